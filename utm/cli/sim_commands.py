"""``utm sim``: fly a scenario in fast time and write its report."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from utm.cli.app import app, out, report_errors
from utm.scenario import load_scenario
from utm.sim import simulate
from utm.sim.output import write_report


@app.command()
@report_errors
def sim(
    scenario: Annotated[Path, typer.Argument(help="Scenario YAML file (docs/scenario-format.md).")],
    out_dir: Annotated[
        Path, typer.Option("--out", help="Directory for metrics.json, trajectories and figures.")
    ],
    period: Annotated[
        float | None, typer.Option(help="Control period h in s (default: the scenario's).")
    ] = None,
    seed: Annotated[
        int | None, typer.Option(help="Seed for the scenario's random draws (another trial).")
    ] = None,
    time_limit: Annotated[
        float | None, typer.Option(help="Simulated time limit in s (default: the scenario's).")
    ] = None,
    figures: Annotated[bool, typer.Option(help="Draw the figures.")] = True,
) -> None:
    """Simulate a scenario in fast time: metrics, trajectories and the paper's figures."""
    sc = load_scenario(scenario, seed=seed).with_overrides(period=period, time_limit=time_limit)
    columns = (TextColumn("[bold]{task.description}"), BarColumn(),
               TextColumn("t = {task.completed:.1f} / {task.total:.0f} s  {task.fields[done]}"),
               TimeElapsedColumn())  # fmt: skip
    with Progress(*columns, console=out, transient=True) as bar:
        task = bar.add_task(sc.name, total=sc.time_limit, done="")

        def progress(t: float, completed: int, n_uav: int) -> None:
            bar.update(task, completed=t, done=f"{completed}/{n_uav} completed")

        result = simulate(sc, progress=progress)
    write_report(result, out_dir, figures=figures)
    _summary(result.metrics, out_dir)


def _summary(m: dict[str, Any], out_dir: Path) -> None:
    """A few lines: completion, the two safety minima against their bounds, violations."""

    def f(x: float | None) -> str:
        return "n/a" if x is None else f"{x:.4g} m"

    r_s = m["safety_radius_m"]
    when = m["t_all_completed_s"]
    out.print(
        f"{m['completed']}/{m['n_uav']} completed"
        + (f", all at {when:.2f} s" if when is not None else "")
        + f" ({m['steps']} steps of {m['control_period_s']} s, {m['wall_s']:.1f} s wall)"
    )
    out.print(
        f"min filtered separation {f(m['min_filtered_separation_m'])} (after recovery "
        f"{f(m['min_filtered_separation_after_recovery_m'])}, bound 2 r_s = {2 * r_s:g} m); "
        f"min physical {f(m['min_separation_m'])}"
    )
    out.print(
        f"min tube-edge distance {f(m['min_tube_edge_distance_m'])} (after recovery "
        f"{f(m['min_tube_edge_distance_after_recovery_m'])}, bound r_s = {r_s:g} m)"
    )
    sv, tv, stuck = m["separation_violations"], m["tube_violations"], len(m["not_completed"])
    style = "green" if sv == tv == stuck == 0 else "yellow"
    out.print(
        f"[{style}]violations after recovery: separation {sv}, tube {tv}; "
        f"not completed at the time limit: {stuck}[/{style}]"
    )
    out.print(f"report written to {out_dir}/ (metrics.json, trajectories.npz, routes.json, *.png)")
