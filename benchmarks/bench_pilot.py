"""A host's pilot step (``Pilot.commands``), old against new, side by side in this process.

Run: ``.venv/bin/python benchmarks/bench_pilot.py [--base REV] [--scenario FILE]
[--uavs 1000] [--host 500] [--at 300] [--repeats 40]``

At 1,000 UAVs in 2 hosts of 500 a host's loop spent 22 % in ``Pilot.commands``, 17 % in its
junction walls, mostly Python loops over the own rows and the states heard (tube codes, own
states heard back). This benchmark takes a city fleet (``utm generate demand`` on the shipped
Voronoi city, as ``bench_hosts.py``; or ``--scenario``), flies it with ``utm sim`` to ``--at``
s, then gives one host's pilot (``--host`` UAVs of a region partition, as ``utm run
--partition region``) every flying UAV's state as heard, exactly, and times:

- ``old``: ``utm/fleet/uav/pilot.py`` as it was at ``--base`` (loaded from git);
- ``new``: this tree's.

Both get the same rows, legs and states; their walls and commands must be equal (checked)
before anything is timed. The two are timed alternately (``time.thread_time``); load affects
both alike. Prints one JSON line at the end.
"""

from __future__ import annotations

import gc
import json
import os
import sys
import tempfile
import time
from inspect import signature
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
from bench_hosts import generate  # this script's directory is on sys.path
from git_baseline import host_bench_arguments, module_at

from utm.fleet.run.runner import partition
from utm.fleet.uav import pilot as new_pilot
from utm.fleet.uav.neighbours import Heard
from utm.scenario import Scenario, load_scenario
from utm.sim import simulate

BASE = "db18ae0"
"""The last revision whose pilot looped in Python over rows and states for its walls."""


def _host(module: ModuleType, sc: Scenario, rows: list[int]) -> Any:
    """A host's pilot of UAVs ``rows`` (as agents/host.py builds it)."""
    return module.Pilot(
        [module.PilotUAV.of_scenario(sc, i) for i in rows],
        sc.params,
        sc.r_d,
        sc.period,
        0.0,
        module.junctions_of(sc),
        12,
        neighbour_timeout=5 * sc.period,
    )


def main(argv: list[str] | None = None) -> int:
    ap = host_bench_arguments(__doc__.split("\n\n")[0], BASE, "old pilot")
    ap.add_argument("--repeats", type=int, default=40)
    args = ap.parse_args(argv)
    old_module = module_at(args.base, "utm/fleet/uav/pilot.py", "bench_old_pilot")
    with tempfile.TemporaryDirectory() as tmp:
        path = args.scenario or generate(args.uavs, Path(tmp))
        sc = load_scenario(path)
    steps = round(args.at / sc.period)
    # The fleet on its own routes (no detours, where the simulator has them): the pilots
    # are built on the scenario's routes.
    plain = {"detour_after": None} if "detour_after" in signature(simulate).parameters else {}
    st = simulate(sc, max_steps=steps, junctions=True, **plain).state
    t = steps * sc.period
    flying = np.flatnonzero(st.flying)
    hosts = partition(sc, args.host, "region")
    own = max(hosts, key=lambda h: int(np.sum(st.flying[h])))  # the busiest host
    # Every flying UAV's state as heard, exactly (a host hears its own back too).
    xi = st.p[flying] + st.v[flying] / st.l[flying, None]
    legs = [min(int(st.leg[i]), len(sc.uavs[i].route) - 1) for i in flying]
    heard = Heard(
        xi=xi, reach=np.zeros(len(flying)), age=np.zeros(len(flying)), p=st.p[flying].copy(),
        tubes=[sc.uavs[i].route[g] for i, g in zip(flying, legs, strict=True)],
        uavs=[sc.uavs[i].name for i in flying],
    )  # fmt: skip
    pilots = {"old": _host(old_module, sc, own), "new": _host(new_pilot, sc, own)}
    for pilot in pilots.values():
        for k, i in enumerate(own):
            if st.flying[i]:
                pilot.phase[k] = new_pilot.FLYING
                pilot.leg[k] = st.leg[i]
    k_step = steps
    p, v = st.p[own].copy(), st.v[own].copy()
    got = {side: pilot.commands(k_step, t, p, v, heard) for side, pilot in pilots.items()}
    if not (
        np.array_equal(got["old"].v_c, got["new"].v_c)
        and np.array_equal(got["old"].area, got["new"].area)
    ):
        raise SystemExit("old and new pilots gave different commands")
    rows = got["new"].rows
    xi_rows = p[rows] + v[rows] / pilots["new"].l[rows, None]
    self_row = np.array([pilots["new"].own.get(u, -1) for u in heard.uavs], dtype=np.intp)
    walls = {s: pl._walls(t, rows, xi_rows, heard, self_row) for s, pl in pilots.items()}
    assert walls["old"] is not None and walls["new"] is not None
    if not all(np.array_equal(a, b) for a, b in zip(walls["old"], walls["new"], strict=True)):
        raise SystemExit("old and new pilots gave different walls")
    held = int(walls["new"][0].size)
    gc.collect()
    gc.freeze()
    cpu = {(what, side): 0.0 for what in ("commands", "walls") for side in pilots}
    for r in range(args.repeats):
        for side in ("old", "new") if r % 2 == 0 else ("new", "old"):
            pilot = pilots[side]
            c0 = time.thread_time()
            pilot.commands(k_step, t, p, v, heard)
            c1 = time.thread_time()
            pilot._walls(t, rows, xi_rows, heard, self_row)
            cpu["commands", side] += c1 - c0
            cpu["walls", side] += time.thread_time() - c1
    ms = {key: value / args.repeats * 1e3 for key, value in cpu.items()}
    load = os.getloadavg()
    print(f"Pilot of a host of {len(own)} ({rows.size} flying, {held} held at junctions), "
          f"{len(flying)} states heard, at t = {t:.1f} s of {path.name}; {args.repeats} "
          f"repeats a side; load {load[0]:.2f}")  # fmt: skip
    print(f"{'':>22} {'old ms':>8} {'new ms':>8} {'new/old':>8}")
    for what, label in (("commands", "Pilot.commands (all)"), ("walls", "Pilot._walls")):
        old, new = ms[what, "old"], ms[what, "new"]
        print(f"{label:>22} {old:>8.2f} {new:>8.2f} {new / old:>8.3f}")
    print(
        json.dumps(
            {
                "base": args.base,
                "host": len(own),
                "flying": int(rows.size),
                "heard": len(flying),
                "held": held,
                "t": t,
                "repeats": args.repeats,
                "ms": {f"{w}_{s}": v for (w, s), v in ms.items()},
                "load": load[0],
            }
        )
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
