"""Routes: the best sequence of one-way tubes between two nodes of an airspace.

Weights work as in NetworkX: ``weight`` is the name of an edge attribute of
``Airspace.graph`` (``"length"`` in m, ``"time"`` = length / max_speed in s) or a callable
``weight(u, v, attrs) -> float | None`` called for each tube from node ``u`` to node ``v``
with that tube's edge attributes (``attrs["tube"]`` is the Tube); ``None`` hides the tube.
Of parallel tubes between the same two nodes, the lightest is taken (ties: the smallest id).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import networkx as nx

from utm.airspace.model import Airspace, Tube
from utm.errors import NoRouteError, ParameterError

Weight = str | Callable[[str, str, Mapping[str, Any]], float | None]


def route(
    airspace: Airspace, origin: str, destination: str, weight: Weight = "length"
) -> list[Tube]:
    """The lightest sequence of tubes from node ``origin`` to node ``destination``.

    If ``origin == destination`` the route is the lightest non-empty loop back to it (one
    lap, as on the three-tube circuit of flight experiment 2), never the empty route.

    Parameters
    ----------
    airspace : Airspace
    origin, destination : str
        Node ids.
    weight : str or callable
        An edge attribute name, or ``weight(u, v, attrs) -> float | None`` (see module doc).

    Returns
    -------
    list of Tube
        Consecutive tubes: each one's ``to_node`` is the next one's ``from_node``.

    Raises
    ------
    UnknownNameError
        ``origin`` or ``destination`` is not a node of the airspace.
    NoRouteError
        No sequence of tubes leads from ``origin`` to ``destination``.
    ParameterError
        ``weight`` names an attribute that some tube lacks (``"time"`` on a tube without a
        speed limit), or gives a negative or non-finite weight.
    """
    for end in (origin, destination):
        airspace.node(end)
    tube_weight = _tube_weight(airspace, weight)
    graph = airspace.graph

    def edge_weight(u: str, v: str, parallel: Mapping[str, Mapping[str, Any]]) -> float | None:
        best = _lightest(tube_weight, u, v, parallel)
        return None if best is None else best[0]

    if origin != destination:
        try:
            nodes = nx.dijkstra_path(graph, origin, destination, weight=edge_weight)
        except nx.NetworkXNoPath:
            raise NoRouteError(
                origin, destination, explain_no_route(airspace, origin, destination)
            ) from None
        return _tubes(graph, nodes, tube_weight)
    # A loop: the lightest first tube out of the origin plus the lightest way back.
    best: tuple[float, list[str]] | None = None
    for first in sorted(graph.successors(origin)):
        step = _lightest(tube_weight, origin, first, graph[origin][first])
        if step is None:
            continue
        try:
            back, path = nx.single_source_dijkstra(graph, first, origin, weight=edge_weight)
        except nx.NetworkXNoPath:
            continue
        if best is None or step[0] + back < best[0]:
            best = (step[0] + back, [origin, *path])
    if best is None:
        raise NoRouteError(origin, destination, "no loop of tubes leads back to it")
    return _tubes(graph, best[1], tube_weight)


def route_length(tubes: Sequence[Tube]) -> float:
    """Total centreline length of a route, m."""
    return math.fsum(t.length for t in tubes)


def min_flight_time(tubes: Sequence[Tube], default_speed: float | None = None) -> float | None:
    """Least time to fly a route at every tube's speed limit, s.

    ``None`` if some tube has no ``max_speed`` and no ``default_speed`` (m/s) is given.
    """
    total = 0.0
    for t in tubes:
        speed = t.max_speed if t.max_speed is not None else default_speed
        if speed is None:
            return None
        total += t.length / speed
    return total


def route_summary(origin: str, destination: str, tubes: Sequence[Tube]) -> dict[str, Any]:
    """The route as the JSON object of ``utm route --json``.

    ``{"origin", "destination", "tubes": [{"id", "from", "to", "length_m"}], "length_m",
    "min_time_s"}``; ``min_time_s`` is None if a tube has no speed limit.
    """
    return {
        "origin": origin,
        "destination": destination,
        "tubes": [
            {"id": t.id, "from": t.from_node, "to": t.to_node, "length_m": t.length} for t in tubes
        ],
        "length_m": route_length(tubes),
        "min_time_s": min_flight_time(tubes),
    }


TubeWeight = Callable[[str, str, Mapping[str, Any]], float | None]


def _tube_weight(airspace: Airspace, weight: Weight) -> TubeWeight:
    if callable(weight):
        return weight
    for _u, _v, key, attrs in airspace.graph.edges(keys=True, data=True):
        if weight not in attrs:
            hint = ""
            if weight == "time":
                hint = " (it has no max_speed: set one on the tube or in defaults)"
            raise ParameterError(
                f"cannot route by {weight!r}: tube {key!r} has no {weight!r}{hint}"
            )

    def by_attribute(u: str, v: str, attrs: Mapping[str, Any]) -> float | None:
        value: float = attrs[weight]
        return value

    return by_attribute


def _lightest(
    tube_weight: TubeWeight, u: str, v: str, parallel: Mapping[str, Mapping[str, Any]]
) -> tuple[float, str] | None:
    """(weight, tube id) of the lightest usable tube among the parallel ones from u to v."""
    best: tuple[float, str] | None = None
    for key in sorted(parallel):
        w = tube_weight(u, v, parallel[key])
        if w is None:
            continue
        w = float(w)
        if not (w >= 0.0 and math.isfinite(w)):
            raise ParameterError(f"tube {key!r} has weight {w}; weights must be finite and >= 0")
        if best is None or w < best[0]:
            best = (w, key)
    return best


def _tubes(graph: nx.MultiDiGraph, nodes: list[str], tube_weight: TubeWeight) -> list[Tube]:
    tubes = []
    for u, v in itertools.pairwise(nodes):
        best = _lightest(tube_weight, u, v, graph[u][v])
        if best is None:  # dijkstra only walks edges with a weight
            raise AssertionError(f"no usable tube from {u!r} to {v!r} on a found path")
        tubes.append(graph[u][v][best[1]]["tube"])
    return tubes


def explain_no_route(airspace: Airspace, origin: str, destination: str) -> str:
    if airspace.graph.out_degree(origin) == 0:
        return f"no tube leaves {origin!r}"
    if airspace.graph.in_degree(destination) == 0:
        return f"no tube arrives at {destination!r}"
    return "no sequence of one-way tubes leads there"
