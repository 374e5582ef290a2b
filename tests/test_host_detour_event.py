"""A host's detour is said in a ``rerouted`` event, so the log report measures the UAV
against the route it flew (the lead's 1,000-UAV flight: 190 tube violations, -587 m, all of
detoured host UAVs measured against their planned routes)."""

from __future__ import annotations

import threading
from pathlib import Path

from agents.host import Host, build_parser, config_from_args
from utm.fleet.manager.recorder import EventRow
from utm.fleet.uav.reroute import flown_routes, with_flown_routes
from utm.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios" / "junctions" / "plus.yaml"


def _host() -> Host:
    args = build_parser().parse_args(["h0", "--scenario", str(SCENARIO), "--indices", "0,1"])
    return Host(config_from_args(args), load_scenario(SCENARIO), threading.Event())


def _logged(host: Host) -> list[EventRow]:
    """The host's queued events as the manager logs them."""
    return [
        EventRow(e.wall, e.kind, e.t, e.uav, {"leg": e.leg, "tube": e.tube, "info": e.info})
        for queue in host._events
        for e in queue.pending
    ]


def test_a_detour_is_said_once_with_the_route_flown() -> None:
    host = _host()
    airspace = host.scenario.airspace
    k = 0
    planned = list(host.pilot.tube_ids[k])
    # Another way on from the end of leg 0 (any tubes of the airspace other than planned).
    rest = [t for t in airspace.tubes if t not in planned][:2]
    host._say_detours(1.0)
    assert _logged(host) == []  # no detour yet: nothing said
    host.pilot.reroute(k, [airspace.tube(t) for t in rest])
    host._say_detours(1.05)
    host._say_detours(1.10)  # said once
    events = [e for e in _logged(host) if e.kind == "rerouted"]
    assert len(events) == 1
    event = events[0]
    info = event.detail["info"]
    assert event.uav == host.names[k] and event.t == 1.05
    assert info["route"] == [planned[0], *rest] == host.pilot.tube_ids[k]
    assert info["old_rest"] == planned[1:] and info["new_rest"] == rest
    assert info["node"] == airspace.tube(planned[0]).to_node and info["detour"] is True
    # The report's routes flown: the new one for this UAV, the planned one for the other.
    flown = flown_routes({n: host.scenario.uavs[i].route for i, n in enumerate(host.names)},
                         _logged(host))  # fmt: skip
    assert list(flown[host.names[k]]) == host.pilot.tube_ids[k]
    assert list(flown[host.names[1]]) == list(host.pilot.tube_ids[1])
    scenario = with_flown_routes(host.scenario, _logged(host))
    assert list(scenario.uavs[0].route) == host.pilot.tube_ids[k]


def test_a_longer_detour_keeps_the_other_rows_legs() -> None:
    # Pilot.reroute widens its per-leg tube table for a route longer than any so far; the
    # other rows' new columns repeat their last tube (as their own padding does).
    host = _host()
    pilot, airspace = host.pilot, host.scenario.airspace
    before = pilot._leg_tube[1].copy()
    longer = [airspace.tube(x) for x in pilot.tube_ids[0][1:]] * 5
    pilot.reroute(0, longer)
    assert pilot._leg_tube.shape[1] > before.size
    assert list(pilot._leg_tube[1, : before.size]) == list(before)
    assert set(pilot._leg_tube[1, before.size :].tolist()) == {before[-1]}
