"""Each rule of the mission is written once (issue 11): ``utm sim``, the fleet's pilot, the
agents, the manager and the fleet log's report call one implementation of it.

Two kinds of guard. Behaviour: the places that apply a rule give the same answer on the same
input. And "change the one implementation, every caller follows": the one function is
replaced by a marked double where each caller looks it up, so a copy written back into a
caller would not follow it and the test fails.
"""

from __future__ import annotations

import numpy as np
import pytest

from utm.airspace import Tube
from utm.airspace import junctions as junction_module
from utm.airspace.checks import bands
from utm.control import vehicle
from utm.control.remedy import heard_now
from utm.fleet.manager import monitor as monitor_module
from utm.fleet.manager.monitor import Monitor
from utm.fleet.manager.recorder import StateRow
from utm.fleet.run import logreport
from utm.fleet.uav import neighbours as neighbours_module
from utm.fleet.uav.neighbours import NeighbourTable
from utm.fleet.wire.protocol import State
from utm.scenario import Scenario, load_scenario
from utm.shipped import shipped_file
from utm.sim import link_faults
from utm.sim.link_faults import AgedLinks, LinkFaults
from utm.tube_frame import to_tube_frame, tube_axes


def _three_tubes() -> Scenario:
    return load_scenario(shipped_file("scenarios", "three_tubes.yaml"))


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
    monkeypatch.setattr(logreport, "along_held_command", far)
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
