"""Areas of the general problem and their helper tubes (paper Section V, SPEC section 4)."""

from __future__ import annotations

from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from utm.control.geometry import dot, to_tube_frame, tube_axes
from utm.control.params import ControlParams
from utm.control.smooth import Array


class Area(IntEnum):
    """Area of a filtered position in the frame of its tube (Section V-A, SPEC table)."""

    TUBE = 0
    EXTENSION = 1
    LEFT_STANDBY = 2
    RIGHT_STANDBY = 3
    LEFT_READY = 4
    RIGHT_READY = 5

    @property
    def label(self) -> str:
        """Lower-case name, e.g. ``"left_standby"``."""
        return self.name.lower()


AREA_LABELS = np.array([a.label for a in Area])
"""Labels indexed by Area value."""


def classify(xi: ArrayLike, p_t1: ArrayLike, p_t2: ArrayLike, r_t: ArrayLike) -> NDArray[np.int_]:
    """Area of each filtered position ``xi`` (M, 2) with respect to its own tube.

    Uses SPEC's reading of the paper's conditions: Ready is x <= 0 beside the band (the paper
    prints "Standby"), Extension is ``(x <= 0 or x > L)`` in the band (the paper prints "and").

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


def classify_active(
    xi: Array, p_t1: Array, p_t2: Array, r_t: Array, params: ControlParams
) -> tuple[NDArray[np.int_], Array, Array, Array, Array]:
    """:func:`classify` and :func:`active_tube` fused: the tube axes are computed once.

    Returns
    -------
    area, q1, q2, q3, half_width
    """
    u, n, length = tube_axes(p_t1, p_t2)
    rel = xi - p_t1
    area = areas_of(dot(rel, u), dot(rel, n), length, r_t)
    return (area, *_helper_tubes(area, p_t1, u, n, length, r_t, params))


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
    coeff = _helper_table(params)[area]  # (M, 7, 3): coefficients of L, r_t and 1
    vals = coeff[..., 0] * length[..., None] + coeff[..., 1] * r_t[..., None] + coeff[..., 2]

    def world(k: int) -> Array:
        return origin + vals[..., k, None] * u + vals[..., k + 1, None] * n

    return world(0), world(2), world(4), vals[..., 6]


def _helper_table(params: ControlParams) -> Array:
    """Tube-frame coordinates x1, y1, x2, y2, x3, y3 and half-width of each area's tube.

    Each entry is ``(a, b, c)`` meaning ``a L + b r_t + c``; rows follow ``Area``.
    """
    sr, rt, rb = params.r_sr, params.r_rt, params.r_b
    band = [(0, 0, 0), (0, 0, 0), (1, 0, 0), (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 1, 0)]

    def standby(side: int) -> list[tuple[float, float, float]]:
        return [(1, 0, 0), (0, side, side * sr), (0, 0, -rb), (0, side, side * sr),
                (0, 0, -rb), (0, side, 0), (0, 0, sr)]  # fmt: skip

    def ready(side: int) -> list[tuple[float, float, float]]:
        return [(0, 0, -rt), (0, side, side * rt), (0, 0, -rt), (0, side, -side * rb),
                (0, 0, 0), (0, side, -side * rb), (0, 0, rt)]  # fmt: skip

    return np.array([band, band, standby(1), standby(-1), ready(1), ready(-1)], dtype=float)
