"""The tube frame of Section V-A, for arrays of tubes: the one frame of the law
(``utm.control``: areas, arrival, the remedy) and of the airspace model (``Tube.direction``,
``Tube.normal``, ``Tube.frame``), so a point is where the law sees it wherever it is asked.

NumPy alone (no compiled kernels): ``utm.airspace`` loads it without the law.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]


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
