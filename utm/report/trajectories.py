"""Recorded trajectories of a run and their file format.

A run directory holds two files (format documented in docs/simulator.md):

``trajectories.npz`` (NumPy, compressed), T recorded frames of N UAVs:

- ``t`` (T,) float64, s
- ``p``, ``v``, ``xi`` (T, N, 2) float32: position (m), velocity (m/s), filtered position
  xi = p + v / l (m, eq. FilteredPosition); NaN where the UAV is not flying
- ``leg`` (T, N) int16: index of the current leg in the UAV's route (-1 before departure,
  len(route) once completed)
- ``area`` (T, N) int8: the ``utm.control.Area`` the UAV's xi was in when its command was
  computed (-1 when not flying)
- ``status`` (T, N) int8: 0 waiting, 1 flying, 2 completed (``utm.sim.Status``)

``routes.json``: ``{"airspace": path, "r_s", "r_a", "control_period_s", "record_period_s",
"uavs": [{"name", "route": [tube ids], "l", "v_max"}]}``.

Positions are stored in single precision (about 1 mm at 10 km) to halve the file; the record
rate is set by the scenario (``record_rate_hz``) so a long run of many UAVs stays small. On a
run longer than the recorder's frame cap the rate halves each time the cap is reached
(:class:`TrajectoryRecorder`); ``record_period_s`` is then the final, coarser interval and ``t``
holds every frame's time.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from utm.airspace import Airspace
from utm.errors import InputError, Problem
from utm.report.metrics import MetricsAccumulator, recovery_deadlines, stall_window

if TYPE_CHECKING:
    from utm.scenario import Scenario

TRAJECTORIES_FILE = "trajectories.npz"
ROUTES_FILE = "routes.json"


@dataclass(frozen=True)
class UAVRecord:
    """What a trajectory file says about one UAV: name, route (tube ids), l (1/s), v_max (m/s)."""

    name: str
    route: tuple[str, ...]
    l: float  # noqa: E741 (the paper's l_i)
    v_max: float


@dataclass(frozen=True)
class Trajectories:
    """Frames of a run (shapes in the module docstring) and the UAVs' descriptions."""

    t: NDArray[np.float64]
    p: NDArray[np.floating[Any]]
    v: NDArray[np.floating[Any]]
    xi: NDArray[np.floating[Any]]
    leg: NDArray[np.integer[Any]]
    area: NDArray[np.integer[Any]]
    status: NDArray[np.integer[Any]]
    uavs: tuple[UAVRecord, ...]
    airspace: str
    r_s: float
    r_a: float
    control_period_s: float
    record_period_s: float

    @property
    def n_uav(self) -> int:
        """Number of UAVs N."""
        return len(self.uavs)

    def save(self, directory: str | Path) -> tuple[Path, Path]:
        """Write ``trajectories.npz`` and ``routes.json`` into ``directory`` (created)."""
        out = Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        npz = out / TRAJECTORIES_FILE
        np.savez_compressed(
            npz, t=self.t, p=self.p, v=self.v, xi=self.xi,
            leg=self.leg, area=self.area, status=self.status,
        )  # fmt: skip
        meta = {
            "airspace": self.airspace,
            "r_s": self.r_s,
            "r_a": self.r_a,
            "control_period_s": self.control_period_s,
            "record_period_s": self.record_period_s,
            "uavs": [
                {"name": u.name, "route": list(u.route), "l": u.l, "v_max": u.v_max}
                for u in self.uavs
            ],
        }
        routes = out / ROUTES_FILE
        routes.write_text(json.dumps(meta, indent=2) + "\n")
        return npz, routes


def load_trajectories(directory: str | Path) -> Trajectories:
    """Read the trajectory files of a run directory; raises InputError if they are unreadable."""
    d = Path(directory)
    try:
        meta = json.loads((d / ROUTES_FILE).read_text())
        with np.load(d / TRAJECTORIES_FILE) as z:
            arrays = {k: z[k] for k in ("t", "p", "v", "xi", "leg", "area", "status")}
        uavs = tuple(
            UAVRecord(str(u["name"]), tuple(u["route"]), float(u["l"]), float(u["v_max"]))
            for u in meta["uavs"]
        )
        return Trajectories(
            **arrays,
            uavs=uavs,
            airspace=str(meta["airspace"]),
            r_s=float(meta["r_s"]),
            r_a=float(meta["r_a"]),
            control_period_s=float(meta["control_period_s"]),
            record_period_s=float(meta["record_period_s"]),
        )
    except (OSError, KeyError, ValueError, TypeError) as e:
        raise InputError([Problem(str(d), "", f"not a readable trajectory record: {e}")]) from e


MAX_FRAMES = 20_000
"""Default cap on the frames a :class:`TrajectoryRecorder` holds."""
MAX_BYTES = 256 * 2**20
"""Default cap on the bytes of frame data it holds (a large fleet gets fewer frames)."""
FRAME_BYTES_PER_UAV = 3 * 2 * 4 + 2 + 1 + 1
"""p, v, xi (float32 pairs), leg (int16), area and status (int8) of one UAV in one frame."""


class TrajectoryRecorder:
    """Collects frames at its own rate: one kept for every ``every`` calls of :meth:`tick`.

    Memory stays bounded on a run of any length: once more than ``cap`` frames are held, every
    other one is dropped and ``every`` doubles, so the frames kept stay evenly spaced (one
    per ``every`` ticks, from the first) and number between ``cap / 2`` and ``cap``, plus the
    final frame. ``cap`` is ``max_frames``, or fewer when N UAVs' frames would exceed
    ``max_bytes``.

    Frames are written into arrays allocated once for ``cap`` + 2 frames (the operating system
    backs only the pages written, so an unused cap costs no memory) and :meth:`arrays` returns
    views of them: no per-frame arrays to make and none to stack at the end.

    Parameters
    ----------
    every : int
        Keep one offered frame in ``every`` (>= 1); the first frame is always kept.
    max_frames : int, optional
        Most frames held (rounded down to an even number, at least 2); default
        :data:`MAX_FRAMES`.
    max_bytes : int, optional
        Most bytes of frame arrays held, given N at the first frame; default :data:`MAX_BYTES`.
    """

    def __init__(
        self, every: int, *, max_frames: int | None = None, max_bytes: int | None = None
    ) -> None:
        self.every = max(1, int(every))
        # Module defaults read at construction, so a test can lower them.
        self.max_frames = int(MAX_FRAMES if max_frames is None else max_frames)
        self.max_bytes = int(MAX_BYTES if max_bytes is None else max_bytes)
        self.cap: int | None = None
        """Frame cap, set at the first frame (it depends on N)."""
        self._offers = 0
        self._n = 0
        self._frames: dict[str, NDArray[Any]] = {}

    @property
    def n_frames(self) -> int:
        """Frames held now."""
        return self._n

    def tick(self) -> bool:
        """Count one step; True if its frame is to be kept (every ``every``-th, from the first)."""
        keep = self._offers % self.every == 0
        self._offers += 1
        return keep

    def keep(
        self,
        t: float,
        p: NDArray[np.float64],
        v: NDArray[np.float64],
        xi: NDArray[np.float64],
        leg: NDArray[np.integer[Any]],
        area: NDArray[np.integer[Any]],
        status: NDArray[np.integer[Any]],
    ) -> None:
        """Keep one frame (full fleet: (N, 2) p, v, xi; (N,) leg, area, status).

        A second frame at the time of the last one kept replaces it (the final state).
        """
        if self.cap is None:
            self._allocate(len(status))
        f = self._frames
        if self._n and float(f["t"][self._n - 1]) == float(t):
            self._n -= 1
        k = self._n
        grounded = np.asarray(status) != 1
        # x * 1.0 is x and x * nan is nan: one pass that also casts to float32
        blank = np.where(grounded, np.nan, 1.0)[:, None]
        f["t"][k] = t
        for name, arr in (("p", p), ("v", v), ("xi", xi)):
            np.multiply(arr, blank, out=f[name][k], casting="same_kind")
        f["leg"][k] = leg
        np.copyto(f["area"][k], area, casting="unsafe")
        np.copyto(f["area"][k], -1, where=grounded)
        f["status"][k] = status
        self._n += 1
        if self._n > self.cap:  # type: ignore[operator]
            self._decimate()

    def _allocate(self, n_uav: int) -> None:
        per_frame = n_uav * FRAME_BYTES_PER_UAV + 8
        cap = min(self.max_frames, self.max_bytes // per_frame)
        self.cap = max(2, cap - cap % 2)
        rows = self.cap + 2  # the cap, the frame that triggers a halving, the final frame
        self._frames = {
            "t": np.empty(rows, np.float64),
            **{k: np.empty((rows, n_uav, 2), np.float32) for k in ("p", "v", "xi")},
            "leg": np.empty((rows, n_uav), np.int16),
            "area": np.empty((rows, n_uav), np.int8),
            "status": np.empty((rows, n_uav), np.int8),
        }

    def _decimate(self) -> None:
        """Drop every other frame and double the interval.

        Called at cap + 1 frames: with cap even, the newest frame has an even index and is
        kept, and the frames left are those at multiples of the new ``every``.
        """
        kept = (self._n + 1) // 2
        for arr in self._frames.values():
            arr[:kept] = arr[: self._n : 2].copy()
        self._n = kept
        self.every *= 2

    def arrays(self) -> dict[str, NDArray[Any]]:
        """The kept frames: ``t`` (T,), ``p`` (T, N, 2), ... (views of the recorder's arrays)."""
        if not self._frames:
            return {k: np.empty(0) for k in ("t", "p", "v", "xi", "leg", "area", "status")}
        return {k: arr[: self._n] for k, arr in self._frames.items()}


def leg_frames(
    traj: Trajectories, airspace: Airspace
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Every UAV's legs as padded arrays: p_t1, p_t2 (N, L, 2) and r_t (N, L), m.

    Raises
    ------
    UnknownNameError
        A route names a tube the airspace does not have (wrong airspace for the record).
    """
    from utm.sim.legs import Legs  # the simulator's (imported here: utm.sim imports this)

    legs = Legs.of_routes([[airspace.tube(t) for t in u.route] for u in traj.uavs])
    return legs.p_t1, legs.p_t2, legs.r_t


def replay_metrics(
    traj: Trajectories, airspace: Airspace, scenario: Scenario | None = None
) -> MetricsAccumulator:
    """Feed a metrics accumulator with the recorded frames (completions from ``status``).

    The accumulator is ``MetricsAccumulator.for_scenario(scenario)`` when the scenario is
    given (its ``recovery_deadline`` and ``stall_window`` keys apply), else the record's own
    names, r_s, r_v,i and the documented defaults. The minima are those of the recorded
    frames, i.e. at the record rate; ``utm sim``'s own ``metrics.json`` is accumulated every
    control step.
    """
    acc = (
        record_accumulator(traj) if scenario is None else MetricsAccumulator.for_scenario(scenario)
    )
    return replay_into(acc, traj, airspace)


def replay_into(
    acc: MetricsAccumulator,
    traj: Trajectories,
    airspace: Airspace,
    each: Callable[[int, NDArray[np.int8]], None] | None = None,
) -> MetricsAccumulator:
    """Feed ``acc`` the recorded frames in order: completions from ``status``, the flying
    UAVs' positions on their legs (the one replay of the report, :func:`replay_metrics`, and of
    the city figures, ``utm.report.city_figures.city_view``); ``each(k, status)`` after frame
    k. Returns ``acc``."""
    p_t1, p_t2, r_t = leg_frames(traj, airspace)
    n_legs = np.array([len(u.route) for u in traj.uavs])
    rows_all = np.arange(traj.n_uav)
    for k, t in enumerate(traj.t):
        status = traj.status[k]
        acc.complete(np.flatnonzero(status == 2), float(t))
        rows = np.flatnonzero(status == 1)
        leg = np.clip(traj.leg[k][rows].astype(np.int64), 0, n_legs[rows] - 1)
        acc.update_rows(
            float(t), rows_all[rows],
            traj.p[k][rows].astype(float), traj.xi[k][rows].astype(float),
            p_t1[rows, leg], p_t2[rows, leg], r_t[rows, leg], leg,
        )  # fmt: skip
        if each is not None:
            each(k, status)
    return acc


def record_accumulator(traj: Trajectories) -> MetricsAccumulator:
    """An accumulator from what a record says (no scenario at hand): the default windows."""
    v_max = np.array([u.v_max for u in traj.uavs])
    return MetricsAccumulator(
        traj.n_uav,
        traj.r_s,
        control_period_s=traj.control_period_s,
        names=[u.name for u in traj.uavs],
        recovery_deadline_s=recovery_deadlines(traj.r_a, v_max),
        r_v=v_max / np.array([u.l for u in traj.uavs]),
        stall_window_s=stall_window(traj.r_a, v_max),
    )
