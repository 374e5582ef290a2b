"""The calculation-speed comparison of paper Section VI-A-2 (specification §7), reproducible.

One trial: UAV 1 starts at rest at p_t1, the other N - 1 at random separated positions inside
the tube, moving at ``others_velocity``; every UAV is flown by the method under test with the
exact vehicle model (``utm.control.vehicle.step``) until UAV 1 passes the finishing line
(``utm.control.arrived``, Assumption 4); UAVs that pass leave the airspace. What is timed,
with ``time.perf_counter``, is the controller alone, once per control step:

- ``law``: the neighbour search of the simulator (``utm.sim.neighbour_pairs``) and the call to
  ``utm.control.fleet_commands`` for every flying UAV;
- ``planner_<coupling>``: :meth:`RecedingHorizonPlanner.commands`, the optimisation.

Both methods fly the same initial configurations (drawn from ``(seed, N, r_s, trial)``).
"""

from __future__ import annotations

import dataclasses
import math
import platform
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree
from threadpoolctl import threadpool_limits

import utm
from utm.control import ControlParams, arrived, fleet_commands, vehicle
from utm.errors import ParameterError
from utm.planning.horizon_problem import FloatArray
from utm.planning.receding_horizon import PlannerParams, RecedingHorizonPlanner
from utm.planning.sweep_file import CalcSpeedConfig, Sweep
from utm.sim.neighbour_pairs import neighbour_pairs

LAW = "law"


def planner_method(coupling: str) -> str:
    """The method name of the planner with this coupling (``planner_centralised``...)."""
    return f"planner_{coupling}"


@dataclass(frozen=True, slots=True)
class Setting:
    """One point of the sweep: N UAVs with safety radius r_s (m)."""

    n_uav: int
    r_s: float


def settings(sweep: Sweep) -> list[Setting]:
    """N at ``at_r_s``, then r_s at ``at_n_uav``, each setting once, in that order."""
    out: list[Setting] = []
    for s in [Setting(n, sweep.at_r_s) for n in sweep.n_uav] + [
        Setting(sweep.at_n_uav, r) for r in sweep.r_s
    ]:
        if s not in out:
            out.append(s)
    return out


@dataclass(frozen=True, slots=True)
class Fleet:
    """What both methods fly: one tube, one vehicle type, one control period."""

    v_max: float
    l: float  # noqa: E741 (the paper's l_i)
    p_t1: FloatArray
    p_t2: FloatArray
    r_t: float
    eps_0: float
    period: float
    time_limit: float


def initial_state(
    config: CalcSpeedConfig, setting: Setting, trial: int
) -> tuple[FloatArray, FloatArray]:
    """Positions and velocities (N, 2) of one trial, seeded by ``(seed, N, r_s, trial)``.

    UAV 1 is at rest at p_t1; the others are drawn uniformly in the tube (along-axis in
    [0, L], lateral offset within r_t - r_s), more than ``2 r_s + clearance`` from every
    other, moving at ``others_velocity``.
    """
    rng = np.random.default_rng([config.seed, setting.n_uav, round(setting.r_s * 1000), trial])
    p_t1, p_t2 = np.asarray(config.p_t1), np.asarray(config.p_t2)
    axis = p_t2 - p_t1
    length = float(np.linalg.norm(axis))
    d = axis / length
    n = np.array([-d[1], d[0]])
    gap = 2 * setting.r_s + config.clearance
    points = [p_t1]
    attempts = 0
    while len(points) < setting.n_uav:
        attempts += 1
        if attempts > 10_000 * setting.n_uav:
            raise ParameterError(
                f"cannot place {setting.n_uav} UAVs {gap:g} m apart in the tube; "
                "lower n_uav or r_s, or widen the tube"
            )
        q = rng.uniform([0.0, -(config.r_t - setting.r_s)], [length, config.r_t - setting.r_s])
        candidate = p_t1 + q[0] * d + q[1] * n
        if min(float(np.linalg.norm(candidate - other)) for other in points) > gap:
            points.append(candidate)
    p = np.array(points)
    v = np.tile(np.asarray(config.others_velocity, dtype=float), (setting.n_uav, 1))
    v[0] = 0.0
    return p, v


class Controller(Protocol):
    """Velocity commands (N, 2) for filtered positions ``xi`` and positions ``p`` (N, 2)."""

    def __call__(self, xi: FloatArray, p: FloatArray, flying: NDArray[np.bool_]) -> FloatArray: ...


@dataclass
class LawController:
    """The paper's law, as the simulator runs it: neighbour search + ``fleet_commands``."""

    params: ControlParams
    fleet: Fleet
    r_d: float
    n_uav: int

    def __post_init__(self) -> None:
        n = self.n_uav
        self._v_max = np.full(n, self.fleet.v_max)
        self._p_t1 = np.tile(self.fleet.p_t1, (n, 1))
        self._p_t2 = np.tile(self.fleet.p_t2, (n, 1))
        self._r_t = np.full(n, self.fleet.r_t)

    def __call__(self, xi: FloatArray, p: FloatArray, flying: NDArray[np.bool_]) -> FloatArray:
        rows = np.flatnonzero(flying)
        xi_f = xi[rows]
        pair_i, pair_j = neighbour_pairs(xi_f, p[rows], self.params.r_a + self.params.r_s, self.r_d)
        v_c_f, _ = fleet_commands(
            xi_f,
            self._v_max[rows],
            self._p_t1[rows],
            self._p_t2[rows],
            self._r_t[rows],
            pair_i,
            xi_f[pair_j],
            self.params,
            period=self.fleet.period,
        )
        v_c = np.zeros_like(xi)
        v_c[rows] = v_c_f
        return v_c


@dataclass
class PlannerController:
    """The receding-horizon planner over the same fleet."""

    planner: RecedingHorizonPlanner
    fleet: Fleet

    def __call__(self, xi: FloatArray, p: FloatArray, flying: NDArray[np.bool_]) -> FloatArray:
        v_max = np.full(len(xi), self.fleet.v_max)
        return self.planner.commands(
            xi, v_max, flying, self.fleet.p_t1, self.fleet.p_t2, self.fleet.r_t
        )


@dataclass(frozen=True, slots=True)
class TrialResult:
    """One method on one initial configuration.

    Attributes
    ----------
    steps : int
        Control steps flown.
    passed : bool
        UAV 1 passed the finishing line within the time limit.
    t_pass_s : float or None
        When it did, s.
    step_times_s : (steps,) float
        Controller wall time of each step (``time.perf_counter``), s.
    step_cpu_s : (steps,) float
        Controller CPU time of each step (``time.thread_time``), s: the same work, robust to
        other processes sharing the cores.
    min_filtered_separation_m, min_separation_m : float
        Smallest distance between two flying UAVs' filtered positions / positions (inf if
        never two flew at once), m.
    max_lateral_m : float
        Largest lateral offset of a flying UAV's filtered position from the centreline, m.
    solver : dict or None
        The planner's solver counts (:class:`~utm.planning.PlannerStats`).
    """

    steps: int
    passed: bool
    t_pass_s: float | None
    step_times_s: FloatArray
    step_cpu_s: FloatArray
    min_filtered_separation_m: float
    min_separation_m: float
    max_lateral_m: float
    solver: dict[str, int] | None = None

    @property
    def mean_step_s(self) -> float:
        """Mean controller time per step, s."""
        return float(np.mean(self.step_times_s)) if self.steps else math.nan

    @property
    def mean_step_cpu_s(self) -> float:
        """Mean controller CPU time per step, s."""
        return float(np.mean(self.step_cpu_s)) if self.steps else math.nan


def run_trial(controller: Controller, p: FloatArray, v: FloatArray, fleet: Fleet) -> TrialResult:
    """Fly ``controller`` from (p, v) (N, 2) until UAV 1 passes or the time limit.

    BLAS is held to one thread meanwhile: both methods then run on one core, as the law does
    anyway; on a shared machine multi-threaded OpenBLAS inside SLSQP measured 5 to 15 times
    slower per step.
    """
    with threadpool_limits(limits=1, user_api="blas"):
        return _run_trial(controller, p, v, fleet)


def _run_trial(controller: Controller, p: FloatArray, v: FloatArray, fleet: Fleet) -> TrialResult:
    p, v = np.array(p, dtype=float), np.array(v, dtype=float)
    n = len(p)
    flying = np.ones(n, dtype=bool)
    n_steps = math.ceil(fleet.time_limit / fleet.period - 1e-9)
    times = np.zeros(n_steps)
    cpu = np.zeros(n_steps)
    axis = fleet.p_t2 - fleet.p_t1
    normal = np.array([-axis[1], axis[0]]) / np.linalg.norm(axis)
    min_xi = min_p = math.inf
    max_lateral = 0.0
    t_pass: float | None = None
    steps = 0
    for k in range(n_steps):
        xi = vehicle.filtered_position(p, v, fleet.l)
        t0, c0 = time.perf_counter(), time.thread_time()
        v_c = controller(xi, p, flying)
        times[k], cpu[k] = time.perf_counter() - t0, time.thread_time() - c0
        steps = k + 1
        rows = np.flatnonzero(flying)
        p[rows], v[rows] = vehicle.step(p[rows], v[rows], v_c[rows], fleet.l, fleet.period)
        xi_f = vehicle.filtered_position(p[rows], v[rows], fleet.l)
        max_lateral = max(max_lateral, float(np.max(np.abs((xi_f - fleet.p_t1) @ normal))))
        if len(rows) > 1:
            min_xi = min(min_xi, _nearest(xi_f))
            min_p = min(min_p, _nearest(p[rows]))
        flying[rows] &= ~arrived(p[rows], fleet.p_t1, fleet.p_t2, fleet.r_t, fleet.eps_0)
        if not flying[0]:
            t_pass = steps * fleet.period
            break
    solver = None
    if isinstance(controller, PlannerController):
        solver = controller.planner.stats.as_dict()
    return TrialResult(
        steps=steps,
        passed=t_pass is not None,
        t_pass_s=t_pass,
        step_times_s=times[:steps],
        step_cpu_s=cpu[:steps],
        min_filtered_separation_m=min_xi,
        min_separation_m=min_p,
        max_lateral_m=max_lateral,
        solver=solver,
    )


def _nearest(x: FloatArray) -> float:
    """Smallest pairwise distance among the rows of x (M >= 2, k-d tree)."""
    d, _ = cKDTree(x).query(x, k=2)
    return float(np.min(d[:, 1]))


def law_params(config: CalcSpeedConfig, r_s: float) -> ControlParams:
    """The law's parameters: the scale-aware defaults at the control period (as ``utm sim``
    derives them), with the file's gain overrides."""
    params = ControlParams.for_scale(
        r_s=r_s, r_a=config.r_a, v_max=config.v_max, period=config.period
    )
    return dataclasses.replace(params, **config.gains) if config.gains else params


def fleet_for(config: CalcSpeedConfig, params: ControlParams) -> Fleet:
    """The fleet both methods fly, for the law's parameters (eps_0)."""
    return Fleet(
        v_max=config.v_max,
        l=config.l,
        p_t1=np.asarray(config.p_t1, dtype=float),
        p_t2=np.asarray(config.p_t2, dtype=float),
        r_t=config.r_t,
        eps_0=params.eps_0,
        period=config.period,
        time_limit=config.time_limit,
    )


def make_controller(
    method: str, config: CalcSpeedConfig, setting: Setting
) -> tuple[Controller, Fleet]:
    """A fresh controller (no state from another trial) for ``method`` and its fleet."""
    params = law_params(config, setting.r_s)
    fleet = fleet_for(config, params)
    if method == LAW:
        return LawController(params, fleet, config.r_d, setting.n_uav), fleet
    for coupling in config.planner.couplings:
        if method == planner_method(coupling):
            spec = config.planner
            planner = RecedingHorizonPlanner(
                PlannerParams(
                    r_s=setting.r_s,
                    period=config.period,
                    horizon=spec.horizon,
                    effort_weight=spec.effort_weight,
                    margin=spec.margin,
                    coupling=coupling,
                    max_iter=spec.max_iter,
                    ftol=spec.ftol,
                ),
                setting.n_uav,
            )
            return PlannerController(planner, fleet), fleet
    raise ParameterError(f"unknown method {method!r}; expected one of {', '.join(methods(config))}")


def methods(config: CalcSpeedConfig) -> list[str]:
    """Every method compared: the law, then the planner in each listed coupling."""
    return [LAW] + [planner_method(c) for c in config.planner.couplings]


def summarise(trials: list[TrialResult]) -> dict[str, Any]:
    """Mean/std over trials of the per-trial mean step time, and what every trial showed."""
    means = np.array([t.mean_step_s for t in trials])
    cpu = np.array([t.mean_step_cpu_s for t in trials])
    out: dict[str, Any] = {
        "mean_step_s": float(np.mean(means)),
        "std_step_s": float(np.std(means)),
        "mean_step_cpu_s": float(np.mean(cpu)),
        "std_step_cpu_s": float(np.std(cpu)),
        "max_step_s": float(max(float(np.max(t.step_times_s)) for t in trials)),
        "mean_steps": float(np.mean([t.steps for t in trials])),
        "passed": sum(t.passed for t in trials),
        "trials": len(trials),
        "min_filtered_separation_m": _finite(min(t.min_filtered_separation_m for t in trials)),
        "min_separation_m": _finite(min(t.min_separation_m for t in trials)),
        "max_lateral_m": max(t.max_lateral_m for t in trials),
        "per_trial": [
            {
                "steps": t.steps,
                "passed": t.passed,
                "t_pass_s": t.t_pass_s,
                "mean_step_s": t.mean_step_s,
                "mean_step_cpu_s": t.mean_step_cpu_s,
                "min_filtered_separation_m": _finite(t.min_filtered_separation_m),
                "min_separation_m": _finite(t.min_separation_m),
                **({"solver": t.solver} if t.solver is not None else {}),
            }
            for t in trials
        ],
    }
    return out


def _finite(x: float) -> float | None:
    """JSON has no infinity: None where no two UAVs ever flew at once."""
    return x if math.isfinite(x) else None


def run_comparison(
    config: CalcSpeedConfig,
    *,
    quick: bool = False,
    trials: int | None = None,
    on_trial: Callable[[Setting, str, int], None] | None = None,
) -> dict[str, Any]:
    """Run the whole sweep; returns the document written to ``calc_speed.json``.

    Parameters
    ----------
    config : CalcSpeedConfig
    quick : bool
        Run the file's ``quick`` sweep instead of the full one.
    trials : int, optional
        Override the number of trials per setting.
    on_trial : callable, optional
        Called as ``on_trial(setting, method, trial)`` after every trial (progress bars).
    """
    sweep = config.quick if quick else config.full
    n_trials = sweep.trials if trials is None else trials
    if n_trials < 1:
        raise ParameterError(f"trials must be at least 1, got {n_trials}")
    names = methods(config)
    warm_up(config, names)
    rows = [_setting_row(config, sweep, s, names, n_trials, on_trial) for s in settings(sweep)]
    return {
        "name": config.name,
        "file": config.file,
        "seed": config.seed,
        "quick": quick,
        "trials": n_trials,
        "control_period_s": config.period,
        "time_limit_s": config.time_limit,
        "sweep": {
            "n_uav": list(sweep.n_uav),
            "at_r_s": sweep.at_r_s,
            "r_s": list(sweep.r_s),
            "at_n_uav": sweep.at_n_uav,
        },
        "r_a": config.r_a,
        "r_d": config.r_d,
        "r_t": config.r_t,
        "v_max": config.v_max,
        "l": config.l,
        "planner": dataclasses.asdict(config.planner),
        "methods": names,
        "settings": rows,
        "machine": {
            "python": platform.python_version(),
            "processor": platform.processor() or platform.machine(),
            "utm": utm.__version__,
        },
    }


def _setting_row(
    config: CalcSpeedConfig,
    sweep: Sweep,
    setting: Setting,
    names: list[str],
    n_trials: int,
    on_trial: Callable[[Setting, str, int], None] | None,
) -> dict[str, Any]:
    """Every method on every trial of one setting, summarised."""
    results: dict[str, list[TrialResult]] = {m: [] for m in names}
    for trial in range(n_trials):
        p, v = initial_state(config, setting, trial)
        for method in names:
            controller, fleet = make_controller(method, config, setting)
            results[method].append(run_trial(controller, p, v, fleet))
            if on_trial is not None:
                on_trial(setting, method, trial)
    return {
        "n_uav": setting.n_uav,
        "r_s": setting.r_s,
        "in_n_sweep": setting.r_s == sweep.at_r_s and setting.n_uav in sweep.n_uav,
        "in_r_s_sweep": setting.n_uav == sweep.at_n_uav and setting.r_s in sweep.r_s,
        "methods": {m: summarise(results[m]) for m in names},
    }


def warm_up(config: CalcSpeedConfig, names: list[str]) -> None:
    """Fly every method a few untimed steps so that one-off costs (lazy imports, first calls
    into SLSQP) do not land in the first setting's times."""
    setting = Setting(2, config.r_s)
    p, v = initial_state(config, setting, trial=0)
    for method in names:
        controller, fleet = make_controller(method, config, setting)
        run_trial(controller, p, v, dataclasses.replace(fleet, time_limit=5 * fleet.period))


def total_trials(config: CalcSpeedConfig, *, quick: bool = False, trials: int | None = None) -> int:
    """How many (setting, method, trial) runs :func:`run_comparison` makes."""
    sweep = config.quick if quick else config.full
    n_trials = sweep.trials if trials is None else trials
    return len(settings(sweep)) * len(methods(config)) * n_trials
