"""Random start positions and loop routes for groups of UAVs in a scenario file."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from utm.airspace import Airspace, Tube
from utm.control.law import arrived

MAX_ROUNDS = 200
"""Batches of candidate points drawn before a placement is declared impossible."""

Reject = Callable[[NDArray[np.float64]], NDArray[np.bool_]]
"""Marks, for (M, 2) candidate points, those a start must not be at (True: refuse)."""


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


@dataclass(frozen=True)
class _Shapes:
    """The geometry a region's draws are filtered by, built once per group."""

    box: tuple[float, float, float, float] | None
    near: shapely.Geometry | None
    inside: shapely.Geometry | None
    edges: shapely.Geometry | None


def _shapes(region: StartRegion, airspace: Airspace) -> _Shapes:
    bands = [t.polygon for t in airspace.tubes.values()]
    near: shapely.Geometry | None = None
    if region.around_tubes is not None and bands:
        near = shapely.union_all(bands).buffer(region.around_tubes)
    box = region.box
    if box is None and near is not None:
        b = shapely.bounds(near)
        box = (float(b[0]), float(b[1]), float(b[2]), float(b[3]))
    edges = shapely.union_all([b.exterior for b in bands]) if bands else None
    inside = shapely.union_all(bands) if bands else None
    return _Shapes(box, near, inside, edges)


def capacity(
    region: StartRegion, airspace: Airspace, forbidden: shapely.Geometry | None = None
) -> int:
    """An upper bound on how many starts ``min_spacing`` apart the region can hold.

    Disks of radius s/2 about starts at least s apart do not overlap, and they lie within
    the allowed area grown by s/2; so no more than ``area(allowed + s/2) / (pi s^2 / 4)``
    starts fit. The allowed area is the box (within ``around_tubes`` of the bands), less
    the strips closer than ``edge_clearance`` to a band's edge inside it, less
    ``forbidden``. Starts already placed are not subtracted: the bound stays a bound.

    Parameters
    ----------
    region : StartRegion
    airspace : Airspace
    forbidden : shapely geometry, optional
        More places a start must not be (the arrival zone of the group's first tube).

    Returns
    -------
    int
        0 if the region is empty.
    """
    shapes = _shapes(region, airspace)
    if shapes.box is None:
        return 0
    allowed = shapely.box(*shapes.box)
    if shapes.near is not None:
        allowed = allowed.intersection(shapes.near)
    if region.edge_clearance > 0 and shapes.edges is not None and shapes.inside is not None:
        strip = shapes.edges.buffer(region.edge_clearance).intersection(shapes.inside)
        allowed = allowed.difference(strip)
    if forbidden is not None:
        allowed = allowed.difference(forbidden)
    if allowed.is_empty:
        return 0
    s = region.min_spacing
    return math.floor(allowed.buffer(s / 2).area / (math.pi * s * s / 4))


def draw_starts(
    rng: np.random.Generator,
    count: int,
    region: StartRegion,
    airspace: Airspace,
    taken: NDArray[np.float64],
    reject: Reject | None = None,
) -> NDArray[np.float64] | None:
    """Draw ``count`` starts in ``region``, spaced from each other and from ``taken``.

    Candidates are drawn in batches of ``max(64, 4 count)`` uniform points and kept in
    draw order when they pass every filter and are ``min_spacing`` from every start kept
    before them (sequential thinning, i.e. dart throwing). The spacing test runs on k-d
    trees, a batch at a time, so 10,000 starts take seconds; the starts are those the
    point-by-point test gives, and depend on the seed alone.

    Parameters
    ----------
    rng : numpy Generator
        The scenario's generator (every random choice comes from it).
    count : int
    region : StartRegion
    airspace : Airspace
    taken : (K, 2) float
        Starts already placed, m.
    reject : callable, optional
        Marks candidates that must not be drawn (a start its first tube already counts as
        arrived, the paper's Assumption 2').

    Returns
    -------
    (count, 2) float, or None if the region cannot hold them after MAX_ROUNDS batches.
    """
    shapes = _shapes(region, airspace)
    box = shapes.box
    if box is None:
        return None
    placed = np.asarray(taken, dtype=float).reshape(-1, 2)
    out: list[NDArray[np.float64]] = []
    s = region.min_spacing
    batch = max(64, 4 * count)
    occupied = _Occupancy(box, s, placed)
    for _ in range(MAX_ROUNDS):
        pts = np.column_stack(
            [rng.uniform(box[0], box[2], batch), rng.uniform(box[1], box[3], batch)]
        )
        ok = np.ones(batch, dtype=bool)
        if shapes.near is not None:
            ok &= shapely.contains_xy(shapes.near, pts[:, 0], pts[:, 1])
        if region.edge_clearance > 0 and shapes.edges is not None and shapes.inside is not None:
            in_band = shapely.intersects_xy(shapes.inside, pts[:, 0], pts[:, 1])
            gap = shapely.distance(shapely.points(pts), shapes.edges)
            ok &= ~in_band | (gap >= region.edge_clearance)
        cand = pts[ok]
        if len(cand):
            cand = cand[occupied.free(cand)]
        if reject is not None and len(cand):
            cand = cand[~reject(cand)]
        kept = _thin(cand, s, count - len(out))
        out.extend(kept)
        if len(out) == count:
            return np.asarray(out)
        if len(kept):
            occupied.add(kept)
    return None


_OFFSETS = sorted(
    ((dx, dy) for dx in range(-2, 3) for dy in range(-2, 3)), key=lambda d: d[0] ** 2 + d[1] ** 2
)


class _Occupancy:
    """The starts kept so far, answering "is a candidate s from all of them?" in bulk.

    A grid of cells of side s / sqrt(2) over the box (grown by s) holds one start per cell
    (two starts s apart never share one), so a candidate need only look at the 5 x 5 cells
    around its own: one vector gather per offset. Starts that share a cell (given by hand,
    closer than s) go to a small k-d tree instead, and so does everything if the box is too
    large for a grid.
    """

    MAX_CELLS = 20_000_000

    def __init__(
        self, box: tuple[float, float, float, float], s: float, placed: NDArray[np.float64]
    ) -> None:
        self.s = s
        self.cell = s / math.sqrt(2.0)
        self.x0, self.y0 = box[0] - s, box[1] - s
        nx = math.ceil((box[2] - box[0] + 2 * s) / self.cell) + 1
        ny = math.ceil((box[3] - box[1] + 2 * s) / self.cell) + 1
        self.points = np.zeros((0, 2))
        self.extra = np.zeros((0, 2))
        self.tree: cKDTree | None = None
        self.grid: NDArray[np.intp] | None = None
        if nx * ny <= self.MAX_CELLS:
            self.grid = np.full((nx + 4, ny + 4), -1, dtype=np.intp)  # 2-cell margin
        self.add(np.asarray(placed, dtype=float).reshape(-1, 2))

    def _cells(self, pts: NDArray[np.float64]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        ix = np.floor((pts[:, 0] - self.x0) / self.cell).astype(np.intp) + 2
        iy = np.floor((pts[:, 1] - self.y0) / self.cell).astype(np.intp) + 2
        return ix, iy

    def add(self, pts: NDArray[np.float64]) -> None:
        """Keep these starts too."""
        if not len(pts):
            return
        if self.grid is None:
            self.extra = np.vstack([self.extra, pts])
            self.tree = cKDTree(self.extra)
            return
        n = len(self.points)
        self.points = np.vstack([self.points, pts])
        ix, iy = self._cells(pts)
        w, h = self.grid.shape
        # Starts outside the grown box are farther than s from any candidate: not needed.
        inside = np.flatnonzero((ix >= 2) & (ix < w - 2) & (iy >= 2) & (iy < h - 2))
        flat = ix[inside] * h + iy[inside]
        _, first = np.unique(flat, return_index=True)
        lone = np.zeros(len(inside), dtype=bool)
        lone[first] = True
        lone &= self.grid[ix[inside], iy[inside]] < 0
        rows = inside[lone]
        self.grid[ix[rows], iy[rows]] = n + rows
        shared = inside[~lone]
        if len(shared):
            self.extra = np.vstack([self.extra, pts[shared]])
            self.tree = cKDTree(self.extra)

    def free(self, pts: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Whether each point is at least s from every start kept so far."""
        ok = np.ones(len(pts), dtype=bool)
        if self.tree is not None:
            d, _ = self.tree.query(pts, distance_upper_bound=self.s)
            ok &= d >= self.s
        if self.grid is None or not len(self.points):
            return ok
        ix, iy = self._cells(pts)
        s2 = self.s * self.s
        alive = np.flatnonzero(ok)
        # Nearest cells first (a start in the candidate's own cell is always too close), and
        # only the candidates still free are looked at further: in a crowded region most are
        # settled in the first few cells.
        for dx, dy in _OFFSETS:
            if not len(alive):
                break
            j = self.grid[ix[alive] + dx, iy[alive] + dy]
            near = np.flatnonzero(j >= 0)
            gap2 = np.sum((self.points[j[near]] - pts[alive[near]]) ** 2, axis=1)
            hit = near[gap2 < s2]
            if len(hit):
                ok[alive[hit]] = False
                alive = np.delete(alive, hit)
        return ok


def _thin(cand: NDArray[np.float64], s: float, limit: int) -> NDArray[np.float64]:
    """The candidates, in order, that are s from every earlier kept one (at most ``limit``)."""
    n = len(cand)
    if n == 0:
        return cand
    pairs = cKDTree(cand).query_pairs(s, output_type="ndarray")
    if len(pairs):
        gap2 = np.sum((cand[pairs[:, 0]] - cand[pairs[:, 1]]) ** 2, axis=1)
        pairs = pairs[gap2 < s * s]
    if not len(pairs):
        return cand[:limit]
    lo, hi = np.minimum(pairs[:, 0], pairs[:, 1]), np.maximum(pairs[:, 0], pairs[:, 1])
    order = np.argsort(hi, kind="stable")
    lo, hi = lo[order], hi[order]
    bounds = np.searchsorted(hi, np.arange(n + 1))
    keep = np.zeros(n, dtype=bool)
    kept = 0
    for k in range(n):
        earlier = lo[bounds[k] : bounds[k + 1]]
        if not keep[earlier].any():
            keep[k] = True
            kept += 1
            if kept == limit:
                break
    return cand[keep]


def arrival_zone(tube: Tube, eps_0: float, reach: float) -> shapely.Polygon:
    """Where ``law.arrived`` already holds on ``tube``: in its band, x >= L - eps_0.

    Parameters
    ----------
    tube : Tube
    eps_0 : float
        The arrival tolerance, m.
    reach : float
        How far past the finishing line to draw the (unbounded) zone, m.
    """
    u, n = tube.direction, tube.normal
    w = tube.half_width * n
    a = np.asarray(tube.end, dtype=float) - eps_0 * u
    b = np.asarray(tube.end, dtype=float) + reach * u
    return shapely.Polygon([a - w, b - w, b + w, a + w])


def arrives_at_start(
    points: NDArray[np.float64], tube: Tube | list[Tube], eps_0: float
) -> NDArray[np.bool_]:
    """Whether each start would already count as arrived on its first tube.

    Parameters
    ----------
    points : (M, 2) float
    tube : Tube, or list of M Tubes
        The first tube of each start's route.
    eps_0 : float
        The arrival tolerance (``ControlParams.eps_0``), m.
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if isinstance(tube, Tube):  # one tube for all: broadcast, no per-point lists
        return arrived(pts, tube.start, tube.end, tube.half_width, eps_0)
    p1 = np.array([t.start for t in tube], dtype=float).reshape(-1, 2)
    p2 = np.array([t.end for t in tube], dtype=float).reshape(-1, 2)
    r_t = np.array([t.half_width for t in tube], dtype=float)
    return arrived(pts, p1, p2, r_t, eps_0)


def loop_first(
    airspace: Airspace,
    loop: Sequence[str],
    points: NDArray[np.float64],
    eps_0: float | None = None,
) -> NDArray[np.intp]:
    """Index into ``loop`` of the tube each point joins the loop at (see :func:`loop_route`).

    Parameters
    ----------
    airspace : Airspace
    loop : sequence of str
    points : (M, 2) float
    eps_0 : float, optional
        The arrival tolerance, m. Given, a tube on which a point already counts as arrived
        (in its band at or past its finishing line) is not joined: the point joins the
        nearest of the others, as a UAV there would fly on to the next tube at once.

    Returns
    -------
    (M,) int
    """
    tubes = [airspace.tube(t) for t in loop]
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    geoms = shapely.points(pts)
    dist = np.stack([shapely.distance(t.polygon, geoms) for t in tubes])
    if eps_0 is not None:
        done = np.stack([arrives_at_start(pts, t, eps_0) for t in tubes])
        # Past every finishing line at once cannot happen in a loop of bands; keep them then.
        done &= ~done.all(axis=0)
        dist = np.where(done, np.inf, dist)
    along = np.stack([t.frame(pts)[:, 0] / t.length for t in tubes])
    # Among the nearest bands, prefer the one the UAV is least far along (it has the most of
    # that tube still ahead), so that a UAV at a corner joins the tube that begins there.
    nearest = dist <= dist.min(axis=0) + 1e-9
    return np.asarray(np.argmin(np.where(nearest, along, np.inf), axis=0), dtype=np.intp)


def loop_route(
    airspace: Airspace,
    loop: Sequence[str],
    laps: int,
    start: NDArray[np.float64],
    eps_0: float | None = None,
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
    eps_0 : float, optional
        The arrival tolerance, m: given, a tube the start already counts as arrived on is
        not the first (see :func:`loop_first`), so that no lap begins with a leg done at 0 s.

    Returns
    -------
    tuple of str, of length ``laps * len(loop)``
    """
    first = int(loop_first(airspace, loop, np.asarray(start, dtype=float), eps_0)[0])
    order = [loop[(first + k) % len(loop)] for k in range(len(loop))]
    return tuple(order * laps)
