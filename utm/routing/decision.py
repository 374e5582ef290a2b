"""The re-route decision at a junction: one rule for ``utm sim --reroute``
(``utm.routing.inflight``) and the live route service of ``utm serve`` (``utm.routing.live``).

A mission about to fly ``rest`` (tube by tube, to its destination) from a node at time ``t``
is costed in a picture of the expected occupancy (``CapacityRouter.tube_time``, chained). If
one of its next ``lookahead`` tubes is expected to take ``congestion`` more than its free time
or more, the tubes ahead are saturated: a new route is planned from the node (time-dependent,
``CapacityRouter.route``) and taken only if it is expected faster by at least ``gain`` of the
rest's expected time and by ``min_gain_s`` (the hysteresis that keeps a mission from flapping
between two near-equal ways). How many times a mission may be re-routed is the caller's count.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from utm.airspace.model import Tube
from utm.errors import ParameterError
from utm.routing.capacity import CapacityRouter, Mission

SPEED_FLOOR = 0.1
"""Share of v_max below which a UAV's current speed is not believed for its exit time."""


@dataclass(frozen=True)
class ReroutePolicy:
    """When a mission in flight takes another way (module doc).

    Attributes
    ----------
    congestion : float
        Re-plan when one of the next ``lookahead`` tubes is expected to take this share more
        than its free time or more. Without ``observed_delay`` that is its volume-delay penalty
        ``alpha (occupancy / capacity) ** beta``: 0.25 is a tube booked at half its capacity
        (``tube_capacity``) with the default alpha 1, beta 2.
    lookahead : int
        How many tubes ahead are watched (the one being entered first).
    gain : float
        Take a new route only if it is expected at least this share faster than the rest...
    min_gain_s : float
        ...and at least this many seconds faster.
    max_reroutes : int
        Re-routes allowed per mission.
    refresh_s : float
        The occupancy picture is rebuilt from the fleet this often (simulated s; the live
        route service builds it afresh at every question).
    observed_delay : bool
        Add the delays the fleet shows now to the model's forecast (``utm sim`` only,
        ``utm.routing.inflight``): a tube entered within ``horizon_s`` costs, on top of its
        volume-delay time, the delay UAVs meet on it now. Off by default: measured, it made
        re-routed missions herd onto the same detours (README, "Re-routing in flight").
    horizon_s : float
        How far ahead a delay seen now is expected to last (simulated s).
    """

    congestion: float = 0.25
    lookahead: int = 2
    gain: float = 0.1
    min_gain_s: float = 2.0
    max_reroutes: int = 3
    refresh_s: float = 1.0
    observed_delay: bool = False
    horizon_s: float = 60.0

    def __post_init__(self) -> None:
        checks = {
            "congestion": self.congestion > 0,
            "lookahead": self.lookahead >= 1,
            "gain": 0 <= self.gain < 1,
            "min_gain_s": self.min_gain_s >= 0,
            "max_reroutes": self.max_reroutes >= 0,
            "refresh_s": self.refresh_s > 0,
            "horizon_s": self.horizon_s >= 0,
        }
        for name, ok in checks.items():
            value = getattr(self, name)
            if not (ok and math.isfinite(value)):
                raise ParameterError(f"re-route policy: {name} = {value!r} is out of range")


@dataclass(frozen=True)
class Judgement:
    """The decision for one mission at one node.

    Attributes
    ----------
    rest : list of Tube
        The tubes it flies from the node: the new route if ``taken``, else the rest it had.
    times : list of float
        Their expected times at each node (``len(rest) + 1`` values, the first ``t``).
    old_s, new_s : float
        Expected time of the rest it had, and of the new route (= ``old_s`` if none was
        planned), s.
    saturation : float
        Highest share of its capacity booked on the tubes ahead.
    congestion : float
        Highest share more than its free time a tube ahead is expected to take.
    saturated : bool
        The trigger fired (a new route was planned).
    taken : bool
        The new route is other than the rest and passed the hysteresis.
    old : list of Tube
        The rest it had.
    """

    rest: list[Tube]
    times: list[float]
    old_s: float
    new_s: float
    saturation: float
    congestion: float
    saturated: bool
    taken: bool
    old: list[Tube]


def chain(router: CapacityRouter, tubes: list[Tube], t: float, v: float) -> list[float]:
    """Expected times at the nodes of ``tubes`` entered at ``t`` (as ``CapacityRouter``)."""
    times = [t]
    for tube in tubes:
        times.append(times[-1] + router.tube_time(tube, times[-1], v))
    return times


def judge(
    router: CapacityRouter,
    rest: list[Tube],
    destination: str,
    t: float,
    v: float,
    policy: ReroutePolicy,
    allowed: bool = True,
) -> Judgement:
    """Keep ``rest`` (from its first tube's start node at ``t``, flying at up to ``v``) or
    take another way to ``destination``, against ``router``'s bookings, which must not hold
    the mission's own (module doc). ``allowed=False`` (the mission used up its re-routes):
    the rest is costed and judged, but no other way is planned.

    Raises what ``CapacityRouter.route`` raises.
    """
    times = chain(router, rest, t, v)
    ahead = range(min(policy.lookahead, len(rest)))
    cap = router.capacity
    bookings = router.bookings
    saturation = max(
        bookings.occupancy(rest[j].id, times[j], times[j + 1]) / cap(rest[j].id) for j in ahead
    )
    congestion = max(
        (times[j + 1] - times[j]) * rest[j].top_speed(v) / rest[j].length - 1.0 for j in ahead
    )
    old_s = new_s = times[-1] - t
    saturated = congestion >= policy.congestion
    if not (saturated and allowed):
        return Judgement(rest, times, old_s, new_s, saturation, congestion, saturated, False, rest)
    planned = router.route(Mission(rest[0].from_node, destination, t, v))
    new_s = planned.expected_time
    better = old_s - new_s >= max(policy.gain * old_s, policy.min_gain_s)
    taken = better and [x.id for x in planned.tubes] != [x.id for x in rest]
    if not taken:
        return Judgement(rest, times, old_s, new_s, saturation, congestion, True, False, rest)
    return Judgement(
        planned.tubes, planned.times, old_s, new_s, saturation, congestion, True, True, rest
    )


def leave_time(tube: Tube, along: float, now: float, v_max: float, speed: float | None) -> float:
    """When a UAV ``along`` m into ``tube`` at ``now`` is expected to leave it: at its current
    ``speed`` (at least ``SPEED_FLOOR`` of its free speed: a UAV held before a junction stays
    in its tube), or at its free speed if its speed is not known."""
    left = min(max(tube.length - along, 0.0), tube.length)
    free = tube.top_speed(v_max)
    v = free if speed is None else min(free, max(speed, SPEED_FLOOR * free))
    return now + left / v
