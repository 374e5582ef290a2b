"""The tube controller of the basic problem, eq. ``control_highway_dis``, vectorised.

Neighbours come as flat pair arrays (owner row ``pair_i``, neighbour filtered position
``xi_j``): the law needs no identities, only positions (the paper's "no ID required").
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from utm.control.barriers import dV_m, dV_t
from utm.control.geometry import remove_along, unit
from utm.control.params import ControlParams
from utm.control.smooth import Array, sat

# Caps a conflict-region barrier term so that its square cannot overflow; sat() brings it
# to v_max anyway.
_HUGE = 1.0e150


def avoidance_sum(
    xi: ArrayLike, pair_i: ArrayLike, xi_j: ArrayLike, params: ControlParams
) -> Array:
    """``sum_{j in N_m,i} b_ij (xi_i - xi_j)`` for every owner row i (m/s), eq. ``control_mul``.

    Parameters
    ----------
    xi : (M, 2) float
        Filtered positions of the owners.
    pair_i : (P,) int
        Owner row of each pair.
    xi_j : (P, 2) float
        Filtered position of the neighbour in each pair. Pairs farther than r_a + r_s
        contribute nothing; a neighbour at exactly the owner's position has no direction and
        contributes nothing either.

    Returns
    -------
    (M, 2) float
    """
    xi = np.asarray(xi, dtype=float)
    pair_i = np.asarray(pair_i, dtype=np.intp)
    w = xi[pair_i] - np.asarray(xi_j, dtype=float).reshape(-1, 2)
    d = np.linalg.norm(w, axis=-1)
    # b_ij xi_m,ij = (-dV_m/dd) * xi_m,ij / d: the unit vector keeps the product finite.
    mag = np.minimum(-dV_m(d, params), _HUGE)
    push = unit(w) * np.where(d > 0, mag, 0.0)[:, None]
    out = np.zeros_like(xi)
    np.add.at(out, pair_i, push)
    return out


def tube_law(
    xi: ArrayLike,
    v_max: ArrayLike,
    q1: ArrayLike,
    q2: ArrayLike,
    q3: ArrayLike,
    half_width: ArrayLike,
    avoid: ArrayLike,
    params: ControlParams,
) -> Array:
    """``v_T,i = -sat(A_23 sat(k1 xi_l,i, v_m,i) - avoid_i + c_i A_12 xi_t,i, v_m,i)``.

    Eq. ``control_highway_dis`` against the tube ``q1 -> q2`` of half-width ``half_width`` whose
    finishing line passes through q2 and q3: line approaching uses ``A_t23 = A(q2, q3)``, tube
    keeping ``A_t12 = A(q1, q2)`` (the helper tubes of eq. ``vsrl``..``vrtr`` the same way).

    Parameters
    ----------
    xi : (M, 2) float
    v_max : (M,) float
    q1, q2, q3 : (M, 2) float
    half_width : (M,) float
    avoid : (M, 2) float
        ``avoidance_sum`` for these rows.

    Returns
    -------
    (M, 2) float
        Velocity commands, each of norm <= v_max.
    """
    xi = np.asarray(xi, dtype=float)
    v_max = np.broadcast_to(np.asarray(v_max, dtype=float), xi.shape[:-1])
    rel = xi - np.asarray(q2, dtype=float)
    xi_l = remove_along(rel, q2, q3)
    xi_t = remove_along(rel, q1, q2)
    line = remove_along(sat(params.k1 * xi_l, v_max), q2, q3)
    e = np.linalg.norm(xi_t, axis=-1)
    # c_i A_12 xi_t,i = (dV_t/de) xi_t,i / e; A_12 xi_t = xi_t since A_12 is a projector.
    mag = np.minimum(dV_t(e, half_width, params), _HUGE)
    keep = unit(xi_t) * np.where(e > 0, mag, 0.0)[:, None]
    return -sat(line - np.asarray(avoid, dtype=float) + keep, v_max)


def lateral(xi: ArrayLike, q1: ArrayLike, q2: ArrayLike) -> tuple[Array, Array]:
    """Lateral offset ``xi_t,i = A_t12 (xi_i - q2)`` and its norm e (m), per row."""
    xi_t = remove_along(np.asarray(xi, dtype=float) - np.asarray(q2, dtype=float), q1, q2)
    return xi_t, np.linalg.norm(xi_t, axis=-1)


def pair_offsets(xi: ArrayLike, pair_i: NDArray[np.intp], xi_j: ArrayLike) -> tuple[Array, Array]:
    """``xi_j - xi_i`` per pair (P, 2) and its norm (P,)."""
    w = np.asarray(xi_j, dtype=float).reshape(-1, 2) - np.asarray(xi, dtype=float)[pair_i]
    return w, np.linalg.norm(w, axis=-1)
