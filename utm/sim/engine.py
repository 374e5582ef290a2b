"""The fast-time simulator: one Python loop over control steps, arrays for everything else.

Each step, for the M flying UAVs at once:

1. departures: due UAVs whose starts are clear of every safety area enter;
2. neighbours: pairs within r_a + r_s (filtered positions) and r_d (positions), k-d tree;
3. commands: ``utm.control.fleet_commands`` in the frame of each UAV's current leg, with the
   discrete-time remedy for the control period h (SPEC section 6);
4. vehicles: ``utm.control.vehicle.step``, the exact zero-order-hold update (SPEC section 5);
5. legs: on ``utm.control.arrived`` a UAV goes to its next leg; after its last it has
   completed its mission and leaves the airspace (no one's neighbour any more);
6. metrics on the new state, every step; trajectory frames at the scenario's record rate.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from utm.control import arrived
from utm.report.metrics import MetricsAccumulator
from utm.report.trajectories import Trajectories, TrajectoryRecorder, UAVRecord
from utm.scenario import Scenario
from utm.sim.departures import clear_to_enter
from utm.sim.fleet import FleetState, Status
from utm.sim.legs import Legs
from utm.sim.step import control_step

Progress = Callable[[float, int, int], None]
"""``progress(t, completed, n_uav)``: called now and then with the simulated time (s)."""


@dataclass(frozen=True)
class SimResult:
    """What a run produced.

    Attributes
    ----------
    scenario : Scenario
        The scenario as run (with any overrides).
    metrics : dict
        The ``metrics.json`` content (utm.report.metrics).
    trajectories : Trajectories
        The recorded frames.
    series : dict of str to (S,) float
        Per-step minima (every control step), from the metrics accumulator.
    state : FleetState
        The fleet at the end.
    t_end : float
        Simulated time at the end, s.
    """

    scenario: Scenario
    metrics: dict[str, Any]
    trajectories: Trajectories
    series: dict[str, NDArray[np.float64]]
    state: FleetState
    t_end: float


def simulate(
    scenario: Scenario,
    *,
    progress: Progress | None = None,
    max_steps: int | None = None,
) -> SimResult:
    """Fly every UAV of ``scenario`` until all complete or the time limit passes.

    Parameters
    ----------
    scenario : Scenario
    progress : callable, optional
        ``progress(t, completed, n_uav)``, called about 200 times over the run.
    max_steps : int, optional
        Stop after this many control steps (tests; the time limit still applies).

    Returns
    -------
    SimResult
    """
    h = scenario.period
    params = scenario.params
    n = scenario.n_uav
    n_steps = math.ceil(scenario.time_limit / h - 1e-9)
    if max_steps is not None:
        n_steps = min(n_steps, max_steps)
    state = FleetState.initial(scenario)
    legs = Legs.of(scenario)
    starts = scenario.starts()
    v0 = state.v.copy()
    departure = np.array([u.departure for u in scenario.uavs], dtype=float)
    acc = MetricsAccumulator(n, params.r_s, control_period_s=h)
    recorder = TrajectoryRecorder(max(1, round(scenario.record_period / h)))
    report_every = max(1, n_steps // 200)

    def measure(t: float) -> None:
        rows = np.flatnonzero(state.flying)
        p1, p2, r_t, _ = legs.current(rows, state.leg[rows])
        xi = state.p[rows] + state.v[rows] / state.l[rows, None]
        acc.update_rows(t, rows, state.p[rows], xi, p1, p2, r_t, state.leg[rows])

    wall0 = time.perf_counter()
    t = 0.0
    steps = 0
    for k in range(n_steps):
        t = k * h
        _depart(state, t, departure, starts, v0, params.r_s)
        if k == 0:
            measure(t)
        rows = np.flatnonzero(state.flying)
        if rows.size == 0 and not (state.status == Status.WAITING).any():
            break
        p1, p2, r_t, limit = legs.current(rows, state.leg[rows])
        if rows.size:
            v_max = np.minimum(state.v_max[rows], limit)
            p, v, area = control_step(
                state.p[rows], state.v[rows], state.l[rows], v_max, p1, p2, r_t,
                params, scenario.r_d, h,
            )  # fmt: skip
            state.area[rows] = area
        if recorder.tick():
            recorder.keep(t, state.p, state.v, state.xi, state.leg, state.area, state.status)
        steps = k + 1
        t = steps * h
        if rows.size == 0:
            measure(t)
            continue
        state.p[rows] = p
        state.v[rows] = v
        done = arrived(p, p1, p2, r_t, params.eps_0)
        if done.any():
            switched = rows[done]
            state.leg[switched] += 1
            finished = switched[state.leg[switched] >= legs.n_legs[switched]]
            state.status[finished] = Status.COMPLETED
            state.area[finished] = -1
            acc.complete(finished, t)
        measure(t)
        if progress is not None and steps % report_every == 0:
            progress(t, int((state.status == Status.COMPLETED).sum()), n)
        if (state.status == Status.COMPLETED).all():
            break
    wall = time.perf_counter() - wall0
    recorder.keep(t, state.p, state.v, state.xi, state.leg, state.area, state.status)
    if progress is not None:
        progress(t, int((state.status == Status.COMPLETED).sum()), n)
    return SimResult(
        scenario=scenario,
        metrics=acc.result(steps=steps, wall_s=wall),
        trajectories=_trajectories(scenario, recorder),
        series=acc.series,
        state=state,
        t_end=t,
    )


def _depart(
    state: FleetState,
    t: float,
    departure: NDArray[np.float64],
    starts: NDArray[np.float64],
    v0: NDArray[np.float64],
    r_s: float,
) -> None:
    """Let due, clear UAVs enter (in place)."""
    due = np.flatnonzero((state.status == Status.WAITING) & (departure <= t + 1e-9))
    if due.size == 0:
        return
    flying = state.flying
    xi_flying = state.p[flying] + state.v[flying] / state.l[flying, None]
    enter = due[clear_to_enter(starts[due], xi_flying, r_s)]
    state.p[enter] = starts[enter]
    state.v[enter] = v0[enter]
    state.status[enter] = Status.FLYING


def _trajectories(scenario: Scenario, recorder: TrajectoryRecorder) -> Trajectories:
    frames = recorder.arrays()
    return Trajectories(
        **frames,
        uavs=tuple(UAVRecord(u.name, u.route, u.l, u.v_max) for u in scenario.uavs),
        airspace=scenario.airspace_file,
        r_s=scenario.params.r_s,
        r_a=scenario.params.r_a,
        control_period_s=scenario.period,
        record_period_s=recorder.every * scenario.period,
    )
