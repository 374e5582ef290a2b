"""The manager's bookkeeping (utm.fleet.manager.monitor) and the runner's fault syntax, no Zenoh."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from utm.airspace import Tube
from utm.errors import FleetError
from utm.fleet.manager.monitor import Monitor
from utm.fleet.manager.recorder import StateRow
from utm.fleet.run.runner import Fault, check_endpoint_free
from utm.fleet.wire.protocol import Event

TUBES = {
    "ab": Tube("ab", "a", "b", (0.0, 0.0), (8.0, 0.0), 1.5),
    "bc": Tube("bc", "b", "c", (8.0, 0.0), (16.0, 0.0), 1.5),
}
R_S = 0.3


def row(uav: str, t: float, xi: tuple[float, float], leg: int = 0, v=(0.0, 0.0)) -> StateRow:
    tube = ("ab", "bc")[leg]
    return StateRow(uav, int(t * 20), t, t, t, xi[0], xi[1], v[0], v[1], xi[0], xi[1],
                    v[0], v[1], 5.0, 1.0, leg, tube, "tube")  # fmt: skip


def event(uav: str, kind: str, t: float = 0.0, leg: int = 0) -> Event:
    return Event(uav, kind, t, t, leg, None, (0.0, 0.0), {})


def test_conformance_counts_only_after_the_leg_was_entered() -> None:
    m = Monitor(R_S, TUBES)
    m.appeared("u", 0.0)
    # Approaching from outside the band (|y| > r_t - r_s = 1.2): entering, not nonconforming.
    assert m.state(row("u", 0.0, (1.0, 1.4))) == []
    assert m.counts()["nonconforming"] == 0
    assert m.state(row("u", 0.1, (1.5, 1.0))) == []  # now inside: entered
    (lost,) = m.state(row("u", 0.2, (2.0, -1.3)))
    assert lost.kind == "conformance_lost" and lost.detail["tube"] == "ab"
    assert lost.detail["lateral_offset_m"] == pytest.approx(-1.3)
    assert m.counts()["nonconforming"] == 1
    (back,) = m.state(row("u", 0.3, (2.5, 0.0)))
    assert back.kind == "conformance_regained"
    # A new leg starts entering again, even at the edge.
    assert m.state(row("u", 0.4, (8.1, 1.3), leg=1)) == []
    assert m.counts()["nonconforming"] == 0


def test_a_late_state_does_not_move_the_monitor_back() -> None:
    m = Monitor(R_S, TUBES)
    m.appeared("u", 0.0)
    m.state(row("u", 1.0, (1.0, 0.0)))
    m.state(row("u", 0.5, (9.0, 0.0), leg=1))
    assert m.latest_t() == 1.0


def test_conflicts_start_and_end_on_time_aligned_filtered_positions() -> None:
    m = Monitor(R_S, TUBES)
    for u in ("a", "b"):
        m.appeared(u, 0.0)
    m.state(row("a", 1.0, (1.0, 0.0), v=(1.0, 0.0)))
    # b's state is 0.5 s older; brought forward along its velocity it is 0.3 m from a.
    m.state(row("b", 0.5, (0.2, 0.0), v=(1.0, 0.0)))
    (start,) = m.check_conflicts(10.0)
    assert start.kind == "conflict_start" and start.detail["uavs"] == ["a", "b"]
    assert start.detail["filtered_separation_m"] == pytest.approx(0.3)
    assert m.check_conflicts(10.1) == []  # still on: no new event
    assert m.counts()["conflicts"] == 1
    m.state(row("b", 1.1, (3.0, 0.0)))
    (end,) = m.check_conflicts(10.2)
    assert end.kind == "conflict_end" and m.counts()["conflicts_total"] == 1


def test_a_vanished_agent_is_lost_unless_it_completed() -> None:
    m = Monitor(R_S, TUBES)
    for u in ("done", "gone", "home"):
        m.appeared(u, 0.0)
        m.agent_event(event(u, "departed"))
    m.agent_event(event("done", "completed", 5.0, 1))
    m.agent_event(event("home", "stopped", 5.0, 1))
    assert [e.kind for e in m.vanished("done", 6.0)] == ["agent_vanished"]
    assert [e.kind for e in m.vanished("home", 6.0)] == ["agent_vanished"]
    kinds = [e.kind for e in m.vanished("gone", 6.0)]
    assert kinds == ["agent_vanished", "agent_lost"]
    assert m.vanished("gone", 6.1) == []  # once
    c = m.counts()
    assert (c["completed"], c["stopped"], c["lost"], c["flying"]) == (1, 1, 1, 0)
    # Back in reach: flying again (only liveliness decides losses).
    m.appeared("gone", 7.0)
    assert m.status_of("gone") == "waiting"


@settings(max_examples=30, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-2, 18), st.floats(-1.4, 1.4)), min_size=2, max_size=8, unique=True
    )
)
def test_conflicts_are_exactly_the_pairs_closer_than_two_r_s(points: list) -> None:
    m = Monitor(R_S, TUBES)
    for i, p in enumerate(points):
        m.appeared(f"u{i}", 0.0)
        m.state(row(f"u{i}", 1.0, p))
    m.check_conflicts(0.0)
    xy = np.array(points)
    expected = {
        (f"u{i}", f"u{j}")
        for i, j in itertools.combinations(range(len(points)), 2)
        if np.hypot(*(xy[i] - xy[j])) < 2 * R_S
    }
    assert set(m.conflict_pairs()) == {tuple(sorted(p)) for p in expected}


def test_fault_syntax() -> None:
    assert Fault.parse("kill-agent:uav3@60") == Fault("kill-agent", 60.0, uav="uav3")
    assert Fault.parse("kill-agent:2@1.5") == Fault("kill-agent", 1.5, uav="2")
    assert Fault.parse("kill-manager@90:6") == Fault("kill-manager", 90.0, down=6.0)
    assert Fault.parse("kill-manager@90") == Fault("kill-manager", 90.0)
    for bad in ("kill-agent@3", "kill-manager@x", "reboot@3", "kill-agent:a b@3"):
        with pytest.raises(FleetError, match="malformed fault"):
            Fault.parse(bad)


def test_endpoint_check() -> None:
    with pytest.raises(FleetError, match="malformed Zenoh endpoint"):
        check_endpoint_free("udp/127.0.0.1:7447")
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        with pytest.raises(FleetError, match="port in use"):
            check_endpoint_free(f"tcp/127.0.0.1:{port}")
