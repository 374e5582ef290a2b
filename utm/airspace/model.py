"""The airspace model: nodes, straight one-way tubes, and the network they form.

All coordinates are in metres in a local east-north frame (x east, y north); speeds in m/s.
Every value type is an immutable, hashable ``@dataclass(frozen=True, slots=True)``.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import networkx as nx
import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray

from utm.airspace.geo import GeoOrigin
from utm.errors import UnknownNameError
from utm.tube_frame import to_tube_frame, tube_axes


@dataclass(frozen=True, slots=True)
class Node:
    """A point of the network where tubes start or end (an intersection if several meet).

    Attributes
    ----------
    id : str
        Unique among the nodes of its airspace.
    x, y : float
        Position east and north of the local origin, m.
    """

    id: str
    x: float
    y: float

    @property
    def position(self) -> NDArray[np.float64]:
        """``(2,) float``: the position (x, y), m."""
        return np.array([self.x, self.y])


@dataclass(frozen=True, slots=True)
class Tube:
    """One straight one-way virtual tube: the band of half-width ``half_width`` around the
    centreline ``start -> end`` (the paper's p_t1 -> p_t2, r_t).

    Attributes
    ----------
    id : str
        Unique among the tubes of its airspace.
    from_node, to_node : str
        Ids of the nodes at ``start`` and ``end``.
    start, end : tuple of float
        Centreline end points (x, y), m. ``end`` lies on the finishing line.
    half_width : float
        r_t, m (> 0).
    max_speed : float or None
        Speed limit inside the tube, m/s; None if the airspace sets none.
    """

    id: str
    from_node: str
    to_node: str
    start: tuple[float, float]
    end: tuple[float, float]
    half_width: float
    max_speed: float | None = None

    @property
    def length(self) -> float:
        """Centreline length L, m."""
        return math.hypot(self.end[0] - self.start[0], self.end[1] - self.start[1])

    def top_speed(self, v_max: float) -> float:
        """The speed a UAV of maximum speed ``v_max`` may fly here: the smaller of it and the
        tube's limit (the per-leg speed cap; ``utm.sim.legs.Legs.flown`` on arrays)."""
        return v_max if self.max_speed is None else min(v_max, self.max_speed)

    @property
    def direction(self) -> NDArray[np.float64]:
        """``(2,) float``: unit vector along the centreline, from start to end (the law's
        tube frame, ``utm.tube_frame.tube_axes``)."""
        return tube_axes(self.start, self.end)[0]

    @property
    def normal(self) -> NDArray[np.float64]:
        """``(2,) float``: unit vector to the left of the direction (the tube frame's y axis)."""
        return tube_axes(self.start, self.end)[1]

    @property
    def polygon(self) -> shapely.Polygon:
        """The band as a Shapely rectangle: 0 <= x <= L and |y| <= r_t in the tube frame."""
        return _band(self)

    def frame(self, points: ArrayLike) -> NDArray[np.float64]:
        """Tube-frame coordinates of points (specification §4): the law's frame
        (``utm.tube_frame.to_tube_frame``).

        Parameters
        ----------
        points : (2,) or (N, 2) float
            Positions in the airspace frame, m.

        Returns
        -------
        (2,) or (N, 2) float
            (x, y): x along the centreline from ``start`` towards ``end``, y to its left, m.
        """
        return to_tube_frame(points, self.start, self.end)

    def contains(self, points: ArrayLike) -> NDArray[np.bool_]:
        """Whether points lie in the band (0 <= x <= L and |y| <= r_t, closed).

        Parameters
        ----------
        points : (2,) or (N, 2) float

        Returns
        -------
        () or (N,) bool
        """
        xy = self.frame(points)
        x, y = xy[..., 0], xy[..., 1]
        return (x >= 0.0) & (x <= self.length) & (np.abs(y) <= self.half_width)


@functools.lru_cache(maxsize=4096)
def _band(tube: Tube) -> shapely.Polygon:
    # Cached per (immutable, hashable) tube: placement and drawing ask for it repeatedly.
    s, e = np.asarray(tube.start, dtype=float), np.asarray(tube.end, dtype=float)
    w = tube.half_width * tube.normal
    return shapely.Polygon([s - w, e - w, e + w, s + w])


class Airspace:
    """A named network of nodes and straight one-way tubes.

    Parameters
    ----------
    name : str
    nodes : mapping of str to Node
    tubes : mapping of str to Tube
        Every ``from_node``/``to_node`` must be a key of ``nodes``.
    airways : mapping of str to tuple of str, optional
        The airways of the file: each id of the YAML ``tubes`` list to the ids of the straight
        tubes it became (one for a straight airway, several for one with waypoints). Default:
        every tube its own airway.
    origin : GeoOrigin, optional
        The geographic origin of the local frame, if the file gave one.
    description : str, optional
        Free text from the file.

    Attributes
    ----------
    graph : networkx.MultiDiGraph
        Nodes are node ids; each tube is an edge ``(from_node, to_node, key=tube.id)`` with the
        attributes ``tube`` (the Tube), ``length`` (m) and, when the tube has a speed limit,
        ``max_speed`` (m/s) and ``time`` (length / max_speed, s).
    """

    def __init__(
        self,
        name: str,
        nodes: Mapping[str, Node],
        tubes: Mapping[str, Tube],
        airways: Mapping[str, tuple[str, ...]] | None = None,
        origin: GeoOrigin | None = None,
        description: str = "",
    ) -> None:
        self.name = name
        self.description = description
        self.nodes: Mapping[str, Node] = MappingProxyType(dict(nodes))
        self.tubes: Mapping[str, Tube] = MappingProxyType(dict(tubes))
        if airways is None:
            airways = {t: (t,) for t in self.tubes}
        self.airways: Mapping[str, tuple[str, ...]] = MappingProxyType(dict(airways))
        self.origin = origin
        for tube in self.tubes.values():
            for end in (tube.from_node, tube.to_node):
                if end not in self.nodes:
                    raise UnknownNameError("node", end, list(self.nodes))

    @functools.cached_property
    def graph(self) -> nx.MultiDiGraph:
        """The network graph (see the class docstring), built when first asked for: at city
        scale it costs as much as the tubes themselves, and validating never needs it."""
        graph = nx.MultiDiGraph(name=self.name)
        graph.add_nodes_from(self.nodes)
        for tube in self.tubes.values():
            attrs: dict[str, object] = {"tube": tube, "length": tube.length}
            if tube.max_speed is not None:
                attrs["max_speed"] = tube.max_speed
                attrs["time"] = tube.length / tube.max_speed
            graph.add_edge(tube.from_node, tube.to_node, key=tube.id, **attrs)
        return graph

    def __repr__(self) -> str:
        return f"Airspace({self.name!r}, {len(self.nodes)} nodes, {len(self.tubes)} tubes)"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Airspace):
            return NotImplemented
        return (
            self.name == other.name
            and dict(self.nodes) == dict(other.nodes)
            and dict(self.tubes) == dict(other.tubes)
            and dict(self.airways) == dict(other.airways)
            and self.origin == other.origin
            and self.description == other.description
        )

    __hash__ = None  # type: ignore[assignment]  # mutable graph inside: not hashable

    def node(self, node_id: str) -> Node:
        """The node ``node_id``; raises UnknownNameError."""
        try:
            return self.nodes[node_id]
        except KeyError:
            raise UnknownNameError("node", node_id, list(self.nodes)) from None

    def tube(self, tube_id: str) -> Tube:
        """The tube ``tube_id``; raises UnknownNameError."""
        try:
            return self.tubes[tube_id]
        except KeyError:
            raise UnknownNameError("tube", tube_id, list(self.tubes)) from None

    def tubes_containing(self, point: ArrayLike) -> list[Tube]:
        """The tubes whose band holds ``point`` ((2,) float, m), sorted by id.

        Near an intersection a point can lie in several bands.
        """
        p = np.asarray(point, dtype=float)
        return [t for _, t in sorted(self.tubes.items()) if bool(t.contains(p))]

    def frame(self, tube_id: str, points: ArrayLike) -> NDArray[np.float64]:
        """Coordinates of ``points`` ((2,) or (N, 2), m) in the frame of tube ``tube_id``."""
        return self.tube(tube_id).frame(points)

    def bounds(self) -> tuple[float, float, float, float]:
        """(min x, min y, max x, max y) of every band, m."""
        if not self.tubes:
            xs = [n.x for n in self.nodes.values()] or [0.0]
            ys = [n.y for n in self.nodes.values()] or [0.0]
            return min(xs), min(ys), max(xs), max(ys)
        b = shapely.bounds(shapely.union_all([t.polygon for t in self.tubes.values()]))
        return float(b[0]), float(b[1]), float(b[2]), float(b[3])
