"""The manager's fleet log (``utm.fleet.manager.recorder.Recorder``): CPU per state logged,
old against new, side by side in this process.

Run: ``.venv/bin/python benchmarks/bench_fleet_log.py [--base REV] [--uavs 1000]
[--seconds 60] [--rounds 3]``

At 1,000 UAVs the manager logs 20,000 states a wall second; in a profile of the 1,000-UAV
city its writer thread took about 30 % of a core, on a machine whose 2 cores the hosts need.
This benchmark logs ``--seconds`` of such a fleet (``--uavs`` UAVs at 20 Hz, each flush one
commit interval's rows, as the writer thread commits them) into a fresh log file, with:

- ``old``: ``utm/fleet/manager/recorder.py`` as it was at ``--base`` (loaded from git);
- ``new``: this tree's.

Rounds alternate old and new, each on its own new file; CPU time of this process
(``time.process_time``: the writer's commits run here). Prints one JSON line at the end.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path
from types import ModuleType

from git_baseline import module_at

import utm.fleet.manager.recorder as new_recorder

BASE = "0348104"
"""The session's start: an index on (uav, t) kept at every insert."""


def _log(module: ModuleType, path: Path, uavs: int, steps: int) -> float:
    """CPU s to log ``steps`` periods of ``uavs`` states through ``module.Recorder``."""
    per_flush = max(1, round(0.2 / 0.05))  # the default commit interval holds 4 periods
    rec = module.Recorder(path, commit_interval=3600.0)  # flushed here, not by its thread
    names = [f"uav{k}" for k in range(uavs)]
    cpu = 0.0
    for k in range(steps):
        t = k * 0.05
        wall = 1e9 + t
        rows = [
            module.StateRow(u, k, t, wall, wall + 0.01, x, 2 * x, 1.0, 2.0, x + 0.2, 2 * x + 0.4,
                            1.0, 2.0, 5.0, 10.0, 3, "n-1-m2_n-3-m4", "tube")
            for x, u in zip(map(float, range(uavs)), names, strict=True)
        ]  # fmt: skip
        c0 = time.process_time()  # the rows are the manager's already: not timed
        rec.states(rows)
        if k % per_flush == per_flush - 1:
            rec.flush()
        cpu += time.process_time() - c0
    c0 = time.process_time()
    rec.close()
    return cpu + time.process_time() - c0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--base", default=BASE, help=f"git revision of the old recorder ({BASE})")
    ap.add_argument("--uavs", type=int, default=1000)
    ap.add_argument("--seconds", type=float, default=60.0, help="fleet seconds logged a round")
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args(argv)
    old = module_at(args.base, "utm/fleet/manager/recorder.py", "bench_old_recorder")
    sides = {"old": old, "new": new_recorder}
    steps = round(args.seconds / 0.05)
    cpu = dict.fromkeys(sides, 0.0)
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.rounds):
            for name in ("old", "new") if r % 2 == 0 else ("new", "old"):
                cpu[name] += _log(sides[name], Path(tmp) / f"{name}{r}.sqlite", args.uavs, steps)
    rows = args.rounds * steps * args.uavs
    us = {name: value / rows * 1e6 for name, value in cpu.items()}
    load = os.getloadavg()
    print(f"Fleet log: {args.uavs} UAVs x {steps} periods a round, {args.rounds} rounds a side; "
          f"load {load[0]:.2f}")  # fmt: skip
    print(f"{'':>22} {'old':>8} {'new':>8} {'new/old':>8}")
    print(f"{'us CPU per state':>22} {us['old']:>8.2f} {us['new']:>8.2f} "
          f"{us['new'] / us['old']:>8.3f}")  # fmt: skip
    print(json.dumps({"base": args.base, "uavs": args.uavs, "steps": steps,
                      "rounds": args.rounds, "us_per_state": us,
                      "ratio": us["new"] / us["old"], "load": load[0]}))  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
