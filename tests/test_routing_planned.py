"""Planned routes of the route service (``LiveTraffic.planned``): one router, built once.

The manager plans every route it serves by tubes (the hosts' 1,000 requests at start-up of the
1,000-UAV city). Building a CapacityRouter for each cost about 2 ms there (its tube capacities),
the service's whole cost per request; now one without bookings serves every plan.
"""

from __future__ import annotations

from utm.routing import CapacityModel
from utm.routing.capacity import Bookings, CapacityRouter
from utm.routing.decision import chain
from utm.routing.live import LiveTraffic
from utm.scenario import load_scenario
from utm.shipped import shipped_file


def test_plans_are_the_free_times_of_a_fresh_router_and_share_one() -> None:
    sc = load_scenario(shipped_file("scenarios", "three_tubes.yaml"))
    model = CapacityModel(sc.params.r_s, sc.params.r_a)
    traffic = LiveTraffic(sc.airspace, model)
    fresh = CapacityRouter(sc.airspace, model, Bookings())
    for u in sc.uavs:
        tubes = [sc.airspace.tube(t) for t in u.route]
        plan = traffic.planned(tubes, u.departure + 3.0, u.v_max)
        assert plan.times == chain(fresh, tubes, u.departure + 3.0, u.v_max)
    router = traffic._free
    traffic.planned([sc.airspace.tube(sc.uavs[0].route[0])], 0.0, 1.0)
    assert router is not None and traffic._free is router  # built once
