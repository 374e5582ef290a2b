"""Areas of the general problem and their helper tubes (paper Section V, specification §4)."""

from __future__ import annotations

import functools
from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from utm.control import kernel
from utm.control.params import ControlParams
from utm.control.smooth import Array


class Area(IntEnum):
    """Area of a filtered position in the frame of its tube (Section V-A, specification §4)."""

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


def _rows(a: ArrayLike, shape: tuple[int, ...]) -> Array:
    return np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=float), shape))


def classify(xi: ArrayLike, p_t1: ArrayLike, p_t2: ArrayLike, r_t: ArrayLike) -> NDArray[np.int_]:
    """Area of each filtered position ``xi`` (M, 2) with respect to its own tube.

    Uses this project's reading of the paper's conditions (specification §4): Ready is x <= 0
    beside the band (the paper prints "Standby"), Extension is ``(x <= 0 or x > L)`` in the band
    (the paper prints "and").
    Computed by ``kernel.classify_rows``, as in the step.

    Returns
    -------
    (M,) int
        ``Area`` values.
    """
    xi_a = np.asarray(xi, dtype=float)
    shape = np.broadcast_shapes(xi_a.shape, np.shape(p_t1), np.shape(p_t2))
    m = shape[0]
    area = np.empty(m, dtype=np.int_)
    kernel.classify_rows(
        _rows(xi_a, shape), _rows(p_t1, shape), _rows(p_t2, shape), _rows(r_t, (m,)),
        np.zeros((0, 7, 3)), area, np.zeros((0, 7)),
    )  # fmt: skip
    return area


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

    Computed by ``kernel.helper_rows``, as in the step.

    Returns
    -------
    q1, q2, q3 : (M, 2) float
        Centreline start, centreline end and finishing-line point, world frame.
    half_width : (M,) float
    """
    k = np.ascontiguousarray(area, dtype=np.intp).reshape(-1)
    m = k.size
    tubes = np.empty((m, 7))
    kernel.helper_rows(
        k, _rows(p_t1, (m, 2)), _rows(p_t2, (m, 2)), _rows(r_t, (m,)), helper_table(params),
        tubes,
    )  # fmt: skip
    return tubes[:, 0:2], tubes[:, 2:4], tubes[:, 4:6], tubes[:, 6]


@functools.lru_cache(maxsize=64)
def helper_table(params: ControlParams) -> Array:
    """Tube-frame coordinates x1, y1, x2, y2, x3, y3 and half-width of each area's tube.

    Each entry is ``(a, b, c)`` meaning ``a L + b r_t + c``; rows follow ``Area``. Read-only,
    cached per parameter set.
    """
    sr, rt, rb = params.r_sr, params.r_rt, params.r_b
    band = [(0, 0, 0), (0, 0, 0), (1, 0, 0), (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 1, 0)]

    def standby(side: int) -> list[tuple[float, float, float]]:
        return [(1, 0, 0), (0, side, side * sr), (0, 0, -rb), (0, side, side * sr),
                (0, 0, -rb), (0, side, 0), (0, 0, sr)]  # fmt: skip

    def ready(side: int) -> list[tuple[float, float, float]]:
        return [(0, 0, -rt), (0, side, side * rt), (0, 0, -rt), (0, side, -side * rb),
                (0, 0, 0), (0, side, -side * rb), (0, 0, rt)]  # fmt: skip

    table = np.array([band, band, standby(1), standby(-1), ready(1), ready(-1)], dtype=float)
    table.flags.writeable = False
    return table
