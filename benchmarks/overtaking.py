"""Overtaking at city scale (issue 9): the loop flown with the old and the new default gains.

``scenarios/overtaking_loop.yaml`` (12 UAVs) and ``overtaking_loop_24.yaml`` (24 UAVs): half
the UAVs at 7.5 m/s, half at 15 m/s, two laps of a square loop of four 400 m tubes, 50 m wide.
Each seed is flown twice, side by side in one run of this script:

- **old**: the defaults before the period-aware gain, ``ControlParams.for_scale`` without a
  period (k2 = v_max (0.03 (r_a - r_s))^2 = 0.1215 m^3/s here);
- **new**: the scenario as ``utm sim`` flies it, ``for_scale`` at the file's period
  (k2 = v_max (0.3 * 2 h v_max / gamma)^2 = 12.15 m^3/s at h = 0.05 s, gamma = 0.5).

Free flow is each UAV's completion time alone, from the same start on the same route
(``utm.sim.batch.free_flow``). Per run the table gives the fast and the slow UAVs' median
completion against their median free flow, and the metrics' violation accounting
(metrics.json: separation / tube / physical violations, unrecovered and stalled UAVs).
The target (issue 9): fast median within 15 % of free flow, 0 violations.

Usage::

    python benchmarks/overtaking.py                      # seeds 1-3, 12 and 24 UAVs
    python benchmarks/overtaking.py --seeds 5 --fleets 12
    python benchmarks/overtaking.py --check              # exit 1 if the new gains miss the target

Each run is ``utm sim scenarios/overtaking_loop[_24].yaml --seed S`` (new gains), or the same
file with ``control: {k2: 0.1215}`` (old gains).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from utm.control import ControlParams
from utm.scenario import Scenario, load_scenario
from utm.sim import simulate
from utm.sim.batch import free_flow

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"
FILES = {12: SCENARIOS / "overtaking_loop.yaml", 24: SCENARIOS / "overtaking_loop_24.yaml"}
TARGET = 1.15
"""Issue 9: the fast UAVs' median completion within 15 % of their free flow."""


def old_gains(sc: Scenario) -> Scenario:
    """``sc`` with the parameters it left to ``for_scale`` derived as before: no period."""
    p = sc.params
    old = ControlParams.for_scale(
        p.r_s, p.r_a, max(u.v_max for u in sc.uavs), margin_share=p.margin_share
    )
    derived = {name: getattr(old, name) for name in sc.derived_params}
    return dataclasses.replace(sc, params=dataclasses.replace(p, **derived))


def fly(sc: Scenario, alone: np.ndarray) -> dict[str, Any]:
    """One run: medians of the fast and slow UAVs against free flow, and the accounting."""
    t0 = time.perf_counter()
    m = simulate(sc).metrics
    wall = time.perf_counter() - t0
    # A UAV that did not complete counts as never finishing, so it can only raise a median.
    done = np.array([np.inf if c is None else c for c in m["completion_times_s"]])
    v = np.array([u.v_max for u in sc.uavs])
    fast = v == v.max()
    out: dict[str, Any] = {
        "k2": sc.params.k2,
        "completed": m["completed"],
        "n": sc.n_uav,
        "end_reason": m["end_reason"],
        "violations": (
            m["separation_violations"],
            m["tube_violations"],
            m["physical_separation_violations"],
            len(m["unrecovered_uavs"]),
            len(m["stalled_uavs"]),
        ),
        "min_sep": m["min_filtered_separation_after_recovery_m"],
        "wall_s": wall,
    }
    for name, rows in (("fast", fast), ("slow", ~fast)):
        out[name] = float(np.median(done[rows]))
        out[f"{name}_free"] = float(np.median(alone[rows]))
        out[f"{name}_x"] = out[name] / out[f"{name}_free"]
    return out


def row(fleet: int, seed: int, gains: str, r: dict[str, Any]) -> str:
    sep, tube, phys, unrec, stall = r["violations"]
    return (
        f"| {fleet} | {seed} | {gains} | {r['k2']:.4g} | {r['completed']}/{r['n']} "
        f"| {r['fast']:.1f} / {r['fast_free']:.1f} ({100 * (r['fast_x'] - 1):+.1f} %) "
        f"| {r['slow']:.1f} / {r['slow_free']:.1f} ({100 * (r['slow_x'] - 1):+.1f} %) "
        f"| {sep} / {tube} / {phys} / {unrec} / {stall} | {r['min_sep']:.3f} "
        f"| {r['wall_s']:.1f} |"
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3, help="seeds 1..N per fleet (3)")
    ap.add_argument(
        "--fleets", type=int, nargs="+", default=[12, 24], choices=sorted(FILES), help="(12 24)"
    )
    ap.add_argument("--check", action="store_true", help="exit 1 if the new gains miss the target")
    args = ap.parse_args(argv)
    if args.seeds < 1:
        ap.error("--seeds must be at least 1")
    print(
        "| UAVs | seed | gains | k2 (m^3/s) | completed | fast median / free flow (s) "
        "| slow median / free flow (s) | violations sep / tube / phys / unrecovered / stalled "
        "| min filtered sep. after recovery (m) | wall (s) |"
    )
    print("|" + "---|" * 10)
    began = time.perf_counter()
    worst: list[float] = []
    clean = True
    for fleet in args.fleets:
        for seed in range(1, args.seeds + 1):
            sc = load_scenario(FILES[fleet], seed=seed)
            alone = free_flow(sc)  # k2 plays no part for a UAV alone
            for gains, flown in (("old", old_gains(sc)), ("new", sc)):
                r = fly(flown, alone)
                print(row(fleet, seed, gains, r), flush=True)
                if gains == "new":
                    worst.append(r["fast_x"])
                    clean &= r["completed"] == r["n"] and not any(r["violations"])
    print(
        f"\nnew gains: fast median at most {100 * (max(worst) - 1):+.1f} % of free flow "
        f"(target +{100 * (TARGET - 1):.0f} %), {'0 violations' if clean else 'VIOLATIONS'}; "
        f"{time.perf_counter() - began:.0f} s wall"
    )
    if args.check and not (clean and max(worst) <= TARGET):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
