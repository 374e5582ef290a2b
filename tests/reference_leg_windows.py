"""The metrics' per-leg bookkeeping as NumPy code, the reference the compiled
``utm.report.leg_windows`` is held to bit for bit (tests/test_metrics_leg_windows.py).

This is the code ``MetricsAccumulator`` ran before the compiled pass replaced it, kept here
unchanged (functions taking the accumulator as ``self``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from utm.report.metrics import PROGRESS_STEP_RS, BoolArray, FloatArray, MetricsAccumulator, _min


def distance_to_go(
    frame: FloatArray, p_t1: FloatArray, p_t2: FloatArray, r_t: FloatArray
) -> FloatArray:
    """Length of the law's way from (x, y) (leg frame) to the end of the leg, m.

    ``(L - x) + max(0, |y| - r_t)``, plus ``2 x`` for a UAV beside the band at x > 0 (a
    standby area): the law sends it back to the ready area (x <= 0) before it enters the
    band, so flying back is progress.

    Parameters
    ----------
    frame : (M, 2) float
        (x, y) of xi in the leg frame (``to_tube_frame``).
    p_t1, p_t2 : (M, 2) float
    r_t : (M,) float
    """
    axis = np.asarray(p_t2, dtype=float) - np.asarray(p_t1, dtype=float)
    length = np.sqrt(axis[:, 0] * axis[:, 0] + axis[:, 1] * axis[:, 1])  # np.linalg.norm
    x, outside = frame[:, 0], np.abs(frame[:, 1]) - r_t
    back = np.where(outside > 0, 2.0 * np.maximum(x, 0.0), 0.0)
    return (length - x) + np.maximum(0.0, outside) + back


def tube(
    self: MetricsAccumulator,
    t: float,
    rows: NDArray[np.intp],
    e: FloatArray,
    r_t: FloatArray,
    new_leg: BoolArray,
) -> tuple[float, float]:
    """Tube keeping from |y| = ``e``: minima, per-leg windows, episodes."""
    for arr, fresh in (
        (self._tube_open_t, np.nan),
        (self._tube_closed, False),
        (self._tube_in_violation, False),
    ):
        arr[rows[new_leg]] = fresh
    in_band = e <= r_t
    edge = r_t - e
    safe = edge >= self.r_s
    opening = in_band & np.isnan(self._tube_open_t[rows])
    self._tube_open_t[rows[opening]] = t
    open_t = self._tube_open_t[rows]
    closed_before = self._tube_closed[rows]
    late = t - open_t >= self.recovery_deadline_s[rows] - 1e-9  # False while not open
    by_deadline = ~closed_before & ~safe & late
    recovered = ~closed_before & safe
    took = np.fmax(self._tube_recovery_s[rows[recovered]], t - open_t[recovered])
    self._tube_recovery_s[rows[recovered]] = took
    onsets = closed_before & ~safe & ~self._tube_in_violation[rows]
    n_new = int(onsets.sum() + by_deadline.sum())
    if n_new:
        self.tube_violations += n_new
        self._note_violation(t)
    self._tube_unrecovered[rows[by_deadline]] = True
    closed = closed_before | by_deadline | recovered
    self._tube_closed[rows] = closed
    self._tube_in_violation[rows] = closed & ~safe
    return _min(edge[in_band]), _min(edge[closed])


def progress(
    self: MetricsAccumulator,
    t: float,
    rows: NDArray[np.intp],
    frame: FloatArray,
    p_t1: FloatArray,
    p_t2: FloatArray,
    r_t: FloatArray,
    new_leg: BoolArray,
) -> None:
    """Distance-to-go on the leg (:func:`distance_to_go`); stalls."""
    to_go = distance_to_go(frame, p_t1, p_t2, r_t)
    best = np.where(new_leg, np.inf, self._best_to_go[rows])
    moved = new_leg | (to_go <= best - PROGRESS_STEP_RS * self.r_s)
    self._best_to_go[rows[moved]] = to_go[moved]
    self._progress_t[rows[moved]] = t
    idle = t - self._progress_t[rows]
    self._idle_max_s[rows] = np.maximum(self._idle_max_s[rows], idle)
    self._stalled[:] = False
    if self.stall_window_s is not None:
        self._stalled[rows] = idle >= self.stall_window_s - 1e-9
