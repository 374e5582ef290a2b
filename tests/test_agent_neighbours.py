"""The agent's neighbour table (expiry, de-duplication, prediction) and its fault injection."""

from __future__ import annotations

import threading

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from agents.vehicle import SimulatedVehicle
from utm.control.vehicle import step
from utm.errors import FleetError
from utm.fleet.uav.neighbours import Inbox, NeighbourTable
from utm.fleet.wire.protocol import State


def _state(uav: str, t: float, seq: int = 0, xi=(0.0, 0.0), v_c=(0.0, 0.0)) -> State:
    return State(uav, seq, t, 0.0, xi, (0.0, 0.0), xi, v_c, 5.0, 1.0, 0, "t", "tube")


def test_expiry_after_the_timeout() -> None:
    table = NeighbourTable(timeout=0.25)
    assert table.offer(_state("a", 1.0), t_now=1.0)
    assert table.offer(_state("b", 1.1), t_now=1.1)
    assert len(table.states(1.25)) == 2
    assert [s.uav for s in table.states(1.30)] == ["b"]  # a: 0.30 s old > 0.25 s
    assert table.states(1.36) == []
    assert table.expired == 2


def test_stale_on_arrival_is_not_kept() -> None:
    table = NeighbourTable(timeout=0.25)
    assert not table.offer(_state("a", 1.0), t_now=1.3)
    assert len(table) == 0


def test_latest_per_sender_wins_and_duplicates_are_counted() -> None:
    table = NeighbourTable(timeout=1.0)
    assert table.offer(_state("a", 1.0, seq=5), 1.0)
    assert not table.offer(_state("a", 1.0, seq=5), 1.0)  # duplicate
    assert not table.offer(_state("a", 0.95, seq=4), 1.0)  # out of order
    assert table.offer(_state("a", 1.05, seq=6), 1.05)
    assert len(table) == 1 and table.states(1.05)[0].seq == 6
    assert table.duplicates == 2
    table.forget("a")
    assert len(table) == 0


def test_timeout_must_be_positive() -> None:
    with pytest.raises(FleetError, match="time-out"):
        NeighbourTable(0.0)


@given(
    xi=st.tuples(st.floats(-10, 10), st.floats(-10, 10)),
    v_c=st.tuples(st.floats(-1, 1), st.floats(-1, 1)),
    age=st.floats(0.0, 0.05),
)
def test_predicted_xi_is_exact_within_one_step(xi, v_c, age) -> None:
    """xi' = xi + v_c h exactly under zero-order hold (specification §5)."""
    p0, v0 = np.array([xi]), np.zeros((1, 2))
    p1, v1 = step(p0, v0, np.array([v_c]), 5.0, age) if age > 0 else (p0, v0)
    table = NeighbourTable(timeout=1.0)
    table.offer(_state("a", 2.0, xi=xi, v_c=v_c), 2.0)
    xi_now, _, _ = table.arrays(2.0 + age)
    np.testing.assert_allclose(xi_now[0], (p1 + v1 / 5.0)[0], atol=1e-9)


def test_inbox_drops_at_the_rate_asked_seeded() -> None:
    n = 4000
    counts = []
    for _ in range(2):
        inbox = Inbox(drop_rate=0.3, seed=7)
        kept = sum(inbox.put(_state("a", i * 0.01, seq=i), i * 0.01, 0.0) for i in range(n))
        counts.append(kept)
        assert inbox.counts.received == n
        assert inbox.counts.dropped == n - kept
    assert counts[0] == counts[1]  # reproducible from the seed
    # Binomial(4000, 0.7): sd ~ 29; 5 sd either side.
    assert abs(counts[0] - 0.7 * n) < 150


def test_inbox_delays_in_scenario_time_and_keeps_order() -> None:
    inbox = Inbox(delay=0.1)
    inbox.put(_state("a", 1.0, seq=1), 1.0, 0.0)
    inbox.put(_state("a", 1.05, seq=2), 1.05, 0.0)
    assert inbox.take(1.09) == []
    assert [s.seq for s, _ in inbox.take(1.10)] == [1]
    assert [s.seq for s, _ in inbox.take(2.0)] == [2]


def test_inbox_is_thread_safe() -> None:
    inbox = Inbox()

    def feed(name: str) -> None:
        for i in range(500):
            inbox.put(_state(name, i * 1e-3, seq=i), i * 1e-3, 0.0)

    threads = [threading.Thread(target=feed, args=(f"u{k}",)) for k in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert len(inbox.take(10.0)) == 2000


@pytest.mark.parametrize(("rate", "delay"), [(-0.1, 0.0), (1.5, 0.0), (0.0, -1.0)])
def test_inbox_rejects_bad_faults(rate: float, delay: float) -> None:
    with pytest.raises(FleetError):
        Inbox(rate, delay)


def test_simulated_vehicle_matches_the_exact_step_whatever_the_timing() -> None:
    """Commands held over uneven intervals integrate exactly (specification §5)."""
    veh = SimulatedVehicle((0.0, 0.0), (0.1, 0.0), l=5.0, t0=0.0)
    p, v = np.array([[0.0, 0.0]]), np.array([[0.1, 0.0]])
    t = 0.0
    for dt, v_c in [(0.05, (1.0, 0.0)), (0.13, (0.0, 1.0)), (0.01, (-0.5, 0.2))]:
        veh.command(t, np.array(v_c))
        p, v = step(p, v, np.array([v_c]), 5.0, dt)
        t += dt
        got_p, got_v = veh.state(t)
        np.testing.assert_allclose(got_p, p[0], atol=1e-12)
        np.testing.assert_allclose(got_v, v[0], atol=1e-12)
    veh.land(t)
    _, v_end = veh.state(t + 5.0)
    assert np.hypot(*v_end) < 1e-6  # brakes to a hover
