"""Standing places are clear: a stop line lies where a UAV held behind it, and the queue an
exit has room for, are out of avoidance range of every tube that shares no node with theirs
(docs/junctions.md)."""

from __future__ import annotations

import pytest

from utm.airspace import parse_airspace
from utm.airspace.junctions import compile_junctions

# A + junction at A (r_t 5, r_s 2, r_a 5: core 12 m, stop line 17 m, commit margin 4 m, claim
# 10 m). The tube PQ runs beside the west arm WA, ``Y`` m north of it, from 40 to 25 m before
# A, sharing no node with it. UAVs keep xi within r_t - r_s = 3 m of their centreline and
# interact below r_a + r_s = 7 m, so within 5 + 5 + 3 = 13 m of PQ a UAV standing on WA could
# stop PQ's traffic.
PLUS = """name: clear
defaults: {{half_width: 5}}
nodes:
  - {{id: W, x: -300, y: 0}}
  - {{id: A, x: 0, y: 0}}
  - {{id: E, x: 300, y: 0}}
  - {{id: S, x: 0, y: -300}}
  - {{id: N, x: 0, y: 300}}
  - {{id: P, x: -40, y: {y}}}
  - {{id: Q, x: -25, y: {y}}}
  - {{id: R, x: -25, y: 300}}
tubes:
  - {{id: WA, from: W, to: A}}
  - {{id: AE, from: A, to: E}}
  - {{id: SA, from: S, to: A}}
  - {{id: AN, from: A, to: N}}
  - {{id: PQ, from: P, to: Q}}
  - {{id: QR, from: Q, to: R}}
"""


def _wall(y: float) -> float:
    g = compile_junctions(parse_airspace(PLUS.format(y=y)), 2.0, 5.0)
    return float(g.arm_wall[g.arm_of_tube["WA"]])


def test_a_stop_line_far_from_other_tubes_stays_where_the_core_puts_it() -> None:
    assert _wall(20.0) == pytest.approx(17.0)


def test_a_stop_line_moves_back_behind_a_tube_passing_its_hold_region() -> None:
    # Exposed from ~19 m (where PQ's end comes within 13 m) to ~46 m before A: the stop line
    # goes to the first stretch of commit margin + claim (14 m) clear beyond it.
    wall = _wall(12.0)
    assert 45.0 <= wall <= 48.0
    g = compile_junctions(parse_airspace(PLUS.format(y=12.0)), 2.0, 5.0)
    # The junction rule's own measure of the region it reads grows with it.
    _centre, radius = g.region(int(g.arm_cluster[g.arm_of_tube["WA"]]))
    assert radius >= wall


# Two junctions A and B on the street A-B (120 m), r_t 5: B's stop line is 17 m before B and
# the exit AB has room for (120 - 12 - 17) / 7 = 13 UAVs (12 in floats). A tube passing AB
# 10 m away, 60 to 70 m before B, cuts the queue: it may stand only from B's stop line back
# to where PQ comes within 13 m of AB.
TWO = """name: two
defaults: {{half_width: 5}}
nodes:
  - {{id: W, x: -300, y: 0}}
  - {{id: A, x: 0, y: 0}}
  - {{id: B, x: 120, y: 0}}
  - {{id: E, x: 420, y: 0}}
  - {{id: SA, x: 0, y: -300}}
  - {{id: NA, x: 0, y: 300}}
  - {{id: SB, x: 120, y: -300}}
  - {{id: NB, x: 120, y: 300}}
  - {{id: P, x: 50, y: {y}}}
  - {{id: Q, x: 60, y: {y}}}
  - {{id: R, x: 60, y: -300}}
tubes:
  - {{id: WA, from: W, to: A}}
  - {{id: AB, from: A, to: B}}
  - {{id: SAA, from: SA, to: A}}
  - {{id: ANA, from: A, to: NA}}
  - {{id: SBB, from: SB, to: B}}
  - {{id: BNB, from: B, to: NB}}
  - {{id: BE, from: B, to: E}}
  - {{id: PQ, from: P, to: Q}}
  - {{id: QR, from: Q, to: R}}
"""


def test_an_exit_has_room_only_up_to_where_another_tube_passes_its_queue() -> None:
    far = compile_junctions(parse_airspace(TWO.format(y=-40.0)), 2.0, 5.0)
    assert far.exit_capacity[far.exit_of_tube["AB"]] == 12
    near = compile_junctions(parse_airspace(TWO.format(y=-10.0)), 2.0, 5.0)
    assert float(near.arm_wall[near.arm_of_tube["AB"]]) == pytest.approx(17.0)
    # PQ's end Q (60 m before B) comes within 13.5 m (13 m and half a sampling step) of AB
    # from about 51 m before B: the queue may stand from 17 m to there, (51 - 17) / 7 -> 4.
    assert near.exit_capacity[near.exit_of_tube["AB"]] == 4


# A cluster of C and D (DC, 40 m, is too short for C's stop line and D's core, about 90 m:
# D's two other tubes leave it 11 degrees apart). The arm SC comes up from the south through
# the waypoint P, 40 m before C: its last tube holds C's stop line and claim region, and its
# first, SP, passes 57 m from D, inside D's core. A queue standing on SP waits for C; were it
# counted as an occupant of C's cluster (a UAV in one of its cores), it would keep its own
# arm out for good.
CLUSTER = """name: cluster
defaults: {half_width: 5}
nodes:
  - {id: C, x: 0, y: 0}
  - {id: D, x: 40, y: 0}
  - {id: W, x: -300, y: 0}
  - {id: N, x: 0, y: 300}
  - {id: S, x: 0, y: -300}
  - {id: S2, x: 40, y: -300}
  - {id: S3, x: 100, y: -300}
tubes:
  - {id: WC, from: W, to: C}
  - {id: DC, from: D, to: C}
  - {id: CN, from: C, to: N}
  - {id: S2D, from: S2, to: D}
  - {id: DS3, from: D, to: S3}
  - {id: SC, from: S, to: C, waypoints: [{x: 0, y: -40}]}
"""


def test_an_arm_is_its_chain_back_through_its_own_clusters_cores() -> None:
    g = compile_junctions(parse_airspace(CLUSTER), 2.0, 5.0)
    assert sorted(sorted(c) for c in g.cluster_nodes) == [["C", "D"]]
    assert g.core_radius.max() > 57.0
    first, last = g.arm_of_tube.get("SC.1"), g.arm_of_tube["SC.2"]
    assert first is not None and g.arm_path[first] == g.arm_path[last]
