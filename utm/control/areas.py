"""Areas of the general problem and their helper tubes (paper Section V, SPEC section 4)."""

from __future__ import annotations

from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from utm.control.geometry import from_tube_frame, to_tube_frame, tube_axes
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
    x, y = q[..., 0], q[..., 1]
    r_t = np.asarray(r_t, dtype=float)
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
    area = np.asarray(area)
    r_t = np.broadcast_to(np.asarray(r_t, dtype=float), area.shape)
    _, _, length = tube_axes(p_t1, p_t2)
    length = np.broadcast_to(length, area.shape)
    zero = np.zeros(area.shape)
    sr, rt, rb = params.r_sr, params.r_rt, params.r_b
    # Tube-frame points of every candidate tube, shape (6 areas, M); right = mirror of left.
    x1 = np.stack([zero, zero, length, length, zero - rt, zero - rt])
    y1 = np.stack([zero, zero, r_t + sr, -(r_t + sr), r_t + rt, -(r_t + rt)])
    x2 = np.stack([length, length, zero - rb, zero - rb, zero - rt, zero - rt])
    y2 = np.stack([zero, zero, r_t + sr, -(r_t + sr), r_t - rb, -(r_t - rb)])
    x3 = np.stack([length, length, zero - rb, zero - rb, zero, zero])
    y3 = np.stack([r_t, r_t, r_t, -r_t, r_t - rb, -(r_t - rb)])
    width = np.stack([r_t, r_t, zero + sr, zero + sr, zero + rt, zero + rt])
    pick = area[None, ...]

    def chosen(a: Array) -> Array:
        return np.take_along_axis(a, pick, axis=0)[0]

    def world(xs: Array, ys: Array) -> Array:
        return from_tube_frame(np.stack([chosen(xs), chosen(ys)], axis=-1), p_t1, p_t2)

    return world(x1, y1), world(x2, y2), world(x3, y3), chosen(width)
