"""A host's receive path (batches in, neighbours out), old against new, side by side.

Run: ``.venv/bin/python benchmarks/bench_table.py [--base REV] [--scenario FILE] [--uavs 1000]
[--host 500] [--at 300] [--steps 200] [--quiet-after 20]``

What a host of 500 does every step with what it hears, without Zenoh: each batch of the
city's states (one per batch cell and host, as hosts publish them) through
``StateGate.take_records`` (budgets, plausibility on the arrays, State objects, the inbox),
then ``Inbox.take``, ``NeighbourTable.offer`` of each, ``listen`` around its UAVs in the air
(and their junction regions) and ``heard``: the table the pilot reads. The city is flown by
``utm sim`` to ``--at`` s (as ``bench_pilot.py``); the busiest host of a region partition
hears every state published within r_d and a cell of one of its flying UAVs, its own among
them. After ``--quiet-after`` steps the other host falls silent (a lagging host: the last
flight's hosts held up to 497 silent neighbours), so the table holds, lets go and recalls
silent neighbours every step.

- ``old``: ``utm/fleet/uav/neighbours.py`` and ``agents/link.py`` as they were at ``--base``
  (loaded from git);
- ``new``: this tree's.

Both get the same batches at the same times; what ``heard`` returns must be equal at every
step (checked, untimed). Old and new steps alternate (``time.thread_time``); load affects
both alike. Prints one JSON line at the end.
"""

from __future__ import annotations

import gc
import json
import os
import sys
import tempfile
import time
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
from bench_hosts import generate  # this script's directory is on sys.path
from git_baseline import host_bench_arguments, module_at
from scipy.spatial import cKDTree

import agents.link as new_link
import utm.fleet.uav.neighbours as new_neighbours
from utm.fleet.run.runner import partition
from utm.fleet.uav.pilot import junctions_of
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.plausibility import Bounds, SenderBudget
from utm.scenario import Scenario, load_scenario
from utm.sim import simulate
from utm.sim.junction_rule import listen_region

BASE = "0348104"
"""The session's start: a lock and a heap push per state, a Python loop per silent neighbour."""

CELL = 44.0
"""State cell side, m (``utm run --cell-size 44``, as the 1,000-UAV flights)."""


class Side:
    """One side's gate, inbox and table, as ``agents/host.py`` builds them."""

    def __init__(self, neighbours: ModuleType, link: ModuleType, sc: Scenario, own: list[str],
                 bounds: Bounds, timeout: float) -> None:  # fmt: skip
        self.r_d = sc.r_d
        self.inbox = neighbours.Inbox(0.0, 0.0, 0)
        self.table = neighbours.NeighbourTable(
            timeout, max(sc.n_uav, 1), period=sc.period, hold_silent=True, lost_within=2.0,
            ask_every=1.0,
        )  # fmt: skip
        self.gate = link.StateGate(
            0.0, 1.0, self.inbox, SenderBudget.for_states(1.0 / sc.period, 1.0),
            link.RejectionLog(), [], own={n: k for k, n in enumerate(own)},
        )  # fmt: skip
        self.gate.bounds = bounds

    def step(self, batches: list[bytes], t: float, here: np.ndarray, regions: Any) -> Any:
        """One step's hearing: ``batches`` arrive at scenario time t, then the table's view."""
        for data in batches:
            batch = proto.StateRecords.decode(data)
            self.gate.take_records(batch, None, t, t)  # wall = t: the run's epoch is 0
        for state, _ in self.inbox.take(t):
            self.table.offer(state, t)
        self.table.listen(here, self.r_d, regions)
        return self.table.heard(t)


def _batches(rec: np.ndarray, hosts: np.ndarray) -> list[tuple[int, np.ndarray]]:
    """The records grouped as hosts publish them: per host and batch cell, MAX_BATCH at most."""
    coarse = np.floor_divide(np.floor(rec["p"] / CELL).astype(np.int64), proto.BATCH_CELLS)
    out = []
    for h in np.unique(hosts):
        mine = np.flatnonzero(hosts == h)
        _, which = np.unique(coarse[mine], axis=0, return_inverse=True)
        for c in np.unique(which):
            part = mine[which.reshape(-1) == c]
            for i in range(0, part.size, proto.MAX_BATCH):
                out.append((int(h), part[i : i + proto.MAX_BATCH]))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = host_bench_arguments(__doc__.split("\n\n")[0], BASE, "old code")
    ap.add_argument("--steps", type=int, default=200, help="steps timed, each side")
    ap.add_argument(
        "--quiet-after", type=int, default=20, help="steps before the other host is silent"
    )
    args = ap.parse_args(argv)
    old_neighbours = module_at(args.base, "utm/fleet/uav/neighbours.py", "bench_old_neighbours")
    old_link = module_at(args.base, "agents/link.py", "bench_old_link")
    with tempfile.TemporaryDirectory() as tmp:
        path = args.scenario or generate(args.uavs, Path(tmp))
        sc = load_scenario(path)
    steps = round(args.at / sc.period)
    # The fleet on its own routes (no detours): the table's tubes are the scenario's.
    st = simulate(sc, max_steps=steps, junctions=True, detour_after=None).state
    t0 = steps * sc.period
    h = sc.period
    flying = np.flatnonzero(st.flying)
    groups = partition(sc, args.host, "region")
    host_of = np.zeros(sc.n_uav, dtype=np.intp)
    for g, rows in enumerate(groups):
        host_of[rows] = g
    own = max(range(len(groups)), key=lambda g: int(np.sum(st.flying[groups[g]])))
    own_flying = flying[host_of[flying] == own]
    # Every flying UAV's state; heard if within r_d and a cell of one of ours in the air.
    rec = np.zeros(flying.size, proto.RECORD)
    legs = [min(int(st.leg[i]), len(sc.uavs[i].route) - 1) for i in flying]
    rec["uav"] = [sc.uavs[i].name.encode() for i in flying]
    rec["p"], rec["v"] = st.p[flying], st.v[flying]
    rec["xi"] = st.p[flying] + st.v[flying] / st.l[flying, None]
    rec["v_c"] = st.v[flying]
    rec["l"], rec["v_max"] = st.l[flying], [sc.uavs[i].v_max for i in flying]
    rec["leg"] = legs
    rec["tube"] = [sc.uavs[i].route[g].encode() for i, g in zip(flying, legs, strict=True)]
    rec["area"] = b"tube"
    near = cKDTree(st.p[own_flying]).query(st.p[flying], distance_upper_bound=sc.r_d + CELL)[0]
    heard_rows = np.flatnonzero(np.isfinite(near))
    rec, senders = rec[heard_rows], host_of[flying[heard_rows]]
    chunks = _batches(rec, senders)
    geometry = junctions_of(sc)
    disks = [listen_region(geometry, str(t, "ascii")) for t in set(rec["tube"][senders == own])]
    found = list({(float(d[0][0]), float(d[0][1]), float(d[1])) for d in disks if d is not None})
    regions = (np.array([d[:2] for d in found]), np.array([d[2] for d in found]))
    here = st.p[own_flying]
    timeout = 5 * h
    bounds = Bounds.of_fleet(
        [proto.TubeSpec.from_tube(t) for t in sc.airspace.tubes.values()],
        [u.start for u in sc.uavs], r_a=sc.params.r_a, r_s=sc.params.r_s, r_d=sc.r_d,
        v_max=max(u.v_max for u in sc.uavs), timeout=timeout, period=h,
    )  # fmt: skip
    own_names = [sc.uavs[i].name for i in groups[own]]
    sides = {
        "old": Side(old_neighbours, old_link, sc, own_names, bounds, timeout),
        "new": Side(new_neighbours, new_link, sc, own_names, bounds, timeout),
    }

    def batches_at(k: int) -> list[bytes]:
        t = t0 + k * h
        out = []
        for g, rows in chunks:
            if g != own and k >= args.quiet_after:
                continue  # the other host has fallen silent
            part = rec[rows].copy()
            part["t"], part["wall"], part["seq"] = t, t, k
            out.append(proto.StateRecords(f"host-{g}", part).encode())
        return out

    gc.collect()
    gc.freeze()
    cpu = dict.fromkeys(sides, 0.0)
    most_silent = 0
    total = args.quiet_after + args.steps
    for k in range(total):
        t = t0 + k * h
        data = batches_at(k)
        got = {}
        for name in ("old", "new") if k % 2 == 0 else ("new", "old"):
            c0 = time.thread_time()
            got[name] = sides[name].step(data, t, here, regions)
            if k >= args.quiet_after:
                cpu[name] += time.thread_time() - c0
        a, b = got["old"], got["new"]
        if not (
            a.uavs == b.uavs and np.array_equal(a.xi, b.xi) and np.array_equal(a.reach, b.reach)
        ):
            raise SystemExit(f"old and new tables differ at step {k}")
        most_silent = max(most_silent, sides["new"].table.silent)
    ms = {name: value / args.steps * 1e3 for name, value in cpu.items()}
    load = os.getloadavg()
    table = sides["new"].table
    print(f"Receive path of a host of {len(groups[own])} ({own_flying.size} flying), "
          f"{len(rec)} states heard a step in {len(chunks)} batches, at t = {t0:.1f} s of "
          f"{path.name}; the other host silent after {args.quiet_after} steps (at most "
          f"{most_silent} silent held, {table.left} let go, {table.recalled} recalled); "
          f"{args.steps} steps a side; load {load[0]:.2f}")  # fmt: skip
    print(f"{'':>30} {'old ms':>8} {'new ms':>8} {'new/old':>8}")
    print(f"{'receive + table, per step':>30} {ms['old']:>8.2f} {ms['new']:>8.2f} "
          f"{ms['new'] / ms['old']:>8.3f}")  # fmt: skip
    print(json.dumps({"base": args.base, "host": len(groups[own]), "flying": int(own_flying.size),
                      "heard": len(rec), "batches": len(chunks), "silent_max": most_silent,
                      "steps": args.steps, "ms": ms, "ratio": ms["new"] / ms["old"],
                      "load": load[0]}))  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
