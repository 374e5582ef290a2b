"""The receding-horizon planner: its derivatives, its constraints, and that it really flies."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from threadpoolctl import threadpool_limits

from utm.control import arrived, vehicle
from utm.errors import ParameterError
from utm.planning import PlannerParams, RecedingHorizonPlanner
from utm.planning.horizon_problem import (
    HorizonProblem,
    constraints,
    constraints_jac,
    objective,
    objective_grad,
)


@pytest.fixture(autouse=True)
def _one_blas_thread() -> Iterator[None]:
    # As in utm calc-speed: multi-threaded BLAS inside SLSQP is many times slower on a busy
    # machine, for problems of this size.
    with threadpool_limits(limits=1, user_api="blas"):
        yield


def _problem(rng: np.random.Generator, M: int = 3, H: int = 4) -> HorizonProblem:
    return HorizonProblem(
        xi0=rng.uniform(-20, 20, (M, 2)),
        v_max=rng.uniform(1, 5, M),
        h=0.1,
        direction=np.array([0.6, 0.8]),
        normal=np.array([-0.8, 0.6]),
        p_t1=np.array([1.0, -2.0]),
        half_width=30.0,
        separation=10.01,
        own_pairs=np.array([[0, 1], [1, 2]], dtype=np.intp),
        fixed_pairs=np.array([0, 2], dtype=np.intp),
        fixed_paths=rng.uniform(-20, 20, (2, H, 2)),
        tube_rows=np.array([1, 2], dtype=np.intp),
        effort_weight=0.1,
        horizon=H,
    )


def _central_difference(f, z: np.ndarray, step: float = 1e-6) -> np.ndarray:  # type: ignore[no-untyped-def]
    cols = []
    for k in range(len(z)):
        dz = np.zeros_like(z)
        dz[k] = step
        cols.append((np.asarray(f(z + dz)) - np.asarray(f(z - dz))) / (2 * step))
    return np.stack(cols, axis=-1)


def test_gradient_and_jacobian_match_finite_differences() -> None:
    rng = np.random.default_rng(7)
    prob = _problem(rng)
    z = rng.uniform(-3, 3, 2 * prob.n_uav * prob.horizon)
    fd_grad = _central_difference(lambda x: objective(x, prob), z)
    np.testing.assert_allclose(objective_grad(z, prob), fd_grad, rtol=1e-6, atol=1e-9)
    fd_jac = _central_difference(lambda x: constraints(x, prob), z)
    jac = constraints_jac(z, prob)
    assert jac.shape == (len(constraints(z, prob)), len(z))
    np.testing.assert_allclose(jac, fd_jac, rtol=1e-5, atol=1e-7)


def test_constraint_values_are_the_defining_distances() -> None:
    rng = np.random.default_rng(3)
    prob = _problem(rng)
    u = rng.uniform(-3, 3, (prob.n_uav, prob.horizon, 2))
    g = constraints(u.reshape(-1), prob)
    X = prob.positions(u)
    M, H = prob.n_uav, prob.horizon
    np.testing.assert_allclose(
        g[: M * H], 1 - np.sum(u**2, axis=2).ravel() / np.repeat(prob.v_max, H) ** 2
    )
    d01 = np.linalg.norm(X[0] - X[1], axis=1)
    np.testing.assert_allclose(g[M * H : M * H + H], d01**2 / prob.separation**2 - 1)
    # xi' = xi + v_c h (specification §5): the first predicted point is one step of the command.
    np.testing.assert_allclose(X[:, 0], prob.xi0 + prob.h * u[:, 0])


@pytest.mark.parametrize(
    ("field", "value"),
    [("r_s", 0.0), ("period", -1.0), ("horizon", 0), ("margin", 0.0), ("coupling", "magic")],
)
def test_params_reject_impossible_values(field: str, value: object) -> None:
    with pytest.raises(ParameterError, match=field):
        PlannerParams(**{"r_s": 2.0, field: value})  # type: ignore[arg-type]


def _fly(
    planner: RecedingHorizonPlanner,
    p: np.ndarray,
    v_max: np.ndarray,
    r_t: float,
    steps: int,
    l: float = 5.0,  # noqa: E741 (the paper's l_i)
) -> dict[str, float | bool]:
    """Fly the planner with the exact vehicle model; UAVs that pass leave (Assumption 4)."""
    p_t1, p_t2 = np.array([0.0, 0.0]), np.array([30.0, 0.0])
    v = np.zeros_like(p)
    flying = np.ones(len(p), dtype=bool)
    h = planner.params.period
    min_sep, max_lateral, max_speed_ratio = np.inf, 0.0, 0.0
    for _ in range(steps):
        xi = p + v / l
        v_c = planner.commands(xi, v_max, flying, p_t1, p_t2, r_t)
        max_speed_ratio = max(max_speed_ratio, float(np.max(np.linalg.norm(v_c, axis=1) / v_max)))
        rows = np.flatnonzero(flying)
        p[rows], v[rows] = vehicle.step(p[rows], v[rows], v_c[rows], l, h)
        xi = p + v / l
        if len(rows) > 1:
            d = np.linalg.norm(xi[rows, None] - xi[None, rows], axis=2)
            min_sep = min(min_sep, float(np.min(d[np.triu_indices(len(rows), 1)])))
        max_lateral = max(max_lateral, float(np.max(np.abs(xi[rows, 1]))))
        flying[rows] &= ~arrived(p[rows], p_t1, p_t2, r_t, 0.1)
        if not flying.any():
            break
    return {
        "all_passed": not flying.any(),
        "min_sep": min_sep,
        "max_lateral": max_lateral,
        "max_speed_ratio": max_speed_ratio,
    }


@pytest.mark.parametrize("coupling", ["sequential", "centralised"])
def test_fast_uav_overtakes_in_a_narrow_tube_without_violations(coupling: str) -> None:
    # A fast UAV right behind a slow one on the centreline, a third beside them, a tube
    # barely wide enough to pass: separation and tube constraints are both active.
    r_s, r_t = 2.0, 9.0
    p = np.array([[0.0, 0.0], [6.0, 0.0], [4.0, 4.5]])
    v_max = np.array([4.0, 2.0, 3.0])
    planner = RecedingHorizonPlanner(
        PlannerParams(r_s=r_s, period=0.1, horizon=10, coupling=coupling),
        n_uav=3,  # type: ignore[arg-type]
    )
    out = _fly(planner, p, v_max, r_t, steps=250)
    assert out["all_passed"]
    assert out["min_sep"] >= 2 * r_s
    assert out["max_lateral"] <= r_t - r_s + 1e-9
    assert out["max_speed_ratio"] <= 1 + 1e-6
    assert planner.stats.infeasible == 0
    assert planner.stats.solves > 0


@pytest.mark.parametrize("coupling", ["sequential", "centralised"])
def test_fast_uav_passes_the_slow_one_rather_than_queueing(coupling: str) -> None:
    # A 4 m/s UAV 6 m right behind a 1 m/s one on the centreline (the symmetric case, where
    # the straight plan is a stationary point): it must get past, not follow.
    p = np.array([[0.0, 0.0], [6.0, 0.0]])
    planner = RecedingHorizonPlanner(
        PlannerParams(r_s=2.0, period=0.1, horizon=10, coupling=coupling),
        n_uav=2,  # type: ignore[arg-type]
    )
    v = np.zeros_like(p)
    flying = np.ones(2, dtype=bool)
    for _ in range(100):
        v_c = planner.commands(p + v / 5.0, np.array([4.0, 1.0]), flying, [0, 0], [60, 0], 9.0)
        p, v = vehicle.step(p, v, v_c, 5.0, 0.1)
    assert p[0, 0] > p[1, 0] + 4.0  # ahead after 10 s; following would leave it 6 m behind
    assert planner.stats.detour_solves > 0


def test_a_solver_stopped_early_keeps_the_feasible_warm_start() -> None:
    # One SLSQP iteration per step cannot always reach a feasible point; the planner must then
    # keep the previous plan shifted (recursively feasible), never an unsafe command.
    r_s, r_t = 2.0, 9.0
    planner = RecedingHorizonPlanner(
        PlannerParams(r_s=r_s, period=0.1, horizon=10, max_iter=1), n_uav=3
    )
    p = np.array([[0.0, 0.0], [4.2, 0.0], [4.0, 4.5]])
    out = _fly(planner, p, np.array([4.0, 1.0, 2.0]), r_t, steps=200)
    assert planner.stats.not_converged > 0
    assert out["min_sep"] >= 2 * r_s
    assert out["max_lateral"] <= r_t - r_s + 1e-9
    assert planner.stats.infeasible == 0


@settings(max_examples=15, deadline=None)
@given(
    seed=st.integers(0, 2**16),
    n=st.integers(2, 6),
    coupling=st.sampled_from(["sequential", "centralised"]),
)
def test_one_step_respects_speed_separation_and_tube(seed: int, n: int, coupling: str) -> None:
    rng = np.random.default_rng(seed)
    r_s, r_t = 2.0, 15.0
    points: list[np.ndarray] = []
    while len(points) < n:
        c = rng.uniform([0.0, -(r_t - r_s)], [30.0, r_t - r_s])
        if all(np.linalg.norm(c - q) > 2 * r_s + 0.05 for q in points):
            points.append(c)
    xi = np.array(points)
    v_max = rng.uniform(1.0, 5.0, n)
    planner = RecedingHorizonPlanner(
        PlannerParams(r_s=r_s, period=0.1, horizon=6, coupling=coupling),
        n_uav=n,  # type: ignore[arg-type]
    )
    v_c = planner.commands(xi, v_max, np.ones(n, dtype=bool), [0, 0], [60, 0], r_t)
    assert np.all(np.linalg.norm(v_c, axis=1) <= v_max * (1 + 1e-6))
    plan_xi = xi[:, None, :] + 0.1 * np.cumsum(planner.plans, axis=1)
    gaps = np.linalg.norm(plan_xi[:, None] - plan_xi[None, :], axis=3)
    iu = np.triu_indices(n, 1)
    assert np.all(gaps[iu[0], iu[1]] >= 2 * r_s)
    assert np.all(np.abs(plan_xi[:, :, 1]) <= r_t - r_s + 1e-9)


def test_grounded_uavs_get_zero_commands_and_are_ignored() -> None:
    planner = RecedingHorizonPlanner(PlannerParams(r_s=2.0), n_uav=2)
    xi = np.array([[0.0, 0.0], [1.0, 0.0]])  # in conflict, but UAV 2 has left the airspace
    v_c = planner.commands(xi, np.array([3.0, 3.0]), np.array([True, False]), [0, 0], [60, 0], 9.0)
    assert np.allclose(v_c[1], 0.0)
    assert v_c[0, 0] > 2.9
