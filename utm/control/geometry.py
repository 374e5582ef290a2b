"""Projectors of eq. ``define`` for arrays of tubes; the tube frame of Section V-A
(``utm.tube_frame``, the airspace's too)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from utm.control.smooth import Array
from utm.tube_frame import dot, from_tube_frame, norm, to_tube_frame, tube_axes

__all__ = [
    "dot",
    "from_tube_frame",
    "norm",
    "projector",
    "remove_along",
    "remove_unit",
    "to_tube_frame",
    "tube_axes",
    "unit",
]


def unit(v: ArrayLike) -> Array:
    """Rows of ``v`` (..., 2) divided by their norms; zero rows stay zero."""
    v = np.asarray(v, dtype=float)
    n = norm(v)[..., None]
    return np.divide(v, n, out=np.zeros_like(v), where=n > 0)


def remove_unit(v: Array, u: Array) -> Array:
    """``(I - u u^T) v`` row by row for unit rows ``u``: :func:`remove_along` with u given."""
    return v - dot(v, u)[..., None] * u


def remove_along(v: ArrayLike, a: ArrayLike, b: ArrayLike) -> Array:
    """``A(a, b) v = (I - (a - b)(a - b)^T / |a - b|^2) v``, eq. ``define``, row by row.

    ``A_t12 = A(p_t1, p_t2)`` keeps the part of v normal to the centreline; ``A_t23 =
    A(p_t2, p_t3)`` keeps the part normal to the finishing line, i.e. along the centreline.

    Parameters
    ----------
    v, a, b : (M, 2) float (or broadcastable)
    """
    v = np.asarray(v, dtype=float)
    return remove_unit(v, unit(np.asarray(a, dtype=float) - np.asarray(b, dtype=float)))


def projector(a: ArrayLike, b: ArrayLike) -> Array:
    """The matrix ``A(a, b)`` of eq. ``define``, shape (..., 2, 2)."""
    u = unit(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))
    return np.eye(2) - u[..., :, None] * u[..., None, :]
