"""The figure of the calculation-speed comparison, in the layout of the paper's Fig. "compare".

Two panels, log time axis: mean controller wall time per control step against the number of
UAVs (at fixed r_s) and against the safety radius r_s (at fixed N), one line per method, with
the standard deviation over trials as error bars and the CPU time dotted.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

LABELS = {
    "law": "distributed law (ours, utm.control)",
    "planner_centralised": "receding-horizon planner, centralised",
    "planner_sequential": "receding-horizon planner, per UAV",
}
MARKERS = {"law": "o", "planner_centralised": "s", "planner_sequential": "^"}


def plot_calc_speed(result: dict[str, Any], path: str | Path) -> None:
    """Write the two-panel figure of ``result`` (as :func:`run_comparison` returns) to ``path``."""
    # A bare Figure (no pyplot): no global backend state, nothing to close.
    fig = Figure(figsize=(10, 4), layout="constrained")
    ax_n, ax_r = fig.subplots(1, 2)
    sweep = result["sweep"]
    for method in result["methods"]:
        for ax, flag, key in ((ax_n, "in_n_sweep", "n_uav"), (ax_r, "in_r_s_sweep", "r_s")):
            rows = sorted((r for r in result["settings"] if r[flag]), key=lambda r: r[key])
            if not rows:
                continue
            x = [r[key] for r in rows]
            y = [1e3 * r["methods"][method]["mean_step_s"] for r in rows]
            e = [1e3 * r["methods"][method]["std_step_s"] for r in rows]
            line = ax.errorbar(
                x,
                y,
                yerr=e,
                marker=MARKERS.get(method, "x"),
                capsize=3,
                label=LABELS.get(method, method),
            )
            # CPU time of the same work: the steadier measure on a shared machine.
            cpu = [1e3 * r["methods"][method]["mean_step_cpu_s"] for r in rows]
            ax.plot(x, cpu, ls=":", lw=1, color=line.lines[0].get_color())
    trials = result["trials"]
    ax_n.set(
        xlabel="number of UAVs N",
        ylabel="mean computation time per control step (ms)",
        yscale="log",
        title=f"(a) r_s = {sweep['at_r_s']:g} m",
    )
    ax_r.set(
        xlabel="safety radius r_s (m)",
        ylabel="mean computation time per control step (ms)",
        yscale="log",
        title=f"(b) N = {sweep['at_n_uav']}",
    )
    ax_n.xaxis.set_major_locator(MaxNLocator(integer=True))
    for ax in (ax_n, ax_r):
        ax.grid(True, which="both", alpha=0.3)
    ax_n.legend(fontsize=8, loc="best")
    fig.suptitle(
        f"Controller time per step until UAV 1 passes: wall time, mean ± std over {trials} "
        f"trial{'s' if trials != 1 else ''} (dotted: CPU time), control period "
        f"{result['control_period_s']:g} s",
        fontsize=10,
    )
    fig.savefig(path, dpi=120)
