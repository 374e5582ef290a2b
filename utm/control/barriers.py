"""Barrier functions of the basic problem and their coefficients (paper Section IV-A, IV-B).

``V_m`` (eq. ``Vmij``) keeps filtered positions more than 2 r_s apart, ``V_t`` keeps the lateral
offset below r_t - r_s, ``line_potential`` is the line-integral Lyapunov function ``V_l`` of
eq. ``Vli``. ``b`` (eq. ``bij``) and ``c`` (eq. ``ci``) are the gains the controller applies.

The denominators cancel in the conflict regions (SPEC section 2): they are written here as
``eps_m d + 2 r_s (x - s(x))`` and ``(r_t - r_s) eps_t / (e + eps_t) + e (q - s(q))``, which are
the same functions without the loss of digits.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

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


def V_m(d: ArrayLike, p: ControlParams) -> Array:  # noqa: N802 (paper's name)
    """Inter-UAV barrier, eq. ``Vmij``, at filtered distance ``d = |xi_i - xi_j|`` (m).

    Returns ``k2 sigma(d, 2 r_s, r_a + r_s) / ((1 + eps_m) d - 2 r_s s(d / (2 r_s), eps_s))``
    (units of k2 per m); ``inf`` at d = 0.
    """
    d = np.asarray(d, dtype=float)
    sig, _, den, _ = _vm_parts(d, p)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(sig > 0.0, p.k2 * sig / den, 0.0)


def dV_m(d: ArrayLike, p: ControlParams) -> Array:  # noqa: N802 (paper's name)
    """d V_m / dd (<= 0), analytic; ``-inf`` at d = 0."""
    d = np.asarray(d, dtype=float)
    sig, dsig, den, dden = _vm_parts(d, p)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        val = p.k2 * (dsig * den - sig * dden) / den**2
    return np.where(sig > 0.0, val, 0.0)


def b(d: ArrayLike, p: ControlParams) -> Array:
    """Avoidance gain ``b_ij = -(dV_m/dd) / d`` (1/s), eq. ``bij``; 0 beyond r_a + r_s."""
    d = np.asarray(d, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return np.where(d < p.r_a + p.r_s, -dV_m(d, p) / d, 0.0)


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


def V_t(e: ArrayLike, r_t: ArrayLike, p: ControlParams) -> Array:  # noqa: N802 (paper's name)
    """Tube barrier of Section IV-A-3 at lateral offset ``e = |xi_t,i|`` (m), half-width r_t.

    ``k3 sigma(r_t - e, r_s, r_a) / ((r_t - r_s) - e s((r_t - r_s) / (e + eps_t), eps_s))``.
    """
    e = np.asarray(e, dtype=float)
    sig, _, den, _ = _vt_parts(e, np.asarray(r_t, dtype=float), p)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(sig > 0.0, p.k3 * sig / den, 0.0)


def dV_t(e: ArrayLike, r_t: ArrayLike, p: ControlParams) -> Array:  # noqa: N802 (paper's name)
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


def _dV_t(e: Array, r_t: Array, p: ControlParams) -> Array:  # noqa: N802 (paper's name)
    sig, dsig, den, dden = _vt_parts(e, r_t, p)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        val = p.k3 * (dsig * den - sig * dden) / den**2
    return np.where(sig > 0.0, val, 0.0)


def c(e: ArrayLike, r_t: ArrayLike, p: ControlParams) -> Array:
    """Tube-keeping gain ``c_i = (dV_t/de) / e`` (1/s), eq. ``ci``; 0 while e <= r_t - r_a."""
    e = np.asarray(e, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return np.where(e > np.asarray(r_t) - p.r_a, dV_t(e, r_t, p) / e, 0.0)


def line_potential(y: ArrayLike, k1: float, v_max: ArrayLike) -> Array:
    """``V_l`` of eq. ``Vli`` at offset norm ``y = |xi_l|`` (m): the line integral of sat(k1 x).

    ``k1 y^2 / 2`` while ``k1 y <= v_max``, then ``v_max^2 / (2 k1) + v_max (y - v_max / k1)``.
    """
    y = np.asarray(y, dtype=float)
    v = np.asarray(v_max, dtype=float)
    knee = v / k1
    return np.where(y <= knee, 0.5 * k1 * y**2, 0.5 * v * knee + v * (y - knee))
