"""``agents.link.StateGate``: a host's batch passes each of its states' checks, as alone."""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from agents.link import RejectionLog, StateGate
from tests.test_agent_guard import Sample
from tests.test_plausibility import BOUNDS, state
from utm.fleet.uav.neighbours import Inbox
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.plausibility import SenderBudget


def _gate(epoch: float, members: dict[str, frozenset[str]] | None = None) -> StateGate:
    gate = StateGate(epoch, 1.0, Inbox(0.0, 0.0, 1), SenderBudget(1e-3, 2.0), RejectionLog(),
                     [], own={"uav0"}, batch_budget=SenderBudget(1e-3, 5.0),
                     members=members)  # fmt: skip
    gate.bounds = BOUNDS
    return gate


def _states(wall: float) -> list[proto.State]:
    out = []
    for n in range(18):
        good = state(uav=f"uav{n % 6}", seq=n, wall=wall - 0.01)
        if n % 5 == 1:
            good = dataclasses.replace(good, t=12.0)  # future
        elif n % 5 == 2:
            good = dataclasses.replace(good, xi=(3.0, 0.0))  # xi disagrees
        out.append(good)
    return out


def test_a_batch_gives_the_inbox_and_the_log_what_its_states_alone_give() -> None:
    wall = time.time()
    epoch = wall - 10.0  # scenario time now: 10 s, as the states' BOUNDS want
    batched, alone = _gate(epoch), _gate(epoch)
    states = _states(wall)
    key = proto.batch_key("utm", (0, 0), "h0")
    batched.on_batch(Sample(key, proto.StateRecords.of_states("h0", states).encode()))  # type: ignore[arg-type]
    for s in states:
        alone.on_state(Sample(proto.state_key("utm", (0, 0), s.uav), proto.encode(s)))  # type: ignore[arg-type]
    now = (time.time() - epoch) + 1.0
    got, want = batched.inbox.take(now), alone.inbox.take(now)
    assert [s for s, _ in got] == [s for s, _ in want] and got
    assert batched.log.rejections.summary() == alone.log.rejections.summary()
    assert set(batched.log.rejections.summary()) == {
        "rate limit",
        "time stamp in the future",
        "xi disagrees with p + v / l",
    }
    assert len(batched.latency) == len(alone.latency) > 0  # uav0's own: none counted
    assert batched.log.drain() and batched.inbox.counts.received == alone.inbox.counts.received


def test_a_batch_keeps_the_selected_records_and_only_its_hosts_uavs() -> None:
    wall = time.time()
    gate = _gate(wall - 10.0, members={"h0": frozenset({"uav1", "uav2"})})
    gate.select = lambda rec: np.flatnonzero(rec["uav"] == b"uav2")
    key = proto.batch_key("utm", (0, 0), "h0")
    two = [state(uav="uav1", wall=wall), state(uav="uav2", wall=wall)]
    gate.on_batch(Sample(key, proto.StateRecords.of_states("h0", two).encode()))  # type: ignore[arg-type]
    assert [s.uav for s, _ in gate.inbox.take(11.0)] == ["uav2"]
    stranger = [state(uav="uav3", wall=wall)]
    gate.on_batch(Sample(key, proto.StateRecords.of_states("h0", stranger).encode()))  # type: ignore[arg-type]
    assert gate.inbox.counts.malformed == 1 and gate.log.rejections.summary() == {"malformed": 1}
