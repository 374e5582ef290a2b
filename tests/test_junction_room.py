"""Don't block the box: a junction lets a UAV in only when its exit has room."""

from __future__ import annotations

import numpy as np

from utm.airspace import parse_airspace
from utm.airspace.junctions import MAX_CLUSTER_NODES, UNLIMITED, compile_junctions
from utm.generate.grid import grid_airspace
from utm.sim.junction_rule import junction_walls

# A + junction at C whose exit CD (160 m) ends at the merge D; D's exit DE ends at E, where
# nothing leaves (every UAV on it lands there). r_t 10, r_s 5, r_a 10: both cores 25 m, D's
# stop line 35 m before D, so CD has room for floor((160 - 25 - 35) / 15) = 6 UAVs.
TWO = """name: two
defaults: {half_width: 10}
nodes:
  - {id: W, x: -300, y: 0}
  - {id: S, x: 0, y: -300}
  - {id: C, x: 0, y: 0}
  - {id: N, x: 0, y: 300}
  - {id: D, x: 160, y: 0}
  - {id: M, x: 160, y: 300}
  - {id: E, x: 460, y: 0}
tubes:
  - {id: WC, from: W, to: C}
  - {id: SC, from: S, to: C}
  - {id: CN, from: C, to: N}
  - {id: CD, from: C, to: D}
  - {id: MD, from: M, to: D}
  - {id: DE, from: D, to: E}
"""


def _geometry():
    return compile_junctions(parse_airspace(TWO), 5.0, 10.0)


def test_exits_and_their_room() -> None:
    g = _geometry()
    assert sorted(sorted(c) for c in g.cluster_nodes) == [["C"], ["D"]]
    cd, de, cn = g.exit_of_tube["CD"], g.exit_of_tube["DE"], g.exit_of_tube["CN"]
    assert g.exit_capacity[cd] == 6
    assert g.exit_capacity[de] == UNLIMITED == g.exit_capacity[cn]
    assert g.exit_after("WC", ["CD", "DE"]) == cd
    assert g.exit_after("WC", ["CN"]) == cn
    assert g.exit_after("CN", []) == -1  # not an arm
    assert g.exit_after("WC", []) == -1  # the route ends at C


def _walls(queued: int, next_exit: int | None):
    g = _geometry()
    cd = g.exit_of_tube["CD"]
    # WC's candidate 50 m before C (stop line 35, commit line 45, claim to 66); ``queued``
    # UAVs on CD beyond C's core, none committed at D (commit line 45 m before D).
    xs = [30.0, 45.0, 60.0, 75.0, 90.0, 100.0][:queued]
    xi = np.array([[-50.0, 0.0]] + [[x, 0.0] for x in xs]).reshape(-1, 2)
    arm = np.array([g.arm_of_tube["WC"]] + [g.arm_of_tube["CD"]] * queued)
    on_exit = np.array([-1] + [cd] * queued)
    nxt = None if next_exit is None else np.array([next_exit] + [-1] * queued)
    return junction_walls(
        g,
        0.1,
        xi,
        arm,
        np.full(len(xi), -1),
        on_exit=on_exit if nxt is not None else None,
        next_exit=nxt,
    )


def test_a_candidate_waits_while_its_exit_is_full() -> None:
    cd = _geometry().exit_of_tube["CD"]
    full = _walls(6, cd)
    assert full.candidate[0] and full.hold[0]
    assert not full.committed[1:].any() and not full.hold[1:5].any()
    assert not _walls(5, cd).hold[0]  # one place left: it goes
    assert not _walls(6, None).hold[0]  # without its route: the old rule, no room check


def test_close_junctions_merge_into_clusters_of_at_most_the_cap() -> None:
    # 50 m blocks: every street is too short for a stop line, so junctions merge; before the
    # cap held for merges between clusters, the whole grid became one cluster.
    airspace = grid_airspace(9, 9, 50.0, 8.0)
    g = compile_junctions(airspace, 5.0, 10.0)
    sizes = [len(c) for c in g.cluster_nodes]
    assert max(sizes) <= MAX_CLUSTER_NODES
    assert sizes.count(MAX_CLUSTER_NODES) >= 4  # merged as far as the cap lets them
    assert any("merged" in w.message for w in g.warnings)
