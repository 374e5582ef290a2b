"""Consistency checks of a network of straight tubes that need its geometry."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import shapely
from numpy.typing import NDArray

from utm.airspace.model import Tube
from utm.tube_frame import tube_axes

# Bands that only touch along an edge (parallel tubes exactly 2 r_t apart) overlap by a
# rounding error's area; only an overlap larger than this fraction of a band counts.
_OVERLAP_TOLERANCE = 1e-9

# Tubes looked up in the spatial index at a time (bounds the candidate arrays' memory).
_CHUNK = 32_768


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
    # Node ids as integers, so that "shares a node" is four array comparisons, not 10^6 sets.
    index: dict[str, int] = {}
    starts = np.array([index.setdefault(t.from_node, len(index)) for t in usable])
    ends = np.array([index.setdefault(t.to_node, len(index)) for t in usable])
    s = np.array([t.start for t in usable], dtype=float)
    e = np.array([t.end for t in usable], dtype=float)
    half_width = np.array([t.half_width for t in usable], dtype=float)
    # The index holds centrelines, not bands: a band lies within its half-width of its
    # centreline, so two bands can only overlap if the box round one band, grown by the
    # widest half-width, meets the other's centreline. A 2-point line costs a tenth of a
    # rectangle in memory, and bands are only made for the few candidates left at the end.
    lines = shapely.linestrings(np.stack([s, e], axis=1))
    tree = shapely.STRtree(lines)
    reach = half_width + half_width.max()
    low = np.minimum(s, e) - reach[:, None]
    high = np.maximum(s, e) + reach[:, None]
    lefts, rights = [], []
    for first in range(0, len(usable), _CHUNK):
        last = min(first + _CHUNK, len(usable))
        boxes = shapely.box(
            low[first:last, 0], low[first:last, 1], high[first:last, 0], high[first:last, 1]
        )
        right, left = tree.query(boxes)
        right = right + first
        fl, tl, fr, tr = starts[left], ends[left], starts[right], ends[right]
        keep = (left < right) & (fl != fr) & (fl != tr) & (tl != fr) & (tl != tr)
        left, right = left[keep], right[keep]
        near = shapely.distance(lines[left], lines[right]) <= half_width[left] + half_width[right]
        lefts.append(left[near])
        rights.append(right[near])
    left, right = np.concatenate(lefts), np.concatenate(rights)
    if not len(left):
        return []
    involved = np.unique(np.concatenate([left, right]))
    polygons = np.empty(len(usable), dtype=object)
    polygons[involved] = bands([usable[i] for i in involved])
    overlap = shapely.area(shapely.intersection(polygons[left], polygons[right]))
    area_l, area_r = shapely.area(polygons[left]), shapely.area(polygons[right])
    crossing = overlap > _OVERLAP_TOLERANCE * np.minimum(area_l, area_r)
    left, right = left[crossing], right[crossing]
    order = np.lexsort((right, left))
    return [(usable[i], usable[j]) for i, j in zip(left[order], right[order], strict=True)]


def bands(tubes: Sequence[Tube]) -> NDArray[np.object_]:
    """The bands of ``tubes`` (each of non-zero length) as an array of Shapely polygons.

    The same rectangles as ``Tube.polygon`` (the same arithmetic), built in one call: at city
    scale a Python object per corner costs more than the whole crossing check.
    """
    s = np.array([t.start for t in tubes], dtype=float)
    e = np.array([t.end for t in tubes], dtype=float)
    half_width = np.array([t.half_width for t in tubes], dtype=float)
    _, normal, _ = tube_axes(s, e)
    w = half_width[:, None] * normal
    corners = np.stack([s - w, e - w, e + w, s + w], axis=1)
    return np.asarray(shapely.polygons(corners))
