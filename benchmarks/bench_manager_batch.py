"""The manager's batch callback, old against new, side by side in this process.

Run: ``.venv/bin/python benchmarks/bench_manager_batch.py [--base REV] [--uavs 1000]
[--batch 200] [--rounds 30]``

A host of the fleet puts one batch (``protocol.StateRecords``, up to ``MAX_BATCH`` records)
per batch cell a period; the manager's ``_on_batch`` checks and logs each record. At 1,000
UAVs the manager used about 0.9 of a core, most of it making a ``State`` object per record
for ``check_state``, then a ``StateRow`` from it. This benchmark feeds the same batches of
plausible states to two managers built on the same scenario:

- ``old``: ``utm/fleet/manager/service.py`` as it was at ``--base`` (loaded from git), one
  State object, ``check_state`` and ``StateRow.from_state`` per record;
- ``new``: this tree's, ``check_records`` on the batch's arrays and ``StateRow.of_records``.

Both managers' monitors and route checks run as in a fleet; the recorder's queue is replaced
by a list (its writer thread would otherwise share the CPU with what is measured). The two
are timed alternately, round by round, and the CPU per record (``time.thread_time``) is
reported with the ratio; load affects both sides alike. Prints one JSON line at the end.
"""

from __future__ import annotations

import argparse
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
from git_baseline import module_at  # this script's directory is on sys.path

from utm.fleet.manager import service
from utm.fleet.wire import protocol as proto
from utm.scenario import load_scenario

BASE = "ec4acf7"
"""The last revision whose manager made a State object per batch record."""

AIRSPACE = """\
name: bench_line
nodes:
{nodes}
tubes:
{tubes}
"""
SCENARIO = """\
name: bench_manager
airspace: line.yaml
seed: 1
period: 0.05
time_limit: 600
r_d: 11
control: {{r_s: 1.0, r_a: 2.0}}
vehicle: {{l: 5}}
uavs:
{uavs}
"""


class _Sample:
    def __init__(self, key: str, data: bytes) -> None:
        self.key_expr, self.data = key, data

    @property
    def payload(self) -> _Sample:
        return self

    def to_bytes(self) -> bytes:
        return self.data


def _scenario(directory: Path, n_uav: int, n_tubes: int = 50) -> Path:
    """A straight line of ``n_tubes`` 100 m tubes and ``n_uav`` UAVs along it."""
    nodes = "\n".join(f"  - {{id: n{i}, x: {100 * i}, y: 0}}" for i in range(n_tubes + 1))
    tubes = "\n".join(
        f"  - {{id: t{i}, from: n{i}, to: n{i + 1}, half_width: 6}}" for i in range(n_tubes)
    )
    (directory / "line.yaml").write_text(AIRSPACE.format(nodes=nodes, tubes=tubes))
    uavs = "\n".join(
        f"  - {{start: [{-5 - (i % 40)}, {(i // 40) % 5 - 2}], v_max: 2.0, route: [t0, t1]}}"
        for i in range(n_uav)
    )
    path = directory / "bench.yaml"
    path.write_text(SCENARIO.format(uavs=uavs))
    return path


def _old_service(base: str) -> ModuleType:
    """``utm.fleet.manager.service`` as it was at ``base``, on the recorder of ``base`` (its
    StateRow was a frozen dataclass)."""
    recorder = module_at(base, "utm/fleet/manager/recorder.py", "bench_old_recorder")
    current = sys.modules["utm.fleet.manager.recorder"]
    sys.modules["utm.fleet.manager.recorder"] = recorder  # what the old service imports
    try:
        return module_at(base, "utm/fleet/manager/service.py", "bench_old_service")
    finally:
        sys.modules["utm.fleet.manager.recorder"] = current


def _batches(manager: Any, names: list[str], size: int, t: float) -> list[bytes]:
    """The fleet's states at scenario time ``t`` as batches of ``size`` (all plausible)."""
    rng = np.random.default_rng(1)
    n = len(names)
    x = rng.uniform(0.0, 5000.0, n)
    y = rng.uniform(-3.0, 3.0, n)
    v = rng.uniform(0.0, 2.0, n)
    leg = np.minimum((x // 100).astype(int), 49)
    states = [
        proto.State(
            uav=names[i],
            seq=1,
            t=t,
            wall=time.time(),
            p=(x[i], y[i]),
            v=(v[i], 0.0),
            xi=(x[i] + v[i] / 5.0, y[i]),
            v_c=(v[i], 0.0),
            l=5.0,
            v_max=2.0,
            leg=int(leg[i]),
            tube=f"t{leg[i]}",
            area="tube",
        )
        for i in range(n)
    ]
    for s in states:  # every tube a UAV flies was served to it
        manager._served.setdefault(s.uav, set()).add(s.tube)
    return [
        proto.StateRecords.of_states("h0", states[i : i + size]).encode() for i in range(0, n, size)
    ]


def _manager(module: ModuleType, scenario: Path, log: Path) -> Any:
    config = module.ManagerConfig(scenario=scenario, log=log, epoch=time.time())
    manager = module.Manager(config, load_scenario(scenario))
    sink: list[Any] = []  # emptied each round: only its count is kept
    manager.recorder.state = sink.append
    manager.recorder.states = sink.extend
    manager.state_budget = type(manager.state_budget)(1e9, 1e9)  # measure the checks
    manager.batch_budget = type(manager.batch_budget)(1e9, 1e9)
    manager.sink = sink
    return manager


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--base", default=BASE, help=f"git revision of the old manager ({BASE})")
    ap.add_argument("--uavs", type=int, default=1000)
    ap.add_argument("--batch", type=int, default=proto.MAX_BATCH)
    ap.add_argument("--rounds", type=int, default=30)
    args = ap.parse_args(argv)
    if not 1 <= args.batch <= proto.MAX_BATCH:
        ap.error(f"--batch must be in 1..{proto.MAX_BATCH}")
    old_module = _old_service(args.base)
    with tempfile.TemporaryDirectory() as tmp:
        directory = Path(tmp)
        scenario = _scenario(directory, args.uavs)
        names = [u.name for u in load_scenario(scenario).uavs]
        sides = {
            "old": _manager(old_module, scenario, directory / "old.sqlite"),
            "new": _manager(service, scenario, directory / "new.sqlite"),
        }
        cpu = {side: 0.0 for side in sides}
        logged = {side: 0 for side in sides}
        records = 0
        gc.collect()
        gc.freeze()  # as the manager does before its loop (processes.freeze_loaded)
        key = proto.batch_key("utm", (0, 0), "h0")
        try:
            for r in range(args.rounds):
                t = sides["new"].scenario_time(time.time())
                payloads = _batches(sides["new"], names, args.batch, t)
                _batches(sides["old"], names, args.batch, t)  # its served routes
                order = ("old", "new") if r % 2 == 0 else ("new", "old")
                for side in order:
                    m = sides[side]
                    before = m.received["states"]
                    c0 = time.thread_time()
                    for data in payloads:
                        m._on_batch(_Sample(key, data))
                    cpu[side] += time.thread_time() - c0
                    if m.received["states"] - before != args.uavs:
                        raise SystemExit(f"{side}: {m.received['states'] - before} states kept")
                    logged[side] += len(m.sink)
                    m.sink.clear()
                records += args.uavs
            if list(logged.values()) != [records, records]:
                raise SystemExit("the two managers logged different numbers of rows")
        finally:
            for m in sides.values():
                m.close()
    per = {side: cpu[side] / records * 1e6 for side in cpu}
    load = os.getloadavg()
    print(f"manager _on_batch, {args.uavs} UAVs in batches of {args.batch}, "
          f"{args.rounds} rounds ({records} records a side), load {load[0]:.2f}")  # fmt: skip
    print(f"{'side':>5} {'CPU us/record':>14} {'CPU ms per period of the fleet':>31}")
    for side in ("old", "new"):
        print(f"{side:>5} {per[side]:>14.2f} {per[side] * args.uavs / 1e3:>31.2f}")
    print(f"new/old = {per['new'] / per['old']:.3f}")
    print(json.dumps({"base": args.base, "uavs": args.uavs, "batch": args.batch,
                      "rounds": args.rounds, "us_per_record": per,
                      "ratio_new_old": per["new"] / per["old"], "load": load[0]}))  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
