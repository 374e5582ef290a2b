"""Scheduled departures: a UAV enters when its start is clear of others' safety areas."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from utm.report.nearest import nearest_within


def clear_to_enter(
    starts: NDArray[np.float64],
    xi_flying: NDArray[np.float64],
    r_s: float,
    flying_tree: cKDTree | None = None,
) -> NDArray[np.bool_]:
    """Which of K UAVs due to depart may enter now.

    A UAV at rest at its start has xi = start, so its safety area (radius r_s around xi)
    overlaps no other when every flying UAV's xi is at least 2 r_s away. Two candidates
    closer than 2 r_s to each other would conflict on entry: the one listed later waits.

    Parameters
    ----------
    starts : (K, 2) float
        Starts of the candidates, in UAV order, m.
    xi_flying : (F, 2) float
        Filtered positions of the flying UAVs, m.
    r_s : float
        Safety radius, m.
    flying_tree : cKDTree, optional
        A k-d tree on ``xi_flying`` already built (the metrics' tree of the same state).

    Returns
    -------
    (K,) bool
    """
    k = len(starts)
    ok = np.zeros(k, dtype=bool)
    if k == 0:
        return ok
    # Candidates queued at the same start: only the first listed can go (the others have it,
    # at distance 0, before them), so the checks run once per distinct start, on its first.
    first = _first_of_each(starts)
    spots = starts[first]
    go = np.ones(first.size, dtype=bool)
    if len(xi_flying) and flying_tree is not None:
        d, _ = flying_tree.query(spots, k=1)
        go &= d >= 2.0 * r_s
    elif len(xi_flying):
        # Only whether a flying UAV is nearer than 2 r_s matters: a bounded grid query.
        go &= ~(nearest_within(xi_flying, spots, 2.0 * r_s) < 2.0 * r_s)
    if first.size > 1:
        pairs = cKDTree(spots).query_pairs(2.0 * r_s, output_type="ndarray")
        # Any candidate with a conflicting candidate before it waits: a conservative, order-
        # stable rule that needs no loop over candidates.
        go[np.unique(pairs.max(axis=1))] = False
    ok[first] = go
    return ok


def _first_of_each(points: NDArray[np.float64]) -> NDArray[np.intp]:
    """Index of the first row of each distinct row of ``points`` (K, 2), in row order.

    ``np.unique(points, axis=0, return_index=True)`` sorted, at a fifth of its cost: a
    stable lexicographic sort puts each distinct row's first occurrence first in its run.
    """
    order = np.lexsort((points[:, 1], points[:, 0]))
    ranked = points[order]
    starts_run = np.ones(len(points), dtype=bool)
    np.not_equal(ranked[1:], ranked[:-1]).any(axis=1, out=starts_run[1:])
    first = order[starts_run]
    first.sort()
    return first
