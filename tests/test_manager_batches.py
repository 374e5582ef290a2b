"""The manager's batch path (checks on the batch's arrays) against its single-state path."""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

from tests.fleet_support import write_scenario
from tests.test_agent_guard import Sample
from utm.fleet.manager.recorder import StateRow
from utm.fleet.manager.service import Manager, ManagerConfig
from utm.fleet.wire import protocol as proto
from utm.scenario import load_scenario


def _manager(tmp_path: Path, name: str, epoch: float) -> Manager:
    scenario = write_scenario(tmp_path)
    config = ManagerConfig(scenario=scenario, log=tmp_path / f"{name}.sqlite", epoch=epoch)
    return Manager(config, load_scenario(scenario))


def _states(t: float) -> list[proto.State]:
    rng = np.random.default_rng(3)
    out = []
    for n in range(60):
        p = (float(rng.uniform(0.0, 16.0)), float(rng.uniform(-1.0, 1.0)))
        v = (float(rng.uniform(0.0, 1.0)), 0.0)
        good = proto.State(
            uav=f"uav{n % 20}", seq=n, t=t, wall=time.time(), p=p, v=v,
            xi=(p[0] + v[0] / 5.0, p[1]), v_c=v, l=5.0, v_max=1.0, leg=int(p[0] > 8.0),
            tube="bc" if p[0] > 8.0 else "ab", area="tube",
        )  # fmt: skip
        lie = n % 6
        if lie == 1:
            good = dataclasses.replace(good, t=t + 5.0)  # future
        elif lie == 2:
            good = dataclasses.replace(good, xi=(p[0] + 1.0, p[1]))  # xi disagrees
        elif lie == 3:
            good = dataclasses.replace(good, tube="cd")  # flies a tube not served
        out.append(good)
    return out


def test_a_batch_is_checked_counted_and_logged_as_its_states_alone(tmp_path: Path) -> None:
    # One epoch: both managers put the same states at the same age (each its own epoch, the
    # second one started later; on a loaded machine by more than the oldest age taken).
    epoch = time.time()
    batched, alone = _manager(tmp_path, "batch", epoch), _manager(tmp_path, "alone", epoch)
    try:
        logged: dict[int, list[StateRow]] = {id(batched): [], id(alone): []}
        for m in (batched, alone):
            m._served = {f"uav{n}": {"ab", "bc"} for n in range(20)}
            # 3 states a UAV, a burst of 2 and hardly any refill: the third is over budget
            m.state_budget = type(m.state_budget)(1e-3, 2.0)
            m.recorder.state = logged[id(m)].append  # type: ignore[method-assign]
            m.recorder.states = logged[id(m)].extend  # type: ignore[method-assign]
        wall = time.time()
        states = _states(batched.scenario_time(wall))
        payload = proto.StateRecords.of_states("h0", states).encode()
        key = proto.batch_key("utm", (0, 0), "h0")
        batched._on_batch(Sample(key, payload))  # type: ignore[arg-type]
        for s in states:
            key = proto.state_key("utm", (0, 0), s.uav)
            alone._on_state(Sample(key, proto.encode(s)))  # type: ignore[arg-type]
        assert batched.received["states"] == alone.received["states"] > 0
        assert batched.received["rejected"] == alone.received["rejected"] > 0
        assert batched.rejections.summary() == alone.rejections.summary()
        assert len(batched.rejections.summary()) == 3  # rate, future, xi
        fields = [f for f in StateRow._fields if f != "recv_wall"]

        def rows(m: Manager) -> list[tuple[object, ...]]:
            return [tuple(getattr(r, f) for f in fields) for r in logged[id(m)]]

        assert rows(batched) == rows(alone)
        mismatched = sorted(batched._mismatched)
        assert mismatched == sorted(alone._mismatched) and mismatched  # the "cd" flyers
        with batched._lock, alone._lock:
            assert batched.monitor.counts() == alone.monitor.counts()
    finally:
        batched.close()
        alone.close()
