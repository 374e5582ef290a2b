"""Who avoids whom: neighbour pairs from a k-d tree, never an all-pairs matrix."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree


def neighbour_pairs(
    xi: NDArray[np.float64], p: NDArray[np.float64], r_avoid: float, r_d: float
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Ordered pairs (i, j), i != j, that UAV i must avoid (SPEC section 3, N_m,i).

    j is a neighbour of i when their filtered positions are within ``r_avoid`` = r_a + r_s and
    their positions within the detection radius ``r_d`` (what i can sense). Both directions
    of each pair are returned, as the law takes (owner row, neighbour) pairs.

    Parameters
    ----------
    xi, p : (M, 2) float
        Filtered positions and positions of the M flying UAVs, m.
    r_avoid, r_d : float
        Radii, m.

    Returns
    -------
    pair_i, pair_j : (P,) int
        Row of the owner and of its neighbour.
    """
    if len(xi) < 2:
        empty = np.empty(0, dtype=np.intp)
        return empty, empty
    # An unbalanced, uncompacted tree builds faster; it is rebuilt every step anyway.
    tree = cKDTree(xi, balanced_tree=False, compact_nodes=False)
    pairs = tree.query_pairs(r_avoid, output_type="ndarray")
    a, b = pairs[:, 0], pairs[:, 1]
    if np.isfinite(r_d):
        gap = p[a] - p[b]
        seen = gap[:, 0] ** 2 + gap[:, 1] ** 2 <= r_d * r_d
        a, b = a[seen], b[seen]
    return np.concatenate([a, b]), np.concatenate([b, a])
