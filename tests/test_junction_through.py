"""Don't block the next box: into an exit whose downstream cluster cannot hold a UAV beyond
this core, a UAV goes only when its exit out of that cluster has room (docs/junctions.md)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from utm.airspace import junctions, parse_airspace
from utm.airspace.junctions import compile_junctions
from utm.scenario import load_scenario
from utm.sim import simulate
from utm.sim.junction_rule import junction_walls

# Two + junctions A and B 35 m apart on one street W-A-B-E (r_t 5, r_s 2, r_a 5: cores 12 m,
# stop lines 17 m, claim regions 10 m), so B's claim region on AB reaches into A's core; the
# cluster cap (1 node here, 12 in a city) keeps them apart. BE ends at the diverge E (room 3).
CLOSE = """name: close
defaults: {half_width: 5}
nodes:
  - {id: W, x: -300, y: 0}
  - {id: A, x: 0, y: 0}
  - {id: B, x: 35, y: 0}
  - {id: E, x: 70, y: 0}
  - {id: SA, x: 0, y: -300}
  - {id: NA, x: 0, y: 300}
  - {id: SB, x: 35, y: -300}
  - {id: NB, x: 35, y: 300}
  - {id: F1, x: 70, y: 300}
  - {id: F2, x: 370, y: 0}
tubes:
  - {id: WA, from: W, to: A}
  - {id: AB, from: A, to: B}
  - {id: BE, from: B, to: E}
  - {id: SAA, from: SA, to: A}
  - {id: ANA, from: A, to: NA}
  - {id: SBB, from: SB, to: B}
  - {id: BNB, from: B, to: NB}
  - {id: EF1, from: E, to: F1}
  - {id: EF2, from: E, to: F2}
"""


@pytest.fixture
def geometry(monkeypatch: pytest.MonkeyPatch) -> junctions.JunctionGeometry:
    monkeypatch.setattr(junctions, "MAX_CLUSTER_NODES", 1)
    return compile_junctions(parse_airspace(CLOSE), 2.0, 5.0)


def test_a_tight_exit_feeds_the_next_clusters_arm(geometry: junctions.JunctionGeometry) -> None:
    g = geometry
    assert g.n_clusters == 2
    ab, be = g.exit_of_tube["AB"], g.exit_of_tube["BE"]
    assert g.exit_tight[ab] and g.exit_feeds[ab] == g.arm_path[g.arm_of_tube["AB"]]
    assert not g.exit_tight[be] and g.exit_feeds[be] == -1  # E is no cluster
    assert g.exit_capacity[be] == 3
    assert g.exits_after("WA", ["AB", "BE", "EF1"]) == (ab, be)
    assert g.exits_after("WA", ["ANA"]) == (g.exit_of_tube["ANA"], -1)


def _walls(g: junctions.JunctionGeometry, t: float, others: list[tuple[float, float, str]]):
    """X on WA 30 m before A (a candidate, route WA AB BE EF1) and ``others`` (x, y, tube)."""
    xi = np.array([[-30.0, 0.0]] + [[x, y] for x, y, _ in others]).reshape(-1, 2)
    tubes = ["WA"] + [tube for _, _, tube in others]
    arm = np.array([g.arm_of_tube.get(x, -1) for x in tubes])
    on_exit = np.array([g.exit_of_tube.get(x, -1) for x in tubes])
    nxt = np.full(len(tubes), -1)
    then = np.full(len(tubes), -1)
    nxt[0], then[0] = g.exits_after("WA", ["AB", "BE", "EF1"])
    return junction_walls(g, t, xi, arm, np.full(len(tubes), -1), None, on_exit, nxt,
                          then_exit=then)  # fmt: skip


def test_it_goes_only_when_its_exit_beyond_the_next_cluster_has_room(
    geometry: junctions.JunctionGeometry,
) -> None:
    g = geometry
    assert not _walls(g, 0.1, []).hold[0]
    # B's exit BE full (3 on it): X holds at A for room beyond B, so it may detour.
    w = _walls(g, 0.1, [(52.0, 0.0, "BE"), (58.0, 0.0, "BE"), (64.0, 0.0, "BE")])
    assert w.hold[0] and w.no_room is not None and w.no_room[0]
    assert w.room_only is not None and w.room_only[0]
    w = _walls(g, 0.1, [(52.0, 0.0, "BE"), (58.0, 0.0, "BE")])
    assert not w.hold[0]


def test_traffic_through_two_close_clusters_completes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(junctions, "MAX_CLUSTER_NODES", 1)
    (tmp_path / "close.yaml").write_text(CLOSE)
    starts = {"WA": [-300, 0], "SAA": [0, -300], "SBB": [35, -300]}
    routes = {
        "WA": ["WA", "AB", "BE", "EF2"],
        "SAA": ["SAA", "AB", "BNB"],
        "SBB": ["SBB", "BE", "EF1"],
    }
    uavs = [
        {"start": starts[first], "route": routes[first], "departure": round(2.0 * k, 3)}
        for k in range(8)
        for first in routes
    ]
    doc = {
        "airspace": "close.yaml",
        "time_limit": 600,
        "control": {"r_s": 2, "r_a": 5},
        "vehicle": {"l": 5, "v_max": 10},
        "uavs": uavs,
    }
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(doc))
    m = simulate(load_scenario(tmp_path / "s.yaml")).metrics
    assert m["completed"] == len(uavs)
    assert m["separation_violations"] == 0 == m["tube_violations"]


def test_a_tight_arm_holds_nobody(geometry: junctions.JunctionGeometry) -> None:
    # AB is B's arm and too short for B's stop line beyond A's core: a UAV held on it would
    # stand in A's core, so its stop line is its start and every UAV on it is committed.
    g = geometry
    k = g.arm_of_tube["AB"]
    assert g.arm_wall[k] >= 35.0
    w = _walls(g, 0.1, [(5.0, 0.0, "AB"), (20.0, 0.0, "AB")])
    assert w.committed[1] and w.committed[2] and not w.hold[1:].any()


def test_into_a_tight_exit_only_while_the_next_cluster_is_free_for_it(
    geometry: junctions.JunctionGeometry,
) -> None:
    g = geometry
    # A committed UAV of B's arm SBB (2 m before B): B is busy with another arm, so X, whose
    # UAV would go on through B unheld, waits at A's stop line; not for room (no detour).
    w = _walls(g, 0.1, [(35.0, -6.0, "SBB")])
    assert w.hold[0] and w.no_room is not None and not w.no_room[0]
    # Once B is free, X goes.
    assert not _walls(g, 0.1, [(35.0, -30.0, "SBB")]).hold[0]
    # A UAV on AB (B's own arm, committed there): a tight exit's room is 1, one at a time.
    w = _walls(g, 0.1, [(20.0, 0.0, "AB")])
    assert w.hold[0] and w.no_room is not None and w.no_room[0]
