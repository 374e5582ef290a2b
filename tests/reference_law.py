"""The law's building blocks as they were written in NumPy before the compiled kernel.

Kept only as a reference: ``tests/test_control_fused.py`` holds ``utm.control.kernel`` (the one
implementation the law runs) against these, bit for bit.
"""

# ruff: noqa: N802
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from utm.control.areas import Area, helper_table
from utm.control.geometry import to_tube_frame, tube_axes
from utm.control.params import ControlParams
from utm.control.smooth import Array, ds_gap, dsigma, s_gap, sigma


def _vm_parts(d: Array, p: ControlParams) -> tuple[Array, Array, Array, Array]:
    """sigma_m, d sigma_m / dd, the V_m denominator and its derivative, at distances d."""
    two_rs = 2.0 * p.r_s
    x = d / two_rs
    far = d - two_rs  # exact form of 2 r_s (x - 1) where s(x) = 1
    gap = np.where(x >= 1.0 + p.eps_s, far, two_rs * s_gap(x, p.eps_s))
    den = p.eps_m * d + gap
    dden = p.eps_m + ds_gap(x, p.eps_s)
    sig = sigma(d, two_rs, p.r_a + p.r_s)
    dsig = dsigma(d, two_rs, p.r_a + p.r_s)
    return sig, dsig, den, dden


def V_m(d: ArrayLike, p: ControlParams) -> Array:
    """Inter-UAV barrier, eq. ``Vmij``, at filtered distance ``d = |xi_i - xi_j|`` (m).

    Returns ``k2 sigma(d, 2 r_s, r_a + r_s) / ((1 + eps_m) d - 2 r_s s(d / (2 r_s), eps_s))``
    (units of k2 per m); ``inf`` at d = 0.
    """
    d = np.asarray(d, dtype=float)
    sig, _, den, _ = _vm_parts(d, p)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(sig > 0.0, p.k2 * sig / den, 0.0)


def dV_m(d: ArrayLike, p: ControlParams) -> Array:
    """d V_m / dd (<= 0), analytic; ``-inf`` at d = 0."""
    d = np.asarray(d, dtype=float)
    sig, dsig, den, dden = _vm_parts(d, p)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        val = p.k2 * (dsig * den - sig * dden) / den**2
    return np.where(sig > 0.0, val, 0.0)


def _vt_parts(e: Array, r_t: Array, p: ControlParams) -> tuple[Array, Array, Array, Array]:
    """sigma_t, d sigma_t / de, the V_t denominator and its derivative, at lateral offsets e."""
    w = r_t - p.r_s
    shift = e + p.eps_t
    q = w / shift
    g = s_gap(q, p.eps_s)
    dg = ds_gap(q, p.eps_s)
    # Where s(q) = 1 the denominator is exactly (r_t - r_s) - e with derivative -1.
    plain = q >= 1.0 + p.eps_s
    den = np.where(plain, w - e, w * p.eps_t / shift + e * g)
    dden = np.where(plain, -1.0, -q * p.eps_t / shift + g - e * dg * q / shift)
    sig = sigma(r_t - e, p.r_s, p.r_a)
    dsig = -dsigma(r_t - e, p.r_s, p.r_a)
    return sig, dsig, den, dden


def V_t(e: ArrayLike, r_t: ArrayLike, p: ControlParams) -> Array:
    """Tube barrier of Section IV-A-3 at lateral offset ``e = |xi_t,i|`` (m), half-width r_t.

    ``k3 sigma(r_t - e, r_s, r_a) / ((r_t - r_s) - e s((r_t - r_s) / (e + eps_t), eps_s))``.
    """
    e = np.asarray(e, dtype=float)
    sig, _, den, _ = _vt_parts(e, np.asarray(r_t, dtype=float), p)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(sig > 0.0, p.k3 * sig / den, 0.0)


def dV_t(e: ArrayLike, r_t: ArrayLike, p: ControlParams) -> Array:
    """d V_t / de (>= 0), analytic."""
    e = np.asarray(e, dtype=float)
    r_t = np.broadcast_to(np.asarray(r_t, dtype=float), e.shape)
    # sigma_t(r_t - e) is 0, and so the derivative, wherever r_t - e >= r_a (rounding is
    # monotonic): most UAVs, in the middle of their tube. Only the others are evaluated.
    live = r_t - e < p.r_a
    if e.ndim == 1 and not live.all():
        out = np.zeros(e.shape)
        if live.any():
            out[live] = _dV_t(e[live], r_t[live], p)
        return out
    return _dV_t(e, r_t, p)


def _dV_t(e: Array, r_t: Array, p: ControlParams) -> Array:
    sig, dsig, den, dden = _vt_parts(e, r_t, p)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        val = p.k3 * (dsig * den - sig * dden) / den**2
    return np.where(sig > 0.0, val, 0.0)


def classify(xi: ArrayLike, p_t1: ArrayLike, p_t2: ArrayLike, r_t: ArrayLike) -> NDArray[np.int_]:
    """Area of each filtered position ``xi`` (M, 2) with respect to its own tube.

    Uses this project's reading of the paper's conditions (specification §4): Ready is x <= 0
    beside the band (the paper prints "Standby"), Extension is ``(x <= 0 or x > L)`` in the band
    (the paper prints "and").

    Returns
    -------
    (M,) int
        ``Area`` values.
    """
    q = to_tube_frame(xi, p_t1, p_t2)
    _, _, length = tube_axes(p_t1, p_t2)
    return areas_of(q[..., 0], q[..., 1], length, np.asarray(r_t, dtype=float))


def areas_of(x: Array, y: Array, length: Array, r_t: Array) -> NDArray[np.int_]:
    """:func:`classify` from tube-frame coordinates (x, y) and the tubes' lengths."""
    return np.select(
        [
            (y > r_t) & (x > 0),
            (y < -r_t) & (x > 0),
            y > r_t,
            y < -r_t,
            (x > 0) & (x <= length),
        ],
        [Area.LEFT_STANDBY, Area.RIGHT_STANDBY, Area.LEFT_READY, Area.RIGHT_READY, Area.TUBE],
        default=Area.EXTENSION,
    ).astype(np.int_)


def active_tube(
    area: ArrayLike, p_t1: ArrayLike, p_t2: ArrayLike, r_t: ArrayLike, params: ControlParams
) -> tuple[Array, Array, Array, Array]:
    """The virtual tube each UAV's controller runs against, eq. ``control_general``.

    In the tube and its extension it is the tube itself, with finishing-line point
    ``p_t3 = p_t2 + r_t n``; in the other areas the helper tube of Section V-C, given in the
    tube frame and mirrored in y on the right:

    - LS2R (standby): ``(L, r_t + r_sr) -> (-r_b, r_t + r_sr)``, third point ``(-r_b, r_t)``,
      half-width r_sr, eq. ``vsrl``/``vsrr``;
    - LR2T (ready): ``(-r_rt, r_t + r_rt) -> (-r_rt, r_t - r_b)``, third point
      ``(0, r_t - r_b)``, half-width r_rt, eq. ``vrtl``/``vrtr``.

    Returns
    -------
    q1, q2, q3 : (M, 2) float
        Centreline start, centreline end and finishing-line point, world frame.
    half_width : (M,) float
    """
    area = np.asarray(area, dtype=np.intp)
    r_t = np.broadcast_to(np.asarray(r_t, dtype=float), area.shape)
    u, n, length = tube_axes(p_t1, p_t2)
    return _helper_tubes(area, np.asarray(p_t1, dtype=float), u, n, length, r_t, params)


def _helper_tubes(
    area: NDArray[np.int_],
    origin: Array,
    u: Array,
    n: Array,
    length: Array,
    r_t: Array,
    params: ControlParams,
) -> tuple[Array, Array, Array, Array]:
    """:func:`active_tube` from the tube axes."""
    coeff = helper_table(params)[area]  # (M, 7, 3): coefficients of L, r_t and 1
    vals = coeff[..., 0] * length[..., None] + coeff[..., 1] * r_t[..., None] + coeff[..., 2]

    def world(k: int) -> Array:
        return origin + vals[..., k, None] * u + vals[..., k + 1, None] * n

    return world(0), world(2), world(4), vals[..., 6]


def arrived(
    p: ArrayLike, p_t1: ArrayLike, p_t2: ArrayLike, r_t: ArrayLike, eps_0: float
) -> NDArray[np.bool_]:
    """Assumption 4 (``utm.control.law.arrived``) as written in NumPy before the kernel."""
    p_a = np.asarray(p, dtype=float)
    m = p_a.shape[0]
    p1 = np.broadcast_to(np.asarray(p_t1, dtype=float), (m, 2))
    p2 = np.broadcast_to(np.asarray(p_t2, dtype=float), (m, 2))
    q = to_tube_frame(p_a, p1, p2)
    _, _, length = tube_axes(p1, p2)
    r = np.broadcast_to(np.asarray(r_t, dtype=float), (m,))
    return np.asarray((np.abs(q[:, 1]) <= r) & (q[:, 0] - length >= -eps_0))
