"""A neighbour whose process is alive but starved of CPU: silent, its tokens still there.

Replayed from the log of a 1,000-UAV host flight (README, Fleet): uav873's host stepped at
about 1.5 Hz for 4 s, its UAV braking after each step, while uav308 of another host flew up
behind it at 10 m/s and came within 0.73 m (2 r_s = 4 m). After the time-out the table let
uav873 go as one that "may have left earshot" (``far + v_max (T - h) > r_d``: 9.1 + 2 > 11 m),
so uav308's law never saw it again. Known open: the fix needs the manager's word on where a
silent, live neighbour is (README, Known limitations); until then this test fails.
"""

from __future__ import annotations

import pytest

from utm.fleet.uav.neighbours import NeighbourTable
from utm.fleet.wire.protocol import State

PERIOD = 0.05
TIMEOUT = 5 * PERIOD  # the agents' and hosts' default neighbour time-out
R_D = 11.0  # r_s + r_a + 2 v_max / l of the flight: 2 + 5 + 2 * 10 / 5

# uav873's last state before a stall of 0.7 s (the log, t = 401.80 s), braked, command held.
STALLED = State(
    uav="uav873", seq=6134, t=401.8, wall=0.0,
    p=(412.9268, 857.4650), v=(-0.0184, -0.2333), xi=(412.9231, 857.4184),
    v_c=(-0.7870, -9.9690), l=5.0, v_max=10.0, leg=20, tube="n-205-m51_n-446-m210", area="tube",
)  # fmt: skip
FOLLOWER_P = (413.9137, 866.5418)  # uav308's position at t = 402.10 s, 9.1 m behind


def _table() -> NeighbourTable:
    table = NeighbourTable(TIMEOUT, period=PERIOD, hold_silent=True)
    table.token("alive", STALLED.uav, True, 401.0)  # its process is up: the token stays
    assert table.offer(STALLED, 401.8)
    table.listen(FOLLOWER_P, R_D)
    return table


def test_a_silent_live_neighbour_is_held_within_the_time_out():
    heard = _table().heard(401.8 + TIMEOUT - PERIOD)
    assert heard.uavs == [STALLED.uav]


@pytest.mark.xfail(
    strict=True,
    reason="known open (README, Known limitations): a silent neighbour whose process is alive "
    "is let go after the time-out as 'may have left earshot', also when it is starved of CPU",
)
def test_a_starved_neighbour_is_still_held_after_the_time_out():
    # 0.3 s of silence: past the time-out; it braked within v_max (T - h) of its last state.
    heard = _table().heard(402.1)
    assert heard.uavs == [STALLED.uav]
