"""The paper's scalar building blocks: sat (eq. sat0), the bump sigma (eq. zerofunction) and the
smooth saturation s (eq. sat), with their derivatives.

All functions are pure and work elementwise on arrays of any shape. SI units: the arguments of
``sigma`` are lengths (m); ``s`` works on a dimensionless ratio.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]

# Eq. sat: x2 = 1 + eps_s / tan 67.5 deg and x1 = x2 - eps_s sin 45 deg.
_COT_67_5 = 1.0 / math.tan(math.radians(67.5))
_SIN_45 = math.sin(math.radians(45.0))
EPS_S_MAX = math.tan(math.radians(67.5)) / (math.tan(math.radians(67.5)) * _SIN_45 - 1.0)
"""Largest eps_s for which x1 >= 0 (paper, after eq. sat): about 3.414."""


def sat(v: ArrayLike, a: ArrayLike) -> Array:
    """Direction-keeping saturation, eq. ``sat0``: ``v`` if ``|v| <= a`` else ``a v / |v|``.

    Parameters
    ----------
    v : (..., 2) float
        Vectors to saturate.
    a : (...) float or scalar
        Bound on the norm (> 0).

    Returns
    -------
    (..., 2) float
    """
    v = np.asarray(v, dtype=float)
    a = np.asarray(a, dtype=float)
    # sqrt(x*x + y*y): np.linalg.norm(v, axis=-1) bit for bit, without its overhead.
    norm = np.sqrt(v[..., 0] * v[..., 0] + v[..., 1] * v[..., 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = np.where(norm > a, a / norm, 1.0)
    return v * kappa[..., None]


def sigma(x: ArrayLike, d1: ArrayLike, d2: ArrayLike) -> Array:
    """Bump function, eq. ``zerofunction``: 1 for x <= d1, 0 for x >= d2, a cubic between.

    The cubic ``A x^3 + B x^2 + C x + D`` of the paper equals ``1 - 3 t^2 + 2 t^3`` with
    ``t = (x - d1) / (d2 - d1)``; this form is used because it does not cancel.
    """
    lo = np.asarray(d1, dtype=float)
    t = np.clip((np.asarray(x, dtype=float) - lo) / (np.asarray(d2, dtype=float) - lo), 0.0, 1.0)
    return np.asarray(1.0 - t * t * (3.0 - 2.0 * t), dtype=float)


def dsigma(x: ArrayLike, d1: ArrayLike, d2: ArrayLike) -> Array:
    """d sigma / dx (1/m): ``6 t (t - 1) / (d2 - d1)`` between d1 and d2, 0 outside."""
    lo = np.asarray(d1, dtype=float)
    width = np.asarray(d2, dtype=float) - lo
    t = np.clip((np.asarray(x, dtype=float) - lo) / width, 0.0, 1.0)
    return np.asarray(6.0 * t * (t - 1.0) / width, dtype=float)


def _knots(eps_s: float) -> tuple[float, float]:
    x2 = 1.0 + _COT_67_5 * eps_s
    return x2 - _SIN_45 * eps_s, x2


def s(x: ArrayLike, eps_s: float) -> Array:
    """Smooth saturation, eq. ``sat``: x on [0, x1], a circular arc on [x1, x2], 1 beyond."""
    x = np.asarray(x, dtype=float)
    x1, x2 = _knots(eps_s)
    arc = (1.0 - eps_s) + np.sqrt(np.clip(eps_s**2 - (x - x2) ** 2, 0.0, None))
    return np.where(x <= x1, x, np.where(x >= x2, 1.0, arc))


def ds(x: ArrayLike, eps_s: float) -> Array:
    """d s / dx: 1 on [0, x1], ``(x2 - x) / sqrt(eps_s^2 - (x - x2)^2)`` on the arc, 0 beyond."""
    x = np.asarray(x, dtype=float)
    x1, x2 = _knots(eps_s)
    root = np.sqrt(np.clip(eps_s**2 - (x - x2) ** 2, 0.0, None))
    with np.errstate(divide="ignore", invalid="ignore"):
        arc = (x2 - x) / root
    return np.where(x <= x1, 1.0, np.where(x >= x2, 0.0, arc))


def s_gap(x: ArrayLike, eps_s: float) -> Array:
    """``x - s(x, eps_s)``, computed without cancellation (specification §2).

    It is exactly 0 on [0, x1] and ``x - 1`` beyond x2; on the arc it is written from the
    small quantities ``x - x2`` and ``eps_s`` so that no digits are lost when eps_s is 1e-6.
    """
    x = np.asarray(x, dtype=float)
    x1, x2 = _knots(eps_s)
    dx = x - x2
    root = np.sqrt(np.clip(eps_s**2 - dx**2, 0.0, None))
    arc = dx + eps_s * (1.0 + _COT_67_5) - root
    return np.where(x <= x1, 0.0, np.where(x >= x2, x - 1.0, arc))


def ds_gap(x: ArrayLike, eps_s: float) -> Array:
    """d (x - s(x)) / dx = 1 - ds/dx: 0 on [0, x1], 1 beyond x2."""
    x = np.asarray(x, dtype=float)
    return 1.0 - ds(x, eps_s)
