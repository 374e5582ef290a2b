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

from utm.control import kernel
from utm.control.areas import helper_table
from utm.control.geometry import norm, remove_along
from utm.control.params import ControlParams
from utm.control.smooth import Array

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
    def of(cls, xi: Array, a: IntArray, b: IntArray, one_i: IntArray, xi_j: Array) -> PairGeometry:
        """Geometry of mutual pairs ``(a, b)`` and one-way pairs ``(one_i, xi_j)``
        (``kernel.pair_pushes``; the pushes are not kept)."""
        f = np.ascontiguousarray
        rows = a.size + one_i.size
        d, u = np.empty(rows), np.empty((rows, 2))
        kernel.pair_geometry(f(xi, dtype=float), f(a), f(b), f(one_i), f(xi_j, dtype=float), d, u)
        return cls(np.concatenate([a, b, one_i]), int(a.size), d, u)

    def directed(self, values: Array, sign: float = 1.0) -> Array:
        """Per-pair ``values`` (H + E, ...) spread to the 2H + E directed pairs.

        A reverse pair gets ``sign * value`` of its mutual pair (-1 for an odd quantity such
        as the unit vector, +1 for the distance).
        """
        h = self.n_mutual
        back = -values[:h] if sign < 0 else values[:h]
        return np.concatenate([values[:h], back, values[h:]])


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


def _pairs(
    xi: Array, a: IntArray, b: IntArray, one_i: IntArray, xi_j: Array, params: ControlParams
) -> tuple[PairGeometry, Array]:
    """The pair geometry and every owner's avoidance sum (M, 2) (``kernel.pair_pushes``)."""
    rows = a.size + one_i.size
    d, u, avoid = np.empty(rows), np.empty((rows, 2)), np.zeros((xi.shape[0], 2))
    kernel.pair_pushes(xi, a, b, one_i, xi_j, kernel.constants(params), d, u, avoid)
    return PairGeometry(np.concatenate([a, b, one_i]), int(a.size), d, u), avoid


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
    xi = np.ascontiguousarray(xi, dtype=float)
    none = np.zeros(0, dtype=np.intp)
    one_i = np.ascontiguousarray(pair_i, dtype=np.intp)
    others = np.ascontiguousarray(np.asarray(xi_j, float).reshape(-1, 2))
    return _pairs(xi, none, none, one_i, others, params)[1]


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


def law_terms(
    xi: Array,
    v_max: Array,
    p_t1: Array,
    p_t2: Array,
    r_t: Array,
    a: IntArray,
    b: IntArray,
    one_i: IntArray,
    xi_j: Array,
    params: ControlParams,
) -> tuple[PairGeometry, NDArray[np.int_], TubeTerms, Array]:
    """The law of eq. ``control_general`` before the remedy, in one compiled pass
    (``kernel.law_step``): areas, active tubes, pair geometry, avoidance, tube law.

    Returns
    -------
    geometry : PairGeometry
    area : (M,) int
    terms : TubeTerms
    half_width : (M,) float
        Of each UAV's active tube.
    """
    m = xi.shape[0]
    rows = a.size + one_i.size
    area = np.empty(m, dtype=np.int_)
    width, e = np.empty(m), np.empty(m)
    d, u = np.empty(rows), np.empty((rows, 2))
    v_c, n_t = np.empty((m, 2)), np.empty((m, 2))
    c = kernel.constants(params)
    f = np.ascontiguousarray
    kernel.law_step(
        f(xi), f(v_max), f(p_t1), f(p_t2), f(r_t), f(a), f(b), f(one_i), f(xi_j),
        c, helper_table(params), area, width, d, u, v_c, e, n_t,
    )  # fmt: skip
    geometry = PairGeometry(np.concatenate([a, b, one_i]), int(a.size), d, u)
    return geometry, area, TubeTerms(v_c, e, n_t), width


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
    Computed by ``kernel.tube_command``, as in the step.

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
    xi = np.ascontiguousarray(xi, dtype=float)
    m = xi.shape[0]

    def rows(x: ArrayLike, shape: tuple[int, ...]) -> Array:
        return np.ascontiguousarray(np.broadcast_to(np.asarray(x, dtype=float), shape))

    v_c, e, n_t = np.empty((m, 2)), np.empty(m), np.empty((m, 2))
    kernel.tube_rows(
        xi, rows(v_max, (m,)), rows(q1, xi.shape), rows(q2, xi.shape), rows(q3, xi.shape),
        rows(half_width, (m,)), rows(avoid, xi.shape), kernel.constants(params), v_c, e, n_t,
    )  # fmt: skip
    return v_c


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
    "avoidance_sum",
    "lateral",
    "law_terms",
    "pair_offsets",
    "scatter_min",
    "tube_law",
]
