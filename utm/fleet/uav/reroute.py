"""Re-routing in flight in a live fleet: a UAV's side (agents), and what the log says of it.

A UAV flying an origin/destination mission with re-routing on asks the manager's route
service again **as it enters each leg** whose end is not its destination: "at the end of this
tube I reach node N and then fly ``rest`` to my destination; keep it?"
(``RouteRequest.rest``, docs/protocol.md "Re-routing in flight"). The manager decides with the
rule of ``utm sim --reroute`` against the occupancy it sees now (``utm.routing.live``,
``utm.routing.decision``: the trigger, the new route, the hysteresis, at most 3 per mission)
and answers the rest to fly from N, the same or another.

The question is asked a tube ahead because an answer takes a round trip: the UAV never turns
inside a junction it is already crossing. It is asked asynchronously (a Zenoh query with a
callback, :data:`REROUTE_TIMEOUT`), so the control loop never waits. The UAV keeps its route
when the answer is **late** (it reaches the last :attr:`Rerouting.margin` m of its tube, or
its next leg, first), **refused** (an error reply, or more than one answer: only the manager
may answer, the ACL), **missing**, or **malformed** (not a route from N to its destination, or
a tube unlike the airspace's: the ``check`` it is given). A taken re-route changes only the
legs after the current one, so the law, the junction rule (``ahead``) and the log see a leg
switch like any other; the UAV says so in a ``rerouted`` event.

The log report (``utm run``, ``utm report``) rebuilds the routes flown from these events
(:func:`flown_routes`) and writes a ``rerouting`` entry into ``metrics.json``
(:func:`rerouting_summary`), as ``utm sim --reroute`` does.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import zenoh

from utm.errors import FleetError
from utm.fleet.wire import protocol as proto

REROUTE_TIMEOUT = 1.0
"""Wall seconds a re-route question waits for the manager's answer."""


@dataclass(frozen=True)
class Taken:
    """A re-route taken at leg ``leg``: the whole new ``route``; the rest after the leg went
    from ``old_rest`` to ``new_rest`` (tube ids) from node ``node``, expected ``old_s`` and
    ``new_s`` s (None: the manager did not say)."""

    route: tuple[proto.TubeSpec, ...]
    leg: int
    node: str
    old_rest: tuple[str, ...]
    new_rest: tuple[str, ...]
    old_s: float | None
    new_s: float | None

    def info(self) -> dict[str, Any]:
        """The ``info`` of the ``rerouted`` event."""
        return {
            "route": [t.id for t in self.route],
            "node": self.node,
            "old_rest": list(self.old_rest),
            "new_rest": list(self.new_rest),
            "expected_old_s": self.old_s,
            "expected_new_s": self.new_s,
        }


class _Question:
    """One query in flight: its answers, gathered on Zenoh threads."""

    def __init__(self, leg: int, route: tuple[str, ...]) -> None:
        self.leg = leg
        self.route = route
        self.replies: list[zenoh.Reply] = []
        self.done = threading.Event()


class Rerouting:
    """One UAV's re-routes in flight (module doc): call :meth:`step` once a control step.

    Parameters
    ----------
    fleet, uav : str
    destination : str
        Its mission's destination node.
    margin : float
        An answer that comes when the UAV is within this many m of its tube's end (along
        it) is late: it is about to enter the junction (use the law's r_a + r_s).
    check : callable
        ``check(route)`` raises FleetError if a route (TubeSpecs) may not be flown (the
        agent's check against the airspace).
    r_s : float
        The law's safety radius, m: a tube no wider is refused.
    """

    def __init__(
        self,
        fleet: str,
        uav: str,
        destination: str,
        margin: float,
        check: Callable[[Sequence[proto.TubeSpec]], None],
        r_s: float,
    ) -> None:
        self.fleet, self.uav, self.destination = fleet, uav, destination
        self.r_s = r_s
        self.margin = margin
        self.check = check
        self._question: _Question | None = None
        self._asked: set[int] = set()
        self.counts = {"asked": 0, "kept": 0, "rerouted": 0, "late": 0, "refused": 0}

    def step(
        self,
        session: zenoh.Session | None,
        route: Sequence[proto.TubeSpec],
        leg: int,
        p: Sequence[float] | np.ndarray,
        t: float,
        v_max: float,
    ) -> Taken | None:
        """At the control step at ``t`` (scenario s), at ``p`` on leg ``leg`` of ``route``,
        flying at up to ``v_max``: a re-route to take now, if an answer came in time; asks on
        entering a leg (saying when it expects to reach the leg's end at its free speed)."""
        tube = route[leg]
        dx, dy = tube.end[0] - tube.start[0], tube.end[1] - tube.start[1]
        along = ((p[0] - tube.start[0]) * dx + (p[1] - tube.start[1]) * dy) / tube.length
        left = max(tube.length - along, 0.0)
        taken = self._answer(route, leg, left)
        if taken is not None:
            return taken
        if leg not in self._asked and self._question is None and left >= self.margin:
            free = v_max if tube.max_speed is None else min(v_max, tube.max_speed)
            if session is not None:
                self._ask(session, route, leg, t + left / free)
        return None

    def _ask(
        self, session: zenoh.Session, route: Sequence[proto.TubeSpec], leg: int, at: float
    ) -> None:
        self._asked.add(leg)
        rest = tuple(t.id for t in route[leg + 1 :])
        node = route[leg].to_node
        if not rest or node == self.destination or route[-1].to_node != self.destination:
            return
        question = _Question(leg, tuple(t.id for t in route))
        request = proto.RouteRequest(origin=node, destination=self.destination,
                                     weight="capacity", uav=self.uav, rest=rest, at=at)  # fmt: skip
        try:
            session.get(
                proto.route_key(self.fleet, self.uav),  # the only route key our ACL allows
                zenoh.handlers.Callback(question.replies.append, question.done.set),
                payload=proto.encode(request),
                encoding=proto.ENCODING,
                timeout=REROUTE_TIMEOUT,
                consolidation=zenoh.ConsolidationMode.NONE,  # every answer, to count them
            )
        except zenoh.ZError:
            return  # the session is closing
        self._question = question
        self.counts["asked"] += 1

    def _answer(self, route: Sequence[proto.TubeSpec], leg: int, left: float) -> Taken | None:
        question = self._question
        if question is None or not question.done.is_set():
            if question is not None and (leg != question.leg or left < self.margin):
                self._question = None  # too late whatever it says
                self.counts["late"] += 1
            return None
        self._question = None
        if leg != question.leg or left < self.margin or question.route != _ids(route):
            self.counts["late"] += 1
            return None
        try:
            reply = self._reply(question.replies)
        except FleetError:
            self.counts["refused"] += 1
            return None
        if reply is None:
            self.counts["late"] += 1  # no answer within the time-out
            return None
        new_rest = tuple(t.id for t in reply.tubes)
        old_rest = question.route[leg + 1 :]
        if new_rest == old_rest:
            self.counts["kept"] += 1
            return None
        new_route = tuple(route[: leg + 1]) + reply.tubes
        try:
            if reply.tubes[0].from_node != route[leg].to_node:
                raise FleetError("the re-route does not start where the current leg ends")
            if reply.tubes[-1].to_node != self.destination:
                raise FleetError("the re-route does not end at the destination")
            self.check(new_route)
            if min(x.half_width for x in reply.tubes) <= self.r_s:
                raise FleetError("a tube of the re-route is too narrow")
        except FleetError:
            self.counts["refused"] += 1
            return None
        self.counts["rerouted"] += 1
        node = route[leg].to_node
        return Taken(new_route, leg, node, old_rest, new_rest, reply.rest_expected_s,
                     reply.expected_s)  # fmt: skip

    @staticmethod
    def _reply(replies: list[zenoh.Reply]) -> proto.RouteReply | None:
        """The one answer (None: none in time); FleetError if refused or not believed."""
        # Zenoh ends a query that timed out with an error reply of its own (not ours).
        answers = [r for r in replies if r.ok is not None or _refusal(r)]
        if len(answers) > 1:
            raise FleetError(f"{len(answers)} answers to one re-route question")
        for reply in answers:
            if reply.ok is None:
                raise FleetError("the route service refused the re-route")
            return proto.RouteReply.decode(reply.ok.payload.to_bytes())
        return None


def _refusal(reply: zenoh.Reply) -> bool:
    """An error reply of the route service (an ``ErrorReply``), not Zenoh's time-out."""
    err = reply.err
    if err is None:
        return False
    try:
        proto.ErrorReply.decode(err.payload.to_bytes())
    except FleetError:
        return False
    return True


def _ids(route: Sequence[proto.TubeSpec]) -> tuple[str, ...]:
    return tuple(t.id for t in route)


# -- what the log says ---------------------------------------------------------------------


def flown_routes(
    routes: Mapping[str, Sequence[str]], events: Sequence[Any]
) -> dict[str, tuple[str, ...]]:
    """Each UAV's route as flown: its route in ``routes`` (name -> tube ids) unless a
    ``rerouted`` event (``kind``, ``uav``, ``t``, ``detail["info"]["route"]``) changed it,
    then the route of its latest such event."""
    flown = {name: tuple(r) for name, r in routes.items()}
    for e in sorted(_rerouted(events), key=lambda e: e.t or 0.0):
        route = _info(e).get("route")
        if e.uav in flown and isinstance(route, list) and all(isinstance(x, str) for x in route):
            flown[e.uav] = tuple(route)
    return flown


def with_flown_routes(scenario: Any, events: Sequence[Any]) -> Any:
    """``scenario`` (a ``utm.scenario.Scenario``) with the routes its UAVs flew, unknown
    tubes left as planned (the report needs tubes of the airspace)."""
    flown = flown_routes({u.name: u.route for u in scenario.uavs}, events)
    tubes = scenario.airspace.tubes
    uavs = tuple(
        replace(u, route=flown[u.name])
        if flown[u.name] != tuple(u.route) and all(t in tubes for t in flown[u.name])
        else u
        for u in scenario.uavs
    )
    return replace(scenario, uavs=uavs)


def rerouting_summary(events: Sequence[Any]) -> dict[str, Any] | None:
    """The ``rerouting`` entry of a fleet run's ``metrics.json`` (None: no UAV asked): the
    questions the route service judged, how many it found saturated, and one event per
    re-route the UAVs took (as ``utm sim --reroute``'s)."""
    judged = [e for e in events if e.kind == "route_served" and _judged(e)]
    taken = sorted(_rerouted(events), key=lambda e: e.t or 0.0)
    if not judged and not taken:
        return None
    return {
        "junction_decisions": len(judged),
        "saturated": sum(1 for e in judged if (e.detail or {}).get("saturated")),
        "reroutes": len(taken),
        "uavs_rerouted": len({e.uav for e in taken}),
        "events": [
            {
                "uav": e.uav,
                "t_s": e.t,
                "node": _info(e).get("node"),
                "leg": (e.detail or {}).get("leg"),
                "old_rest": _info(e).get("old_rest"),
                "new_rest": _info(e).get("new_rest"),
                "expected_old_s": _info(e).get("expected_old_s"),
                "expected_new_s": _info(e).get("expected_new_s"),
            }
            for e in taken
        ],
    }


def _rerouted(events: Sequence[Any]) -> list[Any]:
    return [e for e in events if e.kind == "rerouted" and e.uav is not None]


def _judged(e: Any) -> bool:
    request = (e.detail or {}).get("request")
    return isinstance(request, dict) and request.get("rest") is not None


def _info(e: Any) -> dict[str, Any]:
    info = (e.detail or {}).get("info")
    return info if isinstance(info, dict) else {}


__all__ = [
    "REROUTE_TIMEOUT",
    "Rerouting",
    "Taken",
    "flown_routes",
    "rerouting_summary",
    "with_flown_routes",
]
