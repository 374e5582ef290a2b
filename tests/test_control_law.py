"""The tube controller and the general controller (specification §3, §4)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from utm.control import (
    Area,
    ControlParams,
    active_tube,
    arrived,
    classify,
    fleet_commands,
    general_commands,
    lyapunov,
    neighbour_pairs,
    tube_commands,
)
from utm.control.geometry import to_tube_frame

P1, P2, R_T = np.array([0.0, 0.0]), np.array([500.0, 0.0]), 150.0


@pytest.fixture
def paper() -> ControlParams:
    """Section VI-A: r_s = 20, r_a = 30 m, k = 1, eps = 1e-6, r_b = r_a, r_sr = r_rt = 1e4."""
    return ControlParams(
        r_s=20.0, r_a=30.0, k1=1.0, k2=1.0, k3=1.0, eps_m=1e-6, eps_t=1e-6, eps_s=1e-6,
        r_b=30.0, r_sr=1e4, r_rt=1e4, eps_0=1.0,
    )  # fmt: skip


PAPER = ControlParams(
    r_s=20.0, r_a=30.0, k1=1.0, k2=1.0, k3=1.0, eps_m=1e-6, eps_t=1e-6, eps_s=1e-6,
    r_b=30.0, r_sr=1e4, r_rt=1e4, eps_0=1.0,
)  # fmt: skip


def test_worked_commands(paper):
    # specification §2: tube (0, 0) -> (500, 0), r_t = 150 m
    xi = np.array([[100.0, 0.0], [100.0, 45.0], [300.0, 125.0], [480.0, -10.0]])
    v_max = np.array([10.0, 12.0, 15.0, 8.0])
    expected = [
        [9.9998750054, -0.0499987650],
        [11.9998958372, 0.0499989560],
        [14.9999166674, -0.0499997222],
        [8.0, 0.0],
    ]
    np.testing.assert_allclose(tube_commands(xi, v_max, P1, P2, R_T, paper), expected, rtol=1e-9,
                               atol=1e-9)  # fmt: skip
    v_c, areas = general_commands(xi, v_max, P1, P2, R_T, paper)
    np.testing.assert_allclose(v_c, expected, rtol=1e-9, atol=1e-9)
    assert list(areas) == ["tube"] * 4


def test_classification_uses_the_corrected_conditions():
    # specification §4 table, tube (0, 0) -> (500, 0), r_t = 150 m
    xi = np.array(
        [
            [250.0, 0.0],  # tube
            [500.0, 150.0],  # tube: x = L and |y| = r_t are inside
            [0.0, 10.0],  # extension: x <= 0 (the paper prints "and")
            [600.0, -10.0],  # extension: x > L
            [1.0, 151.0],  # left standby
            [700.0, -151.0],  # right standby (x > L too)
            [0.0, 151.0],  # left ready: x <= 0 (the paper prints "Left Standby")
            [-300.0, -400.0],  # right ready
        ]
    )
    got = classify(xi, P1, P2, np.full(len(xi), R_T))
    assert [Area(a).label for a in got] == [
        "tube", "tube", "extension", "extension",
        "left_standby", "right_standby", "left_ready", "right_ready",
    ]  # fmt: skip


def test_classification_in_a_rotated_tube_frame():
    # the same points in a tube rotated by 90 degrees: classification must follow the frame
    q = np.array([[250.0, 0.0], [100.0, 200.0], [-50.0, -200.0], [-10.0, 0.0]])
    p1, p2 = np.array([10.0, 20.0]), np.array([10.0, 520.0])
    world = p1 + q[:, :1] * np.array([0.0, 1.0]) + q[:, 1:] * np.array([-1.0, 0.0])
    np.testing.assert_allclose(to_tube_frame(world, p1, p2), q, atol=1e-12)
    got = classify(world, p1, p2, np.full(4, R_T))
    assert list(got) == [Area.TUBE, Area.LEFT_STANDBY, Area.RIGHT_READY, Area.EXTENSION]


def test_helper_tubes_match_section_v(paper):
    area = np.array([Area.LEFT_STANDBY, Area.RIGHT_STANDBY, Area.LEFT_READY, Area.RIGHT_READY])
    q1, q2, q3, width = active_tube(area, P1, P2, np.full(4, R_T), paper)
    sr, rt, rb, L = 1e4, 1e4, 30.0, 500.0
    # Section V-C: p_sr1..3, mirrored p'_sr1..3, p_rt1..3, mirrored p'_rt1..3
    np.testing.assert_allclose(q1, [[L, R_T + sr], [L, -R_T - sr], [-rt, R_T + rt],
                                    [-rt, -R_T - rt]])  # fmt: skip
    np.testing.assert_allclose(q2, [[-rb, R_T + sr], [-rb, -R_T - sr], [-rt, R_T - rb],
                                    [-rt, -R_T + rb]])  # fmt: skip
    np.testing.assert_allclose(q3, [[-rb, R_T], [-rb, -R_T], [0.0, R_T - rb], [0.0, -R_T + rb]])
    np.testing.assert_allclose(width, [sr, sr, rt, rt])


def test_each_area_heads_for_the_next(paper):
    # Fig. modeswitching(b): standby -> ready (towards -x), ready -> extension (towards the band)
    xi = np.array([[200.0, 400.0], [200.0, -400.0], [-100.0, 400.0], [-100.0, -400.0]])
    v_c, areas = general_commands(xi, np.full(4, 10.0), P1, P2, R_T, paper)
    assert list(areas) == ["left_standby", "right_standby", "left_ready", "right_ready"]
    np.testing.assert_allclose(v_c, [[-10, 0], [-10, 0], [0, -10], [0, 10]], atol=1e-9)


def test_fleet_commands_agree_with_tube_commands_in_the_tube(paper):
    rng = np.random.default_rng(3)
    xi = np.column_stack([rng.uniform(10, 490, 12), rng.uniform(-140, 140, 12)])
    v_max = rng.uniform(5, 15, 12)
    pi, pj = neighbour_pairs(xi, 50.0)
    v_c, area = fleet_commands(xi, v_max, P1, P2, np.full(12, R_T), pi, xi[pj], paper)
    assert np.all(area == Area.TUBE)
    np.testing.assert_allclose(v_c, tube_commands(xi, v_max, P1, P2, R_T, paper), atol=1e-12)


fleet = st.integers(min_value=1, max_value=8).flatmap(
    lambda n: st.tuples(
        arrays(float, (n, 2), elements=st.floats(-700.0, 700.0)),
        arrays(float, (n,), elements=st.floats(0.5, 20.0)),
    )
)


@settings(max_examples=60, deadline=None)
@given(fleet, st.sampled_from([None, 0.05]))
def test_every_command_is_within_v_max(data, period):
    xi, v_max = data
    pi, pj = neighbour_pairs(xi, 50.0)
    v_c, _ = fleet_commands(xi, v_max, P1, P2, np.full(len(xi), R_T), pi, xi[pj], PAPER, period)
    assert np.all(np.isfinite(v_c))
    assert np.all(np.linalg.norm(v_c, axis=1) <= v_max * (1 + 1e-12))


@settings(max_examples=60, deadline=None)
@given(fleet, st.randoms(use_true_random=False), st.sampled_from([None, 0.05]))
def test_permuting_uavs_permutes_commands(data, rnd, period):
    xi, v_max = data
    perm = np.array(rnd.sample(range(len(xi)), len(xi)))
    r_t = np.full(len(xi), R_T)

    def run(x, v):
        pi, pj = neighbour_pairs(x, 50.0)
        return fleet_commands(x, v, P1, P2, r_t, pi, x[pj], PAPER, period)

    v_c, area = run(xi, v_max)
    v_p, area_p = run(xi[perm], v_max[perm])
    np.testing.assert_allclose(v_p, v_c[perm], rtol=1e-9, atol=1e-9)
    assert np.array_equal(area_p, area[perm])


def safe_crowd(rng, n, x_range, r_t, params, margin=2.0):
    """n filtered positions in the tube, pairwise > 2 r_s + margin, inside r_t - r_s - margin."""
    pts: list[np.ndarray] = []
    while len(pts) < n:
        q = np.array([rng.uniform(*x_range), rng.uniform(-1, 1) * (r_t - params.r_s - margin)])
        if all(np.linalg.norm(q - o) > 2 * params.r_s + margin for o in pts):
            pts.append(q)
    return np.array(pts)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_lyapunov_function_does_not_increase_along_the_flow(paper, seed):
    # Section IV-C, eq. dV2: V is non-increasing along the continuous-time flow xi' = v_c
    rng = np.random.default_rng(seed)
    xi = safe_crowd(rng, 8, (0.0, 160.0), 80.0, paper)
    assert neighbour_pairs(xi, paper.r_a + paper.r_s)[0].size > 0  # the barriers take part
    v_max = rng.uniform(5.0, 15.0, 8)
    h = 1e-3  # fine explicit integration of xi' = v_c (the filtered model is exact)
    values = [lyapunov(xi, v_max, P1, P2, 80.0, paper)]
    for _ in range(1000):
        xi = xi + h * tube_commands(xi, v_max, P1, P2, 80.0, paper)
        values.append(lyapunov(xi, v_max, P1, P2, 80.0, paper))
    v = np.array(values)
    assert v[-1] < v[0]
    assert np.all(np.diff(v) <= 1e-9 * (1.0 + v[:-1]))


def integrate(xi, v_max, r_t, params, h, steps, period):
    """Filtered model xi' = v_c under the general controller, all pairs; returns the history."""
    hist = [xi]
    for _ in range(steps):
        pi, pj = neighbour_pairs(xi, params.r_a + params.r_s)
        v_c, _ = fleet_commands(
            xi, v_max, P1, P2, np.full(len(xi), r_t), pi, xi[pj], params, period
        )
        xi = xi + h * v_c
        hist.append(xi)
    return np.array(hist)


@pytest.mark.parametrize("period", [None, 0.05])
def test_recovery_from_a_pair_conflict(paper, period):
    # Remark 3 / Section VI-A: UAVs 2 and 3 start 0.2 m apart and separate past 2 r_s
    xi = np.array([[-500.0, -0.1], [-500.0, 0.1]])
    hist = integrate(xi, np.array([5.5, 5.75]), R_T, paper, 0.05, 200, period)
    d = np.linalg.norm(hist[:, 0] - hist[:, 1], axis=-1)
    first = np.argmax(d > 2 * paper.r_s)
    assert d[first] > 40.0 and first * 0.05 < 6.0
    assert np.all(d[first:] > 2 * paper.r_s)


@pytest.mark.parametrize("period", [None, 0.05])
def test_recovery_from_a_tube_edge_conflict(paper, period):
    # Remark 4 / Section VI-A: UAV 1 starts 0.1 m from the tube edge and returns inside
    xi = np.array([[0.5, 149.9]])
    hist = integrate(xi, np.array([5.25]), R_T, paper, 0.05, 200, period)
    e = np.abs(hist[:, 0, 1])
    first = np.argmax(e < R_T - paper.r_s)
    assert first > 0 and first * 0.05 < 6.0
    assert np.all(e[first:] < R_T - paper.r_s)


def test_arrival_is_on_position_within_the_band():
    # Assumption 4 with eps_0 = 1 m
    p = np.array([[499.2, 0.0], [498.9, 0.0], [520.0, 149.0], [520.0, 151.0], [499.5, -150.0]])
    assert list(arrived(p, P1, P2, R_T, 1.0)) == [True, False, True, False, True]
