"""Each rule of the mission is written once (issue 11): ``utm sim``, the fleet's pilot, the
agents, the manager and the fleet log's report call one implementation of it.

Two kinds of guard. Behaviour: the places that apply a rule give the same answer on the same
input. And "change the one implementation, every caller follows": the one function is
replaced by a marked double where each caller looks it up, so a copy written back into a
caller would not follow it and the test fails.
"""

from __future__ import annotations

import dataclasses
import threading
from pathlib import Path

import numpy as np
import pytest

from agents.host import Host, build_parser, config_from_args
from utm.airspace import Tube
from utm.airspace import junctions as junction_module
from utm.airspace.checks import bands
from utm.control import remedy, vehicle
from utm.control.params import least_detection_radius
from utm.control.remedy import OwnHistory, aged_pairs, heard_now
from utm.errors import ScenarioError
from utm.fleet.manager import monitor as monitor_module
from utm.fleet.manager.monitor import Monitor
from utm.fleet.manager.recorder import EventRow, StateRow
from utm.fleet.run import gap_replay, logreport
from utm.fleet.uav import neighbours as neighbours_module
from utm.fleet.uav import pilot as pilot_module
from utm.fleet.uav.neighbours import Heard, NeighbourTable
from utm.fleet.uav.pilot import Pilot, PilotUAV
from utm.fleet.wire.protocol import State
from utm.planning import sweep_file
from utm.planning.sweep_file import load_calc_speed
from utm.scenario import Scenario, load_scenario
from utm.scenario import loader as scenario_loader
from utm.shipped import shipped_file
from utm.sim import engine, link_faults, simulate
from utm.sim.legs import Legs
from utm.sim.link_faults import AgedLinks, LinkFaults
from utm.tube_frame import to_tube_frame, tube_axes


def _three_tubes() -> Scenario:
    return load_scenario(shipped_file("scenarios", "three_tubes.yaml"))


def _nobody() -> Heard:
    return Heard(np.zeros((0, 2)), np.zeros(0), np.zeros(0), np.zeros((0, 2)), [], [])


# -- the per-leg speed cap: Legs.flown ----------------------------------------------------


def test_the_speed_cap_is_the_smaller_of_the_uavs_and_the_tubes() -> None:
    sc = _three_tubes()  # tube AB has a limit of 0.2 m/s, BC and CA none
    legs = Legs.of(sc)
    rows = np.arange(sc.n_uav)
    v_max = np.array([u.v_max for u in sc.uavs]) * 3.0  # 0.3 and 0.6: above AB's limit
    for leg in range(legs.width):
        _, _, _, cap = legs.flown(rows, np.full(sc.n_uav, leg), v_max)
        limit = [sc.airspace.tube(u.route[leg]).max_speed or np.inf for u in sc.uavs]
        np.testing.assert_array_equal(cap, np.minimum(v_max, limit))
    assert any(sc.airspace.tube(u.route[0]).max_speed == 0.2 for u in sc.uavs)


def test_simulate_and_the_pilot_cap_speeds_by_legs_flown(monkeypatch: pytest.MonkeyPatch) -> None:
    flown = Legs.flown

    def quarter(self: Legs, rows: np.ndarray, leg: np.ndarray, v_max: np.ndarray) -> tuple:
        p1, p2, r_t, cap = flown(self, rows, leg, v_max)
        return p1, p2, r_t, 0.25 * cap

    seen: dict[str, list[np.ndarray]] = {"sim": [], "pilot": []}

    def spy(name: str, real):  # v_max is the 4th argument of control_step and commands
        def call(*args, **kwargs):
            seen[name].append(np.array(args[3]))
            return real(*args, **kwargs)

        return call

    sc = _three_tubes()
    rows = np.arange(sc.n_uav)
    legs = Legs.of(sc)
    v_max = np.array([u.v_max for u in sc.uavs])
    expected = 0.25 * legs.flown(rows, np.zeros(sc.n_uav, dtype=np.int64), v_max)[3]
    monkeypatch.setattr(Legs, "flown", quarter)
    monkeypatch.setattr(engine, "control_step", spy("sim", engine.control_step))
    monkeypatch.setattr(pilot_module, "commands", spy("pilot", pilot_module.commands))
    simulate(sc, max_steps=1, junctions=False, detour_after=None)
    pilot = Pilot([PilotUAV.of_scenario(sc, i) for i in rows], sc.params, sc.r_d, sc.period,
                  margin=0.0, junctions=None, history_steps=4)  # fmt: skip
    go = pilot.departures(0.0, _nobody())
    assert go.size == sc.n_uav
    pilot.commands(0, 0.0, pilot.starts.copy(), pilot.v0.copy(), _nobody())
    np.testing.assert_array_equal(seen["sim"][0], expected)
    np.testing.assert_array_equal(seen["pilot"][0], expected)


def test_the_routers_fly_the_tubes_speed_cap(monkeypatch: pytest.MonkeyPatch) -> None:
    # Tube.top_speed is the scalar form of the cap (Legs.flown's) that route planning, live
    # decisions and in-flight re-routing take (utm.routing had three copies of it).
    from utm.routing import capacity, decision

    tube = Tube("t", "a", "b", (0.0, 0.0), (100.0, 0.0), 2.0, max_speed=5.0)
    free = Tube("f", "b", "c", (100.0, 0.0), (200.0, 0.0), 2.0)
    assert (tube.top_speed(8.0), tube.top_speed(3.0), free.top_speed(8.0)) == (5.0, 3.0, 8.0)
    legs = Legs.of_routes([[tube], [free]])
    cap = legs.flown(np.array([0, 1]), np.zeros(2, dtype=np.int64), np.array([8.0, 8.0]))[3]
    assert cap.tolist() == [5.0, 8.0]
    assert capacity.free_time([tube, free], 8.0) == 100.0 / 5.0 + 100.0 / 8.0
    assert decision.leave_time(tube, 50.0, 0.0, 8.0, None) == 50.0 / 5.0
    monkeypatch.setattr(Tube, "top_speed", lambda self, v_max: 1.0)
    assert capacity.free_time([tube, free], 8.0) == 200.0
    assert decision.leave_time(tube, 50.0, 0.0, 8.0, None) == 50.0


# -- leg switching and the leg after the last: Legs.switch, recorded_legs -----------------


def test_the_leg_after_the_last_is_one_convention_in_sim_and_report() -> None:
    # The simulator's fleet state and trajectories, and a fleet log's frames of the very same
    # flight (its states: the simulator's recorded frames), give every UAV the same leg:
    # -1 before departure, its leg in flight, the number of its legs once completed.
    sc = _three_tubes()
    late = dataclasses.replace(sc.uavs[0], departure=5.0)
    sc = dataclasses.replace(sc, uavs=(late, *sc.uavs[1:]))
    sim = simulate(sc)
    assert sim.metrics["all_completed"]
    n_legs = np.array([len(u.route) for u in sc.uavs])
    np.testing.assert_array_equal(sim.state.leg, n_legs)
    tr = sim.trajectories
    np.testing.assert_array_equal(tr.leg[-1], n_legs)
    assert (tr.leg[tr.t < 5.0, 0] == -1).all() and (tr.leg[tr.t > 5.5, 0] >= 0).all()
    states = []
    for k, t in enumerate(tr.t.tolist()):
        for i in np.flatnonzero(tr.status[k] == 1).tolist():
            p, v, xi, leg = tr.p[k, i], tr.v[k, i], tr.xi[k, i], int(tr.leg[k, i])
            states.append(StateRow(
                sc.uavs[i].name, k, t, t, t, float(p[0]), float(p[1]), float(v[0]), float(v[1]),
                float(xi[0]), float(xi[1]), 0.0, 0.0, sc.uavs[i].l, sc.uavs[i].v_max, leg,
                sc.uavs[i].route[leg], "tube",
            ))  # fmt: skip
    done = sim.metrics["completion_times_s"]
    events = [EventRow(0.0, "completed", t, u.name) for u, t in zip(sc.uavs, done, strict=True)]
    report = logreport.frames(sc, states, events, t_end=float(tr.t[-1]))
    at = np.searchsorted(report.t, tr.t - 1e-9)
    assert np.allclose(report.t[at], tr.t)
    same = report.status[at] == tr.status  # frame times on a completion may round apart
    assert same.mean() > 0.99
    np.testing.assert_array_equal(report.leg[at][same], tr.leg[same])
    assert (report.leg[at][same & (tr.status == 2)] > 0).any()


def test_the_sim_and_the_report_record_legs_by_recorded_legs(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def marked(leg: np.ndarray, status: np.ndarray, n_legs: np.ndarray) -> np.ndarray:
        return np.full(np.shape(leg), 77, dtype=np.int64)

    monkeypatch.setattr(engine, "recorded_legs", marked)
    monkeypatch.setattr(logreport, "recorded_legs", marked)
    sc = _three_tubes()
    assert (simulate(sc, max_steps=3).trajectories.leg == 77).all()
    row = StateRow("uav1", 0, 0.0, 0.0, 0.0, *(0.0,) * 8, 5.0, 0.1, 0, "AB", "tube")
    assert (logreport.frames(sc, [row], [], t_end=0.2).leg == 77).all()


def test_a_routes_legs_are_one_padded_table_for_sim_pilot_and_report() -> None:
    from utm.report.trajectories import leg_frames

    sc = _three_tubes()
    legs = Legs.of(sc)
    pilot = Pilot([PilotUAV.of_scenario(sc, i) for i in range(sc.n_uav)], sc.params, sc.r_d,
                  sc.period, margin=0.0, junctions=None, history_steps=4)  # fmt: skip
    for name in ("p_t1", "p_t2", "r_t", "speed_limit", "n_legs"):
        np.testing.assert_array_equal(getattr(pilot.legs, name), getattr(legs, name))
    traj = simulate(sc, max_steps=2).trajectories
    for got, want in zip(leg_frames(traj, sc.airspace), (legs.p_t1, legs.p_t2, legs.r_t),
                         strict=True):  # fmt: skip
        np.testing.assert_array_equal(got, want)


# -- xi along a held command: vehicle.along_held_command, remedy.heard_now ---------------


def test_xi_moves_along_the_held_command_for_as_long_as_it_is_held() -> None:
    xi, v_c = np.array([[1.0, 2.0]] * 3), np.array([[0.5, -1.0]] * 3)
    age = np.array([-1.0, 0.03, 0.4])
    got = vehicle.along_held_command(xi, v_c, age, 0.05)
    np.testing.assert_array_equal(got, xi + v_c * np.array([0.0, 0.03, 0.05])[:, None])
    np.testing.assert_array_equal(vehicle.along_held_command(xi, v_c, age)[2], xi[2] + v_c[2] * 0.4)
    centre, reach = heard_now(xi, v_c, [0.2, 2.0, 2.0], age, 0.05, timeout=0.25)
    np.testing.assert_array_equal(centre, got)
    np.testing.assert_allclose(reach, [0.0, 0.0, 2.0 * (0.25 - 0.05)])  # |v_c| > 0.2: its speed


def test_the_neighbour_table_and_sim_links_predict_a_late_state_alike() -> None:
    # One state, three periods old: an agent's table and utm sim's aged links (the same
    # receiver, sender and time-out) put its neighbour at the same place with the same reach.
    h, timeout = 0.05, 0.25
    xi_j, v_c, p_j, v_max = np.array([1.0, 0.3]), np.array([0.07, -0.11]), np.array([1.0, 0.2]), 0.1
    links = AgedLinks(LinkFaults(drop_rate=0.0, delay=0.0), 2, h, np.array([0.2, v_max]), timeout)
    own = np.array([0.0, 0.0])
    links.publish(0, np.array([1]), xi_j[None], v_c[None], p_j[None])
    rows = np.array([0, 1])
    xi_now = np.array([own, xi_j + 3 * h * v_c])
    sc = _three_tubes()
    owner, centre, aged = links.heard(3, rows, xi_now, xi_now, 2.0, np.inf, sc.params)
    assert owner.tolist() == [0]
    table = NeighbourTable(timeout, period=h)
    state = State("uav2", 0, 0.0, 0.0, tuple(p_j), (0.0, 0.0), tuple(xi_j), tuple(v_c), 5.0,
                  v_max, 0, "AB", "tube")  # fmt: skip
    assert table.offer(state, 3 * h)
    heard = table.heard(3 * h)
    np.testing.assert_array_equal(heard.xi, centre)
    np.testing.assert_array_equal(heard.reach, aged.reach)
    assert heard.reach[0] > 0.0


def test_a_late_state_gets_its_gap_floor_by_the_one_rule() -> None:
    # utm sim's aged links take the remedy's gap floor from aged_pairs, as the fleet's pilot:
    # from the receiver's own xi at the step after the sender's state, none where the
    # receiver did not fly then (its own xi there is not known; the links took the zeros of
    # an unwritten slot, a floor of 100 m for a neighbour 0.5 m away).
    sc = _three_tubes()
    h, none = 0.05, np.zeros(0, dtype=np.intp)
    near = np.array([[100.5, 0.0]])
    for flying_then, expect_floor in ((False, False), (True, True)):
        links = AgedLinks(LinkFaults(0.0, 0.0), 2, h, np.array([0.2, 0.2]), timeout=1.0)
        links.publish(0, np.array([1]), near, np.zeros((1, 2)), near)  # the sender's state
        if flying_then:
            links.publish(1, np.array([0]), np.array([[100.0, 0.0]]), np.zeros((1, 2)), near)
        else:
            links.publish(1, none, np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2)))
        links.publish(2, none, np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2)))
        xi = np.array([[100.0, 0.0], [100.5, 0.0]])
        owner, centre, aged = links.heard(3, np.array([0, 1]), xi, xi, 1.0, np.inf, sc.params)
        (mine,) = np.flatnonzero(owner == 0)
        history = OwnHistory(2, 8)
        if flying_then:
            history.keep(1, np.array([0]), np.array([[100.0, 0.0]]))
        want = aged_pairs(
            3,
            h,
            xi[:1],
            np.array([0]),
            centre[mine : mine + 1],
            np.array([3 * h]),
            aged.reach[mine : mine + 1],
            history,
            sc.params,
        )
        np.testing.assert_array_equal(aged.floor[mine], want.floor[0])
        assert (aged.floor[mine] > 0) == expect_floor and aged.floor[mine] < 1.0


def test_utm_sim_with_aged_links_steps_as_the_fleets_pilot(monkeypatch: pytest.MonkeyPatch) -> None:
    # AgedLinks.control_step calls utm.sim.step.commands(heard=), the pilot's step, instead of
    # its own copy of the walls and the law on the states heard.
    calls: list[bool] = []
    real = link_faults.commands

    def spy(*args, **kwargs):
        calls.append(kwargs.get("heard") is not None)
        return real(*args, **kwargs)

    monkeypatch.setattr(link_faults, "commands", spy)
    simulate(_three_tubes(), max_steps=3, links=LinkFaults(drop_rate=0.1, delay=0.0))
    assert calls == [True] * 3


def test_every_prediction_along_a_held_command_is_the_one(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def far(xi, v_c, age, held_for=np.inf):
        return np.full(np.shape(np.asarray(xi, dtype=float).reshape(-1, 2)), 1e6)

    def far_heard(xi, v_c, v_max, age, period, timeout=np.inf):
        return far(xi, v_c, age), np.full(len(np.atleast_1d(age)), 7.0)

    monkeypatch.setattr(neighbours_module, "heard_now", far_heard)
    monkeypatch.setattr(link_faults, "heard_now", far_heard)
    monkeypatch.setattr(monitor_module, "along_held_command", far)
    monkeypatch.setattr(gap_replay, "along_held_command", far)
    # The neighbour table (agents, hosts).
    table = NeighbourTable(0.25, period=0.05)
    table.offer(State("u", 0, 0.0, 0.0, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), (0.1, 0.0), 5.0,
                      0.1, 0, "AB", "tube"), 0.1)  # fmt: skip
    heard = table.heard(0.1)
    assert heard.xi[0, 0] == 1e6 and heard.reach[0] == 7.0
    # utm sim's aged links: a neighbour put 1e6 m away is nobody's.
    sc = _three_tubes()
    links = AgedLinks(LinkFaults(drop_rate=0.0, delay=0.0), 2, 0.05, np.array([0.1, 0.1]))
    two = np.array([[0.0, 0.0], [0.1, 0.0]])
    links.publish(0, np.array([0, 1]), two, np.zeros((2, 2)), two)
    assert links.heard(1, np.array([0, 1]), two, two, 1.0, np.inf, sc.params)[0].size == 0
    # The manager's conflict check: two UAVs 6 m apart, put at one point by the double.
    tubes = {"AB": Tube("AB", "a", "b", (0.0, 0.0), (8.0, 0.0), 1.5)}
    m = Monitor(0.3, tubes)
    for u, x in (("a", 1.0), ("b", 7.0)):
        m.appeared(u, 0.0)
        m.state(StateRow(u, 20, 1.0, 1.0, 1.0, x, 0.0, 0.0, 0.0, x, 0.0, 0.0, 0.0, 5.0, 1.0, 0,
                         "AB", "tube"))  # fmt: skip
    (conflict,) = m.check_conflicts(2.0)
    assert conflict.detail is not None and conflict.detail["filtered_separation_m"] == 0.0
    # The fleet log's frames.
    row = StateRow("uav1", 0, 0.0, 0.0, 0.0, *(0.0,) * 8, 5.0, 0.1, 0, "AB", "tube")
    frames = logreport.frames(sc, [row], [], t_end=0.1)
    assert frames.xi[0, 0, 0] == np.float32(1e6)


def _held(uav: str, t: float, p: tuple[float, float], v_c: tuple[float, float], v_max: float):
    return State(uav, 0, t, 0.0, p, (0.0, 0.0), p, v_c, 5.0, v_max, 0, "AB", "tube")


def test_a_held_silent_state_gets_the_reach_heard_now_gives_at_the_time_out() -> None:
    # NeighbourTable lets a silent neighbour go (or recalls it) by the most it may have flown,
    # the reach heard_now gives once it turned silent (remedy.heard_reach), bit for bit: its
    # own copy (math.hypot per state) differed in the last bit for about 1 state in 18.
    h, timeout = 0.05, 0.25
    rng = np.random.default_rng(5)
    table = NeighbourTable(timeout, 512, period=h, hold_silent=True)
    states = []
    for k in range(300):
        v_c = rng.uniform(-12.0, 12.0, 2)
        s = _held(f"u{k}", 10.0, (float(k), 0.0), (float(v_c[0]), float(v_c[1])), 10.0)
        table.token("alive", s.uav, True, 9.0)
        assert table.offer(s, 10.0 + float(rng.uniform(0.0, 0.5)))  # each its own lag
        states.append(s)
    table.listen([s.p for s in states], 11.0)
    heard = table.heard(20.0)  # all silent and held (heard around each)
    assert heard.uavs == [s.uav for s in states] and heard.braked.all()
    horizon = np.array([timeout + table.lag(s.uav) for s in states])
    assert np.ptp(horizon) > 0.1  # the lags differ
    np.testing.assert_array_equal(table._caps(states), heard.reach)
    assert np.all(heard.reach > 0.0)


def test_a_silent_neighbour_is_let_go_and_recalled_by_the_one_reach(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # Both places that use a held state's largest reach (expire's let-go, _recall) take it
    # from remedy.heard_reach as the table looks it up: a double 100 m longer holds a
    # neighbour 48 m away that the rule lets go.
    def table() -> NeighbourTable:
        t = NeighbourTable(0.25, period=0.05, hold_silent=True)
        t.token("alive", "w", True, 0.0)
        assert t.offer(_held("w", 10.0, (0.0, 0.0), (9.5, 3.0), 10.0), 10.0)
        t.listen((48.0, 0.0), 11.0)
        return t

    real = table()
    assert real.heard(10.3).uavs == []  # let go: out of earshot however it flew
    monkeypatch.setattr(
        neighbours_module, "heard_reach", lambda *a, **k: remedy.heard_reach(*a, **k) + 100.0
    )
    assert table().heard(10.3).uavs == ["w"]
    real.listen((48.0, 0.0), 11.0)  # listening anew: it is recalled by the double's reach
    assert real.heard(10.35).uavs == ["w"] and real.recalled == 1


# -- a route's tube names as the host's records carry them: Pilot.encoded_tubes -------------


def _plus_host() -> Host:
    path = shipped_file("scenarios", "junctions/plus.yaml")
    args = build_parser().parse_args(["h0", "--scenario", str(path), "--indices", "0,1"])
    return Host(config_from_args(args), load_scenario(path), threading.Event())


def _published_tubes(host: Host, rows: np.ndarray) -> list[bytes]:
    n = rows.size
    zeros = np.zeros((n, 2))
    host._publish_rows(rows, 1.0, zeros, zeros, zeros, zeros, np.zeros(n, dtype=np.intp))
    return host._outbox.pop()["tube"].tolist()


def test_a_hosts_states_name_the_pilots_route_after_a_reroute() -> None:
    host = _plus_host()
    pilot, airspace = host.pilot, host.scenario.airspace
    rows = np.array([0, 1], dtype=np.intp)
    longer = [airspace.tube(x) for x in pilot.tube_ids[0][1:]] * 4  # wider than any route
    pilot.reroute(0, longer)
    for leg in range(len(pilot.tube_ids[0]) + 1):  # + 1: completed, its last leg named
        pilot.leg[:] = leg
        named = pilot.named_legs(rows)
        want = [pilot.tube_ids[k][n].encode() for k, n in zip(rows, named, strict=True)]
        assert _published_tubes(host, rows) == want
    encoded = [[x.decode() for x in row] for row in pilot.encoded_tubes.tolist()]
    for k, route in enumerate(pilot.tube_ids):
        assert encoded[k] == route + [route[-1]] * (len(encoded[k]) - len(route))


def test_a_host_publishes_the_tube_names_its_pilot_encodes(monkeypatch: pytest.MonkeyPatch) -> None:
    # One table of a route's encoded tube names, the pilot's (renewed by Pilot.reroute): a
    # host that kept its own copy would not publish the marked one.
    host = _plus_host()
    marked = np.full_like(host.pilot.encoded_tubes, b"marked")
    monkeypatch.setattr(host.pilot, "encoded_tubes", marked)
    assert _published_tubes(host, np.array([0, 1], dtype=np.intp)) == [b"marked"] * 2


# -- the least detection radius: utm.control.params.least_detection_radius ----------------


def _calc_speed_with(tmp_path: Path, r_d: float) -> Path:
    text = shipped_file("scenarios", "calc_speed.yaml").read_text()
    assert "  r_d: 20\n" in text
    path = tmp_path / "calc_speed.yaml"
    path.write_text(text.replace("  r_d: 20\n", f"  r_d: {r_d!r}\n"))
    return path


def test_scenarios_and_sweep_files_take_the_one_least_detection_radius(tmp_path: Path) -> None:
    # r_s + r_a + 2 r_v: a scenario's default r_d and the least a sweep file takes (it refused
    # r_d equal to it while the loader took it as its default).
    sc = _three_tubes()
    r_v = max(u.v_max / u.l for u in sc.uavs)
    assert sc.r_d == least_detection_radius(sc.params.r_s, sc.params.r_a, r_v)
    least = least_detection_radius(5.0, 7.5, 5.0 / 5.0)  # its largest r_s, v_max / l = 1 m
    assert load_calc_speed(_calc_speed_with(tmp_path, least)).r_d == least
    with pytest.raises(ScenarioError, match="must be at least r_s"):
        load_calc_speed(_calc_speed_with(tmp_path, least - 1e-9))


def test_the_loader_and_the_sweep_file_follow_the_least_detection_radius(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setattr(scenario_loader, "least_detection_radius", lambda *_: 1234.5)
    monkeypatch.setattr(sweep_file, "least_detection_radius", lambda *_: 1234.5)
    assert _three_tubes().r_d == 1234.5
    with pytest.raises(ScenarioError, match=r"1234\.5"):
        load_calc_speed(_calc_speed_with(tmp_path, 20.0))


# -- the tube frame: utm.tube_frame, the law's and the airspace model's --------------------


def _tubes(n: int) -> list[Tube]:
    rng = np.random.default_rng(11)
    ends = rng.uniform(-500.0, 500.0, (n, 2, 2))
    return [Tube(f"t{k}", "a", "b", tuple(ends[k, 0]), tuple(ends[k, 1]), 2.0) for k in range(n)]


def test_the_airspace_frame_is_the_laws_bit_for_bit() -> None:
    tubes = _tubes(200)
    points = np.random.default_rng(12).uniform(-600.0, 600.0, (50, 2))
    hypot_apart = 0
    for tube in tubes:
        u, n, _ = tube_axes(tube.start, tube.end)
        np.testing.assert_array_equal(tube.direction, u)
        np.testing.assert_array_equal(tube.normal, n)
        start, end = np.array(tube.start), np.array(tube.end)
        np.testing.assert_array_equal(tube.frame(points), to_tube_frame(points, start, end))
        np.testing.assert_array_equal(tube.frame(points[0]), to_tube_frame(points[:1], start,
                                                                           end)[0])  # fmt: skip
        d = end - start
        hypot_apart += int(not np.array_equal(d / np.hypot(*d), u))
    assert hypot_apart > 0  # the old frame (np.hypot) differs from the law's for some tubes


def test_junctions_and_band_checks_take_the_tubes_frame() -> None:
    from utm.airspace import Airspace, Node

    tubes = _tubes(40)
    nodes = {"a": Node("a", 0.0, 0.0), "b": Node("b", 1.0, 0.0)}
    airspace = Airspace("random", nodes, {t.id: t for t in tubes})
    net = junction_module._Network(airspace)
    for t in tubes:
        assert net.direction[t.id] == tuple(t.direction.tolist())
    for t, band in zip(tubes, bands(tubes), strict=True):
        np.testing.assert_array_equal(
            np.asarray(band.exterior.coords), np.asarray(t.polygon.exterior.coords)
        )


# -- a record's metrics: utm.report.trajectories.replay_into ------------------------------


def test_the_city_figures_replay_a_record_as_the_report_does(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import json

    from utm.report import city_figures, trajectories

    sc = _three_tubes()
    traj = simulate(sc, max_steps=600).trajectories
    report = trajectories.replay_metrics(traj, sc.airspace).result(steps=1, wall_s=0.0)
    view = city_figures.city_view(traj, sc.airspace).accumulator.result(steps=1, wall_s=0.0)
    assert json.dumps(view, sort_keys=True) == json.dumps(report, sort_keys=True)
    replayed: list[str] = []
    real = trajectories.replay_into

    def spy(*args, **kwargs):
        replayed.append("city")
        return real(*args, **kwargs)

    monkeypatch.setattr(city_figures, "replay_into", spy)
    city_figures.city_view(traj, sc.airspace)
    assert replayed == ["city"]
