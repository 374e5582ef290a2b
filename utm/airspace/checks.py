"""Consistency checks of a network of straight tubes that need its geometry."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import shapely

from utm.airspace.model import Tube

# Bands that only touch along an edge (parallel tubes exactly 2 r_t apart) overlap by a
# rounding error's area; only an overlap larger than this fraction of a band counts.
_OVERLAP_TOLERANCE = 1e-9


def crossing_pairs(tubes: Sequence[Tube]) -> list[tuple[Tube, Tube]]:
    """Pairs of tubes whose bands overlap although the tubes share no node.

    Tubes that meet at a node (an intersection) overlap near it by construction, and that is
    allowed; anywhere else two overlapping bands would put two streams of traffic in the same
    space with no node where either could know of the other. Zero-length tubes are skipped
    (they are reported on their own).

    Parameters
    ----------
    tubes : sequence of Tube

    Returns
    -------
    list of (Tube, Tube)
        Each pair once, the earlier tube of ``tubes`` first, in order.
    """
    usable = [t for t in tubes if t.length > 0.0]
    if len(usable) < 2:
        return []
    polygons = np.array([t.polygon for t in usable], dtype=object)
    tree = shapely.STRtree(polygons)
    left, right = tree.query(polygons, predicate="intersects")
    pairs = []
    for i, j in sorted(zip(left.tolist(), right.tolist(), strict=True)):
        if i >= j:
            continue
        a, b = usable[i], usable[j]
        if {a.from_node, a.to_node} & {b.from_node, b.to_node}:
            continue
        overlap = polygons[i].intersection(polygons[j]).area
        if overlap > _OVERLAP_TOLERANCE * min(polygons[i].area, polygons[j].area):
            pairs.append((a, b))
    return pairs
