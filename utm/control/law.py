"""The one implementation of the law and its two public reference views (specification §3, §4)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from utm.control.areas import AREA_LABELS
from utm.control.barriers import V_m, V_t, line_potential
from utm.control.geometry import norm, remove_along, tube_axes
from utm.control.kernel import arrived_rows
from utm.control.params import ControlParams
from utm.control.remedy import AgedPairs, check_period, factor_of
from utm.control.smooth import Array
from utm.control.tube import avoidance_sum, lateral, law_terms, tube_law
from utm.errors import ParameterError


def _rows(name: str, a: ArrayLike, m: int) -> Array:
    """``a`` as (m, 2) floats, broadcasting a single point."""
    out = np.asarray(a, dtype=float)
    if out.shape == (2,):
        out = np.broadcast_to(out, (m, 2))
    if out.shape != (m, 2):
        raise ParameterError(f"{name} must have shape ({m}, 2) or (2,), got {out.shape}")
    return out


def _values(name: str, a: ArrayLike, m: int) -> Array:
    """``a`` as (m,) floats, broadcasting a scalar; all must be > 0 and finite."""
    out = np.asarray(a, dtype=float)
    if out.ndim == 0:
        out = np.broadcast_to(out, (m,))
    if out.shape != (m,):
        raise ParameterError(f"{name} must have shape ({m},) or be a scalar, got {out.shape}")
    if not np.all(np.isfinite(out) & (out > 0)):
        raise ParameterError(f"{name} must be finite and > 0, got {out}")
    return out


def _fleet(
    xi: ArrayLike, v_max: ArrayLike, p_t1: ArrayLike, p_t2: ArrayLike, r_t: ArrayLike
) -> tuple[Array, Array, Array, Array, Array]:
    xi_a = np.asarray(xi, dtype=float)
    if xi_a.ndim != 2 or xi_a.shape[1] != 2:
        raise ParameterError(f"xi must have shape (M, 2), got {xi_a.shape}")
    m = xi_a.shape[0]
    if not np.all(np.isfinite(xi_a)):
        raise ParameterError("xi must be finite")
    p1, p2 = _rows("p_t1", p_t1, m), _rows("p_t2", p_t2, m)
    if np.any(norm(p2 - p1) <= 0):
        raise ParameterError("every tube needs p_t1 != p_t2")
    return xi_a, _values("v_max", v_max, m), p1, p2, _values("r_t", r_t, m)


def _index(name: str, a: ArrayLike | None, m: int) -> NDArray[np.intp]:
    """``a`` as (P,) row indices into M rows (empty for None)."""
    out = np.zeros(0, dtype=np.intp) if a is None else np.asarray(a, dtype=np.intp).reshape(-1)
    if out.size and (out.min() < 0 or out.max() >= m):
        raise ParameterError(f"{name} must index rows of xi")
    return out


def fleet_commands(
    xi: ArrayLike,
    v_max: ArrayLike,
    p_t1: ArrayLike,
    p_t2: ArrayLike,
    r_t: ArrayLike,
    pair_i: ArrayLike,
    xi_j: ArrayLike,
    params: ControlParams,
    period: float | None = None,
    mutual: tuple[ArrayLike, ArrayLike] | None = None,
    aged: AgedPairs | None = None,
) -> tuple[Array, NDArray[np.int_]]:
    """Commands of the general controller, eq. ``control_general``, each UAV in its own tube.

    Parameters
    ----------
    xi : (M, 2) float
        Filtered positions ``p + v / l`` (m), eq. ``FilteredPosition``.
    v_max : (M,) float
        Maximum speeds v_m,i (m/s).
    p_t1, p_t2 : (M, 2) float
        Start and end of the centreline of each UAV's current tube (m).
    r_t : (M,) float
        Half-width of each UAV's current tube (m), > r_s.
    pair_i : (P,) int
        Owner row of each neighbour pair.
    xi_j : (P, 2) float
        The neighbour's filtered position in each pair (pairs beyond r_a + r_s are harmless).
    params : ControlParams
    period : float or None
        None: the paper's continuous-time law as printed. h (s): the same law with the
        discrete-time safety remedy for a control period h (``utm.control.remedy``).
    mutual : (a, b), optional
        (H,) int each: H more pairs of rows, each UAV the other's neighbour (both directions,
        as :func:`mutual_pairs` gives them). The same as listing ``(a, b)``, then ``(b, a)``,
        before the pairs of ``pair_i`` (the same commands bit for bit), with each pair's
        offset and distance computed once.
    aged : AgedPairs, optional
        With ``period``: (P,) each, what is known of each pair's neighbour when its state is
        aged (``utm.control.remedy.AgedPairs``: how far it may truly be from ``xi_j``, and a
        lower bound of the true gap); the remedy then keeps the bound against anywhere it
        may be. None: every xi_j is exact.

    Returns
    -------
    v_c : (M, 2) float
        Velocity commands (m/s), ``|v_c,i| <= v_m,i``.
    area : (M,) int
        ``Area`` of each UAV.
    """
    xi_a, vm, p1, p2, rt = _fleet(xi, v_max, p_t1, p_t2, r_t)
    m = xi_a.shape[0]
    if np.any(rt <= params.r_s):
        raise ParameterError(f"r_t must be > r_s={params.r_s!r} (a tube wider than a UAV)")
    pairs = _index("pair_i", pair_i, m)
    others = np.asarray(xi_j, dtype=float).reshape(-1, 2)
    if pairs.shape[0] != others.shape[0]:
        raise ParameterError(
            f"pair_i and xi_j must have the same length, got {pairs.shape[0]} and {others.shape[0]}"
        )
    a = _index("mutual", None if mutual is None else mutual[0], m)
    b = _index("mutual", None if mutual is None else mutual[1], m)
    if a.shape != b.shape:
        raise ParameterError(f"mutual pairs need as many a as b, got {a.size} and {b.size}")
    geometry, area, terms, width = law_terms(xi_a, vm, p1, p2, rt, a, b, pairs, others, params)
    v_c = terms.v_c
    if period is not None:
        check_period(period, vm, width, params)
        factor = factor_of(v_c, geometry, terms.e, terms.n_t, width, params, period, aged)
        v_c = v_c * factor[:, None]
    return v_c, area


def mutual_pairs(
    xi: ArrayLike,
    radius: float,
    p: ArrayLike | None = None,
    r_d: float = np.inf,
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Every unordered pair (a, b), a != b, with ``|xi_a - xi_b| <= radius`` (k-d tree), once.

    With positions ``p`` and a finite detection radius ``r_d``, only pairs whose positions are
    within r_d are kept. Each pair is listed once; as neighbours they count both ways
    (``fleet_commands(..., mutual=(a, b))``; :func:`neighbour_pairs` lists both directions).
    """
    xi_a = np.asarray(xi, dtype=float)
    if xi_a.shape[0] < 2:
        empty = np.zeros(0, dtype=np.intp)
        return empty, empty
    # An unbalanced, uncompacted tree builds faster; callers rebuild it every step anyway.
    tree = cKDTree(xi_a, balanced_tree=False, compact_nodes=False)
    half = tree.query_pairs(radius, output_type="ndarray").astype(np.intp)
    a, b = half[:, 0], half[:, 1]
    if p is not None and np.isfinite(r_d):
        gap = np.asarray(p, dtype=float)[a] - np.asarray(p, dtype=float)[b]
        seen = gap[:, 0] ** 2 + gap[:, 1] ** 2 <= r_d * r_d
        a, b = a[seen], b[seen]
    return a, b


def neighbour_pairs(
    xi: ArrayLike,
    radius: float,
    p: ArrayLike | None = None,
    r_d: float = np.inf,
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Every ordered pair (i, j), i != j, with ``|xi_i - xi_j| <= radius`` (k-d tree).

    With positions ``p`` and a finite detection radius ``r_d``, only pairs whose positions are
    within r_d are kept (what UAV i can sense). Both directions of each pair are returned, as
    the law takes (owner row, neighbour) pairs; nothing N x N is formed.

    Parameters
    ----------
    xi : (M, 2) float
    radius : float
        Usually r_a + r_s (specification §3, N_m,i), m.
    p : (M, 2) float, optional
    r_d : float

    Returns
    -------
    pair_i, pair_j : (P,) int
    """
    a, b = mutual_pairs(xi, radius, p, r_d)
    return np.concatenate([a, b]), np.concatenate([b, a])


def tube_commands(
    xi: ArrayLike,
    v_max: ArrayLike,
    p_t1: ArrayLike,
    p_t2: ArrayLike,
    r_t: ArrayLike,
    params: ControlParams,
) -> Array:
    """Reference: the basic problem, eq. ``control_highway_dis``, continuous-time law.

    N UAVs all in the tube ``p_t1 -> p_t2`` (half-width r_t), each avoiding every other within
    r_a + r_s.

    Parameters
    ----------
    xi : (N, 2) float
    v_max : (N,) float
    p_t1, p_t2 : (2,) or (N, 2) float
    r_t : float or (N,) float

    Returns
    -------
    (N, 2) float
    """
    xi_a, vm, p1, p2, rt = _fleet(xi, v_max, p_t1, p_t2, r_t)
    _, n, _ = tube_axes(p1, p2)
    pi, pj = neighbour_pairs(xi_a, params.r_a + params.r_s)
    avoid = avoidance_sum(xi_a, pi, xi_a[pj], params)
    return tube_law(xi_a, vm, p1, p2, p2 + rt[:, None] * n, rt, avoid, params)


def general_commands(
    xi: ArrayLike,
    v_max: ArrayLike,
    p_t1: ArrayLike,
    p_t2: ArrayLike,
    r_t: ArrayLike,
    params: ControlParams,
) -> tuple[Array, NDArray[np.str_]]:
    """Reference: the general problem, eq. ``control_general``, continuous-time law.

    Returns
    -------
    commands : (N, 2) float
    areas : (N,) str
        ``"tube"``, ``"extension"``, ``"left_standby"``, ``"right_standby"``,
        ``"left_ready"`` or ``"right_ready"``.
    """
    xi_a = np.asarray(xi, dtype=float)
    pi, pj = neighbour_pairs(xi_a, params.r_a + params.r_s)
    v_c, area = fleet_commands(xi_a, v_max, p_t1, p_t2, r_t, pi, xi_a[pj], params)
    return v_c, AREA_LABELS[area]


def arrived(
    p: ArrayLike, p_t1: ArrayLike, p_t2: ArrayLike, r_t: ArrayLike, eps_0: float
) -> NDArray[np.bool_]:
    """Assumption 4, eq. ``arrivialairway``, on positions p (not xi), within the band.

    True where ``|y| <= r_t`` in the tube frame and the along-axis offset from the finishing
    line ``(p - p_t2) . u`` is ``>= -eps_0``.
    """

    # Contiguous and writable, whatever the caller passed (a broadcast view is read-only):
    # numba compiles one kernel per read-only flag, and each one left to the first call is
    # compiled inside an agent's control loop (tests/test_warm_up.py).
    def c(a: ArrayLike) -> NDArray[np.float64]:
        return np.require(a, dtype=float, requirements=("C", "W"))

    p_a = c(p)
    m = p_a.shape[0]
    p1, p2 = _rows("p_t1", p_t1, m), _rows("p_t2", p_t2, m)
    r = np.broadcast_to(np.asarray(r_t, dtype=float), (m,))
    return np.asarray(arrived_rows(p_a, c(p1), c(p2), c(r), float(eps_0)))


def lyapunov(
    xi: ArrayLike,
    v_max: ArrayLike,
    p_t1: ArrayLike,
    p_t2: ArrayLike,
    r_t: ArrayLike,
    params: ControlParams,
) -> float:
    """V of Section IV-C for the basic problem: ``sum_i V_l,i + V_m,ij / 2 + V_t,i``."""
    xi_a, vm, p1, p2, rt = _fleet(xi, v_max, p_t1, p_t2, r_t)
    _, n, _ = tube_axes(p1, p2)
    xi_l = remove_along(xi_a - p2, p2, p2 + rt[:, None] * n)
    v_l = line_potential(np.linalg.norm(xi_l, axis=-1), params.k1, vm)
    _, e = lateral(xi_a, p1, p2)
    pi, pj = neighbour_pairs(xi_a, params.r_a + params.r_s)
    d = np.linalg.norm(xi_a[pi] - xi_a[pj], axis=-1)
    return float(np.sum(v_l) + 0.5 * np.sum(V_m(d, params)) + np.sum(V_t(e, rt, params)))
