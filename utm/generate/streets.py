"""A directed street graph to a valid airspace: merge, drop, fit half-widths, report.

The input is a ``networkx.MultiDiGraph`` in local metres: node attributes ``x``, ``y``; edge
attribute ``points`` (an (k, 2) array, the street's polyline from its start node to its end
node; a straight edge if absent). Every edge is one one-way airway (a two-way street is
two edges, one each way, which become two parted lanes). :func:`streets_to_airspace` then

1. merges nodes closer than ``merge_distance`` (near-duplicate nodes, tiny edges),
2. simplifies each polyline (points within ``simplify`` m of the line are dropped) and keeps
   the shortest of parallel edges between the same two nodes,
3. parts the two directions of every two-way street into keep-right lanes, each offset
   from the centreline so that their bands are ``lane_gap`` apart (:func:`lane_polyline`),
4. keeps the largest strongly connected component,
5. finds, for every two tubes that share no node, the widest half-width at which their bands
   stay apart (:func:`~utm.generate.clearance.pair_limits`),
6. where that is below ``min_half_width`` (too narrow for r_s plus a margin), drops one
   airway of the pair (the one in most such pairs), and repeats 4-6 until none is left,
7. gives each airway the widest half-width up to ``half_width`` that keeps it clear of every
   tube it shares no node with,

and says what it did in a :class:`StreetReport`.
"""

from __future__ import annotations

import math
from collections.abc import Hashable
from dataclasses import dataclass, field
from typing import Any

import networkx as nx
import numpy as np
import shapely
import shapely.ops
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from utm.airspace.geo import GeoOrigin
from utm.airspace.model import Airspace, Node, Tube
from utm.errors import ParameterError
from utm.generate.clearance import Edge as _Edge
from utm.generate.clearance import fewest_to_drop, pair_limits

LANE_ANGLE_DEG = 30.0
"""The diagonals joining a two-way street's lanes to its nodes leave the street at this
angle: the two lanes of a street then meet a node 60 degrees apart, as the streets of a
three-way junction meet 120 degrees apart."""


@dataclass
class StreetReport:
    """What :func:`streets_to_airspace` did, counted, for the user."""

    nodes_in: int = 0
    edges_in: int = 0
    merged_nodes: int = 0
    tiny_edges: int = 0
    parallel_edges: int = 0
    outside_component: int = 0
    too_narrow: int = 0
    narrowed: int = 0
    waypoints_dropped: int = 0
    notes: list[str] = field(default_factory=list)

    def lines(self, airspace: Airspace) -> list[str]:
        """The report as lines of text, ending with the airspace's size."""
        out = [
            f"read {self.nodes_in} nodes, {self.edges_in} one-way street edges",
            f"merged {self.merged_nodes} near-duplicate nodes; dropped {self.tiny_edges} tiny "
            f"edges and {self.parallel_edges} parallel duplicates",
            f"simplified polylines: {self.waypoints_dropped} points dropped",
            f"dropped {self.outside_component} edges outside the largest strongly connected "
            "component",
            f"dropped {self.too_narrow} edges too narrow for r_s plus the margin",
            f"narrowed {self.narrowed} airways below the requested half-width to keep them "
            "clear of their neighbours",
        ]
        out += self.notes
        widths = [t.half_width for t in airspace.tubes.values()]
        out.append(
            f"airspace: {len(airspace.nodes)} nodes, {len(airspace.airways)} airways, "
            f"{len(airspace.tubes)} tubes; half-widths {min(widths):.2f} to {max(widths):.2f} m"
        )
        return out


def streets_to_airspace(
    graph: nx.MultiDiGraph,
    *,
    name: str,
    half_width: float,
    min_half_width: float,
    merge_distance: float,
    lane_gap: float = 7.0,
    simplify: float = 1.0,
    max_speed: float | None = None,
    description: str = "",
    vertiport: set[Hashable] | None = None,
    origin: GeoOrigin | None = None,
) -> tuple[Airspace, StreetReport]:
    """The airspace of a directed street graph, and what was merged, dropped or narrowed.

    Parameters
    ----------
    graph : networkx.MultiDiGraph
        As in the module doc. Not modified.
    name : str
    half_width : float
        The widest r_t any tube gets, m.
    min_half_width : float
        Airways that cannot be this wide are dropped (r_s plus a margin), m.
    merge_distance : float
        Nodes closer than this are merged into one (at their centroid), m.
    lane_gap : float
        Least distance between the bands of a two-way street's two lanes, m: r_a + r_s of
        the fleet, so that UAVs in opposite lanes are out of each other's avoidance range
        (default 7: r_s 2, r_a 5, as ``utm generate demand``).
    simplify : float
        Polyline points within this distance of the simplified line are dropped, m.
    max_speed : float, optional
        Speed limit of every tube, m/s.
    description : str
    vertiport : set, optional
        Input node keys that are vertiports: their ids get the prefix ``vp`` (see
        ``utm.generate.demand``). Default: none.
    origin : GeoOrigin, optional
        The geographic point at x = y = 0, kept in the airspace.

    Returns
    -------
    (Airspace, StreetReport)

    Raises
    ------
    ParameterError
        If nothing is left (every street dropped).
    """
    if not 0.0 < min_half_width <= half_width:
        raise ParameterError(
            f"min half-width {min_half_width:g} m must be in (0, half-width {half_width:g} m]"
        )
    report = StreetReport(nodes_in=graph.number_of_nodes(), edges_in=graph.number_of_edges())
    positions, edges = _merge_nodes(graph, merge_distance, report)
    edges = _simplify(positions, edges, simplify, merge_distance, report)
    edges = _part_two_way(edges, half_width + lane_gap / 2.0, merge_distance, report)
    while True:
        edges = _largest_component(edges, report)
        first, second, limit = pair_limits(edges, half_width, next_node=max(positions) + 1)
        tight = limit < min_half_width
        drop = fewest_to_drop(first[tight], second[tight], edges)
        if not drop:
            break
        report.too_narrow += len(drop)
        for n in drop:
            del edges[n]
    widths = {n: half_width for n in edges}
    for a, b, w in zip(first.tolist(), second.tolist(), limit.tolist(), strict=True):
        widths[a] = min(widths[a], w)
        widths[b] = min(widths[b], w)
    if not edges:
        raise ParameterError("no street is left: every edge was merged, dropped or too narrow")
    report.narrowed = sum(1 for w in widths.values() if w < half_width)
    vertiport = vertiport or set()
    airspace = _airspace(positions, edges, widths, name, max_speed, description, vertiport)
    if origin is not None:
        airspace = Airspace(
            airspace.name,
            airspace.nodes,
            airspace.tubes,
            airways=airspace.airways,
            origin=origin,
            description=description,
        )
    return airspace, report


def _merge_nodes(
    graph: nx.MultiDiGraph, distance: float, report: StreetReport
) -> tuple[dict[int, tuple[float, float, list[Hashable]]], dict[int, _Edge]]:
    """Cluster nodes closer than ``distance`` (union-find on a k-d tree's pairs)."""
    keys = list(graph.nodes)
    xy = np.array([(graph.nodes[k]["x"], graph.nodes[k]["y"]) for k in keys], dtype=float)
    parent = list(range(len(keys)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i, j in cKDTree(xy).query_pairs(distance) if len(keys) > 1 else ():
        ri, rj = find(i), find(j)
        if ri != rj:
            parent[max(ri, rj)] = min(ri, rj)
    clusters: dict[int, list[int]] = {}
    for i in range(len(keys)):
        clusters.setdefault(find(i), []).append(i)
    report.merged_nodes = len(keys) - len(clusters)
    positions = {}
    for root, members in clusters.items():
        c = xy[members].mean(axis=0)
        positions[root] = (float(c[0]), float(c[1]), [keys[m] for m in members])
    index = {k: i for i, k in enumerate(keys)}
    edges: dict[int, _Edge] = {}
    for n, (u, v, data) in enumerate(graph.edges(data=True)):
        a, b = find(index[u]), find(index[v])
        if a == b:
            report.tiny_edges += 1
            continue
        points = data.get("points")
        pts = (
            np.array([xy[index[u]], xy[index[v]]])
            if points is None
            else np.asarray(points, dtype=float).copy()
        )
        # The polyline now ends at the merged nodes' positions.
        pts[0] = positions[a][:2]
        pts[-1] = positions[b][:2]
        edges[n] = (a, b, pts)
    return positions, edges


def _simplify(
    positions: dict[int, Any],
    edges: dict[int, _Edge],
    tolerance: float,
    min_part: float,
    report: StreetReport,
) -> dict[int, _Edge]:
    """Simplify polylines, drop points closer than ``min_part`` to the last kept, and keep
    the shortest of parallel edges (same from and to nodes)."""
    best: dict[tuple[int, int], tuple[float, int]] = {}
    out: dict[int, _Edge] = {}
    for n, (a, b, pts) in edges.items():
        line = shapely.LineString(pts)
        simple = np.asarray(line.simplify(tolerance, preserve_topology=False).coords)
        kept = [simple[0]]
        for p in simple[1:-1]:
            if np.hypot(*(p - kept[-1])) >= min_part and np.hypot(*(p - simple[-1])) >= min_part:
                kept.append(p)
        kept.append(simple[-1])
        report.waypoints_dropped += len(pts) - len(kept)
        polyline = np.array(kept)
        length = float(np.sum(np.hypot(*np.diff(polyline, axis=0).T)))
        if length < min_part:
            report.tiny_edges += 1
            continue
        out[n] = (a, b, polyline)
        key = (a, b)
        if key in best:
            report.parallel_edges += 1
            if length >= best[key][0]:
                del out[n]
                continue
            del out[best[key][1]]
        best[key] = (length, n)
    return out


def _part_two_way(
    edges: dict[int, _Edge], offset: float, min_part: float, report: StreetReport
) -> dict[int, _Edge]:
    """Part both directions of every two-way street into lanes, keep-right.

    On one centreline the two directions share a band all along the street, so a UAV
    leaving a junction meets, head-on, a UAV held at that junction's stop line (and any
    oncoming UAV): they lock 2 r_s apart. Instead each direction becomes its own lane,
    ``offset`` to the right of its direction of travel (bands ``2 offset - 2 r_t`` apart,
    at least the lane gap), joined to the shared street nodes by straight diagonals
    :data:`LANE_ANGLE_DEG` off the street (docs/junctions.md, "Two-way streets").
    """
    by_ends = {(a, b): n for n, (a, b, _) in edges.items()}
    out = dict(edges)
    parted = 0
    for (a, b), n in by_ends.items():
        if (b, a) not in by_ends:
            continue
        out[n] = (a, b, lane_polyline(edges[n][2], offset, min_part))
        parted += 1
    if parted:
        report.notes.append(
            f"parted {parted // 2} two-way streets into two one-way lanes {offset:.2f} m either "
            "side of the centreline (keep right)"
        )
    return out


def lane_polyline(
    points: NDArray[np.float64], offset: float, min_part: float
) -> NDArray[np.float64]:
    """The keep-right lane of a street polyline: from its start node, a diagonal
    :data:`LANE_ANGLE_DEG` off the street out to ``offset`` m right of the centreline, the
    centreline's parallel there, and a diagonal back into the end node. A street too short
    for both diagonals and ``min_part`` between them is a V (one point, ``offset`` right of
    the middle)."""
    line = shapely.LineString(points)
    length = line.length
    run = offset / math.tan(math.radians(LANE_ANGLE_DEG))
    start, end = points[0], points[-1]
    if length >= 2.0 * run + min_part:
        middle = np.asarray(shapely.ops.substring(line, run, length - run).coords)
        inner = _offset_right(middle, offset)
        # Where bends bring offset points closer than a tube is worth, drop them.
        kept = [inner[0]]
        for p in inner[1:-1]:
            if np.hypot(*(p - kept[-1])) >= min_part and np.hypot(*(p - inner[-1])) >= min_part:
                kept.append(p)
        kept.append(inner[-1])
        inner = np.array(kept)
    else:
        chord = (end - start) / np.hypot(*(end - start))
        mid = np.asarray(line.interpolate(0.5, normalized=True).coords[0])
        inner = (mid + offset * np.array([chord[1], -chord[0]]))[None, :]
    return np.vstack([start, inner, end])


def _offset_right(points: NDArray[np.float64], offset: float) -> NDArray[np.float64]:
    """Each vertex moved ``offset`` m right of the polyline: end points along their segment's
    normal, bends along the bisector (a mitre join, lengthened by at most 2x at sharp bends).
    Point for point, unlike Shapely's offset_curve (which splits a line at its loops)."""
    d = np.diff(points, axis=0)
    d = d / np.hypot(d[:, 0], d[:, 1])[:, None]
    right = np.stack([d[:, 1], -d[:, 0]], axis=1)
    normals = np.vstack([right[:1], right[:-1] + right[1:], right[-1:]])
    normals[1:-1] /= np.hypot(normals[1:-1, 0], normals[1:-1, 1])[:, None]
    # cos of half the turn at each vertex: the mitre needs offset / cos to stay offset away.
    cos_half = np.ones(len(points))
    cos_half[1:-1] = np.einsum("kj,kj->k", normals[1:-1], right[1:])
    return np.asarray(points + normals * (offset / np.maximum(cos_half, 0.5))[:, None])


def _largest_component(edges: dict[int, _Edge], report: StreetReport) -> dict[int, _Edge]:
    graph = nx.DiGraph()
    graph.add_edges_from((a, b) for a, b, _ in edges.values())
    if graph.number_of_nodes() == 0:
        return edges
    keep = max(nx.strongly_connected_components(graph), key=len)
    out = {n: e for n, e in edges.items() if e[0] in keep and e[1] in keep}
    report.outside_component += len(edges) - len(out)
    return out


def _node_name(keys: list[Hashable], vertiport: set[Hashable], index: int) -> str:
    """``n-<input id>`` (``vp-`` for a vertiport); ``n-<k>`` for a node the input named by its
    coordinates (GeoJSON) or by a long id; ``-m<k>`` added where several nodes were merged."""
    prefix = "vp" if any(k in vertiport for k in keys) else "n"
    first = keys[0]
    if isinstance(first, tuple) or len(str(first)) > 24:
        return f"{prefix}-{index}"
    safe = "".join(c if c.isalnum() or c in "_-" else "_" for c in str(first))
    return f"{prefix}-{safe}" if len(keys) == 1 else f"{prefix}-{safe}-m{index}"


def _airspace(
    positions: dict[int, Any],
    edges: dict[int, _Edge],
    widths: dict[int, float],
    name: str,
    max_speed: float | None,
    description: str,
    vertiport: set[Hashable],
) -> Airspace:
    used = sorted({a for a, _, _ in edges.values()} | {b for _, b, _ in edges.values()})
    names: dict[int, str] = {}
    taken: set[str] = set()
    for k, node in enumerate(used):
        candidate = _node_name(positions[node][2], vertiport, k)
        while candidate in taken:
            candidate += "x"
        taken.add(candidate)
        names[node] = candidate
    nodes = {names[n]: Node(names[n], positions[n][0], positions[n][1]) for n in used}
    tubes: dict[str, Tube] = {}
    airways: dict[str, tuple[str, ...]] = {}
    for n, (a, b, pts) in sorted(edges.items()):
        airway = f"{names[a]}_{names[b]}"
        if airway in airways:
            airway = f"{airway}_{n}"
        count = len(pts) - 1
        ids = [airway] if count == 1 else [f"{airway}.{k}" for k in range(1, count + 1)]
        ends = [names[a]] + [f"{airway}.{k}" for k in range(1, count)] + [names[b]]
        for k in range(1, count):
            nodes[ends[k]] = Node(ends[k], float(pts[k][0]), float(pts[k][1]))
        for k, tube_id in enumerate(ids):
            tubes[tube_id] = Tube(
                tube_id,
                ends[k],
                ends[k + 1],
                (float(pts[k][0]), float(pts[k][1])),
                (float(pts[k + 1][0]), float(pts[k + 1][1])),
                _round_down(widths[n]),
                max_speed,
            )
        airways[airway] = tuple(ids)
    return Airspace(name, nodes, tubes, airways=airways, description=description)


def _round_down(width: float) -> float:
    # Written to the file in full precision anyway; millimetres read better.
    return float(np.floor(width * 1000.0) / 1000.0)
