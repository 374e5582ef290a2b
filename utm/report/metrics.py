"""Safety and completion metrics of a run, accumulated snapshot by snapshot.

One accumulator serves both ways of running a fleet, so that ``utm sim`` and ``utm run``
write the same ``metrics.json`` keys with the same meaning:

- the fast-time simulator feeds it every control step;
- a fleet run (agents over Zenoh, states logged to SQLite) feeds it time-aligned snapshots
  read back from the log, and the completion events it recorded.

API::

    acc = MetricsAccumulator(n_uav=N, r_s=r_s, control_period_s=h)
    for each snapshot, in time order:
        acc.update(t, p, xi, flying, p_t1, p_t2, r_t, leg)
        #   t: float, s;  p, xi: (N, 2) positions and filtered positions (rows of UAVs that
        #   are not flying are ignored, NaN is fine);  flying: (N,) bool;  p_t1, p_t2: (N, 2)
        #   centreline start and end of each UAV's current leg;  r_t: (N,) its half-width;
        #   leg: (N,) int, index of the current leg in the UAV's route
        acc.complete(uavs, t)     # uavs: int indices that completed their mission at time t
    metrics = acc.result(steps=..., wall_s=...)   # dict, JSON-ready (see result)
    acc.series                                    # per-snapshot minima, for figures

Definitions (also in docs/simulator.md):

- *Filtered separation* of a pair: |xi_i - xi_j| over flying UAVs; *physical separation*:
  |p_i - p_j|. The law guarantees the first (> 2 r_s); Proposition 1 bounds the second.
- *Tube-edge distance* of a UAV: r_t - |y| where y is the lateral offset of xi from the
  centreline of its current leg, counted while xi is in that leg's band (its tube or
  extension, |y| <= r_t).
- *After recovery*, separation: UAV i is recovered from the first snapshot at which it flies
  with no other flying UAV within 2 r_s (filtered). A pair counts only once both are
  recovered. Tube keeping: per UAV and leg, recovered from the first snapshot on that leg at
  which xi is in the band with |y| <= r_t - r_s; a new leg starts unrecovered, because
  entering a band from a standby or ready area, or from the previous leg at a corner, passes
  through its edge zone by design.
- A *separation violation* is one episode of a recovered pair closer than 2 r_s (counted once
  when it starts); a *tube violation* is one episode of a recovered UAV with |y| > r_t - r_s
  while in the band of its current leg.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from utm.control.geometry import to_tube_frame
from utm.errors import UTMError

FloatArray = NDArray[np.float64]

SMALL_FLEET = 32
"""Up to this many flying UAVs, nearest distances come from the full table (faster)."""


def nearest_distances(points: FloatArray) -> FloatArray:
    """Distance from each point to its nearest other point; inf if there is only one.

    Parameters
    ----------
    points : (M, 2) float

    Returns
    -------
    (M,) float
    """
    m = len(points)
    if m < 2:
        return np.full(m, np.inf)
    if m <= SMALL_FLEET:
        # A few UAVs: the full distance table is cheaper than building a tree.
        gap = points[:, None, :] - points[None, :, :]
        d2 = gap[..., 0] ** 2 + gap[..., 1] ** 2
        np.fill_diagonal(d2, np.inf)
        return np.sqrt(d2.min(axis=1))
    d, _ = cKDTree(points).query(points, k=2)
    return np.asarray(d[:, 1], dtype=float)


def _min(values: FloatArray) -> float:
    return float(values.min()) if values.size else float("inf")


@dataclass
class _Series:
    t: list[float] = field(default_factory=list)
    min_filtered_separation: list[float] = field(default_factory=list)
    min_filtered_separation_after_recovery: list[float] = field(default_factory=list)
    min_separation: list[float] = field(default_factory=list)
    min_tube_edge_distance: list[float] = field(default_factory=list)
    min_tube_edge_distance_after_recovery: list[float] = field(default_factory=list)
    n_flying: list[int] = field(default_factory=list)


class MetricsAccumulator:
    """Minima, violations and completions over a run (see the module docstring).

    Parameters
    ----------
    n_uav : int
        Number of UAVs of the scenario (flying or not).
    r_s : float
        Safety radius, m.
    control_period_s : float
        Control period of the run, reported as is.
    keep_series : bool
        Keep the per-snapshot minima in :attr:`series` (for figures).
    """

    def __init__(
        self, n_uav: int, r_s: float, *, control_period_s: float, keep_series: bool = True
    ) -> None:
        self.n_uav = int(n_uav)
        self.r_s = float(r_s)
        self.control_period_s = float(control_period_s)
        self.keep_series = keep_series
        self.completion_times = np.full(self.n_uav, np.nan)
        self._sep_recovered = np.zeros(self.n_uav, dtype=bool)
        self._tube_recovered = np.zeros(self.n_uav, dtype=bool)
        self._tube_in_violation = np.zeros(self.n_uav, dtype=bool)
        self._last_leg = np.full(self.n_uav, -1, dtype=np.int64)
        self._pairs_in_violation = np.empty(0, dtype=np.int64)
        self.separation_violations = 0
        self.tube_violations = 0
        self.min_filtered_separation = np.inf
        self.min_filtered_separation_after_recovery = np.inf
        self.min_separation = np.inf
        self.min_separation_after_recovery = np.inf
        self.min_tube_edge_distance = np.inf
        self.min_tube_edge_distance_after_recovery = np.inf
        self.first_violation_t: float | None = None
        self.snapshots = 0
        self._series = _Series()

    # ------------------------------------------------------------------ feeding
    def update(
        self,
        t: float,
        p: FloatArray,
        xi: FloatArray,
        flying: NDArray[np.bool_],
        p_t1: FloatArray,
        p_t2: FloatArray,
        r_t: FloatArray,
        leg: NDArray[np.integer[Any]],
    ) -> None:
        """Take one snapshot of the fleet at time ``t`` (shapes in the module docstring)."""
        idx = np.flatnonzero(flying)
        self.update_rows(
            t, idx, np.asarray(p, float)[idx], np.asarray(xi, float)[idx],
            np.asarray(p_t1, float)[idx], np.asarray(p_t2, float)[idx],
            np.asarray(r_t, float)[idx], np.asarray(leg)[idx],
        )  # fmt: skip

    def update_rows(
        self,
        t: float,
        rows: NDArray[np.intp],
        p: FloatArray,
        xi: FloatArray,
        p_t1: FloatArray,
        p_t2: FloatArray,
        r_t: FloatArray,
        leg: NDArray[np.integer[Any]],
    ) -> None:
        """:meth:`update` given only the M flying UAVs: ``rows`` (M,) their indices, the
        other arrays (M, 2) or (M,) their rows (what the simulator has at hand)."""
        self.snapshots += 1
        sep, sep_after, recovered = self._separation(t, rows, xi)
        phys = _min(nearest_distances(p))
        phys_after = phys if recovered.all() else _min(nearest_distances(p[recovered]))
        self.min_separation_after_recovery = min(self.min_separation_after_recovery, phys_after)
        edge, edge_after = self._tube(t, rows, xi, p_t1, p_t2, r_t, leg)
        self.min_filtered_separation = min(self.min_filtered_separation, sep)
        self.min_filtered_separation_after_recovery = min(
            self.min_filtered_separation_after_recovery, sep_after
        )
        self.min_separation = min(self.min_separation, phys)
        self.min_tube_edge_distance = min(self.min_tube_edge_distance, edge)
        self.min_tube_edge_distance_after_recovery = min(
            self.min_tube_edge_distance_after_recovery, edge_after
        )
        if self.keep_series:
            s = self._series
            s.t.append(float(t))
            s.min_filtered_separation.append(sep)
            s.min_filtered_separation_after_recovery.append(sep_after)
            s.min_separation.append(phys)
            s.min_tube_edge_distance.append(edge)
            s.min_tube_edge_distance_after_recovery.append(edge_after)
            s.n_flying.append(len(rows))

    def complete(self, uavs: NDArray[np.integer[Any]] | list[int], t: float) -> None:
        """Record that ``uavs`` (int indices) completed their missions at time ``t``."""
        uavs = np.asarray(uavs, dtype=np.int64)
        first = uavs[np.isnan(self.completion_times[uavs])]
        self.completion_times[first] = t

    def _separation(
        self, t: float, idx: NDArray[np.intp], xi_f: FloatArray
    ) -> tuple[float, float, NDArray[np.bool_]]:
        two_rs = 2.0 * self.r_s
        nn = nearest_distances(xi_f)
        sep = _min(nn)
        recovered_before = self._sep_recovered[idx]
        conflicted = nn < two_rs
        violating = np.empty(0, dtype=np.int64)
        if conflicted.any():
            pairs = cKDTree(xi_f).query_pairs(two_rs, output_type="ndarray")
            both = recovered_before[pairs[:, 0]] & recovered_before[pairs[:, 1]]
            a, b = idx[pairs[both, 0]], idx[pairs[both, 1]]
            violating = np.minimum(a, b) * self.n_uav + np.maximum(a, b)
        onsets = np.setdiff1d(violating, self._pairs_in_violation)
        if onsets.size:
            self.separation_violations += int(onsets.size)
            self._note_violation(t)
        self._pairs_in_violation = np.unique(violating)
        recovered = recovered_before | ~conflicted
        self._sep_recovered[idx] = recovered
        if recovered.all():
            return sep, sep, recovered
        return sep, _min(nearest_distances(xi_f[recovered])), recovered

    def _tube(
        self,
        t: float,
        idx: NDArray[np.intp],
        xi_f: FloatArray,
        p_t1: FloatArray,
        p_t2: FloatArray,
        r_t: FloatArray,
        leg: NDArray[np.integer[Any]],
    ) -> tuple[float, float]:
        new_leg = leg != self._last_leg[idx]
        self._last_leg[idx] = leg
        recovered_before = self._tube_recovered[idx] & ~new_leg
        e = np.abs(to_tube_frame(xi_f, p_t1, p_t2)[:, 1])  # lateral offset, SPEC section 4
        in_band = e <= r_t
        edge = r_t - e
        in_edge_zone = in_band & (edge < self.r_s)
        violating = recovered_before & in_edge_zone
        onsets = violating & ~self._tube_in_violation[idx]
        if onsets.any():
            self.tube_violations += int(onsets.sum())
            self._note_violation(t)
        self._tube_in_violation[idx] = violating
        recovered = recovered_before | (in_band & ~in_edge_zone)
        self._tube_recovered[idx] = recovered
        return _min(edge[in_band]), _min(edge[in_band & recovered])

    def _note_violation(self, t: float) -> None:
        if self.first_violation_t is None:
            self.first_violation_t = float(t)

    # ------------------------------------------------------------------ results
    @property
    def series(self) -> dict[str, FloatArray]:
        """Per-snapshot minima as arrays (inf where nothing was measured), keyed by name."""
        s = self._series
        return {name: np.asarray(getattr(s, name), dtype=float) for name in s.__dataclass_fields__}

    def result(self, *, steps: int, wall_s: float) -> dict[str, Any]:
        """The metrics as a JSON-ready dict (``metrics.json``); unmeasured minima are null.

        Parameters
        ----------
        steps : int
            Control steps run (simulator) or snapshots logged (fleet run).
        wall_s : float
            Wall-clock duration of the run, s.
        """
        done = ~np.isnan(self.completion_times)
        all_done = bool(done.all())
        return {
            "n_uav": self.n_uav,
            "completed": int(done.sum()),
            "all_completed": all_done,
            "t_all_completed_s": _time(self.completion_times.max()) if all_done else None,
            "completion_times_s": [
                None if np.isnan(c) else _time(c) for c in self.completion_times
            ],
            "min_filtered_separation_m": _finite(self.min_filtered_separation),
            "min_filtered_separation_after_recovery_m": _finite(
                self.min_filtered_separation_after_recovery
            ),
            "min_separation_m": _finite(self.min_separation),
            "min_separation_after_recovery_m": _finite(self.min_separation_after_recovery),
            "min_tube_edge_distance_m": _finite(self.min_tube_edge_distance),
            "min_tube_edge_distance_after_recovery_m": _finite(
                self.min_tube_edge_distance_after_recovery
            ),
            "separation_violations": self.separation_violations,
            "tube_violations": self.tube_violations,
            "first_violation_s": self.first_violation_t,
            "deadlocked": [int(i) for i in np.flatnonzero(~done)],
            "safety_radius_m": self.r_s,
            "control_period_s": self.control_period_s,
            "steps": int(steps),
            "snapshots": self.snapshots,
            "wall_s": float(wall_s),
        }


def _time(t: float) -> float:
    """A time for the report, rounded to the microsecond (k h carries float noise)."""
    return round(float(t), 6)


def _finite(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None


def write_metrics(metrics: dict[str, Any], directory: str | Path) -> Path:
    """Write ``metrics`` as ``DIR/metrics.json`` (directory created); returns the path.

    Raises
    ------
    UTMError
        The file cannot be written.
    """
    out = Path(directory)
    try:
        out.mkdir(parents=True, exist_ok=True)
        path = out / "metrics.json"
        path.write_text(json.dumps(metrics, indent=2) + "\n")
    except OSError as e:
        raise UTMError(f"cannot write metrics to {out}: {e.strerror or e}") from e
    return path
