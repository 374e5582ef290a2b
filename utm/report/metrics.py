"""Safety and completion metrics of a run, accumulated snapshot by snapshot.

One accumulator serves every way of running a fleet, so that ``utm sim``, ``utm run`` and
``utm report`` write the same ``metrics.json`` keys with the same meaning:

- the fast-time simulator feeds it every control step;
- a fleet run (agents over Zenoh, states logged to SQLite) feeds it time-aligned snapshots
  read back from the log, and the completion events it recorded.

API::

    acc = MetricsAccumulator.for_scenario(scenario)   # names, deadlines, r_v, stall window
    # or MetricsAccumulator(n_uav, r_s, control_period_s=h, names=None,
    #                       recovery_deadline_s=None, r_v=None, stall_window_s=None)
    for each snapshot, in time order:
        acc.update(t, p, xi, flying, p_t1, p_t2, r_t, leg)
        #   t: float, s;  p, xi: (N, 2) positions and filtered positions (rows of UAVs that
        #   are not flying are ignored, NaN is fine);  flying: (N,) bool;  p_t1, p_t2: (N, 2)
        #   centreline start and end of each UAV's current leg;  r_t: (N,) its half-width;
        #   leg: (N,) int, index of the current leg in the UAV's route
        acc.complete(uavs, t)     # uavs: int indices that completed their mission at time t
        acc.stalled               # (N,) bool: flying UAVs with no progress for the window
    metrics = acc.result(steps=..., wall_s=..., end_reason=...)   # dict, JSON-ready
    acc.series                                    # per-snapshot minima, for figures

Definitions (the full text, with the measured figures behind the defaults, is in
docs/simulator.md, "Metrics"):

- *Filtered separation* of a pair: |xi_i - xi_j| over flying UAVs; *physical separation*:
  |p_i - p_j|. The law guarantees the first (>= 2 r_s); Proposition 1 bounds the second.
- *Separation window* of UAV i: opens at its entry (first snapshot it flies) and closes at
  the first snapshot at which no other flying UAV is within 2 r_s of its xi (recovered), or
  at entry + deadline_i (unrecovered: one separation violation). A pair counts once the
  window of either UAV has closed.
- *Tube window*, per UAV and leg: opens at the first snapshot on that leg at which xi is in
  the leg's band (|y| <= r_t); closes when |y| <= r_t - r_s (recovered) or at opening +
  deadline_i (unrecovered: one tube violation). After it closes every snapshot on that leg
  counts, in the band or not: the edge distance r_t - |y| may be negative.
- *Violations* are episodes, each counted once when it starts: a counted pair closer than
  2 r_s (filtered); a counted pair closer than its physical bound 2 r_s - r_v,i - r_v,j;
  a UAV with |y| > r_t - r_s after its tube window closed.
- *Stalled*: flying, and no progress along its route for the stall window (progress: a leg
  switch, or distance-to-go on the leg at least :data:`PROGRESS_STEP_RS` r_s below its best
  on that leg).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from utm.errors import UTMError
from utm.report.leg_windows import leg_windows
from utm.report.nearest import nearest_within

if TYPE_CHECKING:
    from utm.scenario import Scenario

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

SMALL_FLEET = 32
"""Up to this many flying UAVs, nearest distances come from the full table (faster)."""

RECOVERY_FACTOR = 20.0
"""Default recovery deadline of UAV i: ``RECOVERY_FACTOR * r_a / v_m,i`` s (the time to
cross the avoidance radius at full speed, twenty times; measured headroom in docs/simulator.md)."""

STALL_FACTOR = 60.0
"""Default stall window: ``STALL_FACTOR * r_a / min_i v_m,i`` s (see docs/simulator.md)."""

PROGRESS_STEP_RS = 0.5
"""A UAV progresses when its distance-to-go drops by this many r_s below its best on the leg."""

NEAREST_BOUND_RS = 4.0
"""Nearest distances are queried up to this many r_s (exact below; the minima fall back to an
unbounded query when nothing is that close)."""

SERIES_CAP = 20_000
"""Beyond this many entries, :attr:`MetricsAccumulator.series` pools pairs of entries."""

END_REASONS = ("all_completed", "time_limit", "gridlock", "interrupted")
"""Values of ``end_reason`` in ``metrics.json``."""

_MIN_KEYS = (
    "min_filtered_separation",
    "min_filtered_separation_after_recovery",
    "min_separation",
    "min_tube_edge_distance",
    "min_tube_edge_distance_after_recovery",
)


def recovery_deadlines(r_a: float, v_max: ArrayLike) -> FloatArray:
    """Default recovery deadlines, s: ``RECOVERY_FACTOR * r_a / v_m,i`` for each v_m,i."""
    return RECOVERY_FACTOR * float(r_a) / np.asarray(v_max, dtype=float)


def stall_window(r_a: float, v_max: ArrayLike) -> float:
    """Default stall window, s: ``STALL_FACTOR * r_a / min_i v_m,i``."""
    v = np.asarray(v_max, dtype=float)
    return STALL_FACTOR * float(r_a) / float(v.min()) if v.size else np.inf


def default_recovery_deadlines(scenario: Scenario) -> FloatArray:
    """Per-UAV recovery deadlines of ``scenario``, s (:func:`recovery_deadlines`).

    Returns
    -------
    (N,) float
    """
    return recovery_deadlines(scenario.params.r_a, [u.v_max for u in scenario.uavs])


def default_stall_window(scenario: Scenario) -> float:
    """Default stall window of ``scenario``, s (:func:`stall_window`)."""
    return stall_window(scenario.params.r_a, [u.v_max for u in scenario.uavs])


def kd_tree(points: FloatArray) -> cKDTree:
    """A k-d tree on ``points`` for :func:`nearest_distances` and :func:`close_pairs`.

    Unbalanced and uncompacted: it builds about twice as fast, and every query answers the
    same (distances do not depend on the tree's shape).
    """
    return cKDTree(points, balanced_tree=False, compact_nodes=False)


def nearest_distances(
    points: FloatArray, tree: cKDTree | None = None, bound: float = np.inf
) -> FloatArray:
    """Distance from each point to its nearest other point; inf if there is only one.

    Parameters
    ----------
    points : (M, 2) float
    tree : cKDTree, optional
        :func:`kd_tree` of ``points``, if already built (used above :data:`SMALL_FLEET`).
    bound : float
        Above :data:`SMALL_FLEET`, distances not below ``bound`` may come back as inf (the
        search stops there: much faster); those below are exact. With a finite bound and no
        tree, a grid answers (``utm.report.nearest``, the same values as the tree).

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
    if tree is None and np.isfinite(bound):
        return nearest_within(points, None, bound)  # no tree to build: a grid, compiled
    tree = tree if tree is not None else kd_tree(points)
    d, _ = tree.query(points, k=2, distance_upper_bound=bound)
    return np.asarray(d[:, 1], dtype=float)


def _nearest_minima(
    nn: FloatArray, points: FloatArray, tree: cKDTree | None, bound: float, mask: BoolArray
) -> tuple[float, float]:
    """The smallest exact nearest distance of all ``points`` and of ``points[mask]``, given
    their bounded ones ``nn`` (:func:`nearest_distances` with ``bound``).

    A bounded value below ``bound`` is exact, and every inf stands for a distance not below
    it; only when all of a set's values are inf are the exact distances queried (once).
    """
    low, low_mask = _min(nn), _min(nn[mask])
    needs = (low >= bound and nn.size) or (low_mask >= bound and mask.any())
    if not needs or len(points) <= SMALL_FLEET:  # a small fleet's table is exact, unbounded
        return low, low_mask
    exact = nearest_distances(points, tree)
    return _min(exact), _min(exact[mask])


def close_pairs(points: FloatArray, radius: float, tree: cKDTree | None = None) -> NDArray[np.intp]:
    """Pairs (K, 2) of rows of ``points`` strictly closer than ``radius``, a < b."""
    if len(points) < 2 or radius <= 0:
        return np.empty((0, 2), dtype=np.intp)
    tree = tree if tree is not None else kd_tree(points)
    pairs = tree.query_pairs(radius, output_type="ndarray")
    gap = points[pairs[:, 0]] - points[pairs[:, 1]]
    d = np.sqrt(gap[:, 0] * gap[:, 0] + gap[:, 1] * gap[:, 1])  # np.linalg.norm, bit for bit
    return np.asarray(pairs[d < radius], dtype=np.intp)


def _min(values: FloatArray) -> float:
    return float(values.min()) if values.size else float("inf")


def _per_uav(value: ArrayLike | None, n: int, missing: float) -> FloatArray:
    """A scalar or (N,) setting as an (N,) float array (``missing`` for None)."""
    if value is None:
        return np.full(n, missing)
    return np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy()


class _Series:
    """Per-snapshot minima with bounded memory: past ``cap`` entries, pairs are pooled.

    After each pooling an entry stands for twice as many snapshots (``stride``): minima
    over the pooled snapshots, the earliest t, the largest n_flying.
    """

    def __init__(self, cap: int) -> None:
        self.cap = max(2, int(cap))
        self.stride = 1
        self.rows: dict[str, list[float]] = {k: [] for k in ("t", *_MIN_KEYS, "n_flying")}
        self._bucket: dict[str, float] | None = None
        self._count = 0

    def add(self, t: float, mins: dict[str, float], n_flying: int) -> None:
        b = self._bucket
        if b is None:
            self._bucket = {"t": t, **mins, "n_flying": float(n_flying)}
        else:
            for k in _MIN_KEYS:
                b[k] = min(b[k], mins[k])
            b["n_flying"] = max(b["n_flying"], float(n_flying))
        self._count += 1
        if self._count >= self.stride:
            self._flush()
        if len(self.rows["t"]) >= self.cap:
            self._pool()

    def _flush(self) -> None:
        if self._bucket is not None:
            for k, v in self._bucket.items():
                self.rows[k].append(v)
        self._bucket, self._count = None, 0

    def _pool(self) -> None:
        for k, values in self.rows.items():
            a = np.asarray(values, dtype=float)
            m = len(a) // 2 * 2
            if k == "t":
                pooled = a[:m:2]
            elif k == "n_flying":
                pooled = np.maximum(a[:m:2], a[1:m:2])
            else:
                pooled = np.minimum(a[:m:2], a[1:m:2])
            self.rows[k] = [*pooled.tolist(), *a[m:].tolist()]
        self.stride *= 2

    def arrays(self) -> dict[str, FloatArray]:
        out = {k: np.asarray(v, dtype=float) for k, v in self.rows.items()}
        if self._bucket is not None:
            out = {k: np.append(v, self._bucket[k]) for k, v in out.items()}
        return out


class MetricsAccumulator:
    """Minima, violations, recovery, stalls and completions over a run (module docstring).

    Parameters
    ----------
    n_uav : int
        Number of UAVs of the scenario (flying or not).
    r_s : float
        Safety radius, m.
    control_period_s : float
        Control period of the run, reported as is.
    names : sequence of str, optional
        UAV names for the lists of the result (default ``uav1``, ``uav2``...).
    recovery_deadline_s : float or (N,) float, optional
        How long a UAV's separation window (from its entry) and tube window (from the
        opening on each leg) may stay open, s. None: inf (windows close only on recovery).
    r_v : float or (N,) float, optional
        r_v,i = v_m,i / l_i, m, for the physical bound 2 r_s - r_v,i - r_v,j. None: 0.
    stall_window_s : float, optional
        No progress for this long makes a flying UAV stalled. None: no stall detection.
    keep_series : bool
        Keep the per-snapshot minima in :attr:`series` (for figures).
    series_cap : int
        Entries of :attr:`series` beyond which pairs are pooled (bounded memory).
    """

    def __init__(
        self,
        n_uav: int,
        r_s: float,
        *,
        control_period_s: float,
        names: list[str] | tuple[str, ...] | None = None,
        recovery_deadline_s: ArrayLike | None = None,
        r_v: ArrayLike | None = None,
        stall_window_s: float | None = None,
        keep_series: bool = True,
        series_cap: int = SERIES_CAP,
    ) -> None:
        n = self.n_uav = int(n_uav)
        self.r_s = float(r_s)
        self.control_period_s = float(control_period_s)
        self.names = list(names) if names is not None else [f"uav{i + 1}" for i in range(n)]
        if len(self.names) != n:
            raise ValueError(f"{len(self.names)} names for {n} UAVs")
        self.recovery_deadline_s = _per_uav(recovery_deadline_s, n, np.inf)
        self.r_v = _per_uav(r_v, n, 0.0)
        self.stall_window_s = None if stall_window_s is None else float(stall_window_s)
        self.keep_series = keep_series
        self.completion_times = np.full(n, np.nan)
        self._last_leg = np.full(n, -1, dtype=np.int64)
        # Separation windows.
        self._entry_t = np.full(n, np.nan)
        self._sep_closed = np.zeros(n, dtype=bool)
        self._sep_unrecovered = np.zeros(n, dtype=bool)
        self._sep_recovery_s = np.full(n, np.nan)
        self._pairs_in_violation = np.empty(0, dtype=np.int64)
        self._phys_in_violation = np.empty(0, dtype=np.int64)
        # Tube windows, for the current leg of each UAV.
        self._tube_open_t = np.full(n, np.nan)
        self._tube_closed = np.zeros(n, dtype=bool)
        self._tube_unrecovered = np.zeros(n, dtype=bool)
        self._tube_recovery_s = np.full(n, np.nan)  # longest over legs
        self._tube_in_violation = np.zeros(n, dtype=bool)
        # Progress along the route.
        self._best_to_go = np.full(n, np.inf)
        self._progress_t = np.full(n, np.nan)
        self._stalled = np.zeros(n, dtype=bool)
        self._idle_max_s = np.zeros(n)  # longest no-progress interval, per UAV
        self.separation_violations = 0
        self.tube_violations = 0
        self.physical_separation_violations = 0
        self.min_filtered_separation = np.inf
        self.min_filtered_separation_after_recovery = np.inf
        self.min_separation = np.inf
        self.min_separation_after_recovery = np.inf
        self.min_tube_edge_distance = np.inf
        self.min_tube_edge_distance_after_recovery = np.inf
        self.first_violation_t: float | None = None
        self.snapshots = 0
        self._series = _Series(series_cap)

    @classmethod
    def for_scenario(cls, scenario: Scenario, *, keep_series: bool = True) -> MetricsAccumulator:
        """The accumulator of a run of ``scenario``: its names, r_s, period, r_v,i, and its
        ``recovery_deadline`` / ``stall_window`` or the documented defaults."""
        deadline: ArrayLike = (
            default_recovery_deadlines(scenario)
            if scenario.recovery_deadline is None
            else scenario.recovery_deadline
        )
        window = (
            default_stall_window(scenario)
            if scenario.stall_window is None
            else scenario.stall_window
        )
        return cls(
            scenario.n_uav,
            scenario.params.r_s,
            control_period_s=scenario.period,
            names=[u.name for u in scenario.uavs],
            recovery_deadline_s=deadline,
            r_v=[u.v_max / u.l for u in scenario.uavs],
            stall_window_s=window,
            keep_series=keep_series,
        )

    # ------------------------------------------------------------------ feeding
    def update(
        self,
        t: float,
        p: FloatArray,
        xi: FloatArray,
        flying: BoolArray,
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
        xi_tree: cKDTree | None = None,
    ) -> None:
        """:meth:`update` given only the M flying UAVs: ``rows`` (M,) their indices, the
        other arrays (M, 2) or (M,) their rows (what the simulator has at hand).

        ``xi_tree``: a :func:`kd_tree` of ``xi`` if the caller has one (the simulator builds
        it once a step and checks departures against it too).
        """
        t = float(t)
        rows = np.asarray(rows, dtype=np.intp)
        self.snapshots += 1
        if rows.size == 0:
            self._idle(t)
            return
        leg = np.asarray(leg, dtype=np.int64)
        entering = np.isnan(self._entry_t[rows])
        self._entry_t[rows[entering]] = t
        new_leg = leg != self._last_leg[rows]
        self._last_leg[rows] = leg
        sep, sep_after, counted = self._separation(t, rows, xi, xi_tree)
        phys, phys_after = self._physical(t, rows, p, counted)
        edge, edge_after = self._legs(t, rows, xi, p_t1, p_t2, r_t, new_leg)
        mins = dict(zip(_MIN_KEYS, (sep, sep_after, phys, edge, edge_after), strict=True))
        for k, v in mins.items():
            setattr(self, k, min(getattr(self, k), v))
        self.min_separation_after_recovery = min(self.min_separation_after_recovery, phys_after)
        if self.keep_series:
            self._series.add(t, mins, len(rows))

    def _idle(self, t: float) -> None:
        """A snapshot with nobody flying: what :meth:`update_rows` does on zero rows."""
        self._pairs_in_violation = np.empty(0, dtype=np.int64)
        self._phys_in_violation = np.empty(0, dtype=np.int64)
        self._stalled[:] = False
        if self.keep_series:
            self._series.add(t, dict.fromkeys(_MIN_KEYS, float("inf")), 0)

    def complete(self, uavs: NDArray[np.integer[Any]] | list[int], t: float) -> None:
        """Record that ``uavs`` (int indices) completed their missions at time ``t``."""
        uavs = np.asarray(uavs, dtype=np.int64)
        first = uavs[np.isnan(self.completion_times[uavs])]
        self.completion_times[first] = t
        self._stalled[uavs] = False

    # ------------------------------------------------------------------ measures
    def _pair_keys(self, rows: NDArray[np.intp], pairs: NDArray[np.intp]) -> NDArray[np.int64]:
        a, b = rows[pairs[:, 0]], rows[pairs[:, 1]]
        return np.minimum(a, b).astype(np.int64) * self.n_uav + np.maximum(a, b)

    def _separation(
        self, t: float, rows: NDArray[np.intp], xi: FloatArray, tree: cKDTree | None = None
    ) -> tuple[float, float, BoolArray]:
        """Filtered separation: minima, windows, episodes; returns the counted UAVs (M,)."""
        two_rs = 2.0 * self.r_s
        bound = NEAREST_BOUND_RS * self.r_s
        nn = nearest_distances(xi, tree, bound)
        free = nn >= two_rs
        closed_before = self._sep_closed[rows]
        late = t - self._entry_t[rows] >= self.recovery_deadline_s[rows] - 1e-9
        by_deadline = ~closed_before & ~free & late
        recovered = ~closed_before & free
        self._sep_recovery_s[rows[recovered]] = t - self._entry_t[rows[recovered]]
        counted = closed_before | by_deadline
        if by_deadline.any():
            self._sep_unrecovered[rows[by_deadline]] = True
            self.separation_violations += int(by_deadline.sum())
            self._note_violation(t)
        violating = np.empty(0, dtype=np.int64)
        if not free.all():
            pairs = close_pairs(xi, two_rs, tree)
            now = counted[pairs[:, 0]] | counted[pairs[:, 1]]
            before = closed_before[pairs[:, 0]] | closed_before[pairs[:, 1]]
            # A pair that becomes counted by a deadline is inside that UAV's own violation.
            onsets = np.setdiff1d(
                self._pair_keys(rows, pairs[now & before]), self._pairs_in_violation
            )
            if onsets.size:
                self.separation_violations += int(onsets.size)
                self._note_violation(t)
            violating = self._pair_keys(rows, pairs[now])
        self._pairs_in_violation = np.unique(violating)
        self._sep_closed[rows] = counted | recovered
        after = counted | recovered
        low, low_after = _nearest_minima(nn, xi, tree, bound, after)
        return low, low_after, after

    def _physical(
        self, t: float, rows: NDArray[np.intp], p: FloatArray, counted: BoolArray
    ) -> tuple[float, float]:
        """Physical separation: minima and episodes below each counted pair's bound."""
        # No tree: the bounded nearest distances come from a grid; a tree is built only if a
        # pair is close (close_pairs) or nothing is near (the exact minima).
        bound = NEAREST_BOUND_RS * self.r_s
        nn = nearest_distances(p, None, bound)
        rv = self.r_v[rows]
        widest = 2.0 * self.r_s - 2.0 * _min(rv) if rv.size else 0.0
        violating = np.empty(0, dtype=np.int64)
        if nn.size and _min(nn) < widest:
            pairs = close_pairs(p, widest)
            a, b = pairs[:, 0], pairs[:, 1]
            d = np.linalg.norm(p[a] - p[b], axis=1)
            below = (d < 2.0 * self.r_s - rv[a] - rv[b]) & (counted[a] | counted[b])
            violating = np.unique(self._pair_keys(rows, pairs[below]))
            onsets = np.setdiff1d(violating, self._phys_in_violation)
            if onsets.size:
                self.physical_separation_violations += int(onsets.size)
                self._note_violation(t)
        self._phys_in_violation = violating
        return _nearest_minima(nn, p, None, bound, counted)

    def _legs(
        self,
        t: float,
        rows: NDArray[np.intp],
        xi: FloatArray,
        p_t1: FloatArray,
        p_t2: FloatArray,
        r_t: FloatArray,
        new_leg: BoolArray,
    ) -> tuple[float, float]:
        """Tube windows and progress in one compiled pass (``utm.report.leg_windows``), the
        same bit for bit as the NumPy code it replaced (tests/reference_leg_windows.py)."""
        self._stalled[:] = False
        window = np.inf if self.stall_window_s is None else float(self.stall_window_s)
        edge, edge_after, n_new = leg_windows(
            t, rows, np.ascontiguousarray(xi, dtype=float),
            np.ascontiguousarray(p_t1, dtype=float), np.ascontiguousarray(p_t2, dtype=float),
            np.ascontiguousarray(r_t, dtype=float), np.ascontiguousarray(new_leg, dtype=bool),
            self.r_s, PROGRESS_STEP_RS, window, self.recovery_deadline_s,
            self._tube_open_t, self._tube_closed, self._tube_in_violation,
            self._tube_recovery_s, self._tube_unrecovered,
            self._best_to_go, self._progress_t, self._idle_max_s, self._stalled,
        )  # fmt: skip
        if n_new:
            self.tube_violations += int(n_new)
            self._note_violation(t)
        return float(edge), float(edge_after)

    def _note_violation(self, t: float) -> None:
        if self.first_violation_t is None:
            self.first_violation_t = float(t)

    # ------------------------------------------------------------------ results
    @property
    def stalled(self) -> BoolArray:
        """(N,) bool: flying at the last snapshot, with no progress for the stall window."""
        return self._stalled.copy()

    @property
    def unrecovered(self) -> BoolArray:
        """(N,) bool: UAVs whose separation or (some leg's) tube window closed by deadline."""
        return self._sep_unrecovered | self._tube_unrecovered

    @property
    def series(self) -> dict[str, FloatArray]:
        """Per-snapshot minima as arrays (inf where nothing was measured), keyed by name.

        Keys ``t``, ``n_flying`` and the ``min_*`` of the result (without ``_m``); past
        ``series_cap`` entries, each entry pools consecutive snapshots (module docstring).
        """
        return self._series.arrays()

    def _names(self, mask: BoolArray) -> list[str]:
        return [self.names[i] for i in np.flatnonzero(mask)]

    def result(self, *, steps: int, wall_s: float, end_reason: str | None = None) -> dict[str, Any]:
        """The metrics as a JSON-ready dict (``metrics.json``); unmeasured minima are null.

        Parameters
        ----------
        steps : int
            Control steps run (simulator) or snapshots logged (fleet run).
        wall_s : float
            Wall-clock duration of the run, s.
        end_reason : str, optional
            One of :data:`END_REASONS`. None: ``all_completed`` if every UAV completed,
            else ``time_limit``.

        Raises
        ------
        ValueError
            An ``end_reason`` not in :data:`END_REASONS`.
        """
        done = ~np.isnan(self.completion_times)
        all_done = bool(done.all())
        if end_reason is None:
            end_reason = "all_completed" if all_done else "time_limit"
        if end_reason not in END_REASONS:
            raise ValueError(f"end_reason must be one of {END_REASONS}, got {end_reason!r}")
        return {
            "n_uav": self.n_uav,
            "end_reason": end_reason,
            "completed": int(done.sum()),
            "all_completed": all_done,
            "not_completed": self._names(~done),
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
            "physical_separation_bound_m": self.physical_bound(),
            "min_tube_edge_distance_m": _finite(self.min_tube_edge_distance),
            "min_tube_edge_distance_after_recovery_m": _finite(
                self.min_tube_edge_distance_after_recovery
            ),
            "separation_violations": self.separation_violations,
            "physical_separation_violations": self.physical_separation_violations,
            "tube_violations": self.tube_violations,
            "first_violation_s": self.first_violation_t,
            "unrecovered_uavs": self._names(self.unrecovered),
            "stalled_uavs": self._names(self._stalled),
            "recovery_deadline_s": {
                "min": _finite(_min(self.recovery_deadline_s)),
                "max": _finite(float(self.recovery_deadline_s.max(initial=-np.inf))),
            },
            "max_separation_recovery_s": _nanmax(self._sep_recovery_s),
            "max_tube_recovery_s": _nanmax(self._tube_recovery_s),
            "stall_window_s": self.stall_window_s,
            "max_no_progress_s": _time(self._idle_max_s.max(initial=0.0)),
            "safety_radius_m": self.r_s,
            "control_period_s": self.control_period_s,
            "steps": int(steps),
            "snapshots": self.snapshots,
            "wall_s": float(wall_s),
        }

    def physical_bound(self) -> float:
        """The smallest pair bound 2 r_s - r_v,i - r_v,j, m (the two largest r_v)."""
        rv = np.sort(self.r_v)[::-1]
        pair = rv[:2].sum() if rv.size >= 2 else 2.0 * rv.sum()
        return float(2.0 * self.r_s - pair)


def _time(t: float) -> float:
    """A time for the report, rounded to the microsecond (k h carries float noise)."""
    return round(float(t), 6)


def _nanmax(values: FloatArray) -> float | None:
    """Largest non-NaN value as a report time, or None if there is none."""
    seen = values[~np.isnan(values)]
    return _time(seen.max()) if seen.size else None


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
