"""In-flight re-routing in the simulator (``utm sim --reroute``).

A mission's route is planned before it departs (shortest path, or capacity-aware against the
missions routed before it, ``utm.routing.capacity``). In flight the traffic differs from the
plan: queues form at junctions, missions are late. With re-routing on, an origin/destination
mission looks again **at each junction, as it enters its next tube**:

1. **The picture.** The expected occupancy of every tube from now on, in the model of
   ``utm.routing.capacity`` and built as the live route service builds it
   (``utm.routing.live``): each flying UAV books the rest of its current tube (from now until
   it leaves it) and then the tubes that follow on its route, each for the time its plan
   expects; each waiting UAV books its plan from its departure or now, whichever is later.
   As in the route service, a flying UAV leaves its tube at its current speed (at least
   ``SPEED_FLOOR`` v_max, ``utm.routing.decision.leave_time``): a UAV held before a junction
   stays in its tube. With
   ``observed_delay`` each tube also carries the delay UAVs meet on it now (the latest exits'
   delay against free flight, smoothed, or the delay so far of those still on it), added to
   its time for the ``horizon_s`` ahead. The picture is rebuilt
   every ``refresh_s`` of simulated time and kept up to date in between with every re-route.
2. **The trigger.** The mission's own bookings left out, the rest of its route is costed in
   that picture (``CapacityRouter.tube_time``, chained); if one of its next ``lookahead``
   tubes is expected to take ``congestion`` more than its free time or more, the tubes ahead
   are saturated.
3. **The choice, with a hysteresis.** Only then is a new route planned from the junction to
   the destination (time-dependent, ``CapacityRouter.route``), and taken only if it is
   expected to be faster by at least ``gain`` of the rest's expected time and by
   ``min_gain_s``; a mission is re-routed at most ``max_reroutes`` times. The trigger and the
   margin keep a mission from flapping between two near-equal ways at every junction.
   Steps 2 and 3 are ``utm.routing.decision.judge``, which the live route service of
   ``utm serve`` calls too (``utm.routing.live``, README "Re-routing in flight").

The mission then books whichever rest it keeps. Its route changes only from the tube it is
entering on (the legs flown stay as they were), so the law, the junction rule and the metrics
see a leg switch like any other; routes given as tubes or loops (no origin/destination) are
the author's and are never changed. Each re-route is an event in ``metrics.json``
(``rerouting``), and the routes written to ``routes.json`` are the routes flown.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, fields, replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from utm.airspace.model import Airspace, Tube
from utm.routing.capacity import Bookings, CapacityModel, CapacityRouter
from utm.routing.decision import SPEED_FLOOR, ReroutePolicy, judge, leave_time
from utm.routing.replan import book_flown, model_of
from utm.scenario import Scenario

if TYPE_CHECKING:  # utm.sim imports this module (the simulator's hook)
    from utm.sim.fleet import FleetState
    from utm.sim.junction_rule import JunctionRule
    from utm.sim.legs import Legs


@dataclass(frozen=True)
class Reroute:
    """One re-route: ``uav`` at ``node`` at ``t`` (s), entering leg ``leg``; the rest of its
    route went from ``old`` to ``new`` (tube ids), expected ``old_s`` and ``new_s`` s to the
    destination; the tubes ahead were booked at up to ``saturation`` of their capacity and
    expected to take up to ``congestion`` more than their free time."""

    uav: str
    t: float
    node: str
    leg: int
    old: tuple[str, ...]
    new: tuple[str, ...]
    old_s: float
    new_s: float
    saturation: float
    congestion: float

    def as_json(self) -> dict[str, Any]:
        return {
            "uav": self.uav,
            "t_s": round(self.t, 6),
            "node": self.node,
            "leg": self.leg,
            "old_rest": list(self.old),
            "new_rest": list(self.new),
            "expected_old_s": round(self.old_s, 3),
            "expected_new_s": round(self.new_s, 3),
            "saturation": round(self.saturation, 4),
            "congestion": round(self.congestion, 4),
        }


class InFlightRerouter:
    """Re-routes the missions of one run at their junctions (module doc).

    It changes the run's ``legs`` in place and, when a route outgrows its arrays, hands back
    a new junction rule bound to the routes flown (:meth:`at_junctions`).
    """

    def __init__(
        self,
        scenario: Scenario,
        legs: Legs,
        rule: JunctionRule | None,
        policy: ReroutePolicy | None = None,
        model: CapacityModel | None = None,
    ) -> None:
        self.scenario = scenario
        self.policy = policy or ReroutePolicy()
        self.legs = legs
        self.rule = rule
        airspace = scenario.airspace
        self.router = SeenRouter(airspace, model or model_of(scenario), Bookings())
        # The plans: each route's expected windows, booked in order of departure as planned.
        times = book_flown(self.router, scenario.uavs)
        self.routes: list[list[Tube]] = [[airspace.tube(t) for t in u.route] for u in scenario.uavs]
        self.durations: list[list[float]] = [list(np.diff(ts)) for ts in times]
        self.destination = [None if u.od is None else u.od[1] for u in scenario.uavs]
        self.names = [u.name for u in scenario.uavs]
        self.v_max = np.array([u.v_max for u in scenario.uavs], dtype=float)
        self.departure = np.array([u.departure for u in scenario.uavs], dtype=float)
        self.count = np.zeros(scenario.n_uav, dtype=np.int64)
        self.events: list[Reroute] = []
        self.decisions = 0
        self.saturated = 0
        # What the fleet shows: when each UAV entered its current leg (NaN: not at a
        # junction, its first leg), and each tube's smoothed exit delay with its time.
        self.t_enter = np.full(scenario.n_uav, np.nan)
        self._exit_delay: dict[str, tuple[float, float]] = {}
        self._own: list[list[tuple[str, float, float]]] = [[] for _ in scenario.uavs]
        self._t_picture = -math.inf

    # ---------------------------------------------------------------- the picture
    def refresh(self, t: float, state: FleetState) -> None:
        """Rebuild the expected occupancy from the fleet at time ``t`` (module doc, 1)."""
        from utm.sim.fleet import Status  # not at the top: utm.sim imports this module

        bookings = Bookings()
        own: list[list[tuple[str, float, float]]] = [[] for _ in self.routes]
        horizon = self.policy.horizon_s
        delay = {tube: d for tube, (d, when) in self._exit_delay.items() if t - when <= horizon}
        for i in np.flatnonzero(state.status != Status.COMPLETED):
            route, dur = self.routes[i], self.durations[i]
            if state.status[i] == Status.WAITING:
                k, t_next = 0, max(t, float(self.departure[i]))
            else:
                k = int(state.leg[i])
                if k >= len(route):  # arriving this very step
                    continue
                tube = route[k]
                along = float(np.dot(state.p[i] - tube.start, tube.direction))
                if self.policy.observed_delay and not math.isnan(self.t_enter[i]):
                    so_far = t - self.t_enter[i] - along / tube.top_speed(float(self.v_max[i]))
                    delay[tube.id] = max(delay.get(tube.id, 0.0), so_far)  # its delay here
                speed = float(np.hypot(*state.v[i]))
                t_next = leave_time(tube, along, t, float(self.v_max[i]), speed)
                own[i].append((tube.id, t, t_next))
                k += 1
            for tube, d in zip(route[k:], dur[k:], strict=True):
                own[i].append((tube.id, t_next, t_next + d))
                t_next += d
            for window in own[i]:
                bookings.book(*window)
        self.router.bookings = bookings
        self.router.seen(t, {k: d for k, d in delay.items() if d > 0.0}, horizon)
        self._own = own
        self._t_picture = t

    # ---------------------------------------------------------------- decisions
    def at_junctions(
        self, t: float, uavs: NDArray[np.intp], state: FleetState
    ) -> JunctionRule | None:
        """UAVs ``uavs`` have just switched to their next leg at time ``t``: re-route those
        whose tubes ahead saturate (module doc). Returns the junction rule to use from now on
        (``self.rule``, a new one if a route outgrew it)."""
        if self.policy.observed_delay:
            self._exits(t, uavs, state)
        for i in uavs:
            self._decide(int(i), t, state)
        return self.rule

    def _exits(self, t: float, uavs: NDArray[np.intp], state: FleetState) -> None:
        """Each UAV of ``uavs`` left the tube of its previous leg at ``t``: its delay there."""
        for i in uavs:
            k = int(state.leg[i])
            if not math.isnan(self.t_enter[i]):
                tube = self.routes[i][k - 1]
                d = t - self.t_enter[i] - tube.length / tube.top_speed(float(self.v_max[i]))
                old = self._exit_delay.get(tube.id)
                smooth = d if old is None else 0.5 * (old[0] + d)
                self._exit_delay[tube.id] = (smooth, t)
            self.t_enter[i] = t

    def _decide(self, i: int, t: float, state: FleetState) -> None:
        k = int(state.leg[i])
        route, destination = self.routes[i], self.destination[i]
        if destination is None or k >= len(route) or self.count[i] >= self.policy.max_reroutes:
            return
        node = route[k].from_node
        if node == destination:
            return
        if t - self._t_picture >= self.policy.refresh_s:
            self.refresh(t, state)
        self.decisions += 1
        bookings = self.router.bookings
        for window in self._own[i]:
            bookings.unbook(*window)
        rest = route[k:]
        j = judge(self.router, rest, destination, t, float(self.v_max[i]), self.policy)
        self.saturated += j.saturated
        if j.taken:
            self._take(i, k, j.rest)
            self.events.append(
                Reroute(self.names[i], t, node, k, tuple(x.id for x in rest),
                        tuple(x.id for x in j.rest), j.old_s, j.new_s, j.saturation,
                        j.congestion)
            )  # fmt: skip
        rest, times = j.rest, j.times
        self._own[i] = [(x.id, times[j], times[j + 1]) for j, x in enumerate(rest)]
        for window in self._own[i]:
            bookings.book(*window)
        self.durations[i][k:] = list(np.diff(times))

    def _take(self, i: int, k: int, rest: list[Tube]) -> None:
        """UAV ``i`` flies ``rest`` from leg ``k`` on: its legs and its junction-rule rows."""
        route = self.routes[i][:k] + list(rest)
        self.routes[i] = route
        self.durations[i] = self.durations[i][:k] + [0.0] * len(rest)
        self.count[i] += 1
        self.legs.set_route(i, route)
        if self.rule is not None:
            self.rule = _rebind(self.rule, self.routes, i)

    # ---------------------------------------------------------------- report
    def summary(self) -> dict[str, Any]:
        """The ``rerouting`` entry of ``metrics.json``."""
        return {
            "policy": asdict(self.policy),
            "junction_decisions": self.decisions,
            "saturated": self.saturated,
            "reroutes": len(self.events),
            "uavs_rerouted": int(np.count_nonzero(self.count)),
            "events": [e.as_json() for e in self.events],
        }

    def flown(self, scenario: Scenario) -> Scenario:
        """``scenario`` with the routes flown (the re-routed ones changed)."""
        uavs = tuple(
            u if self.count[i] == 0 else replace(u, route=tuple(x.id for x in self.routes[i]))
            for i, u in enumerate(scenario.uavs)
        )
        return replace(scenario, uavs=uavs)


class SeenRouter(CapacityRouter):
    """A capacity-aware router whose tube time adds the delay UAVs meet on a tube now, for
    tubes entered within a horizon of now (``ReroutePolicy.observed_delay``)."""

    def __init__(self, airspace: Airspace, model: CapacityModel, bookings: Bookings) -> None:
        super().__init__(airspace, model, bookings)
        self.now = 0.0
        self.delay: dict[str, float] = {}
        self.horizon = 0.0

    def seen(self, now: float, delay: dict[str, float], horizon: float) -> None:
        """The delays (s, per tube id) seen at ``now``, expected for ``horizon`` s."""
        self.now, self.delay, self.horizon = now, delay, horizon

    def tube_time(self, tube: Tube, t: float, speed: float) -> float:
        base = super().tube_time(tube, t, speed)
        d = self.delay.get(tube.id)
        return base if d is None or t - self.now > self.horizon else base + d


def _rebind(rule: JunctionRule, routes: list[list[Tube]], i: int) -> JunctionRule:
    """``rule`` with UAV ``i`` bound to its route ``routes[i]`` (:func:`rebind`)."""
    return rebind(rule, [x.id for x in routes[i]], i, lambda: [[x.id for x in r] for r in routes])


def rebind(
    rule: JunctionRule,
    route: Sequence[str],
    i: int,
    every_route: Callable[[], Sequence[Sequence[str]]],
) -> JunctionRule:
    """``rule`` with UAV ``i`` bound to its new ``route`` (tube ids): its rows of every
    per-leg array (``leg_*``) from ``JunctionRule.of`` for that route alone, in place; a whole
    new rule, bound to ``every_route()`` (every UAV's route, ``route`` among them), if the
    route is longer than the arrays."""
    from utm.sim.junction_rule import JunctionRule  # as Status in refresh

    width = rule.leg_arm.shape[1]
    if len(route) > width:
        # Room for more growth: rebinding every route each time one grows costs seconds.
        every = [tuple(r) for r in every_route()]
        return JunctionRule.of(rule.geometry, every, rule.settle, width=2 * len(route))
    one = JunctionRule.of(rule.geometry, [tuple(route)])
    for f in fields(rule):
        if f.name.startswith("leg_"):
            row = getattr(rule, f.name)[i]
            row[:] = -1
            new = getattr(one, f.name)[0]
            row[: new.shape[0]] = new
    return rule


__all__ = [
    "SPEED_FLOOR",
    "InFlightRerouter",
    "Reroute",
    "ReroutePolicy",
    "SeenRouter",
    "rebind",
]
