"""The tube controller of the basic problem, eq. ``control_highway_dis``, vectorised.

Neighbours come as flat pair arrays (owner row ``pair_i``, neighbour filtered position
``xi_j``): the law needs no identities, only positions (the paper's "no ID required").
Mutual pairs (two UAVs of the same fleet, each the other's neighbour) can also be given once,
as ``(a, b)`` row pairs: :class:`PairGeometry` then computes each offset, distance and unit
vector once for both directions, and the avoidance sum and the remedy read them from there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from utm.control.barriers import dV_m, dV_t
from utm.control.geometry import norm, remove_along, remove_unit, unit
from utm.control.params import ControlParams
from utm.control.smooth import Array, sat

# Caps a conflict-region barrier term so that its square cannot overflow; sat() brings it
# to v_max anyway.
_HUGE = 1.0e150

IntArray = NDArray[np.intp]


@dataclass(frozen=True)
class PairGeometry:
    """Offsets of the neighbour pairs of M owners, computed once per step.

    The directed pairs are, in this order: ``(a[k], b[k])`` for the H mutual pairs, their
    reverses ``(b[k], a[k])``, then the E one-way pairs ``(one_i[k], xi_j[k])`` (a neighbour
    that is not an owner row: another fleet's UAV, a junction wall point). Each mutual pair's
    geometry is stored once: the reverse has the opposite offset and unit vector and the same
    distance, exactly (IEEE negation is exact).

    Attributes
    ----------
    owner : (2H + E,) int
        Owner row of each directed pair.
    n_mutual : int
        H.
    d : (H + E,) float
        ``|xi_i - xi_j|`` of the mutual pairs (a-owned direction), then of the one-way pairs.
    u : (H + E, 2) float
        Unit vector from neighbour to owner, ``(xi_i - xi_j) / d`` (0 where d = 0), same rows.
    """

    owner: IntArray
    n_mutual: int
    d: Array
    u: Array

    @classmethod
    def of(
        cls,
        xi: Array,
        a: IntArray,
        b: IntArray,
        one_i: IntArray,
        xi_j: Array,
    ) -> PairGeometry:
        """Geometry of mutual pairs ``(a, b)`` and one-way pairs ``(one_i, xi_j)``."""
        w = xi[a] - xi[b]
        if one_i.size:
            w = np.concatenate([w, xi[one_i] - xi_j])
        d = norm(w)
        u = np.divide(w, d[:, None], out=np.zeros_like(w), where=d[:, None] > 0)
        return cls(np.concatenate([a, b, one_i]), int(a.size), d, u)

    def directed(self, values: Array, sign: float = 1.0) -> Array:
        """Per-pair ``values`` (H + E, ...) spread to the 2H + E directed pairs.

        A reverse pair gets ``sign * value`` of its mutual pair (-1 for an odd quantity such
        as the unit vector, +1 for the distance).
        """
        h = self.n_mutual
        back = -values[:h] if sign < 0 else values[:h]
        return np.concatenate([values[:h], back, values[h:]])

    def scatter_sum(self, push: Array, m: int) -> Array:
        """``sum`` over each owner's directed pairs of an odd per-pair vector ``push`` (H + E, 2).

        ``np.bincount`` adds in pair order, as ``np.add.at`` does, so the sums are the same
        bit for bit.
        """
        out = np.zeros((m, 2))
        for k in (0, 1):
            out[:, k] = np.bincount(self.owner, self.directed(push[:, k], -1.0), minlength=m)
        return out


def scatter_min(factor: Array, rows: IntArray, values: Array) -> None:
    """``factor[r] = min(factor[r], min of values at r)`` in place: the tightest one wins.

    ``np.minimum.at`` semantics, by a stable sort of ``rows`` and ``np.minimum.reduceat``.
    """
    if rows.size == 0:
        return
    order = np.argsort(rows, kind="stable")
    srt = rows[order]
    first = np.flatnonzero(np.concatenate([[True], srt[1:] != srt[:-1]]))
    tightest = np.minimum.reduceat(values[order], first)
    owners = srt[first]
    factor[owners] = np.minimum(factor[owners], tightest)


def avoidance_push(pairs: PairGeometry, params: ControlParams) -> Array:
    """``b_ij (xi_i - xi_j)`` of each stored pair (H + E, 2), m/s (odd: the reverse is -push).

    ``b_ij xi_m,ij = (-dV_m/dd) * xi_m,ij / d``: the unit vector keeps the product finite.
    """
    d = pairs.d
    mag = np.minimum(-dV_m(d, params), _HUGE)
    return pairs.u * np.where(d > 0, mag, 0.0)[:, None]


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
    none = np.zeros(0, dtype=np.intp)
    pairs = PairGeometry.of(
        xi, none, none, np.asarray(pair_i, dtype=np.intp), np.asarray(xi_j, float).reshape(-1, 2)
    )
    return pairs.scatter_sum(avoidance_push(pairs, params), xi.shape[0])


@dataclass(frozen=True)
class TubeTerms:
    """The law's command and the lateral state it used (the remedy reads the latter).

    Attributes
    ----------
    v_c : (M, 2) float
        Commands, each of norm <= v_max.
    e : (M,) float
        ``|xi_t,i|``, the lateral offset from the active tube's centreline, m.
    n_t : (M, 2) float
        ``xi_t,i / e`` (0 where e = 0).
    """

    v_c: Array
    e: Array
    n_t: Array


def tube_terms(
    xi: Array,
    v_max: Array,
    q2: Array,
    u12: Array,
    u23: Array,
    half_width: Array,
    avoid: Array,
    params: ControlParams,
) -> TubeTerms:
    """:func:`tube_law` with the unit vectors ``u12 = unit(q1 - q2)``, ``u23 = unit(q2 - q3)``
    given, keeping the lateral state for the remedy."""
    rel = xi - q2
    xi_l = remove_unit(rel, u23)
    xi_t = remove_unit(rel, u12)
    line = remove_unit(sat(params.k1 * xi_l, v_max), u23)
    e = norm(xi_t)
    n_t = np.divide(xi_t, e[:, None], out=np.zeros_like(xi_t), where=e[:, None] > 0)
    # c_i A_12 xi_t,i = (dV_t/de) xi_t,i / e; A_12 xi_t = xi_t since A_12 is a projector.
    mag = np.minimum(dV_t(e, half_width, params), _HUGE)
    keep = n_t * np.where(e > 0, mag, 0.0)[:, None]
    return TubeTerms(-sat(line - avoid + keep, v_max), e, n_t)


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
    q1, q2, q3 = (np.broadcast_to(np.asarray(q, dtype=float), xi.shape) for q in (q1, q2, q3))
    v_max = np.broadcast_to(np.asarray(v_max, dtype=float), xi.shape[:-1])
    width = np.broadcast_to(np.asarray(half_width, dtype=float), xi.shape[:-1])
    avoid = np.asarray(avoid, dtype=float)
    return tube_terms(xi, v_max, q2, unit(q1 - q2), unit(q2 - q3), width, avoid, params).v_c


def lateral(xi: ArrayLike, q1: ArrayLike, q2: ArrayLike) -> tuple[Array, Array]:
    """Lateral offset ``xi_t,i = A_t12 (xi_i - q2)`` and its norm e (m), per row."""
    xi_t = remove_along(np.asarray(xi, dtype=float) - np.asarray(q2, dtype=float), q1, q2)
    return xi_t, norm(xi_t)


def pair_offsets(xi: ArrayLike, pair_i: NDArray[np.intp], xi_j: ArrayLike) -> tuple[Array, Array]:
    """``xi_j - xi_i`` per pair (P, 2) and its norm (P,)."""
    w = np.asarray(xi_j, dtype=float).reshape(-1, 2) - np.asarray(xi, dtype=float)[pair_i]
    return w, norm(w)


__all__ = [
    "PairGeometry",
    "TubeTerms",
    "avoidance_push",
    "avoidance_sum",
    "lateral",
    "pair_offsets",
    "scatter_min",
    "tube_law",
    "tube_terms",
]
