"""A dead neighbour's reach: held for good (docs/protocol.md, "A silent neighbour stays an
obstacle"), but no larger than what it may have flown before it braked.

tests/test_faults.py's killed agent: uav3 was killed 0.87 m beside uav2's lane (2 r_s = 0.6 m).
Its lag (age on arrival) is at least a period (states are taken at the next step) and two
after one late message (10 ms of wall time at speed-up 5), so its held reach v_max (T + lag - h)
was 0.30 m: more than the 0.27 m of room, and uav2's remedy stopped it behind the dead UAV
until the time limit (2 of 3 runs under load). Once silent, a sender whose session ended
published its last state within T - h of the one held (a later one would have arrived by now,
if it was published where we listen) and braked a period after: v_max (T - h), whatever its lag.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from utm.fleet.uav.neighbours import NeighbourTable
from utm.fleet.wire.protocol import State

H = 0.05
T = 5 * H
LAG = 2 * H
S = State(
    uav="uav3", seq=1, t=6.10, wall=0.0, p=(3.44, 0.14), v=(1.0, 0.0), xi=(3.64, 0.14),
    v_c=(1.0, 0.0), l=5.0, v_max=1.0, leg=0, tube="ab", area="tube",
)  # fmt: skip


def _table_hearing(s: State, r_d: float = 3.0) -> NeighbourTable:
    table = NeighbourTable(T, period=H, hold_silent=True)
    table.listen((1.99, -0.73), r_d)  # uav2, 1.69 m from uav3
    table.offer(s, s.t + LAG)  # one late message: its lag is two periods
    return table


def _reach(table: NeighbourTable, t: float) -> float:
    heard = table.heard(t)
    return float(heard.reach[heard.uavs.index(S.uav)])


def test_a_dead_neighbour_is_held_at_the_reach_it_had_before_braking() -> None:
    table = _table_hearing(S)
    table.token("alive", S.uav, False, S.t + 0.25)  # killed: its session ended
    # Not silent yet (a state stamped up to T after it may still be on the way): it grows.
    assert np.isclose(_reach(table, S.t + T + LAG - H / 2), 1.0 * (T + LAG - H - H / 2))
    for age in (T + LAG + H, 10.0, 100.0):
        heard = table.heard(S.t + age)
        assert heard.uavs == [S.uav] and heard.braked is not None and heard.braked[0]
        assert np.isclose(heard.reach[0], 1.0 * (T - H))  # held for good, 0.2 m about it
        assert np.allclose(heard.xi[0], (S.xi[0] + S.v_c[0] * H, S.xi[1]))


def test_a_silent_neighbour_whose_session_lives_keeps_its_lag_in_its_reach() -> None:
    # Alive and silent: starved, or its states late in a spell: the design's v_max (T + lag - h).
    table = _table_hearing(S)
    assert np.isclose(_reach(table, S.t + 10.0), 1.0 * (T + LAG - H))
    # Back (its token came again, a newer state): it grows again as any sender's.
    table.token("alive", S.uav, False, S.t + 10.0)
    table.token("alive", S.uav, True, S.t + 10.5)
    assert np.isclose(_reach(table, S.t + 11.0), 1.0 * (T + LAG - H))
    table.offer(replace(S, seq=2, t=S.t + 11.0), S.t + 11.0 + H)
    assert np.isclose(_reach(table, S.t + 11.0 + H), 0.0, atol=1e-12)  # fresh: exact


def test_a_dead_neighbour_that_may_have_left_earshot_first_keeps_its_lag() -> None:
    # Its states of the next T + lag may have been published where we do not listen: that
    # none came says nothing of how far it flew before it died.
    table = _table_hearing(S, r_d=1.69 + 0.3)
    table.token("alive", S.uav, False, S.t + 0.25)
    heard = table.heard(S.t + 10.0)
    assert heard.uavs == [S.uav]  # held for good all the same
    assert np.isclose(heard.reach[0], 1.0 * (T + LAG - H))
