"""In-flight re-routing (``utm sim --reroute``, ``utm.routing.inflight``): the trigger, the
hysteresis, the legs and junction rule bound to the new route, the accounting of a whole run,
and the run with re-routing off (or never triggered) unchanged."""

from __future__ import annotations

import itertools
import json
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from utm.airspace import load_airspace
from utm.cli import app
from utm.errors import ParameterError
from utm.generate import grid_airspace
from utm.generate.demand import DemandParams, demand_document
from utm.generate.output import write_generated_airspace
from utm.routing.inflight import InFlightRerouter, ReroutePolicy
from utm.scenario import Scenario, load_scenario
from utm.sim import simulate
from utm.sim.fleet import FleetState, Status
from utm.sim.junction_rule import JunctionRule
from utm.sim.legs import Legs

runner = CliRunner()

# A -> M, then two equal ways to B: north (MN, NB) and south (MS, SB); the north way is the
# shortest path's tie-break (tube ids in order).
FORK = """\
defaults: {half_width: 10}
nodes:
  - {id: A, x: 0, y: 0}
  - {id: M, x: 200, y: 0}
  - {id: N, x: 300, y: 100}
  - {id: S, x: 300, y: -100}
  - {id: B, x: 400, y: 0}
tubes:
  - {id: AM, from: A, to: M}
  - {id: MN, from: M, to: N}
  - {id: NB, from: N, to: B}
  - {id: MS, from: M, to: S}
  - {id: SB, from: S, to: B}
"""


def _fork(tmp_path: Path, north: int, south: int) -> Scenario:
    """Mission uav1 from A to B (origin/destination), ``north`` UAVs given the north way and
    ``south`` the south way (tube lists: never re-routed)."""
    (tmp_path / "fork.yaml").write_text(FORK)
    uavs: list[dict[str, object]] = [
        {"start": [0, 0], "route": {"origin": "A", "destination": "B"}}
    ]
    uavs += [{"start": [200, 0], "route": ["MN", "NB"]} for _ in range(north)]
    uavs += [{"start": [200, 0], "route": ["MS", "SB"]} for _ in range(south)]
    doc = {
        "airspace": "fork.yaml",
        "time_limit": 600,
        "control": {"r_s": 2, "r_a": 5},
        "vehicle": {"l": 5, "v_max": 10},
        "uavs": uavs,
    }
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(doc))
    return load_scenario(tmp_path / "s.yaml")


def _at_m(sc: Scenario, north: int) -> FleetState:
    """uav1 at M entering its second leg; the crowds held in their first tube (at rest)."""
    state = FleetState.initial(sc)
    state.status[:] = Status.FLYING
    state.v[:] = 0.0
    state.p[0] = sc.airspace.nodes["M"].x, sc.airspace.nodes["M"].y
    state.leg[0] = 1
    for k in range(1, sc.n_uav):
        tube = sc.airspace.tube(sc.uavs[k].route[0])
        j = k - 1 if k <= north else k - 1 - north
        along = 5.0 + (j % 20) * 6.0
        state.p[k] = np.add(tube.start, along * tube.direction)
    return state


def _decide(sc: Scenario, state: FleetState, policy: ReroutePolicy) -> InFlightRerouter:
    legs = Legs.of(sc)
    rule = JunctionRule.for_scenario(sc)
    rerouter = InFlightRerouter(sc, legs, rule, policy)
    rerouter.at_junctions(10.0, np.array([0]), state)
    return rerouter


POLICY = ReroutePolicy()


def test_a_queue_ahead_sends_the_mission_the_other_way(tmp_path: Path) -> None:
    sc = _fork(tmp_path, north=40, south=0)
    assert sc.uavs[0].route == ("AM", "MN", "NB")
    r = _decide(sc, _at_m(sc, 40), POLICY)
    assert r.routes[0] and [t.id for t in r.routes[0]] == ["AM", "MS", "SB"]
    (event,) = r.events
    assert (event.node, event.leg, event.old, event.new) == ("M", 1, ("MN", "NB"), ("MS", "SB"))
    assert event.congestion >= POLICY.congestion and event.new_s < 0.9 * event.old_s
    # The legs and the junction rule follow the new route from the leg entered on.
    assert np.allclose(r.legs.p_t2[0, 1], sc.airspace.tube("MS").end)
    assert r.legs.n_legs[0] == 3
    assert r.rule is not None
    whole = JunctionRule.of(r.rule.geometry, [tuple(t.id for t in x) for x in r.routes])
    per_leg = [f.name for f in fields(whole) if f.name.startswith("leg_")]
    assert "leg_arm" in per_leg
    for name in per_leg:  # re-bound in place as a whole new binding would be
        assert np.array_equal(getattr(r.rule, name), getattr(whole, name)), name
    assert r.rule.leg_arm[0, 1] == whole.geometry.arm_of_tube.get("MS", -1)
    # The mission books its new way; its old one no longer.
    assert r.router.bookings.count("MS") == 1
    assert r.router.bookings.count("MN") == 40
    summary = r.summary()
    assert summary["reroutes"] == 1 and summary["uavs_rerouted"] == 1
    assert summary["events"][0]["new_rest"] == ["MS", "SB"]
    flown = r.flown(sc)
    assert flown.uavs[0].route == ("AM", "MS", "SB") and flown.uavs[1] == sc.uavs[1]


def test_no_saturation_no_look_at_other_ways(tmp_path: Path) -> None:
    sc = _fork(tmp_path, north=10, south=0)
    r = _decide(sc, _at_m(sc, 10), POLICY)
    assert [t.id for t in r.routes[0]] == ["AM", "MN", "NB"]
    assert r.decisions == 1 and r.saturated == 0 and not r.events


def test_hysteresis_keeps_the_route_when_the_other_way_is_barely_faster(tmp_path: Path) -> None:
    # Both ways crowded, the north one a little more: saturated, but not 10 % faster south.
    sc = _fork(tmp_path, north=40, south=36)
    r = _decide(sc, _at_m(sc, 40), POLICY)
    assert r.saturated == 1 and not r.events
    assert [t.id for t in r.routes[0]] == ["AM", "MN", "NB"]
    # Without the margin it would have gone.
    eager = ReroutePolicy(gain=0.0, min_gain_s=0.0)
    sc = _fork(tmp_path, north=40, south=36)
    assert _decide(sc, _at_m(sc, 40), eager).events


def test_re_routes_are_capped_per_mission(tmp_path: Path) -> None:
    sc = _fork(tmp_path, north=40, south=0)
    r = _decide(sc, _at_m(sc, 40), ReroutePolicy(max_reroutes=0))
    assert r.decisions == 0 and not r.events


def test_routes_given_as_tubes_are_never_changed(tmp_path: Path) -> None:
    sc = _fork(tmp_path, north=40, south=0)
    state = _at_m(sc, 40)
    legs = Legs.of(sc)
    r = InFlightRerouter(sc, legs, None, POLICY)
    state.leg[1] = 1  # a crowd UAV entering NB
    r.at_junctions(10.0, np.array([1]), state)
    assert r.decisions == 0 and not r.events


def test_legs_grow_when_a_new_route_is_longer(tmp_path: Path) -> None:
    sc = _fork(tmp_path, north=1, south=0)
    legs = Legs.of(sc)
    assert legs.width == 3
    a = sc.airspace
    longer = [a.tube(t) for t in ("AM", "MN", "NB")] + [a.tube("AM")]
    legs.set_route(1, longer)
    assert legs.width == 4 and legs.n_legs[1] == 4 and legs.n_legs[0] == 3
    # Others' padding repeats their last leg, as Legs.of pads.
    assert np.allclose(legs.p_t1[0, 3], a.tube("NB").start)
    assert np.allclose(legs.p_t1[1, 3], a.tube("AM").start)


def test_policy_rejects_values_out_of_range() -> None:
    for bad in ({"congestion": 0.0}, {"gain": 1.0}, {"lookahead": 0}, {"refresh_s": 0.0},
                {"min_gain_s": float("nan")}):  # fmt: skip
        with pytest.raises(ParameterError):
            ReroutePolicy(**bad)


def _grid_demand(tmp_path: Path, uavs: int, rate: float) -> Path:
    grid = tmp_path / "grid.yaml"
    write_generated_airspace(grid_airspace(4, 4, 200.0, 12.0, max_speed=10.0), grid)
    params = DemandParams(uavs=uavs, seed=3, poisson_rate=rate)
    doc = demand_document(load_airspace(grid), grid, tmp_path / "d.yaml", params)
    (tmp_path / "d.yaml").write_text(yaml.safe_dump(doc))
    return tmp_path / "d.yaml"


def test_a_run_that_never_re_routes_flies_exactly_as_without(tmp_path: Path) -> None:
    sc = load_scenario(_grid_demand(tmp_path, 16, 4.0))
    plain = simulate(sc).metrics
    never = simulate(sc, reroute=ReroutePolicy(congestion=1e9)).metrics
    assert never.pop("rerouting")["reroutes"] == 0
    assert "rerouting" not in plain
    plain.pop("wall_s"), never.pop("wall_s")
    assert never == plain


def test_a_busy_run_re_routes_and_accounts_for_every_mission(tmp_path: Path) -> None:
    sc = load_scenario(_grid_demand(tmp_path, 160, 8.0))
    eager = ReroutePolicy(congestion=0.02, gain=0.0, min_gain_s=0.0)
    result = simulate(sc, reroute=eager)
    m = result.metrics
    rr = m["rerouting"]
    assert rr["reroutes"] == len(rr["events"]) > 0
    assert rr["uavs_rerouted"] == len({e["uav"] for e in rr["events"]})
    # Safety does not care about the route; every mission completes and is counted once.
    assert m["all_completed"] and m["completed"] == sc.n_uav
    assert m["separation_violations"] == m["tube_violations"] == 0
    assert m["physical_separation_violations"] == 0
    # The routes flown: the flown legs kept, contiguous, ending at the destination.
    a = sc.airspace
    names = {u.name: k for k, u in enumerate(sc.uavs)}
    for e in rr["events"]:
        k = names[e["uav"]]
        before, after = sc.uavs[k].route, result.scenario.uavs[k].route
        assert after[0] == before[0]
        tubes = [a.tube(t) for t in after]
        assert all(x.to_node == y.from_node for x, y in itertools.pairwise(tubes))
        assert tubes[-1].to_node == sc.uavs[k].od[1]  # type: ignore[index]
    assert any(u.route != v.route for u, v in zip(sc.uavs, result.scenario.uavs, strict=True))
    # The trajectory record names the routes flown: the last leg recorded is the last tube.
    traj = result.trajectories
    assert [u.route for u in traj.uavs] == [u.route for u in result.scenario.uavs]


def test_cli_sim_reroute(tmp_path: Path) -> None:
    path = _grid_demand(tmp_path, 12, 4.0)
    out = tmp_path / "o"
    result = runner.invoke(
        app, ["sim", str(path), "--routing", "capacity", "--reroute", "--out", str(out),
              "--no-figures"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "in-flight re-routing:" in result.output
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["rerouting"]["reroutes"] == len(metrics["rerouting"]["events"])
    assert metrics["all_completed"]
    routes = json.loads((out / "routes.json").read_text())
    assert len(routes["uavs"]) == 12
