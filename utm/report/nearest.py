"""Nearest distances below a bound, on a uniform grid, compiled (numba).

What the metrics and the departure check ask every step: for each point, the distance to the
nearest other point if it is below a bound (a few r_s). A grid of cells a little wider than
the bound answers it with the 3 x 3 cells around each point, in one pass and no tree to build.

The distances are ``sqrt(dx * dx + dy * dy)``, the value a k-d tree reports bit for bit
(``tests/test_sim_fast_paths.py``), and the minimum over the candidates is exact: the square
root is monotonic, so the smallest squared distance gives the smallest distance.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

# Cells are this much wider than the bound, so rounding in the cell index can never put two
# points closer than the bound more than one cell apart.
_CELL_MARGIN = 1.0 + 1e-9


@njit(cache=True, error_model="numpy")
def _nearest_within(ref: FloatArray, query: FloatArray, bound: float, same: bool) -> FloatArray:
    n, q = ref.shape[0], query.shape[0]
    out = np.full(q, np.inf)
    if n == 0 or q == 0:
        return out
    cell = bound * _CELL_MARGIN
    x0, y0 = ref[:, 0].min(), ref[:, 1].min()
    cx = np.floor((ref[:, 0] - x0) / cell).astype(np.int64)
    cy = np.floor((ref[:, 1] - y0) / cell).astype(np.int64)
    nx, ny = cx.max() + 1, cy.max() + 1
    key = cx * ny + cy
    # Any order within a cell will do: the minimum does not depend on the visiting order.
    order = np.argsort(key)
    skey = key[order]
    qx = np.empty(q, np.int64)
    qy = np.empty(q, np.int64)
    for k in range(q):
        qx[k] = math.floor((query[k, 0] - x0) / cell)
        qy[k] = math.floor((query[k, 1] - y0) / cell)
    # Visit the queries in cell order (rows clamped to -1..ny, so no two columns tie): then
    # the first key of each of the three columns around a query never decreases, and one
    # forward pointer per column replaces a binary search per query.
    visit = order if same else np.argsort(qx * (ny + 2) + np.minimum(np.maximum(qy, -1), ny))
    start = np.zeros(3, np.int64)
    for m in range(q):
        k = visit[m]
        px, py = query[k, 0], query[k, 1]
        lo_y, hi_y = max(qy[k] - 1, 0), min(qy[k] + 1, ny - 1)
        best = np.inf
        if lo_y <= hi_y:
            for c in range(3):
                ix = qx[k] - 1 + c
                if ix < 0 or ix > nx - 1:
                    continue
                # The three cells (ix, lo_y..hi_y) are consecutive keys: one scan.
                first, last = ix * ny + lo_y, ix * ny + hi_y
                j = start[c]
                while j < n and skey[j] < first:
                    j += 1
                start[c] = j
                while j < n and skey[j] <= last:
                    r = order[j]
                    j += 1
                    if same and r == k:
                        continue
                    dx, dy = px - ref[r, 0], py - ref[r, 1]
                    d2 = dx * dx + dy * dy
                    if d2 < best:
                        best = d2
        d = math.sqrt(best)
        if d < bound:
            out[k] = d
    return out


def nearest_within(ref: FloatArray, query: FloatArray | None, bound: float) -> FloatArray:
    """Distance from each query point to the nearest ``ref`` point where it is < ``bound``.

    Parameters
    ----------
    ref : (N, 2) float
    query : (Q, 2) float, or None for ``ref`` itself (each point's nearest *other* point)
    bound : float
        Finite, > 0, m.

    Returns
    -------
    (Q,) float
        The exact distance where it is below ``bound``, inf elsewhere.
    """
    if not (np.isfinite(bound) and bound > 0):
        raise ValueError(f"bound must be finite and > 0, got {bound!r}")
    ref = np.ascontiguousarray(ref, dtype=float).reshape(-1, 2)
    same = query is None
    points = ref if query is None else np.ascontiguousarray(query, dtype=float).reshape(-1, 2)
    return np.asarray(_nearest_within(ref, points, float(bound), same))
