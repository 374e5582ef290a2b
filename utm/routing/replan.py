"""Capacity-aware routes for a loaded scenario (``utm sim --routing capacity``, ``utm route
--capacity-aware --traffic``).

Only the missions whose file gave ``{origin, destination}`` are re-planned (``UAVSpec.od``);
routes given as tubes or loops are the author's choice: they are kept, and booked first, so
the planned missions see them as traffic.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace

from utm.routing.capacity import Bookings, CapacityModel, CapacityRouter, Mission, plan_missions
from utm.scenario.model import Scenario, UAVSpec


def model_of(
    scenario: Scenario, alpha: float | None = None, beta: float | None = None
) -> CapacityModel:
    """The capacity model for a scenario's radii (the defaults where ``alpha``/``beta`` are
    None)."""
    base = CapacityModel(scenario.params.r_s, scenario.params.r_a)
    return replace(
        base,
        alpha=base.alpha if alpha is None else alpha,
        beta=base.beta if beta is None else beta,
    )


def book_flown(router: CapacityRouter, uavs: Iterable[UAVSpec]) -> list[list[float]]:
    """Book the routes ``uavs`` fly as they are, in order of departure, each tube over the
    window the router expects (free time plus the congestion booked before it).

    Returns each UAV's expected times at the nodes of its route (in the order ``uavs`` were
    given; ``len(route) + 1`` values, the first its departure).
    """
    airspace = router.airspace
    listed = list(uavs)
    times: list[list[float]] = [[] for _ in listed]
    for k in sorted(range(len(listed)), key=lambda i: listed[i].departure):
        uav = listed[k]
        t = uav.departure
        times[k].append(t)
        for tube_id in uav.route:
            tube = airspace.tube(tube_id)
            t_out = t + router.tube_time(tube, t, uav.v_max)
            router.bookings.book(tube_id, t, t_out)
            t = t_out
            times[k].append(t)
    return times


def replan_capacity(scenario: Scenario, model: CapacityModel | None = None) -> Scenario:
    """A copy of ``scenario`` whose origin/destination missions fly capacity-aware routes.

    Missions are routed in order of departure, each against the occupancy booked by every
    mission before it and by the fixed routes (``utm.routing.capacity``).
    """
    model = model or model_of(scenario)
    router = CapacityRouter(scenario.airspace, model, Bookings())
    book_flown(router, (u for u in scenario.uavs if u.od is None))
    planned_of = [k for k, u in enumerate(scenario.uavs) if u.od is not None]
    missions = []
    for k in planned_of:
        uav = scenario.uavs[k]
        assert uav.od is not None
        missions.append(Mission(uav.od[0], uav.od[1], uav.departure, uav.v_max))
    planned = plan_missions(scenario.airspace, missions, model, router.bookings)
    uavs = list(scenario.uavs)
    for k, p in zip(planned_of, planned, strict=True):
        uavs[k] = replace(uavs[k], route=tuple(t.id for t in p.tubes))
    return replace(scenario, uavs=tuple(uavs))
