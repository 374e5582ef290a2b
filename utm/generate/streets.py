"""A directed street graph to a valid airspace: merge, drop, fit half-widths, report.

The input is a ``networkx.MultiDiGraph`` in local metres: node attributes ``x``, ``y``; edge
attribute ``points`` (an (k, 2) array, the street's polyline from its start node to its end
node; a straight edge if absent). Every edge is one one-way airway (a two-way street is
two edges, one each way). :func:`streets_to_airspace` then

1. merges nodes closer than ``merge_distance`` (near-duplicate nodes, tiny edges),
2. simplifies each polyline (points within ``simplify`` m of the line are dropped) and keeps
   the shortest of parallel edges between the same two nodes,
3. keeps the largest strongly connected component,
4. finds, for every two tubes that share no node, the widest half-width at which their bands
   stay apart (:func:`~utm.generate.clearance.pair_limits`),
5. where that is below ``min_half_width`` (too narrow for r_s plus a margin), drops one
   airway of the pair (the one in most such pairs), and repeats 3-5 until none is left,
6. gives each airway the widest half-width up to ``half_width`` that keeps it clear of every
   tube it shares no node with,

and says what it did in a :class:`StreetReport`.
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass, field
from typing import Any

import networkx as nx
import numpy as np
import shapely
from scipy.spatial import cKDTree

from utm.airspace.geo import GeoOrigin
from utm.airspace.model import Airspace, Node, Tube
from utm.errors import ParameterError
from utm.generate.clearance import Edge as _Edge
from utm.generate.clearance import fewest_to_drop, pair_limits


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
    edges = _share_two_way(positions, edges, report)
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


def _share_two_way(
    positions: dict[int, Any], edges: dict[int, _Edge], report: StreetReport
) -> dict[int, _Edge]:
    """Split both directions of a bent two-way street at shared, explicit nodes.

    As two airways with waypoints, the two directions would have different implicit nodes
    on the same centreline, so their middle parts would share no node and overlap: the
    validator would rightly call that a crossing. Made of straight edges between explicit
    nodes that both directions use, every part shares its nodes with its opposite.
    """
    by_ends = {(a, b): n for n, (a, b, _) in edges.items()}
    out = dict(edges)
    next_node = max(positions) + 1
    next_edge = max(edges, default=0) + 1
    split = 0
    for (a, b), n in sorted(by_ends.items()):
        back = by_ends.get((b, a))
        if back is None or n > back or len(edges[n][2]) <= 2:
            continue
        pts = edges[n][2]
        ids = [a]
        for k, p in enumerate(pts[1:-1], start=1):
            positions[next_node] = (float(p[0]), float(p[1]), [f"{a}-{b}-{k}"])
            ids.append(next_node)
            next_node += 1
        ids.append(b)
        del out[n], out[back]
        for u, v, q, r in zip(ids, ids[1:], pts, pts[1:], strict=False):
            out[next_edge] = (u, v, np.array([q, r]))
            out[next_edge + 1] = (v, u, np.array([r, q]))
            next_edge += 2
        split += 1
    if split:
        report.notes.append(f"split {split} bent two-way streets at nodes both directions share")
    return out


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
