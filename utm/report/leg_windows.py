"""The per-leg bookkeeping of the metrics, compiled (numba): tube windows and progress.

What :class:`utm.report.metrics.MetricsAccumulator` does for each flying UAV at every
snapshot once its separation is measured: the UAV's xi in its leg's frame, the tube-keeping
window of the leg (opening, recovery, violations after recovery) and the distance to go
(progress, stalls). Every row is independent, so one loop over the rows does it in place of
some forty NumPy calls on short arrays, which is what they cost at a few hundred UAVs.

The arithmetic is the NumPy code's, operation for operation (``to_tube_frame``,
``distance_to_go``, ``np.fmax``, NaN-propagating ``np.maximum`` and ``min``; no fast-math), so
the metrics are the same bit for bit (``tests/test_metrics_leg_windows.py`` holds the two
against each other).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from utm.control.kernel import _axes

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


@njit(cache=True, error_model="numpy")
def _nan_min(best: float, value: float) -> float:
    """``min`` as ``ndarray.min`` folds it: a NaN wins."""
    if math.isnan(best) or math.isnan(value):
        return math.nan
    return value if value < best else best


@njit(cache=True, error_model="numpy")
def leg_windows(
    t: float,
    rows: NDArray[np.intp],
    xi: FloatArray,
    p_t1: FloatArray,
    p_t2: FloatArray,
    r_t: FloatArray,
    new_leg: BoolArray,
    r_s: float,
    progress_step: float,
    stall_window: float,
    deadline: FloatArray,
    open_t: FloatArray,
    closed: BoolArray,
    in_violation: BoolArray,
    recovery_s: FloatArray,
    unrecovered: BoolArray,
    best_to_go: FloatArray,
    progress_t: FloatArray,
    idle_max: FloatArray,
    stalled: BoolArray,
) -> tuple[float, float, int]:
    """Tube windows and progress of the M flying UAVs ``rows``, in place on the (N,) arrays.

    Returns the smallest tube-edge distance in the band, the smallest one of the UAVs whose
    window is closed (inf if none) and the number of new tube violations. ``stall_window``
    is inf when stalls are not watched (``stalled`` is then left as it is).
    """
    edge_min, edge_closed_min, violations = math.inf, math.inf, 0
    for k in range(rows.shape[0]):
        i = rows[k]
        # xi in the leg frame (utm.control.geometry.to_tube_frame)
        ux, uy, nx, ny, length = _axes(p_t1, p_t2, k)
        rx, ry = xi[k, 0] - p_t1[k, 0], xi[k, 1] - p_t1[k, 1]
        x = rx * ux + ry * uy
        e = abs(rx * nx + ry * ny)
        # the tube window of the leg
        if new_leg[k]:
            open_t[i], closed[i], in_violation[i] = math.nan, False, False
        in_band = e <= r_t[k]
        edge = r_t[k] - e
        safe = edge >= r_s
        if in_band and math.isnan(open_t[i]):
            open_t[i] = t
        closed_before = closed[i]
        late = t - open_t[i] >= deadline[i] - 1e-9  # False while not open
        by_deadline = not closed_before and not safe and late
        recovered = not closed_before and safe
        if recovered:
            took = t - open_t[i]
            if not math.isnan(recovery_s[i]):  # np.fmax
                took = recovery_s[i] if math.isnan(took) else max(recovery_s[i], took)
            recovery_s[i] = took
        if closed_before and not safe and not in_violation[i]:
            violations += 1
        if by_deadline:
            violations += 1
            unrecovered[i] = True
        now_closed = closed_before or by_deadline or recovered
        closed[i] = now_closed
        in_violation[i] = now_closed and not safe
        if in_band:
            edge_min = _nan_min(edge_min, edge)
        if now_closed:
            edge_closed_min = _nan_min(edge_closed_min, edge)
        # progress (utm.report.metrics.distance_to_go)
        outside = e - r_t[k]
        back = 2.0 * max(x, 0.0) if outside > 0 else 0.0
        to_go = (length - x) + max(0.0, outside) + back
        best = math.inf if new_leg[k] else best_to_go[i]
        if new_leg[k] or to_go <= best - progress_step * r_s:
            best_to_go[i] = to_go
            progress_t[i] = t
        idle = t - progress_t[i]
        if math.isnan(idle) or math.isnan(idle_max[i]):  # np.maximum
            idle_max[i] = math.nan
        elif idle > idle_max[i]:
            idle_max[i] = idle
        if not math.isinf(stall_window):
            stalled[i] = idle >= stall_window - 1e-9
    return edge_min, edge_closed_min, violations
