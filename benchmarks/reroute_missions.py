"""Who gains from re-routing in flight: the re-routed missions' own trips, with and without it.

One demand level of ``benchmarks/throughput_study.py``'s grid (``utm generate grid --rows 5
--cols 5 --spacing 200 --half-width 20``, ``utm generate demand --poisson RATE --uavs RATE*90
--seed SEED``), flown twice side by side as ``utm sim`` does: planned (shortest or
capacity-aware) without and with ``--reroute``. Prints, for the missions that were re-routed,
their mean trip in both runs, the saving the re-route expected, and how many were faster;
and the mean trip of all the other missions in both runs.

Run (about 100 s per base at load 4 on 2 shared cores)::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/reroute_missions.py --rate 24 --base capacity
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/reroute_missions.py --rate 24 --base shortest
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import throughput_study as ts  # noqa: E402

from utm.routing.inflight import ReroutePolicy  # noqa: E402
from utm.routing.replan import replan_capacity  # noqa: E402
from utm.scenario import load_scenario  # noqa: E402
from utm.sim import simulate  # noqa: E402


def trips(m: dict[str, Any], departures: np.ndarray) -> np.ndarray:
    done = [np.nan if c is None else c for c in m["completion_times_s"]]
    return np.asarray(done, dtype=float) - departures


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rate", type=float, default=24.0, help="departures per s")
    ap.add_argument("--window", type=float, default=90.0, help="departure window, s")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--base", choices=("shortest", "capacity"), default="capacity")
    args = ap.parse_args(argv)
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    with tempfile.TemporaryDirectory(prefix="utm-reroute-") as tmp:
        work = Path(tmp)
        net = ts.generated_networks(work, ["grid"], [args.rate])[0]
        n = max(2, round(args.rate * args.window))
        sc = load_scenario(ts.generated_scenario(net, work, args.rate, n, args.seed))
    if args.base == "capacity":
        sc = replan_capacity(sc)
    departures = np.array([u.departure for u in sc.uavs], dtype=float)
    started = time.perf_counter()
    plain = simulate(sc).metrics
    rerouted = simulate(sc, reroute=ReroutePolicy()).metrics
    wall = time.perf_counter() - started
    before, after = trips(plain, departures), trips(rerouted, departures)
    index = {u.name: k for k, u in enumerate(sc.uavs)}
    saving: dict[int, float] = {}
    for e in rerouted["rerouting"]["events"]:
        k = index[e["uav"]]
        saving[k] = saving.get(k, 0.0) + e["expected_old_s"] - e["expected_new_s"]
    moved = np.array(sorted(saving), dtype=np.intp)
    others = np.setdiff1d(np.arange(sc.n_uav), moved)
    expected = float(np.mean(list(saving.values())))
    faster = int(np.sum(after[moved] < before[moved]))
    print(
        f"grid {args.rate:g}/s seed {args.seed}, {args.base} + re-routing: {moved.size} of "
        f"{sc.n_uav} missions re-routed; their mean trip {np.nanmean(before[moved]):.1f} -> "
        f"{np.nanmean(after[moved]):.1f} s (the re-routes expected {expected:.1f} s saved "
        f"each), faster in {faster} of {moved.size}; the other missions "
        f"{np.nanmean(before[others]):.1f} -> {np.nanmean(after[others]):.1f} s; all "
        f"{np.nanmean(before):.1f} -> {np.nanmean(after):.1f} s; {wall:.0f} s wall, load "
        f"average {load} -> {' '.join(f'{x:.2f}' for x in os.getloadavg())}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
