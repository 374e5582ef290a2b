"""Projectors of eq. ``define`` and the tube frame of Section V-A, for arrays of tubes."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from utm.control.smooth import Array


def norm(v: Array) -> Array:
    """Norms of the rows of ``v`` (..., 2): ``sqrt(x*x + y*y)``.

    The same value, bit for bit, as ``np.linalg.norm(v, axis=-1)`` (which sums the two
    squares in the same order), at a tenth of its cost on a length-2 axis.
    """
    x, y = v[..., 0], v[..., 1]
    return np.sqrt(x * x + y * y)


def dot(a: Array, b: Array) -> Array:
    """Row-wise dot products of (..., 2) arrays, as ``np.sum(a * b, axis=-1)`` bit for bit."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]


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


def tube_axes(p_t1: ArrayLike, p_t2: ArrayLike) -> tuple[Array, Array, Array]:
    """Unit direction (towards p_t2), unit left normal and length of each tube.

    Returns
    -------
    u : (M, 2) float
    n : (M, 2) float
    length : (M,) float
    """
    d = np.asarray(p_t2, dtype=float) - np.asarray(p_t1, dtype=float)
    length = norm(d)
    u = np.divide(d, length[..., None], out=np.zeros_like(d), where=length[..., None] > 0)
    n = np.stack([-u[..., 1], u[..., 0]], axis=-1)
    return u, n, length


def to_tube_frame(x: ArrayLike, p_t1: ArrayLike, p_t2: ArrayLike) -> Array:
    """Coordinates of points ``x`` (M, 2) in the frame of Section V-A of their tube.

    Origin p_t1, first axis along the centreline towards p_t2, second axis to its left.
    """
    u, n, _ = tube_axes(p_t1, p_t2)
    rel = np.asarray(x, dtype=float) - np.asarray(p_t1, dtype=float)
    return np.stack([dot(rel, u), dot(rel, n)], axis=-1)


def from_tube_frame(q: ArrayLike, p_t1: ArrayLike, p_t2: ArrayLike) -> Array:
    """World coordinates of tube-frame points ``q`` (M, 2); inverse of ``to_tube_frame``."""
    u, n, _ = tube_axes(p_t1, p_t2)
    q = np.asarray(q, dtype=float)
    return np.asarray(p_t1, dtype=float) + q[..., :1] * u + q[..., 1:] * n
