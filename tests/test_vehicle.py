"""The exact zero-order-hold vehicle step (specification §5, eq. positionmodel_ab_con_i)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from utm.control.vehicle import step
from utm.errors import ParameterError


@pytest.fixture
def state():
    rng = np.random.default_rng(11)
    return rng.normal(size=(5, 2)) * 50, rng.normal(size=(5, 2)) * 3, rng.normal(size=(5, 2)) * 4


def test_filtered_position_moves_by_exactly_v_c_h(state):
    p, v, v_c = state
    gain = np.array([5.0, 1.0, 0.2, 20.0, 5.0])
    p1, v1 = step(p, v, v_c, gain, 0.05)
    xi0, xi1 = p + v / gain[:, None], p1 + v1 / gain[:, None]
    np.testing.assert_allclose(xi1, xi0 + 0.05 * v_c, rtol=1e-13)


def test_matches_a_high_accuracy_ode_solution(state):
    p, v, v_c = state
    gain, h = 5.0, 0.3

    def rhs(_t, y):
        pv = y.reshape(2, 5, 2)
        return np.concatenate([pv[1], -gain * (pv[1] - v_c)]).ravel()

    sol = solve_ivp(rhs, (0, h), np.concatenate([p, v]).ravel(), rtol=1e-12, atol=1e-12)
    ref = sol.y[:, -1].reshape(2, 5, 2)
    p1, v1 = step(p, v, v_c, gain, h)
    np.testing.assert_allclose(p1, ref[0], atol=1e-9)
    np.testing.assert_allclose(v1, ref[1], atol=1e-9)


def test_two_half_steps_equal_one_step(state):
    p, v, v_c = state
    pa, va = step(*step(p, v, v_c, 3.0, 0.1), v_c, 3.0, 0.1)
    pb, vb = step(p, v, v_c, 3.0, 0.2)
    np.testing.assert_allclose(pa, pb, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(va, vb, rtol=1e-12, atol=1e-12)


def test_tiny_l_h_does_not_lose_digits():
    # (1 - exp(-l h)) / l -> h as l h -> 0: expm1 keeps it accurate
    p1, _ = step(np.zeros((1, 2)), np.array([[1.0, 0.0]]), np.zeros((1, 2)), 1e-12, 1.0)
    np.testing.assert_allclose(p1, [[1.0 - 0.5e-12, 0.0]], rtol=1e-15)


@pytest.mark.parametrize("h", [0.0, -0.1, float("nan")])
def test_bad_step_is_a_parameter_error(h):
    with pytest.raises(ParameterError, match="h must be"):
        step(np.zeros((1, 2)), np.zeros((1, 2)), np.zeros((1, 2)), 5.0, h)


def test_bad_gain_is_a_parameter_error():
    with pytest.raises(ParameterError, match="l must be"):
        step(np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((2, 2)), np.array([5.0, 0.0]), 0.1)


def test_a_step_per_row_is_each_row_stepped_alone():
    # The fleet report replays each UAV's frames at their own ages in one call.
    rng = np.random.default_rng(3)
    p, v, v_c = (rng.normal(size=(4, 2)) for _ in range(3))
    l, h = np.array([5.0, 2.0, 5.0, 1.0]), np.array([0.05, 0.3, 1.7, 0.05])  # noqa: E741
    pa, va = step(p, v, v_c, l, h)
    for k in range(4):
        pk, vk = step(p[k : k + 1], v[k : k + 1], v_c[k : k + 1], l[k], float(h[k]))
        np.testing.assert_array_equal(pa[k], pk[0])
        np.testing.assert_array_equal(va[k], vk[0])
    with pytest.raises(ParameterError, match="h must be"):
        step(p, v, v_c, l, np.array([0.05, 0.0, 0.1, 0.1]))


def test_the_agents_vehicle_brakes_after_its_time_out_however_often_it_is_asked():
    # Asked exactly at the time-out, it used to keep the command held from then on.
    from agents.vehicle import SimulatedVehicle

    asked, once = (SimulatedVehicle((0.0, 0.0), (1.0, 0.0), 5.0, 0.0, hold=0.05) for _ in "ab")
    asked.command(0.0, np.array([1.0, 0.0]))
    once.command(0.0, np.array([1.0, 0.0]))
    for k in range(1, 8):
        asked.state(k * 0.05)
    np.testing.assert_allclose(asked.state(0.4)[0], once.state(0.4)[0], atol=1e-12)
    p, v = step(np.zeros((1, 2)), np.array([[1.0, 0.0]]), np.array([[1.0, 0.0]]), 5.0, 0.05)
    p, _ = step(p, v, np.zeros((1, 2)), 5.0, 0.35)
    np.testing.assert_allclose(once.state(0.4)[0], p[0], atol=1e-12)
