"""Capacity-aware routes in a running fleet: the route service's ``weight: capacity``, and
its re-routes in flight.

At each query the occupancy is built afresh from what the manager knows now:

- every UAV heard recently (its latest state) books the rest of its current tube, from now
  until it is expected to leave it at its current speed (at least a tenth of its free speed,
  ``utm.routing.decision.leave_time``: a UAV held before a junction stays in its tube; at its
  free speed if its speed is not known), and then the tubes that follow on the route the
  service planned for it, if it did: the rest of that route after the current tube, or the
  whole of it if it starts where the current tube ends (a route from the next junction on, a
  re-route);
- every UAV planned by the service and not heard yet (waiting to depart) books its planned
  route over the planned windows, shifted to start no earlier than now.

The new mission is then routed against these bookings (``utm.routing.capacity``) and its plan
kept, so the next queries see it.

A **re-route** (:meth:`LiveTraffic.reroute`) is a UAV in flight asking, about the node at the
end of its current tube, whether to keep the rest of its route: its own bookings left out,
the rule of ``utm sim --reroute`` decides (``utm.routing.decision.judge``: the trigger, the
new route, the hysteresis), at most ``max_reroutes`` times per UAV.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from utm.airspace.model import Airspace, Tube
from utm.routing.capacity import (
    Bookings,
    CapacityModel,
    CapacityRouter,
    Mission,
    PlannedRoute,
    free_time,
)
from utm.routing.decision import Judgement, ReroutePolicy, chain, judge, leave_time

MAX_PLANS = 100_000
"""Plans kept (one per UAV name; a flood of names in requests cannot grow it further)."""


@dataclass(frozen=True)
class Seen:
    """A UAV as the latest state it sent shows it: on tube ``tube`` at ``p`` (m), flying at
    up to ``v_max`` (m/s), at ``speed`` (m/s) now if known."""

    uav: str
    tube: str
    p: tuple[float, float]
    v_max: float
    speed: float | None = None


class LiveTraffic:
    """The plans served so far and the bookings they and the UAVs in the air make now."""

    def __init__(self, airspace: Airspace, model: CapacityModel) -> None:
        self.airspace = airspace
        self.model = model
        self.plans: dict[str, PlannedRoute] = {}
        self.reroutes: dict[str, int] = {}  # re-routes taken per UAV
        self._free: CapacityRouter | None = None  # no bookings: built once (see planned)

    def bookings(
        self,
        now: float,
        seen: Iterable[Seen],
        finished: Iterable[str] = (),
        without: str | None = None,
    ) -> Bookings:
        """The occupancy expected from ``now`` on (module doc); the plans of ``finished``
        UAVs (completed, stopped, failed, lost) book nothing, nor does UAV ``without``."""
        bookings = Bookings()
        router = CapacityRouter(self.airspace, self.model, bookings)
        heard = set(finished)
        if without is not None:
            heard.add(without)
        for s in seen:
            tube = self.airspace.tubes.get(s.tube)
            if tube is None or not s.v_max > 0 or s.uav == without:
                continue
            heard.add(s.uav)
            t_out = leave_time(tube, float(tube.frame(s.p)[0]), now, s.v_max, s.speed)
            bookings.book(tube.id, now, t_out)
            for nxt, t, t_next in self._after(s.uav, tube, t_out, s.v_max, router):
                bookings.book(nxt.id, t, t_next)
        for uav, plan in self.plans.items():
            if uav in heard:
                continue
            shift = max(0.0, now - plan.times[0])
            for k, tube in enumerate(plan.tubes):
                bookings.book(tube.id, plan.times[k] + shift, plan.times[k + 1] + shift)
        return bookings

    def _after(
        self, uav: str, tube: Tube, t_out: float, v_max: float, router: CapacityRouter
    ) -> list[tuple[Tube, float, float]]:
        """The windows of the tubes a UAV on ``tube`` (leaving it at ``t_out``) is planned to
        fly next, chained from ``t_out`` (module doc)."""
        plan = self.plans.get(uav)
        if plan is None:
            return []
        ids = [t.id for t in plan.tubes]
        if tube.id in ids:
            nxt = plan.tubes[ids.index(tube.id) + 1 :]
        elif plan.tubes[0].from_node == tube.to_node:
            nxt = plan.tubes
        else:
            return []
        times = chain(router, nxt, t_out, v_max)
        return [(x, times[k], times[k + 1]) for k, x in enumerate(nxt)]

    def route(
        self,
        mission: Mission,
        now: float,
        seen: Iterable[Seen],
        finished: Iterable[str] = (),
        uav: str | None = None,
    ) -> PlannedRoute:
        """Route ``mission`` against the traffic now; remember the plan under ``uav``.

        Raises what ``CapacityRouter.route`` raises.
        """
        bookings = self.bookings(now, seen, finished)
        router = CapacityRouter(self.airspace, self.model, bookings)
        planned = router.route(mission)
        if uav is not None:
            self.remember(uav, planned)
        return planned

    def remember(self, uav: str, planned: PlannedRoute) -> None:
        """Keep ``planned`` as UAV ``uav``'s plan (bounded: :data:`MAX_PLANS` UAVs)."""
        if uav in self.plans or len(self.plans) < MAX_PLANS:
            self.plans[uav] = planned

    def planned(self, tubes: list[Tube], departure: float, speed: float) -> PlannedRoute:
        """A route given as tubes, planned at its free times from ``departure``.

        One router without bookings serves every such plan: built per request, its tube
        capacities cost about 2 ms on the 1,000-UAV city, which the manager paid for each of
        its 1,000 route requests at start-up while the hosts waited."""
        if self._free is None:
            self._free = CapacityRouter(self.airspace, self.model, Bookings())
        times = chain(self._free, tubes, departure, speed)
        return PlannedRoute(tubes, times, free_time(tubes, speed))

    def reroute(
        self,
        uav: str,
        rest: list[Tube],
        destination: str,
        speed: float,
        now: float,
        seen: Iterable[Seen],
        policy: ReroutePolicy,
        finished: Iterable[str] = (),
        at: float | None = None,
    ) -> Judgement:
        """UAV ``uav`` asks whether to keep ``rest`` (its route from the end of its current
        tube to ``destination``) or take another way (module doc); remembers what it is to
        fly as its plan. The rest is entered at ``at`` (s), else when the UAV's latest state
        in ``seen`` says it leaves its tube (at its free speed: it asks as it enters the
        tube), else now.

        Raises what ``CapacityRouter.route`` raises.
        """
        seen = list(seen)
        t = now if at is None else at
        for s in seen:
            tube = self.airspace.tubes.get(s.tube)
            if at is None and s.uav == uav and tube is not None and s.v_max > 0:
                t = leave_time(tube, float(tube.frame(s.p)[0]), now, s.v_max, None)
        bookings = self.bookings(now, seen, finished, without=uav)
        router = CapacityRouter(self.airspace, self.model, bookings)
        allowed = self.reroutes.get(uav, 0) < policy.max_reroutes
        verdict = judge(router, rest, destination, t, speed, policy, allowed)
        if verdict.taken and (uav in self.reroutes or len(self.reroutes) < MAX_PLANS):
            self.reroutes[uav] = self.reroutes.get(uav, 0) + 1
        self.remember(
            uav, PlannedRoute(verdict.rest, verdict.times, free_time(verdict.rest, speed))
        )
        return verdict
