"""Capacity-aware routes in a running fleet: the route service's ``weight: capacity``.

At each query the occupancy is built afresh from what the manager knows now:

- every UAV heard recently (its latest state) books the rest of its current tube, from now
  until it is expected to leave it at its v_max, and then the tubes that follow on the route
  the service planned for it, if it did;
- every UAV planned by the service and not heard yet (waiting to depart) books its planned
  route over the planned windows, shifted to start no earlier than now.

The new mission is then routed against these bookings (``utm.routing.capacity``) and its plan
kept, so the next queries see it.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from utm.airspace.model import Airspace
from utm.routing.capacity import Bookings, CapacityModel, CapacityRouter, Mission, PlannedRoute

MAX_PLANS = 100_000
"""Plans kept (one per UAV name; a flood of names in requests cannot grow it further)."""


@dataclass(frozen=True)
class Seen:
    """A UAV as the latest state it sent shows it: on tube ``tube`` at ``p`` (m), flying at
    up to ``v_max`` (m/s)."""

    uav: str
    tube: str
    p: tuple[float, float]
    v_max: float


class LiveTraffic:
    """The plans served so far and the bookings they and the UAVs in the air make now."""

    def __init__(self, airspace: Airspace, model: CapacityModel) -> None:
        self.airspace = airspace
        self.model = model
        self.plans: dict[str, PlannedRoute] = {}

    def bookings(self, now: float, seen: Iterable[Seen], finished: Iterable[str] = ()) -> Bookings:
        """The occupancy expected from ``now`` on (module doc); the plans of ``finished``
        UAVs (completed, stopped, failed, lost) book nothing."""
        bookings = Bookings()
        router = CapacityRouter(self.airspace, self.model, bookings)
        heard = set(finished)
        for s in seen:
            tube = self.airspace.tubes.get(s.tube)
            if tube is None or not s.v_max > 0:
                continue
            heard.add(s.uav)
            along = float(tube.frame(s.p)[0])
            left = min(max(tube.length - along, 0.0), tube.length)
            t_out = now + left / s.v_max
            bookings.book(tube.id, now, t_out)
            plan = self.plans.get(s.uav)
            if plan is None:
                continue
            ids = [t.id for t in plan.tubes]
            if tube.id in ids:  # the rest of its planned route, chained from here
                t = t_out
                for nxt in plan.tubes[ids.index(tube.id) + 1 :]:
                    t_next = t + router.tube_time(nxt, t, s.v_max)
                    bookings.book(nxt.id, t, t_next)
                    t = t_next
        for uav, plan in self.plans.items():
            if uav in heard:
                continue
            shift = max(0.0, now - plan.times[0])
            for k, tube in enumerate(plan.tubes):
                bookings.book(tube.id, plan.times[k] + shift, plan.times[k + 1] + shift)
        return bookings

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
        if uav is not None and (uav in self.plans or len(self.plans) < MAX_PLANS):
            self.plans[uav] = planned
        return planned
