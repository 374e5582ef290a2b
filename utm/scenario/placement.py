"""Random start positions and loop routes for groups of UAVs in a scenario file."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray

from utm.airspace import Airspace

MAX_ROUNDS = 200
"""Batches of candidate points drawn before a placement is declared impossible."""


@dataclass(frozen=True)
class StartRegion:
    """Where a group's starts are drawn (uniformly, then thinned).

    Attributes
    ----------
    box : (x_min, y_min, x_max, y_max) or None
        A rectangle, m. None: the bounds of ``around_tubes``.
    around_tubes : float or None
        Keep only points within this distance (m) of some tube band of the airspace.
    min_spacing : float
        Every start at least this far (m) from every other start of the scenario.
    edge_clearance : float
        Points inside a band keep at least this far (m) from its edges (0: no constraint).
    """

    box: tuple[float, float, float, float] | None
    around_tubes: float | None
    min_spacing: float
    edge_clearance: float = 0.0


def draw_starts(
    rng: np.random.Generator,
    count: int,
    region: StartRegion,
    airspace: Airspace,
    taken: NDArray[np.float64],
) -> NDArray[np.float64] | None:
    """Draw ``count`` starts in ``region``, spaced from each other and from ``taken``.

    Parameters
    ----------
    rng : numpy Generator
        The scenario's generator (every random choice comes from it).
    count : int
    region : StartRegion
    airspace : Airspace
    taken : (K, 2) float
        Starts already placed, m.

    Returns
    -------
    (count, 2) float, or None if the region cannot hold them after MAX_ROUNDS batches.
    """
    bands = [t.polygon for t in airspace.tubes.values()]
    near: shapely.Geometry | None = None
    if region.around_tubes is not None and bands:
        near = shapely.union_all(bands).buffer(region.around_tubes)
    box = region.box
    if box is None:
        if near is None:
            return None
        b = shapely.bounds(near)
        box = (float(b[0]), float(b[1]), float(b[2]), float(b[3]))
    edges = shapely.union_all([b.exterior for b in bands]) if bands else None
    inside = shapely.union_all(bands) if bands else None
    placed = [np.asarray(q, dtype=float) for q in np.asarray(taken, dtype=float).reshape(-1, 2)]
    out: list[NDArray[np.float64]] = []
    spacing2 = region.min_spacing**2
    batch = max(64, 4 * count)
    for _ in range(MAX_ROUNDS):
        pts = np.column_stack(
            [rng.uniform(box[0], box[2], batch), rng.uniform(box[1], box[3], batch)]
        )
        ok = np.ones(batch, dtype=bool)
        if near is not None:
            ok &= shapely.contains_xy(near, pts[:, 0], pts[:, 1])
        if region.edge_clearance > 0 and edges is not None and inside is not None:
            in_band = shapely.intersects_xy(inside, pts[:, 0], pts[:, 1])
            gap = shapely.distance(shapely.points(pts), edges)
            ok &= ~in_band | (gap >= region.edge_clearance)
        # Sequential thinning keeps the draw reproducible and simple; it runs at load time only.
        for q in pts[ok]:
            if placed and np.min(np.sum((np.asarray(placed) - q) ** 2, axis=1)) < spacing2:
                continue
            placed.append(q)
            out.append(q)
            if len(out) == count:
                return np.asarray(out)
    return None


def loop_route(
    airspace: Airspace, loop: Sequence[str], laps: int, start: NDArray[np.float64]
) -> tuple[str, ...]:
    """``laps`` times round ``loop``, beginning with the loop tube nearest to ``start``.

    Parameters
    ----------
    airspace : Airspace
    loop : sequence of str
        Tube ids, each ending where the next begins and the last where the first begins.
    laps : int
    start : (2,) float
        The UAV's start, m. Distance is to each tube's band; a point in several bands (at a
        corner) takes the one whose end is furthest ahead, i.e. the earliest in loop order
        whose finishing line it has not yet reached.

    Returns
    -------
    tuple of str, of length ``laps * len(loop)``
    """
    tubes = [airspace.tube(t) for t in loop]
    point = shapely.Point(float(start[0]), float(start[1]))
    dist = np.array([t.polygon.distance(point) for t in tubes])
    along = np.array([t.frame(start)[0] / t.length for t in tubes])
    # Among the nearest bands, prefer the one the UAV is least far along (it has the most of
    # that tube still ahead), so that a UAV at a corner joins the tube that begins there.
    nearest = np.flatnonzero(dist <= dist.min() + 1e-9)
    first = int(nearest[np.argmin(along[nearest])])
    order = [loop[(first + k) % len(loop)] for k in range(len(loop))]
    return tuple(order * laps)
