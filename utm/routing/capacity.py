"""Capacity-aware routes: each mission sees the tube occupancy booked by those routed before.

Every routed mission **books** each tube of its route over the time window it is expected to
fly it (entry to exit, at its speed and the congestion it met when it was routed). A new
mission's cost of a tube entered at time ``t`` is its free travel time ``tau0 = L / v`` plus a
congestion penalty from the occupancy booked over ``[t, t + tau0]`` against the tube's
capacity (a BPR-type volume-delay function, as in road traffic assignment)::

    tau(t) = tau0 * (1 + alpha * (occupancy / capacity) ** beta)

and the route is a time-dependent shortest path: the cost of a tube depends on when the
mission reaches it, and the penalty it meets delays its arrival at the next node.

**Capacity** (``tube_capacity``): the UAVs a tube holds with no two within the law's
interaction distance ``d = r_a + r_s`` (beyond it the avoidance term is zero): lanes
``floor(2 (r_t - r_s) / d) + 1`` across (centres stay r_s inside the edge) times ``L / d``
along. Occupancy against this volume is the same ratio as the entry flow against the flow
capacity ``lanes * v / d`` of a tube flown at speed v. At a junction the rule lets one arm in
at a time (docs/junctions.md), so an arm's capacity is shared by the tubes that end at its
node (``junction_share``).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from utm.airspace.model import Airspace, Tube
from utm.errors import NoRouteError, ParameterError
from utm.routing.shortest import explain_no_route


@dataclass(frozen=True)
class CapacityModel:
    """How occupancy turns into delay.

    Attributes
    ----------
    r_s, r_a : float
        The law's safety and avoidance radii, m (the interaction distance is r_a + r_s).
    alpha, beta : float
        The volume-delay function's gain and exponent: at occupancy = capacity a tube costs
        ``1 + alpha`` times its free travel time.
    junction_share : bool
        Divide a tube's capacity by the number of tubes ending at its end node (the junction
        rule serves one arm at a time).
    """

    r_s: float
    r_a: float
    alpha: float = 1.0
    beta: float = 2.0
    junction_share: bool = True

    def __post_init__(self) -> None:
        if not (0.0 < self.r_s < self.r_a and math.isfinite(self.r_a)):
            raise ParameterError(
                f"need 0 < r_s < r_a (finite), got r_s={self.r_s!r}, r_a={self.r_a!r}"
            )
        for name in ("alpha", "beta"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ParameterError(f"{name} must be a finite number >= 0, got {value!r}")


def tube_capacity(tube: Tube, r_s: float, r_a: float, arms: int = 1) -> float:
    """UAVs the tube holds with no pair within ``r_a + r_s`` (module doc), shared by ``arms``."""
    d = r_a + r_s
    across = 2.0 * (tube.half_width - r_s)
    lanes = math.floor(across / d) + 1 if across > 0 else 1
    return lanes * max(1.0, tube.length / d) / max(1, arms)


@dataclass(frozen=True)
class Mission:
    """A mission to route: from node ``origin`` to node ``destination`` (= origin: one loop),
    entering at ``departure`` (s) and flying at up to ``speed`` (m/s)."""

    origin: str
    destination: str
    departure: float
    speed: float


@dataclass(frozen=True)
class PlannedRoute:
    """A routed mission.

    Attributes
    ----------
    tubes : list of Tube
    times : list of float
        Expected time at each node of the route, s (``len(tubes) + 1`` values; the first is
        the departure, the last the expected arrival with the congestion booked before it).
    free_time : float
        Its flight time with no congestion at all, s.
    """

    tubes: list[Tube]
    times: list[float]
    free_time: float

    @property
    def expected_time(self) -> float:
        """Expected flight time with the congestion it was routed through, s."""
        return self.times[-1] - self.times[0]


class Bookings:
    """Per tube, the time windows during which routed missions are expected to occupy it."""

    def __init__(self) -> None:
        self._windows: dict[str, list[tuple[float, float]]] = {}
        self._arrays: dict[str, tuple[np.ndarray, np.ndarray]] = {}

    def book(self, tube_id: str, t_in: float, t_out: float) -> None:
        """One UAV in tube ``tube_id`` from ``t_in`` to ``t_out`` (s)."""
        if not (math.isfinite(t_in) and math.isfinite(t_out) and t_out >= t_in):
            raise ParameterError(f"a booking needs finite t_in <= t_out, got {t_in}, {t_out}")
        self._windows.setdefault(tube_id, []).append((t_in, t_out))
        self._arrays.pop(tube_id, None)

    def book_route(self, planned: PlannedRoute) -> None:
        """Book every tube of a planned route over its expected window."""
        for k, tube in enumerate(planned.tubes):
            self.book(tube.id, planned.times[k], planned.times[k + 1])

    def unbook(self, tube_id: str, t_in: float, t_out: float) -> None:
        """Take back one booking made with exactly these arguments (a mission re-routed).

        Raises
        ------
        KeyError
            No such booking.
        """
        windows = self._windows.get(tube_id)
        try:
            windows.remove((t_in, t_out))  # type: ignore[union-attr]
        except (AttributeError, ValueError):
            raise KeyError(f"no booking of tube {tube_id!r} from {t_in} to {t_out}") from None
        self._arrays.pop(tube_id, None)

    def count(self, tube_id: str) -> int:
        """Number of bookings of the tube."""
        return len(self._windows.get(tube_id, ()))

    def occupancy(self, tube_id: str, a: float, b: float) -> float:
        """Mean number of booked UAVs in the tube over ``[a, b]`` (at ``a`` if ``b <= a``)."""
        windows = self._windows.get(tube_id)
        if not windows:
            return 0.0
        arrays = self._arrays.get(tube_id)
        if arrays is None:
            w = np.asarray(windows, dtype=float)
            arrays = self._arrays[tube_id] = (w[:, 0], w[:, 1])
        starts, ends = arrays
        if b <= a:
            return float(np.count_nonzero((starts <= a) & (ends > a)))
        overlap = np.minimum(ends, b) - np.maximum(starts, a)
        return float(overlap[overlap > 0].sum()) / (b - a)


class CapacityRouter:
    """Capacity-aware routes on one airspace against a set of bookings."""

    def __init__(self, airspace: Airspace, model: CapacityModel, bookings: Bookings) -> None:
        self.airspace = airspace
        self.model = model
        self.bookings = bookings
        graph = airspace.graph
        self._capacity = {
            t.id: tube_capacity(
                t, model.r_s, model.r_a, graph.in_degree(t.to_node) if model.junction_share else 1
            )
            for t in airspace.tubes.values()
        }
        # Out-tubes of each node, in a fixed order (ties go to the first found).
        self._out: dict[str, list[Tube]] = {
            n: sorted(
                (attrs["tube"] for _u, _v, attrs in graph.out_edges(n, data=True)),
                key=lambda t: t.id,
            )
            for n in graph.nodes
        }

    def capacity(self, tube_id: str) -> float:
        """The tube's capacity in UAVs (``tube_capacity`` with the junction share)."""
        return self._capacity[tube_id]

    def tube_time(self, tube: Tube, t: float, speed: float) -> float:
        """Expected time to fly ``tube`` entered at ``t`` (s) at up to ``speed``: free time plus
        the congestion penalty (module doc)."""
        free = tube.length / tube.top_speed(speed)
        booked = self.bookings.occupancy(tube.id, t, t + free)
        if booked == 0.0:
            return free
        x = booked / self._capacity[tube.id]
        return free * (1.0 + self.model.alpha * x**self.model.beta)

    def route(self, mission: Mission) -> PlannedRoute:
        """The time-dependent lightest route of ``mission`` (not booked).

        Raises
        ------
        UnknownNameError
            An end is not a node of the airspace.
        NoRouteError
            No sequence of tubes leads there (for a loop: back to the origin).
        ParameterError
            A speed or departure that is not a finite number (speed > 0).
        """
        origin, destination = mission.origin, mission.destination
        for end in (origin, destination):
            self.airspace.node(end)
        if not (math.isfinite(mission.speed) and mission.speed > 0):
            raise ParameterError(f"a mission's speed must be > 0 m/s, got {mission.speed!r}")
        if not math.isfinite(mission.departure):
            raise ParameterError(f"a mission's departure must be finite, got {mission.departure}")
        best: dict[str, float] = {}
        came: dict[str, tuple[str, Tube]] = {}
        settled: set[str] = set()
        heap: list[tuple[float, int, str]] = []
        order = 0

        def relax(u: str, t: float) -> None:
            nonlocal order
            for tube in self._out[u]:
                v = tube.to_node
                if v in settled:
                    continue
                arrival = t + self.tube_time(tube, t, mission.speed)
                if arrival < best.get(v, math.inf):
                    best[v] = arrival
                    came[v] = (u, tube)
                    order += 1
                    heapq.heappush(heap, (arrival, order, v))

        if origin != destination:
            settled.add(origin)  # a loop leaves the origin open: it is the destination too
        relax(origin, mission.departure)
        while heap:
            t, _, u = heapq.heappop(heap)
            if u == destination:
                return self._planned(mission, came)
            if u in settled or t > best[u]:
                continue
            settled.add(u)
            relax(u, t)
        why = (
            "no loop of tubes leads back to it"
            if origin == destination
            else explain_no_route(self.airspace, origin, destination)
        )
        raise NoRouteError(origin, destination, why)

    def _planned(self, mission: Mission, came: dict[str, tuple[str, Tube]]) -> PlannedRoute:
        tubes: list[Tube] = []
        node = mission.destination
        while True:
            node, tube = came[node]
            tubes.append(tube)
            if node == mission.origin:
                break
        tubes.reverse()
        times = [mission.departure]
        for tube in tubes:
            times.append(times[-1] + self.tube_time(tube, times[-1], mission.speed))
        return PlannedRoute(tubes, times, free_time(tubes, mission.speed))


def free_time(tubes: Iterable[Tube], speed: float) -> float:
    """Time to fly ``tubes`` at up to ``speed`` (each tube's limit kept) with no congestion, s."""
    return math.fsum(t.length / t.top_speed(speed) for t in tubes)


def capacity_route(
    airspace: Airspace, mission: Mission, model: CapacityModel, bookings: Bookings | None = None
) -> PlannedRoute:
    """One mission's capacity-aware route against ``bookings`` (none: its fastest route)."""
    return CapacityRouter(airspace, model, bookings or Bookings()).route(mission)


def plan_missions(
    airspace: Airspace,
    missions: Iterable[Mission],
    model: CapacityModel,
    bookings: Bookings | None = None,
) -> list[PlannedRoute]:
    """Route missions one after the other in order of departure (ties: as given), each
    against the bookings of those routed before it, and book it.

    Returns the planned routes in the order the missions were given. ``bookings`` (if given)
    starts with traffic already planned and is extended in place.
    """
    listed: Sequence[Mission] = list(missions)
    router = CapacityRouter(airspace, model, bookings if bookings is not None else Bookings())
    planned: list[PlannedRoute | None] = [None] * len(listed)
    for k in sorted(range(len(listed)), key=lambda i: listed[i].departure):
        p = router.route(listed[k])
        router.bookings.book_route(p)
        planned[k] = p
    return [p for p in planned if p is not None]
