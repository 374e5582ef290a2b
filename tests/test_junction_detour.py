"""Detours out of a full exit: a UAV held for room takes another exit of the junction."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from utm.airspace import parse_airspace
from utm.airspace.junctions import compile_junctions
from utm.routing.detour import DetourPlanner, due_for_detour
from utm.scenario import load_scenario
from utm.sim import simulate
from utm.sim.junction_rule import junction_walls

# A + junction at C: its exit CD (160 m, room for 6 UAVs at r_t 10, r_s 5, r_a 10) is the
# short way to E (via D); the exit CN the long way round (via N).
FORK = """name: fork
defaults: {half_width: 10}
nodes:
  - {id: W, x: -300, y: 0}
  - {id: S, x: 0, y: -300}
  - {id: C, x: 0, y: 0}
  - {id: N, x: 0, y: 300}
  - {id: D, x: 160, y: 0}
  - {id: M, x: 160, y: -300}
  - {id: E, x: 460, y: 0}
tubes:
  - {id: WC, from: W, to: C}
  - {id: SC, from: S, to: C}
  - {id: CN, from: C, to: N}
  - {id: CD, from: C, to: D}
  - {id: MD, from: M, to: D}
  - {id: DE, from: D, to: E}
  - {id: NE, from: N, to: E}
"""


def _geometry():
    airspace = parse_airspace(FORK)
    return airspace, compile_junctions(airspace, 5.0, 10.0)


def test_the_planner_takes_an_exit_with_room_and_reaches_the_destination() -> None:
    airspace, g = _geometry()
    planner = DetourPlanner(airspace, g)
    cd, cn = g.exit_of_tube["CD"], g.exit_of_tube["CN"]
    room = np.ones(len(g.exit_capacity), dtype=bool)
    room[cd] = False
    d = planner.plan(("WC", "CD", "DE"), 0, "E", room, avoid=cd)
    assert d is not None
    assert d.rest == ("WC", "CN", "NE") and d.exit == cn
    assert d.length == airspace.tube("CN").length + airspace.tube("NE").length
    room[cn] = False  # no exit with room: no detour
    assert planner.plan(("WC", "CD", "DE"), 0, "E", room, avoid=cd) is None
    # The exit it waits for is never taken, room or not.
    room[:] = True
    d = planner.plan(("WC", "CN", "NE"), 0, "E", room, avoid=cn)
    assert d is not None and d.rest == ("WC", "CD", "DE")
    assert planner.plan(("DE",), 0, "E", room, avoid=-1) is None  # E: nothing leaves


def test_walls_say_who_has_no_room() -> None:
    _, g = _geometry()
    cd = g.exit_of_tube["CD"]

    def walls(queued: int):
        xs = [30.0, 45.0, 60.0, 75.0, 90.0, 100.0][:queued]
        xi = np.array([[-50.0, 0.0]] + [[x, 0.0] for x in xs]).reshape(-1, 2)
        arm = np.array([g.arm_of_tube["WC"]] + [g.arm_of_tube["CD"]] * queued)
        on_exit = np.array([-1] + [cd] * queued)
        nxt = np.array([cd] + [-1] * queued)
        return junction_walls(g, 0.1, xi, arm, np.full(len(xi), -1), None, on_exit, nxt)

    full, free = walls(6), walls(5)
    assert full.no_room is not None and free.no_room is not None
    assert full.no_room[0] and full.hold[0]
    assert not free.no_room.any() and not free.hold[0]
    # Room alone holds it (its arm has the turn, the cluster is free), nobody before it.
    assert full.room_only is not None and full.room_only[0]
    assert full.before is not None and full.before[0] == 0


def test_a_detour_is_due_only_when_room_alone_holds() -> None:
    _, g = _geometry()
    cd = g.exit_of_tube["CD"]
    wc, sc = g.arm_of_tube["WC"], g.arm_of_tube["SC"]
    # W's head wants the full CD; S has a candidate too. Find a time when S has the turn.
    xs = [30.0, 45.0, 60.0, 75.0, 90.0, 100.0]
    xi = np.array([[-50.0, 0.0], [0.0, -50.0]] + [[x, 0.0] for x in xs])
    arm = np.array([wc, sc] + [g.arm_of_tube["CD"]] * 6)
    on_exit = np.array([-1, -1] + [cd] * 6)
    nxt = np.array([cd, g.exit_of_tube["CN"]] + [-1] * 6)
    interior = np.full(len(xi), -1)
    times = np.arange(0.1, 60.0, 0.5)
    decided = [junction_walls(g, t, xi, arm, interior, None, on_exit, nxt) for t in times]
    assert all(w.no_room is not None and w.no_room[0] for w in decided)
    mine = [bool(w.room_only[0]) for w in decided if w.room_only is not None]
    assert any(mine) and not all(mine)  # W's turn and S's turn
    rows = np.arange(len(xi))
    since = np.full(len(xi), np.nan)
    count = np.zeros(len(xi), dtype=np.int64)
    due_at = []
    for t, w in zip(times, decided, strict=True):
        assert w.no_room is not None and w.room_only is not None
        if due_for_detour(since, count, rows, w.no_room, t, 3.0, w.room_only).size:
            due_at.append((t, bool(w.room_only[0])))
    # Due only at steps where room alone holds it, and waited at least 3 s since the first.
    assert due_at and all(ready for _, ready in due_at) and due_at[0][0] >= times[0] + 3.0


def _crowded(tmp_path: Path) -> Path:
    """uav1 from W to E (origin/destination: the short way is WC, CD, DE) and a crowd
    entering CD just beyond C's core every 1.5 s for 60 s, which keeps CD full."""
    (tmp_path / "fork.yaml").write_text(FORK)
    uavs: list[dict[str, object]] = [
        {"start": [-300, 0], "route": {"origin": "W", "destination": "E"}, "departure": 0.0}
    ]
    uavs += [
        {"start": [30, 0], "route": ["CD", "DE"], "departure": round(1.5 * k, 3)} for k in range(40)
    ]
    doc = {
        "airspace": "fork.yaml",
        "time_limit": 400,
        "control": {"r_s": 5, "r_a": 10},
        "vehicle": {"l": 5, "v_max": 10},
        "uavs": uavs,
    }
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(doc))
    return tmp_path / "s.yaml"


def test_a_uav_held_for_room_detours_in_utm_sim(tmp_path: Path) -> None:
    sc = load_scenario(_crowded(tmp_path))
    on = simulate(sc, detour_after=3.0)
    off = simulate(sc, detour_after=None)
    for r in (on, off):
        assert r.metrics["completed"] == sc.n_uav
        assert r.metrics["separation_violations"] == 0 == r.metrics["tube_violations"]
    assert off.scenario.uavs[0].route == ("WC", "CD", "DE")
    assert "detours" not in off.metrics
    assert on.scenario.uavs[0].route == ("WC", "CN", "NE")
    d = on.metrics["detours"]
    assert d["detours"] == 1 == d["uavs_detoured"]
    assert d["events"][0]["old_rest"] == ["WC", "CD", "DE"]
    # The crowd's tube-list routes are never changed.
    assert all(u.route == ("CD", "DE") for u in on.scenario.uavs[1:])


def test_the_fleets_pilot_detours_as_utm_sim_does(tmp_path: Path) -> None:
    from tests.test_pilot import fly_over_a_perfect_bus

    sc = load_scenario(_crowded(tmp_path))
    sim = simulate(sc, detour_after=3.0)
    every = round(sim.trajectories.record_period_s / sc.period)
    times, frames = fly_over_a_perfect_bus(sc, sim.metrics["steps"] + 5, every, detour_after=3.0)
    sim_times = np.array(sim.metrics["completion_times_s"], dtype=float)
    np.testing.assert_allclose(times, sim_times, rtol=0, atol=1e-9)
    tr = sim.trajectories
    m = min(len(frames), tr.xi.shape[0])
    expected = np.where((tr.status[:m] == 1)[..., None], tr.xi[:m], np.nan)
    # Pairs are summed one way in the pilot, mutually in the simulator (tests/test_pilot.py):
    # in the crowd's queue the rounding moves positions by under a metre, never a decision
    # (the landing times above are equal). The bus drops a landed UAV's frame at its landing
    # step, the simulator one frame later.
    got = frames[:m]
    both = np.isfinite(got[..., 0]) & np.isfinite(expected[..., 0])
    np.testing.assert_allclose(got[both], expected[both], rtol=0, atol=1.0)
    assert np.count_nonzero(np.isfinite(got[..., 0]) != np.isfinite(expected[..., 0])) <= sc.n_uav
    # Without detours it waits for CD and lands later.
    late, _ = fly_over_a_perfect_bus(sc, sim.metrics["steps"] + 2000, every, detour_after=None)
    assert late[0] > times[0] + 5.0
