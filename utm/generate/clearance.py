"""Clearance of tubes that share no node: the widest half-width two tubes can both have.

Used by :func:`utm.generate.streets.streets_to_airspace`; see docs/city.md, step 6.
"""

from __future__ import annotations

import networkx as nx
import numpy as np
import shapely
from numpy.typing import NDArray

# An airway: (from node, to node, polyline (k, 2) from start to end, m).
Edge = tuple[int, int, NDArray[np.float64]]

# Bisection steps of the half-width fit: the width is then known to W / 2^12 (2 mm at 8 m).
_BISECTIONS = 12


def pair_limits(
    edges: dict[int, Edge], half_width: float, next_node: int
) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.float64]]:
    """For each pair of tubes that share no node and come closer than 2 ``half_width``: the
    two airways they belong to and the largest common half-width h <= ``half_width`` at which
    their bands do not overlap.

    Every straight part of every airway is a tube (a waypoint is an implicit node, numbered
    from ``next_node``). h is found by bisection, vectorised over all pairs. Overlap only
    grows with either width, so airways no wider than every h of theirs are clear.

    Returns
    -------
    first, second : (P,) int
        Edge keys (may be equal: two parts of one bent airway).
    limit : (P,) float
        h, m (0 if the two parts cross outright).
    """
    starts, ends, owner, node_a, node_b = [], [], [], [], []
    for n, (a, b, pts) in edges.items():
        ids = [a, *range(next_node, next_node + len(pts) - 2), b]
        next_node += len(pts) - 2
        for k in range(len(pts) - 1):
            starts.append(pts[k])
            ends.append(pts[k + 1])
            owner.append(n)
            node_a.append(ids[k])
            node_b.append(ids[k + 1])
    none = np.zeros(0, dtype=np.intp)
    if not starts:
        return none, none, np.zeros(0)
    s, e = np.array(starts), np.array(ends)
    fa, fb, own = np.array(node_a), np.array(node_b), np.array(owner)
    lines = shapely.linestrings(np.stack([s, e], axis=1))
    tree = shapely.STRtree(lines)
    i, j = tree.query(lines, predicate="dwithin", distance=2.0 * half_width)
    keep = (i < j) & (fa[i] != fa[j]) & (fa[i] != fb[j]) & (fb[i] != fa[j]) & (fb[i] != fb[j])
    i, j = i[keep], j[keep]
    low = np.zeros(len(i))
    high = np.full(len(i), half_width)
    clear = _clear(s, e, i, j, high)
    low[clear] = half_width
    todo = np.flatnonzero(~clear)
    for _ in range(_BISECTIONS):
        if not len(todo):
            break
        mid = (low[todo] + high[todo]) / 2
        ok = _clear(s, e, i[todo], j[todo], mid)
        low[todo[ok]] = mid[ok]
        high[todo[~ok]] = mid[~ok]
    tight = low < half_width
    return own[i[tight]], own[j[tight]], low[tight]


def fewest_to_drop(
    first: NDArray[np.intp], second: NDArray[np.intp], edges: dict[int, Edge]
) -> list[int]:
    """Airways to drop so that no too-narrow pair is left: greedily the one in most such
    pairs (ties: the shorter), rather than both of every pair."""
    conflicts = nx.Graph()
    drop = sorted({int(a) for a, b in zip(first, second, strict=True) if a == b})
    conflicts.add_edges_from((int(a), int(b)) for a, b in zip(first, second, strict=True) if a != b)
    conflicts.remove_nodes_from(drop)

    length = {n: float(np.sum(np.hypot(*np.diff(edges[n][2], axis=0).T))) for n in conflicts.nodes}
    while conflicts.number_of_edges():
        worst = max(conflicts.degree, key=lambda nd: (nd[1], -length[nd[0]], -nd[0]))[0]
        conflicts.remove_node(worst)
        drop.append(worst)
    return drop


def _clear(
    s: NDArray[np.float64],
    e: NDArray[np.float64],
    i: NDArray[np.intp],
    j: NDArray[np.intp],
    width: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """Whether the bands of parts i and j at half-width ``width`` overlap by nothing."""
    if not len(i):
        return np.zeros(0, dtype=bool)
    a = _rectangles(s[i], e[i], width)
    b = _rectangles(s[j], e[j], width)
    overlap = shapely.area(shapely.intersection(a, b))
    # The loader's tolerance is a 1e-9 fraction of a band; stay well inside it.
    return np.asarray(overlap <= 1e-12 * np.minimum(shapely.area(a), shapely.area(b)))


def _rectangles(
    s: NDArray[np.float64], e: NDArray[np.float64], width: NDArray[np.float64]
) -> NDArray[np.object_]:
    d = e - s
    d = d / np.hypot(d[:, 0], d[:, 1])[:, None]
    w = width[:, None] * np.stack([-d[:, 1], d[:, 0]], axis=1)
    return np.asarray(shapely.polygons(np.stack([s - w, e - w, e + w, s + w], axis=1)))
