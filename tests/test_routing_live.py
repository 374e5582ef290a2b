"""Re-routing in flight in a live fleet: the route service's judgement
(``utm.routing.live``, ``Manager.reroute``), a UAV's side (``utm.fleet.uav.reroute``) over real
Zenoh with a route service that answers late, refuses or answers twice, and ``utm run
--reroute`` end to end (real manager and agent processes on 127.0.0.1)."""

from __future__ import annotations

import contextlib
import json
import math
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
import zenoh
from typer.testing import CliRunner

from tests.fleet_support import assert_states_kept, free_port, wait_no_descendants
from utm.airspace import Airspace, parse_airspace
from utm.cli import app
from utm.errors import FleetError
from utm.fleet.manager.service import Manager, ManagerConfig, recorder
from utm.fleet.uav.pilot import Pilot, PilotUAV, junctions_of
from utm.fleet.uav.reroute import Rerouting, flown_routes, rerouting_summary
from utm.fleet.wire import protocol
from utm.fleet.wire.protocol import RouteReply, RouteRequest, TubeSpec
from utm.fleet.wire.zenoh_config import session_config
from utm.routing import CapacityModel
from utm.routing.decision import ReroutePolicy
from utm.routing.live import LiveTraffic, Seen
from utm.scenario import load_scenario

runner = CliRunner()

REPO = Path(__file__).resolve().parents[1]
FORK_FILE = REPO / "airspaces" / "reroute_fork.yaml"
FORK = FORK_FILE.read_text()
# u0 is planned S-A-B-C-D (the shortest; the other way is B-E-D). Four slow UAVs (0.2 m/s),
# 3 m apart, fly BC from the start: three of them are still there 27-37 s later, when u0
# reaches B after 30 m of SA and 20 m of AB. Both depend only on when the agents start (late
# on a loaded machine, all of them), not on a fixed time. u0 is last, so that its agent
# starts after theirs. BC's capacity: 20 m / (r_a + r_s = 2.8 m) / 2 arms = 3.6 UAVs.
SCENARIO_FILE = REPO / "scenarios" / "reroute_fork.yaml"
MODEL = CapacityModel(r_s=0.3, r_a=2.5)
FLEET = "rr"


@pytest.fixture
def fork() -> Airspace:
    return parse_airspace(FORK, "fork.yaml")


def _blockers(a: Airspace) -> list[Seen]:
    """The four slow UAVs of the scenario, flying: on BC for another 25-70 s."""
    return [Seen(f"b{k}", "BC", (23.0 + 3 * k, 0.0), 0.2, 0.2) for k in range(1, 5)]


def _ids(tubes: list) -> list[str]:
    return [t.id for t in tubes]


def test_a_saturated_rest_is_re_routed_once_it_pays(fork: Airspace) -> None:
    live = LiveTraffic(fork, MODEL)
    rest = [fork.tube("BC"), fork.tube("CD")]
    policy = ReroutePolicy()
    # An empty sky: the rest is kept, not saturated, its free time expected.
    calm = live.reroute("u0", rest, "D", 2.0, 0.0, [], policy, at=10.0)
    assert not calm.saturated and not calm.taken and _ids(calm.rest) == ["BC", "CD"]
    assert calm.old_s == pytest.approx(20.0)
    # Four UAVs on BC until 25-70 s: BC is saturated for u0, which takes B-E-D instead.
    busy = live.reroute("u0", rest, "D", 2.0, 0.0, _blockers(fork), policy, at=10.0)
    assert busy.saturated and busy.taken and _ids(busy.rest) == ["BE", "ED"]
    assert busy.congestion >= policy.congestion
    assert busy.old_s - busy.new_s >= max(policy.gain * busy.old_s, policy.min_gain_s)
    assert live.reroutes == {"u0": 1}
    # Its plan is the new rest, booked after the tube it is on (a plan from the next node).
    assert _ids(live.plans["u0"].tubes) == ["BE", "ED"]
    u0 = Seen("u0", "AB", (5.0, 0.0), 2.0, 2.0)
    booked = live.bookings(0.0, [u0])
    assert booked.count("BE") == booked.count("ED") == 1 and booked.count("BC") == 0
    assert booked.occupancy("BE", 7.6, 7.6) == 1.0  # entered when it leaves AB, 7.5 s
    assert booked.occupancy("BE", 14.0, 14.0) == 0.0  # 12.8 m later
    # ...but not when it judges itself (its own bookings left out).
    assert live.bookings(0.0, [u0], without="u0").count("BE") == 0
    # The hysteresis: a slower detour is not taken even when the rest is saturated.
    far = parse_airspace(FORK.replace("{id: E, x: 30, y: 5}", "{id: E, x: 40, y: 30}"), "f")
    slow = LiveTraffic(far, MODEL).reroute(
        "u0", [far.tube("BC"), far.tube("CD")], "D", 2.0, 0.0, _blockers(far), policy, at=10.0
    )
    assert slow.saturated and not slow.taken and _ids(slow.rest) == ["BC", "CD"]


def test_at_most_max_reroutes_per_uav(fork: Airspace) -> None:
    live = LiveTraffic(fork, MODEL)
    rest = [fork.tube("BC"), fork.tube("CD")]
    policy = ReroutePolicy(max_reroutes=1)
    assert live.reroute("u0", rest, "D", 2.0, 0.0, _blockers(fork), policy, at=10.0).taken
    again = live.reroute("u0", rest, "D", 2.0, 0.0, _blockers(fork), policy, at=10.0)
    assert again.saturated and not again.taken and _ids(again.rest) == ["BC", "CD"]


def test_a_held_uav_stays_in_its_tube_in_the_picture(fork: Airspace) -> None:
    live = LiveTraffic(fork, MODEL)
    moving = live.bookings(0.0, [Seen("x", "BC", (30.0, 0.0), 2.0, 2.0)])
    held = live.bookings(0.0, [Seen("x", "BC", (30.0, 0.0), 2.0, 0.0)])
    unknown = live.bookings(0.0, [Seen("x", "BC", (30.0, 0.0), 2.0)])
    assert moving.occupancy("BC", 4.9, 4.9) == 1.0 and moving.occupancy("BC", 5.1, 5.1) == 0
    assert unknown.occupancy("BC", 5.1, 5.1) == 0  # at its free speed
    assert held.occupancy("BC", 49.0, 49.0) == 1.0  # at a tenth of it: 50 s


def _manager(tmp_path: Path) -> Manager:
    config = ManagerConfig(scenario=SCENARIO_FILE, log=tmp_path / "fleet.sqlite", fleet=FLEET)
    return Manager(config, load_scenario(SCENARIO_FILE))


def test_manager_judges_only_a_uavs_own_served_rest(tmp_path: Path) -> None:
    manager = _manager(tmp_path)
    try:
        ask = RouteRequest(
            origin="B",
            destination="D",
            weight="capacity",
            uav="u0",
            rest=("BC", "CD"),
            at=manager.scenario_time(time.time()) + 5,
        )
        assert not manager.reroute(ask).taken  # nobody on BC
        bad = {
            "names no UAV": RouteRequest(origin="B", destination="D", rest=("BC", "CD")),
            "not from origin": RouteRequest(
                origin="A", destination="D", uav="u0", rest=("BC", "CD")
            ),
            "not to destination": RouteRequest(origin="B", destination="D", uav="u0", rest=("BC",)),
            "not joined": RouteRequest(origin="B", destination="D", uav="u0", rest=("BC", "ED")),
        }
        for why, request in bad.items():
            with pytest.raises(FleetError):
                manager.reroute(request)
            assert why
        # Once served a route, a UAV may only ask about a rest of what it was served.
        manager._served["u0"] = {"AB", "BC", "CD"}
        manager.reroute(ask)
        with pytest.raises(FleetError, match="served"):
            manager.reroute(RouteRequest(origin="B", destination="D", uav="u0", rest=("BE", "ED")))
        # A route asked as tubes by a scenario UAV becomes its plan: the others see it.
        manager.route(RouteRequest(tubes=("BC",), uav="b1"))
        assert _ids(manager.traffic.plans["b1"].tubes) == ["BC"]
    finally:
        manager.recorder.close()


def test_the_pilot_flies_the_new_rest_after_its_current_leg(fork: Airspace) -> None:
    route = _specs(fork, ["AB", "BC", "CD"])
    uav = PilotUAV("u0", route, (0.0, 0.0), (0.0, 0.0), 5.0, 2.0, 0.0)
    sc = load_scenario(SCENARIO_FILE)
    pilot = Pilot([uav], sc.params, math.inf, 0.05, 0.0, junctions_of(sc), 10)
    pilot.leg[0] = 0
    pilot.reroute(0, _specs(fork, ["BE", "ED"]))
    assert pilot.tube_ids[0] == ["AB", "BE", "ED"] and int(pilot.n_legs[0]) == 3
    p1, p2, _, _ = pilot.legs.current(np.array([0]), np.array([1]))
    assert tuple(p1[0]) == (20.0, 0.0) and tuple(p2[0]) == (30.0, 5.0)
    # A longer rest grows the legs; the flown legs stay.
    pilot.leg[0] = 1
    pilot.reroute(0, _specs(fork, ["ED"]))
    pilot.leg[0] = 0
    pilot.reroute(0, _specs(fork, ["BC", "CD"]))
    assert pilot.tube_ids[0] == ["AB", "BC", "CD"]
    assert [t.id for t in pilot.uavs[0].route] == ["AB", "BC", "CD"]
    with pytest.raises(ValueError):
        pilot.reroute(0, [])


# -- a UAV's side, over real Zenoh, against a route service written here -----------------------


def _specs(a: Airspace, ids: list[str]) -> tuple[TubeSpec, ...]:
    return tuple(TubeSpec.from_tube(a.tube(t)) for t in ids)


@pytest.fixture
def link() -> Iterator[tuple[zenoh.Session, zenoh.Session]]:
    """A router session (the route service's side) and a client session (the UAV's)."""
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    service = zenoh.open(session_config("router", listen=[endpoint]))
    uav = zenoh.open(session_config("client", connect=[endpoint]))
    try:
        yield service, uav
    finally:
        uav.close()
        service.close()


def _serve(session: zenoh.Session, answer: Callable[[zenoh.Query], None]) -> zenoh.Queryable[None]:
    return session.declare_queryable(protocol.route_key(FLEET, "u0"), answer)


def _reply(a: Airspace, ids: list[str]) -> Callable[[zenoh.Query], None]:
    body = protocol.encode(RouteReply(_specs(a, ids), 21.5, 25.2))

    def answer(query: zenoh.Query) -> None:
        query.reply(query.key_expr, body)

    return answer


def _fly(
    uav: zenoh.Session, a: Airspace, rerouting: Rerouting, x_of_step: Callable[[int], float]
) -> tuple[str, ...]:
    """Step a UAV along AB (x m at step k, 0.05 s a step) until its question is settled
    (at most 3 s); its route."""
    route = _specs(a, ["AB", "BC", "CD"])
    for k in range(60):
        x = x_of_step(k)
        taken = rerouting.step(uav, route, 0, (x, 0.0), 0.05 * k, 2.0)
        if taken is not None:
            route = taken.route
            assert taken.info()["new_rest"] == ["BE", "ED"]
        if sum(rerouting.counts[c] for c in ("kept", "rerouted", "late", "refused")):
            break  # the question is settled
        time.sleep(0.05)
    return tuple(t.id for t in route)


def _quietly(answer: Callable[[zenoh.Query], None]) -> Callable[[zenoh.Query], None]:
    def late(query: zenoh.Query) -> None:
        with contextlib.suppress(zenoh.ZError):  # the query may be gone: that is the point
            answer(query)

    return late


def _rerouting() -> Rerouting:
    return Rerouting(FLEET, "u0", "D", 2.8, lambda r: None, 0.3)


def test_a_timely_answer_is_taken_and_the_question_says_the_rest(
    fork: Airspace, link: tuple[zenoh.Session, zenoh.Session]
) -> None:
    service, uav = link
    asked: list[RouteRequest] = []
    reply = _reply(fork, ["BE", "ED"])

    def answer(query: zenoh.Query) -> None:
        asked.append(RouteRequest.decode(query.payload.to_bytes() if query.payload else b""))
        reply(query)

    q = _serve(service, answer)
    time.sleep(0.3)
    r = _rerouting()
    assert _fly(uav, fork, r, lambda k: 0.0) == ("AB", "BE", "ED")
    q.undeclare()
    assert len(asked) == 1  # once per leg
    assert asked[0].origin == "B" and asked[0].rest == ("BC", "CD") and asked[0].uav == "u0"
    assert asked[0].weight == "capacity" and asked[0].at == pytest.approx(10.0)
    assert r.counts["rerouted"] == 1


@pytest.mark.parametrize("how", ["refused", "twice", "late", "too_near", "elsewhere", "same"])
def test_the_uav_keeps_its_route_unless_one_answer_comes_in_time(
    fork: Airspace, link: tuple[zenoh.Session, zenoh.Session], how: str
) -> None:
    service, uav = link
    other = _reply(fork, ["BE", "ED"])
    timers: list[threading.Timer] = []

    def answer(query: zenoh.Query) -> None:
        if how == "refused":
            error = protocol.ErrorReply("NoRouteError", "no")
            query.reply_err(protocol.encode(error))
        elif how == "late":  # after the UAV's time-out (1 s)
            timer = threading.Timer(1.5, _quietly(other), (query,))
            timers.append(timer)
            timer.start()
        elif how == "elsewhere":  # a rest that does not end at the destination
            _reply(fork, ["BE"])(query)
        elif how == "same":
            _reply(fork, ["BC", "CD"])(query)
        else:
            other(query)

    queryables = [_serve(service, answer)]
    if how == "twice":  # someone else answers too: none is believed
        queryables.append(_serve(service, other))
    time.sleep(0.3)
    r = _rerouting()
    # too_near: it is within the margin (2.8 m) of B before the answer is read.
    x_of_step = (lambda k: 0.0 if k == 0 else 18.0) if how == "too_near" else (lambda k: 0.0)
    assert _fly(uav, fork, r, x_of_step) == ("AB", "BC", "CD")
    for timer in timers:
        timer.join()
    for queryable in queryables:
        queryable.undeclare()
    expected = {
        "refused": "refused",
        "twice": "refused",
        "late": "late",
        "too_near": "late",
        "elsewhere": "refused",
        "same": "kept",
    }
    assert r.counts[expected[how]] == 1 and r.counts["rerouted"] == 0, r.counts


def test_the_log_gives_the_routes_flown_and_the_rerouting_entry() -> None:
    def row(kind: str, t: float, uav: str | None, detail: dict) -> recorder.EventRow:
        return recorder.EventRow(0.0, kind, t, uav, detail)

    info = {
        "route": ["AB", "BE", "ED"],
        "node": "B",
        "old_rest": ["BC", "CD"],
        "new_rest": ["BE", "ED"],
        "expected_old_s": 25.2,
        "expected_new_s": 21.5,
    }
    events = [
        row(
            "route_served",
            0.1,
            None,
            {"request": {"origin": "B", "rest": ["BC", "CD"]}, "saturated": True},
        ),
        row("route_served", 0.0, None, {"request": {"tubes": ["AB", "BC", "CD"]}}),
        row("rerouted", 0.2, "u0", {"leg": 0, "info": info}),
    ]
    flown = flown_routes({"u0": ("AB", "BC", "CD"), "b1": ("BC",)}, events)
    assert flown == {"u0": ("AB", "BE", "ED"), "b1": ("BC",)}
    summary = rerouting_summary(events)
    assert summary is not None
    assert (summary["junction_decisions"], summary["saturated"], summary["reroutes"]) == (1, 1, 1)
    assert summary["events"][0]["new_rest"] == ["BE", "ED"] and summary["uavs_rerouted"] == 1
    assert rerouting_summary(events[1:2]) is None


# -- utm run --reroute: real manager and agent processes ------------------------------------------


def test_utm_run_reroutes_a_mission_in_flight(tmp_path: Path) -> None:
    """The law alone: the fork compiles into one junction cluster (a diverge just before a
    merge, docs/junctions.md), whose rule holds u0 at B while the slow UAVs are inside it,
    detour or not (utm sim: 109.45 s, re-routed 110.25 s). Without it u0 passes them on BE
    (utm sim: 87.65 s on BC, 60.9 s re-routed; b1 completes at 70.1 s)."""
    scenario = SCENARIO_FILE
    out = tmp_path / "out"
    result = runner.invoke(
        app,
        [
            "run",
            str(scenario),
            "--out",
            str(out),
            "--reroute",
            "--speedup",
            "2",
            "--no-figures",
            "--no-junction-rule",
            "--listen",
            f"tls/127.0.0.1:{free_port()}",
        ],
    )
    text = " ".join(result.output.split())
    assert result.exit_code == 0, text
    assert wait_no_descendants() == []
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["all_completed"], metrics["not_completed"]
    assert metrics["separation_violations"] == 0 and metrics["tube_violations"] == 0
    assert_states_kept(metrics)
    times = dict(zip(["b1", "b2", "b3", "b4", "u0"], metrics["completion_times_s"], strict=True))
    assert times["u0"] < times["b1"], times  # it did not queue behind them
    rerouting = metrics["rerouting"]
    assert rerouting["reroutes"] == 1 and rerouting["uavs_rerouted"] == 1, rerouting
    event = rerouting["events"][0]
    # At A (as it departs, if it already sees their plans; A has one way on, AB, but the
    # rest after it has two) or at B.
    assert event["uav"] == "u0" and event["node"] in ("A", "B"), event
    assert event["old_rest"][-2:] == ["BC", "CD"] and event["new_rest"][-2:] == ["BE", "ED"]
    assert event["expected_new_s"] < event["expected_old_s"]
    assert rerouting["junction_decisions"] >= 1 and rerouting["saturated"] >= 1
    # The report's routes are the routes flown (its tube checks used them).
    routes = json.loads((out / "routes.json").read_text())["uavs"]
    assert {u["name"]: u["route"] for u in routes}["u0"] == ["SA", "AB", "BE", "ED"], routes
    # The manager served the new rest to u0 alone, and u0 flew only tubes it was served.
    db = recorder.connect(out / "fleet.sqlite", readonly=True)
    events = recorder.read_events(db)
    db.close()
    assert not [e for e in events if e.kind == "route_mismatch"]
    judged = [
        e.detail
        for e in events
        if e.kind == "route_served" and e.detail and e.detail["request"].get("rest")
    ]
    assert all(d["request"]["uav"] == "u0" for d in judged)
    assert [d["rerouted"] for d in judged].count(True) == 1


def test_hosts_do_not_reroute_a_usage_error(tmp_path: Path) -> None:
    result = runner.invoke(
        app,
        ["run", str(SCENARIO_FILE), "--reroute", "--uavs-per-process", "2", "--out",
         str(tmp_path / "out")],
    )  # fmt: skip
    assert result.exit_code == 2 and "one agent process per UAV" in " ".join(result.output.split())
    assert not (tmp_path / "out").exists()
