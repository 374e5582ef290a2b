"""Detours in the simulator (``utm sim --detour-after S``): UAVs held for room take another exit.

Every step the junction rule says which candidates have no room in their exit
(``Walls.no_room``). A UAV that has had none for ``after`` s on end, on an
origin/destination mission, at the first step where room alone holds it (it has the turn and
its cluster is free for it, ``Walls.room_only``), asks
:class:`utm.routing.detour.DetourPlanner` for the shortest way to its destination through
another exit of the same cluster that has room for it now (counted as the rule counts:
``ExitRoom.free_for(Walls.before)``), and flies it: its route changes from its current leg
on, as with in-flight re-routing (``utm.routing.inflight``: the legs, the junction rule's
rows), and the rule lets it in at the next step. Why this unwinds a cycle of full exits:
``utm.routing.detour``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from utm.routing.detour import DetourPlanner, ExitRoom, due_for_detour
from utm.routing.inflight import rebind
from utm.scenario import Scenario

if TYPE_CHECKING:
    from utm.routing.inflight import InFlightRerouter
    from utm.sim.junction_rule import JunctionRule, Walls
    from utm.sim.legs import Legs


class Detours:
    """The detours of one run (module doc)."""

    def __init__(self, scenario: Scenario, legs: Legs, rule: JunctionRule, after: float) -> None:
        self.scenario = scenario
        self.legs = legs
        self.after = after
        self.planner = DetourPlanner(scenario.airspace, rule.geometry)
        self.routes: list[tuple[str, ...]] = [tuple(u.route) for u in scenario.uavs]
        self.destination = [None if u.od is None else u.od[1] for u in scenario.uavs]
        n = scenario.n_uav
        self.since = np.full(n, np.nan)
        self.count = np.zeros(n, dtype=np.int64)
        self.events: list[dict[str, Any]] = []
        self.none_found = 0

    def step(
        self,
        t: float,
        rows: NDArray[np.intp],
        leg: NDArray[np.int64],
        walls: Walls,
        rule: JunctionRule,
        rerouter: InFlightRerouter | None = None,
    ) -> JunctionRule:
        """After the rule decided ``walls`` for flying ``rows`` on legs ``leg`` at ``t``:
        detour those held for room ``after`` s. Returns the rule to use from now on."""
        if walls.no_room is None or walls.before is None:
            return rule
        due = due_for_detour(self.since, self.count, rows, walls.no_room, t, self.after,
                             walls.room_only)  # fmt: skip
        if not due.size:
            return rule
        k_all = np.minimum(leg, rule.leg_arm.shape[1] - 1)
        room = ExitRoom(rule.geometry, rule.leg_on_exit[rows, k_all])
        at = dict(zip(rows.tolist(), leg.tolist(), strict=True))
        before = dict(zip(rows.tolist(), walls.before.tolist(), strict=True))
        for i in due.tolist():
            destination = self.destination[i]
            if destination is None:
                continue
            k = int(at[i])
            route = self._route(i, rerouter)
            avoid = int(rule.leg_next_exit[i, min(k, rule.leg_next_exit.shape[1] - 1)])
            d = self.planner.plan(route, k, destination, room.free_for(before[i]), avoid)
            if d is None:
                self.none_found += 1
                continue
            new = (*route[:k], *d.rest)
            rule = self._take(i, new, rule, rerouter)
            room.take(d.exit)
            self.count[i] += 1
            self.events.append(
                {
                    "uav": self.scenario.uavs[i].name,
                    "t_s": round(t, 6),
                    "leg": k,
                    "old_rest": list(route[k:]),
                    "new_rest": list(d.rest),
                }
            )
        return rule

    def _route(self, i: int, rerouter: InFlightRerouter | None) -> tuple[str, ...]:
        if rerouter is not None:  # it may have changed the route since
            return tuple(x.id for x in rerouter.routes[i])
        return self.routes[i]

    def _take(
        self,
        i: int,
        route: tuple[str, ...],
        rule: JunctionRule,
        rerouter: InFlightRerouter | None,
    ) -> JunctionRule:
        airspace = self.scenario.airspace
        tubes = [airspace.tube(x) for x in route]
        self.routes[i] = route
        self.legs.set_route(i, tubes)
        if rerouter is None:
            return rebind(rule, route, i, lambda: self.routes)
        old = rerouter.durations[i]
        rerouter.routes[i] = tubes
        rerouter.durations[i] = (old + [0.0] * len(tubes))[: len(tubes)]
        rerouter.rule = rebind(rule, route, i, lambda: [[x.id for x in r] for r in rerouter.routes])
        return rerouter.rule

    def summary(self) -> dict[str, Any]:
        """The ``detours`` entry of ``metrics.json``."""
        return {
            "after_s": self.after,
            "detours": len(self.events),
            "uavs_detoured": int(np.count_nonzero(self.count)),
            "held_with_no_exit_free": self.none_found,
            "events": self.events,
        }

    def flown(self, scenario: Scenario) -> Scenario:
        """``scenario`` with the routes flown."""
        from dataclasses import replace

        uavs = tuple(
            u if self.count[i] == 0 else replace(u, route=self.routes[i])
            for i, u in enumerate(scenario.uavs)
        )
        return replace(scenario, uavs=uavs)
