"""Plausibility checks of received states and events (utm.fleet.wire.plausibility, issue 12)."""

from __future__ import annotations

import dataclasses

import pytest

from utm.fleet.uav.neighbours import NeighbourTable
from utm.fleet.wire.plausibility import (
    LOG_EVERY,
    LOG_FIRST,
    Bounds,
    Rejections,
    check_event,
    check_state,
)
from utm.fleet.wire.protocol import Event, State, TubeSpec

TUBE = TubeSpec("ab", "a", "b", (0.0, 0.0), (10.0, 0.0), 1.0)
BOUNDS = Bounds.of_tubes([TUBE], [(-2.0, 0.0)], margin=1.0, v_max=1.0, timeout=0.25,
                         period=0.05)  # fmt: skip


def state(**change: object) -> State:
    good = State(uav="uav1", seq=3, t=10.0, wall=0.0, p=(1.0, 0.0), v=(0.5, 0.0),
                 xi=(1.1, 0.0), v_c=(0.5, 0.0), l=5.0, v_max=1.0, leg=0, tube="ab",
                 area="tube")  # fmt: skip
    return dataclasses.replace(good, **change)  # type: ignore[arg-type]


def test_bounds_cover_tubes_starts_and_margin() -> None:
    assert (BOUNDS.x_min, BOUNDS.x_max, BOUNDS.y_min, BOUNDS.y_max) == (-3.0, 12.0, -2.0, 2.0)


def test_a_real_state_passes() -> None:
    assert check_state(state(), 10.0, BOUNDS) is None
    assert check_state(state(), 10.0 + 0.2, BOUNDS) is None  # within the time-out
    assert check_state(state(t=10.04), 10.0, BOUNDS) is None  # less than a period ahead


def test_a_late_state_is_not_a_wrong_one() -> None:
    """Older than the neighbour time-out (a host whose step took longer) is late, not wrong:
    it passes up to 40 periods (2 s at 20 Hz), beyond it is too old."""
    assert BOUNDS.oldest == pytest.approx(2.0)
    assert check_state(state(), 10.0 + 0.4, BOUNDS) is None
    assert check_state(state(), 10.0 + 1.99, BOUNDS) is None
    assert check_state(state(), 10.0 + 2.01, BOUNDS) == "time stamp too old"
    long = dataclasses.replace(BOUNDS, timeout=3.0)  # the time-out itself, if longer
    assert long.oldest == 3.0 and check_state(state(), 12.5, long) is None


@pytest.mark.parametrize(
    ("change", "reason"),
    [
        ({"t": 10.5}, "time stamp in the future"),  # the phantom wall of issue 12
        ({"t": 1e9}, "time stamp in the future"),
        ({"t": 7.9}, "time stamp too old"),
        ({"p": (1.0, 50.0), "xi": (1.1, 50.0)}, "position outside the airspace"),
        ({"p": (1e308, 0.0), "xi": (1e308, 0.0)}, "position outside the airspace"),
        ({"v": (3.0, 0.0), "xi": (1.6, 0.0)}, "speed above the fleet's v_max"),
        ({"v_c": (0.0, 2.0)}, "speed above the fleet's v_max"),
        ({"v_max": 5.0}, "v_max above the fleet's"),
        ({"xi": (3.0, 0.0)}, "xi disagrees with p + v / l"),
        ({"l": 0.0}, "gain l out of range"),
        ({"seq": 2**63}, "seq out of range"),
        ({"seq": -1}, "seq out of range"),
        ({"leg": 10**6}, "leg out of range"),
        ({"uav": "u" * 1_000_000}, "uav longer than 64 characters"),
        ({"uav": "a/b"}, "uav is not a key chunk"),
        ({"area": "moon"}, "unknown area"),
    ],
)
def test_implausible_states_are_refused_with_a_reason(change: dict, reason: str) -> None:
    assert check_state(state(**change), 10.0, BOUNDS) == reason


def test_events_may_be_late_but_not_from_the_future() -> None:
    event = Event("uav1", "completed", 5.0, 0.0, 0, "ab", (10.0, 0.0))
    assert check_event(event, 100.0, BOUNDS) is None  # queued during an outage
    assert check_event(dataclasses.replace(event, t=1e6), 100.0, BOUNDS) == (
        "time stamp in the future"
    )
    assert check_event(dataclasses.replace(event, p=(0.0, 99.0)), 100.0, BOUNDS) == (
        "position outside the airspace"
    )


def test_rejections_are_counted_and_their_logging_thinned_out() -> None:
    rejections = Rejections()
    logged = [rejections.add("rogue", "time stamp in the future") for _ in range(3 * LOG_EVERY)]
    assert rejections.total == 3 * LOG_EVERY
    assert [n for n in logged if n is not None] == [*range(1, LOG_FIRST + 1), LOG_EVERY,
                                                    2 * LOG_EVERY, 3 * LOG_EVERY]  # fmt: skip
    assert rejections.summary() == {"time stamp in the future": 3 * LOG_EVERY}


def test_the_neighbour_table_is_bounded() -> None:
    table = NeighbourTable(timeout=0.25, max_size=3)
    for i in range(10):
        table.offer(state(uav=f"u{i}"), 10.0)
    assert len(table) == 3 and table.refused == 7
    table.offer(state(uav="u0", seq=4, t=10.05), 10.05)  # a known sender still updates
    assert len(table) == 3
    assert table.offer(state(uav="new", t=10.5), 10.5)  # room again once the others expire


def test_a_sender_budget_cuts_a_flood_to_the_senders_rate() -> None:
    from utm.fleet.wire.plausibility import SenderBudget

    budget = SenderBudget.for_states(20.0, 3.0)  # 60 states a wall second: 120 allowed
    assert budget.burst == 120.0 and budget.rate == 120.0  # 2 wall s at once: a backlog
    flood = sum(budget.take("uav1", 100.0 + k * 1e-4) for k in range(10_000))  # 1 s
    assert 120 <= flood <= 120 + 120 + 1
    # another sender is untouched by uav1's flood
    assert all(budget.take("uav2", 101.0 + k / 60.0) for k in range(600))
    # uav1's own rate goes through again once it stops flooding
    assert all(budget.take("uav1", 200.0 + k / 60.0) for k in range(600))
