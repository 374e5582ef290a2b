"""The law's arithmetic, compiled (numba): one pass over the UAVs and one over the pairs.

This module is where the control law is computed. Everything else in ``utm.control`` is
validation, reference views and array wrappers that call these functions, so there is one
implementation of the law (``fleet_commands``, the simulator, the agents, ``tube_law``,
``avoidance_sum``, the barrier functions ``V_m``, ``dV_m``, ``V_t``, ``dV_t``).

Each function repeats, operation for operation, the NumPy expressions the law was written
in before (the same products, sums and comparisons in the same order, no fused multiply-add,
no fast-math), so the commands are the same bit for bit: ``tests/test_control_fused.py``
holds them against that NumPy law. Scatter-sums add the directed pairs in the order
``a``-owned, ``b``-owned, one-way, as ``np.bincount`` did.

The compiled code is cached on disk (``cache=True``, in the user's cache: ``NUMBA_CACHE_DIR``,
set by ``utm/__init__.py``): the first call in a fresh checkout compiles (a few seconds),
later processes load it.

Constants come as one float array (:func:`constants`), so a new ``ControlParams`` never
triggers a compilation.
"""

from __future__ import annotations

import atexit
import functools
import gc
import math
from typing import Any, Literal

import numpy as np
from numba import njit
from numpy.typing import NDArray

from utm.control.params import ControlParams
from utm.control.smooth import Array

# At interpreter exit the last garbage collection walks every object numba made while loading
# the kernels: about a second, and an agent must stop within one of SIGTERM. None of them
# needs finalising, so they are frozen out of that collection (0.1 s instead of 1.5 s).
atexit.register(gc.freeze)


def _jit(inline: Literal["never", "always"] = "never") -> Any:
    """numba's njit as the law needs it: cached on disk, IEEE division (x / 0 is inf or nan,
    as in NumPy, instead of raising), no fast-math (so no reassociation or fused mul-add)."""
    return njit(cache=True, error_model="numpy", inline=inline)


# Caps a conflict-region barrier term so that its square cannot overflow; sat() brings it
# to v_max anyway.
HUGE = 1.0e150

_COT_67_5 = 1.0 / math.tan(math.radians(67.5))
_SIN_45 = math.sin(math.radians(45.0))

# Indices into the constants array.
R_S, R_A, K1, K2, K3, EPS_M, EPS_T = 0, 1, 2, 3, 4, 5, 6
EPS_S, S_PLAIN, X1, X2, EPS_S2, ARC0, R_AS, TWO_RS = 7, 8, 9, 10, 11, 12, 13, 14
N_CONST = 15


@functools.lru_cache(maxsize=64)
def constants(p: ControlParams) -> Array:
    """The scalars the kernels need, computed once in Python (as the NumPy law did);
    read-only, cached per parameter set."""
    x2 = 1.0 + _COT_67_5 * p.eps_s
    c = np.empty(N_CONST)
    c[R_S], c[R_A], c[K1], c[K2], c[K3] = p.r_s, p.r_a, p.k1, p.k2, p.k3
    c[EPS_M], c[EPS_T], c[EPS_S] = p.eps_m, p.eps_t, p.eps_s
    c[S_PLAIN] = 1.0 + p.eps_s  # beyond it s(x) = 1 exactly
    c[X1], c[X2] = x2 - _SIN_45 * p.eps_s, x2  # knots of s, eq. sat
    c[EPS_S2] = p.eps_s**2
    c[ARC0] = p.eps_s * (1.0 + _COT_67_5)
    c[R_AS] = p.r_a + p.r_s
    c[TWO_RS] = 2.0 * p.r_s
    c.flags.writeable = False
    return c


# ----------------------------------------------------------------- scalar building blocks
@_jit(inline="always")
def _clip01(t: float) -> float:
    """np.clip(t, 0, 1), NaN kept."""
    if t < 0.0:
        return 0.0
    if t > 1.0:
        return 1.0
    return t


@_jit(inline="always")
def sigma(x: float, d1: float, d2: float) -> float:
    """Bump of eq. ``zerofunction``: ``1 - 3 t^2 + 2 t^3``, t = (x - d1) / (d2 - d1) in [0, 1]."""
    t = _clip01((x - d1) / (d2 - d1))
    return 1.0 - t * t * (3.0 - 2.0 * t)


@_jit(inline="always")
def dsigma(x: float, d1: float, d2: float) -> float:
    """d sigma / dx."""
    width = d2 - d1
    t = _clip01((x - d1) / width)
    return 6.0 * t * (t - 1.0) / width


@_jit(inline="always")
def s_gap(x: float, c: Array) -> float:
    """``x - s(x, eps_s)`` without cancellation (smooth.s_gap)."""
    if x <= c[X1]:
        return 0.0
    if x >= c[X2]:
        return x - 1.0
    dx = x - c[X2]
    root = math.sqrt(max(c[EPS_S2] - dx * dx, 0.0))
    return dx + c[ARC0] - root


@_jit(inline="always")
def ds_gap(x: float, c: Array) -> float:
    """d (x - s(x)) / dx = 1 - ds/dx."""
    if x <= c[X1]:
        ds = 1.0
    elif x >= c[X2]:
        ds = 0.0
    else:
        dx = x - c[X2]
        ds = (c[X2] - x) / math.sqrt(max(c[EPS_S2] - dx * dx, 0.0))
    return 1.0 - ds


@_jit(inline="always")
def sat2(x: float, y: float, a: float) -> tuple[float, float]:
    """Eq. ``sat0`` of one vector: (x, y) if its norm <= a, else scaled to norm a."""
    norm = math.sqrt(x * x + y * y)
    if norm > a:
        kappa = a / norm
        return x * kappa, y * kappa
    return x, y


# ----------------------------------------------------------------------------- barriers
@_jit(inline="always")
def _vm_parts(d: float, c: Array) -> tuple[float, float, float, float]:
    """sigma_m, d sigma_m / dd, the V_m denominator ``eps_m d + 2 r_s (x - s(x))`` and its
    derivative, at distance d (x = d / 2 r_s)."""
    x = d / c[TWO_RS]
    # d - 2 r_s: the exact form of 2 r_s (x - 1) where s(x) = 1.
    gap = d - c[TWO_RS] if x >= c[S_PLAIN] else c[TWO_RS] * s_gap(x, c)
    den = c[EPS_M] * d + gap
    dden = c[EPS_M] + ds_gap(x, c)
    sig = sigma(d, c[TWO_RS], c[R_AS])
    dsig = dsigma(d, c[TWO_RS], c[R_AS])
    return sig, dsig, den, dden


@_jit()
def v_m(d: float, c: Array) -> float:
    """Inter-UAV barrier V_m, eq. ``Vmij`` (barriers.V_m)."""
    sig, _, den, _ = _vm_parts(d, c)
    return c[K2] * sig / den if sig > 0.0 else 0.0


@_jit()
def dv_m(d: float, c: Array) -> float:
    """d V_m / dd (<= 0), analytic (barriers.dV_m)."""
    sig, dsig, den, dden = _vm_parts(d, c)
    return c[K2] * (dsig * den - sig * dden) / (den * den) if sig > 0.0 else 0.0


@_jit(inline="always")
def _vt_parts(e: float, r_t: float, c: Array) -> tuple[float, float, float, float]:
    """sigma_t, d sigma_t / de, the V_t denominator and its derivative (barriers._vt_parts)."""
    w = r_t - c[R_S]
    shift = e + c[EPS_T]
    q = w / shift
    g = s_gap(q, c)
    dg = ds_gap(q, c)
    # Where s(q) = 1 the denominator is exactly (r_t - r_s) - e with derivative -1.
    if q >= c[S_PLAIN]:
        den, dden = w - e, -1.0
    else:
        den = w * c[EPS_T] / shift + e * g
        dden = -q * c[EPS_T] / shift + g - e * dg * q / shift
    sig = sigma(r_t - e, c[R_S], c[R_A])
    dsig = -dsigma(r_t - e, c[R_S], c[R_A])
    return sig, dsig, den, dden


@_jit()
def v_t(e: float, r_t: float, c: Array) -> float:
    """Tube barrier V_t of Section IV-A-3 (barriers.V_t)."""
    sig, _, den, _ = _vt_parts(e, r_t, c)
    return c[K3] * sig / den if sig > 0.0 else 0.0


@_jit()
def dv_t(e: float, r_t: float, c: Array) -> float:
    """d V_t / de (>= 0), analytic (barriers.dV_t).

    sigma_t(r_t - e), and so the derivative, is 0 wherever r_t - e >= r_a (rounding is
    monotonic): most UAVs, in the middle of their tube. Only the others are evaluated.
    """
    if not r_t - e < c[R_A]:
        return 0.0
    sig, dsig, den, dden = _vt_parts(e, r_t, c)
    return c[K3] * (dsig * den - sig * dden) / (den * den) if sig > 0.0 else 0.0


@_jit()
def _map1(fn_id: int, x: Array, y: Array, c: Array) -> Array:
    """A barrier function over flat arrays (the NumPy-facing wrappers of barriers.py)."""
    out = np.empty(x.size)
    for k in range(x.size):
        if fn_id == 0:
            out[k] = v_m(x[k], c)
        elif fn_id == 1:
            out[k] = dv_m(x[k], c)
        elif fn_id == 2:
            out[k] = v_t(x[k], y[k], c)
        else:
            out[k] = dv_t(x[k], y[k], c)
    return out


BARRIERS = {"V_m": 0, "dV_m": 1, "V_t": 2, "dV_t": 3}


def barrier(name: str, x: Array, y: Array | None, p: ControlParams) -> Array:
    """``name`` of :data:`BARRIERS` at ``x`` (and ``y`` = r_t for the tube barrier), any shape."""
    x = np.asarray(x, dtype=float)
    if y is None:
        xb, yb = x, x
    else:
        xb, yb = np.broadcast_arrays(x, np.asarray(y, dtype=float))
    flat = np.ascontiguousarray(xb).reshape(-1)
    out = _map1(BARRIERS[name], flat, np.ascontiguousarray(yb).reshape(-1), constants(p))
    return out.reshape(xb.shape)


# ------------------------------------------------------------------------- pair terms
@_jit(inline="always")
def push_of(d: float, c: Array) -> float:
    """Magnitude ``min(-dV_m/dd, HUGE)`` of the avoidance push at distance d > 0 (m/s)."""
    mag = -dv_m(d, c)
    if mag > HUGE:
        mag = HUGE
    return mag


@_jit(inline="always")
def _offset(
    xi: Array, a: np.ndarray, b: np.ndarray, one_i: np.ndarray, xi_j: Array, k: int
) -> tuple[int, float, float, float]:
    """Owner, distance and unit vector (neighbour to owner; 0 where d = 0) of stored pair k:
    mutual pairs ``(a, b)`` first, then one-way pairs ``(one_i, xi_j)``."""
    h = a.size
    if k < h:
        i = a[k]
        wx, wy = xi[i, 0] - xi[b[k], 0], xi[i, 1] - xi[b[k], 1]
    else:
        i = one_i[k - h]
        wx, wy = xi[i, 0] - xi_j[k - h, 0], xi[i, 1] - xi_j[k - h, 1]
    d = math.sqrt(wx * wx + wy * wy)
    if d > 0.0:
        return i, d, wx / d, wy / d
    return i, d, 0.0, 0.0


@_jit()
def pair_geometry(
    xi: Array, a: np.ndarray, b: np.ndarray, one_i: np.ndarray, xi_j: Array, d: Array, u: Array
) -> None:
    """Distances ``d`` (H + E,) and unit vectors ``u`` (H + E, 2) of the pairs, in place."""
    for k in range(a.size + one_i.size):
        _, d[k], u[k, 0], u[k, 1] = _offset(xi, a, b, one_i, xi_j, k)


@_jit()
def pair_pushes(
    xi: Array,
    a: np.ndarray,
    b: np.ndarray,
    one_i: np.ndarray,
    xi_j: Array,
    c: Array,
    d: Array,
    u: Array,
    avoid: Array,
) -> None:
    """Geometry (:func:`pair_geometry`) and avoidance sum of the pairs, in place.

    ``avoid`` (M, 2) += ``b_ij (xi_i - xi_j) = (-dV_m/dd) u_ij`` summed over every owner's
    directed pairs: a-owned, then b-owned (the opposite push), then one-way, the order in
    which ``np.bincount`` added them.
    """
    h = a.size
    push = np.empty((h, 2))
    for k in range(h + one_i.size):
        if k == h:
            _reverse_pushes(a, b, push, avoid)
        i, dk, ux, uy = _offset(xi, a, b, one_i, xi_j, k)
        d[k], u[k, 0], u[k, 1] = dk, ux, uy
        mag = push_of(dk, c) if dk > 0.0 else 0.0
        px, py = ux * mag, uy * mag
        if k < h:
            push[k, 0], push[k, 1] = px, py
        avoid[i, 0] += px
        avoid[i, 1] += py
    if one_i.size == 0:
        _reverse_pushes(a, b, push, avoid)


@_jit(inline="always")
def _reverse_pushes(a: np.ndarray, b: np.ndarray, push: Array, avoid: Array) -> None:
    """Each mutual pair's b-owned direction: the opposite of the a-owned push."""
    for m in range(a.size):
        avoid[b[m], 0] += -push[m, 0]
        avoid[b[m], 1] += -push[m, 1]


# --------------------------------------------------------------------------- UAV terms
@_jit(inline="always")
def _unit2(x: float, y: float) -> tuple[float, float]:
    n = math.sqrt(x * x + y * y)
    if n > 0.0:
        return x / n, y / n
    return 0.0, 0.0


@_jit(inline="always")
def tube_command(
    xx: float,
    xy: float,
    v_max: float,
    q1x: float,
    q1y: float,
    q2x: float,
    q2y: float,
    q3x: float,
    q3y: float,
    width: float,
    ax: float,
    ay: float,
    c: Array,
) -> tuple[float, float, float, float, float]:
    """Eq. ``control_highway_dis`` for one UAV against the tube q1 -> q2 (finishing line
    through q2 and q3), avoidance sum (ax, ay) given.

    ``-sat(A_23 sat(k1 xi_l, v_m) - avoid + c A_12 xi_t, v_m)``; returns the command and
    the lateral state the remedy reads: e = |xi_t| and its unit direction n_t.
    """
    u12x, u12y = _unit2(q1x - q2x, q1y - q2y)
    u23x, u23y = _unit2(q2x - q3x, q2y - q3y)
    rx, ry = xx - q2x, xy - q2y
    s23 = rx * u23x + ry * u23y
    lx, ly = rx - s23 * u23x, ry - s23 * u23y  # xi_l = A_23 (xi - q2)
    s12 = rx * u12x + ry * u12y
    tx, ty = rx - s12 * u12x, ry - s12 * u12y  # xi_t = A_12 (xi - q2)
    sx, sy = sat2(c[K1] * lx, c[K1] * ly, v_max)
    s23 = sx * u23x + sy * u23y
    linex, liney = sx - s23 * u23x, sy - s23 * u23y
    e = math.sqrt(tx * tx + ty * ty)
    if e > 0.0:
        ntx, nty = tx / e, ty / e
        # c_i A_12 xi_t = (dV_t/de) xi_t / e; A_12 xi_t = xi_t since A_12 is a projector.
        mag = dv_t(e, width, c)
        if mag > HUGE:
            mag = HUGE
    else:
        ntx, nty, mag = 0.0, 0.0, 0.0
    vx, vy = sat2(linex - ax + ntx * mag, liney - ay + nty * mag, v_max)
    return -vx, -vy, e, ntx, nty


@_jit()
def tube_rows(
    xi: Array,
    v_max: Array,
    q1: Array,
    q2: Array,
    q3: Array,
    width: Array,
    avoid: Array,
    c: Array,
    v_c: Array,
    e: Array,
    n_t: Array,
) -> None:
    """:func:`tube_command` of every row, in place (``tube.tube_law``)."""
    for i in range(xi.shape[0]):
        v_c[i, 0], v_c[i, 1], e[i], n_t[i, 0], n_t[i, 1] = tube_command(
            xi[i, 0], xi[i, 1], v_max[i], q1[i, 0], q1[i, 1], q2[i, 0], q2[i, 1],
            q3[i, 0], q3[i, 1], width[i], avoid[i, 0], avoid[i, 1], c,
        )  # fmt: skip


# Area values (utm.control.areas.Area).
TUBE, EXTENSION, LEFT_STANDBY, RIGHT_STANDBY, LEFT_READY, RIGHT_READY = 0, 1, 2, 3, 4, 5


@_jit(inline="always")
def area_of(x: float, y: float, length: float, r_t: float) -> int:
    """Area of tube-frame point (x, y) (areas.areas_of)."""
    if y > r_t and x > 0:
        return LEFT_STANDBY
    if y < -r_t and x > 0:
        return RIGHT_STANDBY
    if y > r_t:
        return LEFT_READY
    if y < -r_t:
        return RIGHT_READY
    if x > 0 and x <= length:
        return TUBE
    return EXTENSION


@_jit(inline="always")
def _axes(p1: Array, p2: Array, i: int) -> tuple[float, float, float, float, float]:
    """Unit direction, unit left normal and length of row i's tube (geometry.tube_axes)."""
    dx, dy = p2[i, 0] - p1[i, 0], p2[i, 1] - p1[i, 1]
    length = math.sqrt(dx * dx + dy * dy)
    ux, uy = (dx / length, dy / length) if length > 0.0 else (0.0, 0.0)
    nx, ny = -uy, ux  # left normal
    return ux, uy, nx, ny, length


@_jit(inline="always")
def _helper(
    k: int, p1: Array, r_t: Array, table: Array, tubes: Array, i: int,
    axes: tuple[float, float, float, float, float],
) -> None:  # fmt: skip
    """Row i's active tube for area k into ``tubes[i]``: q1, q2, q3 (world) and half-width.

    ``table`` (6, 7, 3): each area's tube-frame x1, y1, x2, y2, x3, y3 and half-width as
    ``a L + b r_t + c`` (areas.helper_table); ``axes``: :func:`_axes` of row i.
    """
    ux, uy, nx, ny, length = axes
    for j in range(7):
        val = table[k, j, 0] * length + table[k, j, 1] * r_t[i] + table[k, j, 2]
        if j == 6 or j % 2 == 0:
            tubes[i, j] = val
        else:
            along = tubes[i, j - 1]
            tubes[i, j - 1] = p1[i, 0] + along * ux + val * nx
            tubes[i, j] = p1[i, 1] + along * uy + val * ny


@_jit()
def classify_rows(
    xi: Array, p1: Array, p2: Array, r_t: Array, table: Array, area: np.ndarray, tubes: Array
) -> None:
    """Area (areas.classify) and, if ``tubes`` has M rows, active tube (areas.active_tube) of
    every row, in place; ``tubes`` (M, 7): q1, q2, q3 and the half-width."""
    for i in range(xi.shape[0]):
        axes = _axes(p1, p2, i)
        ux, uy, nx, ny, length = axes
        rx, ry = xi[i, 0] - p1[i, 0], xi[i, 1] - p1[i, 1]
        k = area_of(rx * ux + ry * uy, rx * nx + ry * ny, length, r_t[i])
        area[i] = k
        if tubes.shape[0]:
            _helper(k, p1, r_t, table, tubes, i, axes)


@_jit()
def helper_rows(
    area: np.ndarray, p1: Array, p2: Array, r_t: Array, table: Array, tubes: Array
) -> None:
    """Active tube of every row for the given areas, in place (areas.active_tube)."""
    for i in range(area.shape[0]):
        _helper(area[i], p1, r_t, table, tubes, i, _axes(p1, p2, i))


@_jit()
def law_step(
    xi: Array,
    v_max: Array,
    p1: Array,
    p2: Array,
    r_t: Array,
    a: np.ndarray,
    b: np.ndarray,
    one_i: np.ndarray,
    xi_j: Array,
    c: Array,
    table: Array,
    area: np.ndarray,
    width: Array,
    d: Array,
    u: Array,
    v_c: Array,
    e: Array,
    n_t: Array,
) -> None:
    """The law of eq. ``control_general`` for M UAVs, in place (``law.fleet_commands``).

    Classification and active tube per UAV, the pair geometry and avoidance sum, then the
    tube law: ``area`` (M,), ``width`` (M,) the active tube's half-width, ``d`` and ``u``
    the pair geometry (:func:`pair_pushes`), ``v_c`` (M, 2), and the lateral state ``e``,
    ``n_t`` the remedy reads.
    """
    m = xi.shape[0]
    tubes = np.empty((m, 7))
    classify_rows(xi, p1, p2, r_t, table, area, tubes)
    avoid = np.zeros((m, 2))
    pair_pushes(xi, a, b, one_i, xi_j, c, d, u, avoid)
    for i in range(m):
        width[i] = tubes[i, 6]
        v_c[i, 0], v_c[i, 1], e[i], n_t[i, 0], n_t[i, 1] = tube_command(
            xi[i, 0], xi[i, 1], v_max[i], tubes[i, 0], tubes[i, 1], tubes[i, 2],
            tubes[i, 3], tubes[i, 4], tubes[i, 5], width[i], avoid[i, 0], avoid[i, 1], c,
        )  # fmt: skip


@_jit()
def arrived_rows(p: Array, p1: Array, p2: Array, r_t: Array, eps_0: float) -> NDArray[np.bool_]:
    """Assumption 4 per row (``utm.control.law.arrived``): ``|y| <= r_t`` and ``x - L >=
    -eps_0`` for p in its tube's frame, the frame computed as ``to_tube_frame`` does."""
    m = p.shape[0]
    out = np.zeros(m, np.bool_)
    for i in range(m):
        ux, uy, nx, ny, length = _axes(p1, p2, i)
        rx, ry = p[i, 0] - p1[i, 0], p[i, 1] - p1[i, 1]
        x = rx * ux + ry * uy
        y = rx * nx + ry * ny
        out[i] = abs(y) <= r_t[i] and x - length >= -eps_0
    return out


def warm_up(law_only: bool = False) -> None:
    """Compile (or load from the on-disk cache) every kernel the simulator and agents call;
    ``law_only``: only what an agent's or a host's control step calls (the law, arrivals,
    and the departures' clearance, ``utm.sim.departures.clear_to_enter``). Anything left
    out is compiled, or loaded, inside the control loop at its first call: with a cold
    cache (a fresh checkout) seconds of skipped steps."""
    from utm.control import ControlParams, fleet_commands
    from utm.control.areas import active_tube, classify
    from utm.control.barriers import V_m, V_t, dV_m, dV_t
    from utm.control.law import arrived
    from utm.report.nearest import nearest_within

    p = ControlParams.for_scale(2.0, 5.0, 10.0)
    xi = np.array([[0.0, 0.0], [3.0, 0.5], [6.0, -0.5]])
    p1, p2 = np.array([-10.0, 0.0]), np.array([10.0, 0.0])
    walls = (np.array([0]), np.array([[1.0, 1.0]]))
    for period in (None, 0.05):
        fleet_commands(xi, 10.0, p1, p2, 5.0, *walls, p, period=period,
                       mutual=(np.array([0]), np.array([1])))  # fmt: skip
    arrived(xi, p1, p2, 5.0, 0.1)
    nearest_within(xi, xi[:1], 4.0)  # clear_to_enter: flying UAVs near the starts due
    if law_only:
        return
    area = classify(xi, p1, p2, 5.0)
    active_tube(area, p1, p2, 5.0, p)
    for f in (V_m, dV_m):
        f(np.array([1.0, 6.0]), p)
    for g in (V_t, dV_t):
        g(np.array([1.0, 4.0]), 5.0, p)
    nearest_within(xi, None, 8.0)
    from utm.report.metrics import MetricsAccumulator

    m = len(xi)
    MetricsAccumulator(m, 2.0, control_period_s=0.05).update(
        0.0, xi, xi, np.ones(m, bool), np.tile(p1, (m, 1)), np.tile(p2, (m, 1)),
        np.full(m, 5.0), np.zeros(m, np.int64),
    )  # fmt: skip
