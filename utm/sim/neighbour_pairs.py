"""Who avoids whom: neighbour pairs from a k-d tree, never an all-pairs matrix."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from utm.control.law import mutual_pairs as _mutual
from utm.control.law import neighbour_pairs as _pairs


def neighbour_pairs(
    xi: NDArray[np.float64], p: NDArray[np.float64], r_avoid: float, r_d: float
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Ordered pairs (i, j), i != j, that UAV i must avoid (specification §3, N_m,i).

    j is a neighbour of i when their filtered positions are within ``r_avoid`` = r_a + r_s and
    their positions within the detection radius ``r_d`` (what i can sense): the control law's
    own pair search (``utm.control.neighbour_pairs``), with the simulator's argument order.
    """
    return _pairs(xi, r_avoid, p=p, r_d=r_d)


def mutual_pairs(
    xi: NDArray[np.float64], p: NDArray[np.float64], r_avoid: float, r_d: float
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """The pairs of :func:`neighbour_pairs`, each unordered pair once (a, b): each UAV of a
    pair avoids the other (``utm.control.fleet_commands(..., mutual=(a, b))``)."""
    return _mutual(xi, r_avoid, p=p, r_d=r_d)
