"""Seed sweep of the junction gallery (docs/junctions.md): completion, time lost, violations.

For every scenario of ``scenarios/junctions/`` and every seed, flies the scenario with the
junction rule (``utm sim``'s default) and, with ``--baseline``, with the law alone
(``--no-junction-rule``). The **time lost** of a UAV is its completion time minus its free-flow
time: the time the same UAV takes alone, from the same start on the same route (all the
single-UAV trials of a seed flown side by side in one simulation, ``utm.sim.batch``).

Prints a Markdown table (README, "Junctions"): per junction the UAVs per run, runs that
completed, end reasons, separation / tube / physical-separation violations summed over the
runs, the mean free-flow time, and the mean and largest time lost over all UAVs of all runs.

Usage::

    python benchmarks/junction_sweep.py                    # 20 seeds per junction
    python benchmarks/junction_sweep.py --seeds 3 --baseline
    python benchmarks/junction_sweep.py --only plus,t_head_on --seeds 5
"""

from __future__ import annotations

import argparse
import time
from collections import Counter
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from utm.scenario import load_scenario
from utm.sim import simulate
from utm.sim.batch import free_flow

GALLERY = Path(__file__).resolve().parent.parent / "scenarios" / "junctions"


def gallery(only: Iterable[str] = ()) -> list[Path]:
    """The gallery's scenario files (all, or those named in ``only``), by name."""
    files = sorted(GALLERY.glob("*.yaml"))
    wanted = set(only)
    return [f for f in files if not wanted or f.stem in wanted]


def run(path: Path, seed: int, baseline: bool) -> dict[str, Any]:
    """One seed of one junction: metrics with the rule, free flow, optionally the law alone."""
    sc = load_scenario(path, seed=seed)
    m = simulate(sc).metrics
    alone = free_flow(sc)
    done = np.array([np.nan if c is None else c for c in m["completion_times_s"]])
    out: dict[str, Any] = {
        "n": sc.n_uav,
        "completed": m["completed"],
        "end_reason": m["end_reason"],
        "violations": (
            m["separation_violations"],
            m["tube_violations"],
            m["physical_separation_violations"],
        ),
        "free_flow": alone,
        "lost": done - alone,
        "t_all": m["t_all_completed_s"],
    }
    if baseline:
        b = simulate(sc, junctions=False).metrics
        out["baseline"] = (b["completed"], b["end_reason"])
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20, help="seeds 1..N per junction (20)")
    ap.add_argument("--only", default="", help="comma-separated gallery names")
    ap.add_argument("--baseline", action="store_true", help="also fly the law alone")
    args = ap.parse_args()
    only = [s for s in args.only.split(",") if s]
    head = (
        "| junction | UAVs | runs completed | end reasons | violations sep / tube / phys "
        "| free flow mean (s) | time lost mean / max (s) | last completion max (s) |"
    )
    if args.baseline:
        head += " law alone: completed (mean), gridlocks |"
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    began = time.perf_counter()
    for path in gallery(only):
        rows = [run(path, s, args.baseline) for s in range(1, args.seeds + 1)]
        n = rows[0]["n"]
        full = sum(r["completed"] == r["n"] for r in rows)
        reasons = Counter(r["end_reason"] for r in rows)
        viol = np.sum([r["violations"] for r in rows], axis=0)
        ff = np.concatenate([r["free_flow"] for r in rows])
        lost = np.concatenate([r["lost"] for r in rows])
        t_all = [r["t_all"] for r in rows if r["t_all"] is not None]
        line = (
            f"| {path.stem} | {n} | {full}/{len(rows)} "
            f"| {', '.join(f'{k} {v}' for k, v in sorted(reasons.items()))} "
            f"| {viol[0]} / {viol[1]} / {viol[2]} | {np.nanmean(ff):.1f} "
            f"| {np.nanmean(lost):.1f} / {np.nanmax(lost):.1f} "
            f"| {max(t_all) if t_all else float('nan'):.1f} |"
        )
        if args.baseline:
            base = [r["baseline"] for r in rows]
            mean_done = np.mean([c for c, _ in base])
            locks = sum(e == "gridlock" for _, e in base)
            line += f" {mean_done:.1f}/{n}, {locks}/{len(rows)} |"
        print(line, flush=True)
    print(f"\n{args.seeds} seeds per junction, {time.perf_counter() - began:.0f} s wall")


if __name__ == "__main__":
    main()
