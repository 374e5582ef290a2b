"""Capacity-aware routing: the tube capacity, the booked occupancy, the time-dependent weight,
heavy demand spread over parallel paths, and the CLI (``utm route --capacity-aware``,
``utm sim --routing capacity``, ``utm generate demand --routing capacity``)."""

from __future__ import annotations

import json
import math
import time
from collections import Counter
from pathlib import Path

import pytest
import yaml
import zenoh
from typer.testing import CliRunner

from tests.fleet_support import free_port, wait_no_descendants
from tests.test_manager import FLEET, _ask, _now, _start_manager, _stop
from utm.airspace import Airspace, load_airspace, parse_airspace
from utm.airspace.model import Tube
from utm.cli import app
from utm.errors import NoRouteError, ParameterError, UnknownNameError
from utm.fleet.manager import recorder
from utm.fleet.wire import protocol
from utm.fleet.wire.protocol import RouteReply, RouteRequest, State
from utm.fleet.wire.zenoh_config import session_config
from utm.generate import grid_airspace
from utm.generate.demand import DemandParams, demand_document
from utm.generate.output import write_generated_airspace
from utm.routing import (
    Bookings,
    CapacityModel,
    Mission,
    capacity_route,
    plan_missions,
    route,
    tube_capacity,
)
from utm.routing.capacity import CapacityRouter
from utm.routing.live import LiveTraffic, Seen
from utm.routing.replan import replan_capacity
from utm.scenario import load_scenario

runner = CliRunner()

# Two equal ways from A to B (north and south, 2 x 141.4 m), a longer one (east, 2 x 223.6 m)
# and a dead end.
PARALLEL = """\
defaults: {half_width: 10}
nodes:
  - {id: A, x: 0, y: 0}
  - {id: N, x: 100, y: 100}
  - {id: S, x: 100, y: -100}
  - {id: E, x: 100, y: -200}
  - {id: B, x: 200, y: 0}
  - {id: X, x: 0, y: 300}
tubes:
  - {id: AN, from: A, to: N}
  - {id: NB, from: N, to: B}
  - {id: AS, from: A, to: S}
  - {id: SB, from: S, to: B}
  - {id: AE, from: A, to: E}
  - {id: EB, from: E, to: B}
  - {id: BA, from: B, to: A}
  - {id: AX, from: A, to: X}
"""
MODEL = CapacityModel(r_s=2.0, r_a=5.0)


@pytest.fixture
def parallel() -> Airspace:
    return parse_airspace(PARALLEL, "parallel.yaml")


def _tube(half_width: float, length: float) -> Tube:
    return Tube("t", "a", "b", (0.0, 0.0), (length, 0.0), half_width)


def test_tube_capacity_lanes_times_length_over_interaction_distance() -> None:
    # d = r_a + r_s = 7: 2 (20 - 2) = 36 m wide holds floor(36 / 7) + 1 = 6 lanes; 70 m = 10 d.
    assert tube_capacity(_tube(20.0, 70.0), 2.0, 5.0) == pytest.approx(60.0)
    # Shared by the 3 arms of the junction at its end.
    assert tube_capacity(_tube(20.0, 70.0), 2.0, 5.0, arms=3) == pytest.approx(20.0)
    # A tube narrower than one interaction distance is a single file: 1 lane.
    assert tube_capacity(_tube(4.0, 70.0), 2.0, 5.0) == pytest.approx(10.0)
    # A tube shorter than d still holds one UAV per lane.
    assert tube_capacity(_tube(4.0, 3.0), 2.0, 5.0) == pytest.approx(1.0)


def test_bookings_mean_occupancy_over_a_window() -> None:
    b = Bookings()
    b.book("t", 0.0, 10.0)
    b.book("t", 5.0, 15.0)
    assert b.occupancy("t", 0.0, 10.0) == pytest.approx(1.5)  # 10 + 5 UAV-s over 10 s
    assert b.occupancy("t", 20.0, 30.0) == 0.0
    assert b.occupancy("t", 7.0, 7.0) == 2.0  # instantaneous
    assert b.occupancy("other", 0.0, 10.0) == 0.0
    b.book("t", 0.0, 10.0)  # the cached arrays are refreshed
    assert b.occupancy("t", 0.0, 10.0) == pytest.approx(2.5)
    with pytest.raises(ParameterError):
        b.book("t", 5.0, 1.0)
    with pytest.raises(ParameterError):
        b.book("t", 0.0, math.inf)


def test_weight_is_free_time_plus_the_volume_delay_penalty(parallel: Airspace) -> None:
    tube = parallel.tube("AN")
    bookings = Bookings()
    router = CapacityRouter(parallel, MODEL, bookings)
    free = tube.length / 10.0
    assert router.tube_time(tube, 0.0, 10.0) == pytest.approx(free)
    capacity = router.capacity("AN")  # N has one arm: no share
    assert capacity == pytest.approx(tube_capacity(tube, 2.0, 5.0))
    # Book exactly `capacity` UAVs over a window covering the flight: occupancy / capacity = 1.
    whole = math.floor(capacity)
    for _ in range(whole):
        bookings.book("AN", -100.0, 100.0)
    x = whole / capacity
    assert router.tube_time(tube, 0.0, 10.0) == pytest.approx(free * (1 + MODEL.alpha * x**2))
    # Time-dependent: long after those UAVs have left, the tube is free again.
    assert router.tube_time(tube, 500.0, 10.0) == pytest.approx(free)
    # The speed limit of a tube caps the UAV's speed.
    slow = Tube("s", "a", "b", (0.0, 0.0), (100.0, 0.0), 10.0, max_speed=2.0)
    assert CapacityRouter(parallel, MODEL, Bookings()).tube_time(slow, 0.0, 10.0) == 50.0


def test_empty_sky_gives_the_fastest_route(parallel: Airspace) -> None:
    planned = capacity_route(parallel, Mission("A", "B", 3.0, 10.0), MODEL)
    shortest = route(parallel, "A", "B")
    assert [t.id for t in planned.tubes] == [t.id for t in shortest]
    assert planned.free_time == pytest.approx(sum(t.length for t in shortest) / 10.0)
    assert planned.times[0] == 3.0 and planned.expected_time == pytest.approx(planned.free_time)
    loop = capacity_route(parallel, Mission("A", "A", 0.0, 10.0), MODEL)
    assert [t.id for t in loop.tubes] == [t.id for t in route(parallel, "A", "A")]
    with pytest.raises(NoRouteError):
        capacity_route(parallel, Mission("X", "B", 0.0, 10.0), MODEL)
    with pytest.raises(UnknownNameError):
        capacity_route(parallel, Mission("A", "nowhere", 0.0, 10.0), MODEL)
    with pytest.raises(ParameterError):
        capacity_route(parallel, Mission("A", "B", 0.0, 0.0), MODEL)


def test_heavy_demand_spreads_over_parallel_paths(parallel: Airspace) -> None:
    # 300 missions from A to B, one every 0.2 s: shortest paths put all on one way.
    missions = [Mission("A", "B", 0.2 * k, 10.0) for k in range(300)]
    shortest = Counter(tuple(t.id for t in route(parallel, "A", "B")) for _ in missions)
    assert len(shortest) == 1
    planned = plan_missions(parallel, missions, CapacityModel(2.0, 5.0, alpha=1.0, beta=2.0))
    ways = Counter(tuple(t.id for t in p.tubes) for p in planned)
    north, south = ways[("AN", "NB")], ways[("AS", "SB")]
    assert north + south + ways[("AE", "EB")] == 300
    # The two equal ways share the load evenly; the longer one only takes overflow.
    assert abs(north - south) <= 0.1 * 300
    assert ways[("AE", "EB")] < min(north, south)
    # Each planned mission expects at least its free time, and no less than the first one.
    assert all(p.expected_time >= p.free_time - 1e-9 for p in planned)


def test_missions_after_the_rush_take_the_shortest_way(parallel: Airspace) -> None:
    rush = [Mission("A", "B", 0.1 * k, 10.0) for k in range(200)]
    late = Mission("A", "B", 10_000.0, 10.0)
    planned = plan_missions(parallel, [*rush, late], MODEL)
    assert [t.id for t in planned[-1].tubes] == [t.id for t in route(parallel, "A", "B")]
    assert planned[-1].expected_time == pytest.approx(planned[-1].free_time)


def test_plan_missions_books_in_order_of_departure(parallel: Airspace) -> None:
    # Given out of order, the result is in the given order and routed by departure.
    missions = [Mission("A", "B", float(t), 10.0) for t in (5, 0, 3)]
    bookings = Bookings()
    planned = plan_missions(parallel, missions, MODEL, bookings)
    assert [p.times[0] for p in planned] == [5.0, 0.0, 3.0]
    assert sum(bookings.count(t) for t in parallel.tubes) == sum(len(p.tubes) for p in planned)


def test_model_rejects_bad_radii_and_gains() -> None:
    with pytest.raises(ParameterError):
        CapacityModel(5.0, 2.0)
    with pytest.raises(ParameterError):
        CapacityModel(2.0, 5.0, alpha=-1.0)
    with pytest.raises(ParameterError):
        CapacityModel(2.0, 5.0, beta=math.nan)


def _grid_demand(tmp_path: Path, uavs: int, routing: str = "shortest") -> Path:
    grid = tmp_path / "grid.yaml"
    write_generated_airspace(grid_airspace(4, 4, 200.0, 12.0, max_speed=10.0), grid)
    params = DemandParams(uavs=uavs, seed=3, poisson_rate=4.0, routing=routing)
    doc = demand_document(load_airspace(grid), grid, tmp_path / "d.yaml", params)
    (tmp_path / "d.yaml").write_text(yaml.safe_dump(doc))
    return tmp_path / "d.yaml"


def test_replan_keeps_given_routes_and_spreads_origin_destination_ones(tmp_path: Path) -> None:
    path = _grid_demand(tmp_path, 120)
    doc = yaml.safe_load(path.read_text())
    fixed = route(load_airspace(tmp_path / "grid.yaml"), "vp-0-0", "vp-2-2")
    doc["uavs"][0]["route"] = [t.id for t in fixed]  # one mission given as tubes
    doc["uavs"][0]["start"] = list(fixed[0].start)
    path.write_text(yaml.safe_dump(doc))
    sc = load_scenario(path)
    assert sc.uavs[0].od is None and all(u.od is not None for u in sc.uavs[1:])
    planned = replan_capacity(sc)
    assert planned.uavs[0].route == sc.uavs[0].route
    changed = [a.name for a, b in zip(sc.uavs, planned.uavs, strict=True) if a.route != b.route]
    assert changed  # the rush spreads
    for a, b in zip(sc.uavs, planned.uavs, strict=True):  # same missions, other ways
        ta, tb = sc.airspace.tube(a.route[0]), sc.airspace.tube(b.route[0])
        assert ta.from_node == tb.from_node
        assert sc.airspace.tube(a.route[-1]).to_node == sc.airspace.tube(b.route[-1]).to_node


def test_cli_generate_demand_and_sim_with_capacity_routing(tmp_path: Path) -> None:
    path = _grid_demand(tmp_path, 12)
    result = runner.invoke(
        app, ["sim", str(path), "--routing", "capacity", "--out", str(tmp_path / "o"),
              "--no-figures"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "12 origin/destination missions re-planned" in result.output
    metrics = json.loads((tmp_path / "o" / "metrics.json").read_text())
    assert metrics["all_completed"] and metrics["separation_violations"] == 0
    out = tmp_path / "cap.yaml"
    result = runner.invoke(
        app, ["generate", "demand", str(tmp_path / "grid.yaml"), "--uavs", "40", "--poisson",
              "4", "--routing", "capacity", "--out", str(out)],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    doc = yaml.safe_load(out.read_text())
    assert all(isinstance(u["route"], list) for u in doc["uavs"])  # tube lists
    assert "--routing capacity" in out.read_text().splitlines()[0]
    assert all(u.od is None for u in load_scenario(out).uavs)


def test_cli_route_capacity_aware_against_traffic(tmp_path: Path) -> None:
    path = _grid_demand(tmp_path, 200)
    grid = str(tmp_path / "grid.yaml")
    args = ["route", grid, "--from", "vp-0-0", "--to", "vp-2-2", "--json"]
    plain = json.loads(runner.invoke(app, args).stdout)
    empty = runner.invoke(app, [*args, "--capacity-aware"])
    assert empty.exit_code == 0, empty.output
    free = json.loads(empty.stdout)
    assert free["capacity_aware"]["expected_time_s"] == pytest.approx(plain["length_m"] / 10.0)
    busy = runner.invoke(app, [*args, "--capacity-aware", "--traffic", str(path), "--departure",
                               "20"])  # fmt: skip
    assert busy.exit_code == 0, busy.output
    summary = json.loads(busy.stdout)["capacity_aware"]
    assert summary["departure_s"] == 20.0 and summary["times_s"][0] == 20.0
    assert summary["expected_time_s"] > summary["free_time_s"]  # it meets the booked traffic
    table = runner.invoke(app, [*args[:-1], "--capacity-aware", "--traffic", str(path)])
    assert table.exit_code == 0 and "expected" in table.stdout
    for bad in (["--speed", "0"], ["--departure", "nan"]):
        result = runner.invoke(app, [*args, "--capacity-aware", *bad])
        assert result.exit_code == 2, result.output
    result = runner.invoke(app, [*args, "--traffic", str(path)])  # without --capacity-aware
    assert result.exit_code == 2 and "--capacity-aware" in result.output


def _seen_on(airspace: Airspace, tube_id: str, count: int, v_max: float = 10.0) -> list[Seen]:
    """``count`` UAVs spread along the first half of a tube."""
    tube = airspace.tube(tube_id)
    (x0, y0), (x1, y1) = tube.start, tube.end
    return [
        Seen(f"u{k}", tube_id, (x0 + (x1 - x0) * k / (2 * count), y0 + (y1 - y0) * k / (2 * count)),
             v_max)
        for k in range(count)
    ]  # fmt: skip


# As PARALLEL, but the north way is shorter (2 x 128.1 m against 2 x 141.4 m).
SHORT_NORTH = PARALLEL.replace("{id: N, x: 100, y: 100}", "{id: N, x: 100, y: 80}")


def test_live_traffic_books_the_uavs_in_the_air_and_the_plans_served() -> None:
    a = parse_airspace(SHORT_NORTH, "short_north.yaml")
    live = LiveTraffic(a, MODEL)
    mission = Mission("A", "B", 0.0, 10.0)
    assert [t.id for t in live.route(mission, 0.0, []).tubes] == ["AN", "NB"]  # an empty sky
    # 40 UAVs on AN: the south way is now faster.
    crowd = _seen_on(a, "AN", 40)
    bookings = live.bookings(0.0, crowd)
    assert bookings.count("AN") == 40
    # Each books the rest of AN at its speed: the first, at AN's start, all of it.
    assert bookings.occupancy("AN", 0.0, 0.0) == 40
    assert bookings.occupancy("AN", a.tube("AN").length / 10.0 + 0.1, 1e3) == 0.0
    assert [t.id for t in live.route(mission, 0.0, crowd).tubes] == ["AS", "SB"]
    # Time-dependent: the same crowd on NB has left it by the time the mission gets there.
    assert [t.id for t in live.route(mission, 0.0, _seen_on(a, "NB", 40)).tubes] == ["AN", "NB"]
    # Served plans book their routes: 40 missions asked one after the other spread out.
    for k in range(40):
        live.route(Mission("A", "B", 0.0, 10.0), 0.0, [], uav=f"m{k}")
    ways = Counter(tuple(t.id for t in p.tubes) for p in live.plans.values())
    assert ways[("AN", "NB")] > 0 and ways[("AS", "SB")] > 0
    # A UAV heard on its planned route books only the rest of it; a finished one nothing.
    m0 = live.plans["m0"]
    first = m0.tubes[0]
    heard = [Seen("m0", m0.tubes[1].id, m0.tubes[1].start, 10.0)]
    before = live.bookings(0.0, []).count(first.id)
    assert live.bookings(0.0, heard).count(first.id) == before - 1
    assert live.bookings(0.0, [], finished=["m0"]).count(first.id) == before - 1
    # Unknown tubes in a state (refused elsewhere) are ignored, not an error.
    assert live.bookings(0.0, [Seen("x", "nope", (0.0, 0.0), 10.0)]).count("nope") == 0


def test_manager_route_service_weighs_the_occupancy_it_hears(tmp_path: Path) -> None:
    """A real manager process: a capacity query avoids a tube full of reported UAVs."""
    (tmp_path / "short_north.yaml").write_text(SHORT_NORTH)
    scenario = tmp_path / "s.yaml"
    scenario.write_text(
        "airspace: short_north.yaml\ntime_limit: 600\ncontrol: {r_s: 2, r_a: 5}\n"
        "vehicle: {l: 5, v_max: 10}\nuavs:\n"
        "  - {name: uav1, start: [0, 0], route: {origin: A, destination: B}}\n"
    )
    port = free_port()
    log = tmp_path / "fleet.sqlite"
    proc = _start_manager(scenario, log, port)
    try:
        endpoint = f"tcp/127.0.0.1:{port}"
        config = session_config("peer", connect=[endpoint], listen=["tcp/127.0.0.1:0"])
        with zenoh.open(config) as s:

            def ask(weight: str) -> list[str]:
                request = RouteRequest(origin="A", destination="B", weight=weight)
                reply = _ask(s, request)
                assert reply.ok is not None, reply.err
                return [t.id for t in RouteReply.decode(reply.ok.payload.to_bytes()).tubes]

            assert ask("capacity") == ["AN", "NB"]  # nobody in the air yet
            a = parse_airspace(SHORT_NORTH, "short_north.yaml")
            block = zenoh.CongestionControl.BLOCK

            def report_crowd(seq: int) -> None:  # 40 UAVs on AN, as their agents would
                for k, seen in enumerate(_seen_on(a, "AN", 40)):
                    direction = a.tube("AN").direction
                    v = (float(direction[0]), float(direction[1]))
                    state = State(
                        uav=f"flyer{k}", seq=seq, t=_now(), wall=time.time(), p=seen.p, v=v,
                        xi=(seen.p[0] + v[0] / 5.0, seen.p[1] + v[1] / 5.0), v_c=v, l=5.0,
                        v_max=10.0, leg=0, tube="AN", area="tube",
                    )  # fmt: skip
                    key = protocol.state_key(FLEET, (0, 0), f"flyer{k}")
                    s.put(key, protocol.encode(state), congestion_control=block)

            # States count for 1 s of scenario time: report again until the service has
            # heard them (a loaded machine delays delivery), for at most 10 s.
            deadline = time.monotonic() + 10
            answers = []
            for seq in range(1000):
                report_crowd(seq)
                time.sleep(0.2)
                answers.append(ask("capacity"))
                if answers[-1] != ["AN", "NB"] or time.monotonic() > deadline:
                    break
            assert answers[-1] == ["AS", "SB"], answers  # it heard the crowd on AN
            report_crowd(seq + 1)
            assert ask("length") == ["AN", "NB"]  # shortest paths ignore it
    finally:
        assert _stop(proc) == 0
    assert wait_no_descendants() == []
    db = recorder.connect(log, readonly=True)
    served = [e for e in recorder.read_events(db) if e.kind == "route_served"]
    db.close()
    assert [(e.detail or {})["tubes"] for e in served][-2:] == [["AS", "SB"], ["AN", "NB"]]
    assert (served[0].detail or {})["tubes"] == ["AN", "NB"]


def test_agent_asks_the_route_service_for_the_weight_it_is_given() -> None:
    from agents.command_line import config_from_args
    from utm.cli.agent_commands import agent_args, run_agent

    base = ["u1", "--start", "0,0", "--v-max", "10", "--r-s", "2", "--r-a", "5",
            "--origin", "A", "--destination", "B"]  # fmt: skip
    for extra, weight in (([], "length"), (["--weight", "capacity"], "capacity")):
        mission = config_from_args(agent_args(base + extra)).mission
        assert mission is not None and mission.weight == weight
    assert run_agent([*base, "--weight", "nope"]) == 2  # a usage error: it does not fly
