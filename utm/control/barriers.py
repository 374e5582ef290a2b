"""Barrier functions of the basic problem and their coefficients (paper Section IV-A, IV-B).

``V_m`` (eq. ``Vmij``) keeps filtered positions more than 2 r_s apart, ``V_t`` keeps the lateral
offset below r_t - r_s, ``line_potential`` is the line-integral Lyapunov function ``V_l`` of
eq. ``Vli``. ``b`` (eq. ``bij``) and ``c`` (eq. ``ci``) are the gains the controller applies.

The denominators cancel in the conflict regions (specification §2): they are written here as
``eps_m d + 2 r_s (x - s(x))`` and ``(r_t - r_s) eps_t / (e + eps_t) + e (q - s(q))``, which are
the same functions without the loss of digits. They are computed by ``utm.control.kernel``
(the code the law runs); these are their array views.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from utm.control import kernel
from utm.control.params import ControlParams
from utm.control.smooth import Array


def V_m(d: ArrayLike, p: ControlParams) -> Array:  # noqa: N802 (paper's name)
    """Inter-UAV barrier, eq. ``Vmij``, at filtered distance ``d = |xi_i - xi_j|`` (m).

    Returns ``k2 sigma(d, 2 r_s, r_a + r_s) / ((1 + eps_m) d - 2 r_s s(d / (2 r_s), eps_s))``
    (units of k2 per m); ``inf`` at d = 0.
    """
    return kernel.barrier("V_m", np.asarray(d, dtype=float), None, p)


def dV_m(d: ArrayLike, p: ControlParams) -> Array:  # noqa: N802 (paper's name)
    """d V_m / dd (<= 0), analytic; ``-inf`` at d = 0."""
    return kernel.barrier("dV_m", np.asarray(d, dtype=float), None, p)


def b(d: ArrayLike, p: ControlParams) -> Array:
    """Avoidance gain ``b_ij = -(dV_m/dd) / d`` (1/s), eq. ``bij``; 0 beyond r_a + r_s."""
    d = np.asarray(d, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return np.where(d < p.r_a + p.r_s, -dV_m(d, p) / d, 0.0)


def V_t(e: ArrayLike, r_t: ArrayLike, p: ControlParams) -> Array:  # noqa: N802 (paper's name)
    """Tube barrier of Section IV-A-3 at lateral offset ``e = |xi_t,i|`` (m), half-width r_t.

    ``k3 sigma(r_t - e, r_s, r_a) / ((r_t - r_s) - e s((r_t - r_s) / (e + eps_t), eps_s))``.
    """
    return kernel.barrier("V_t", np.asarray(e, dtype=float), np.asarray(r_t, dtype=float), p)


def dV_t(e: ArrayLike, r_t: ArrayLike, p: ControlParams) -> Array:  # noqa: N802 (paper's name)
    """d V_t / de (>= 0), analytic; 0 wherever r_t - e >= r_a (most UAVs, mid-tube)."""
    return kernel.barrier("dV_t", np.asarray(e, dtype=float), np.asarray(r_t, dtype=float), p)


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
