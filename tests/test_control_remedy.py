"""The discrete-time safety remedy of fleet_commands(period=h) (specification §6)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from utm.control import (
    ControlParams,
    active_tube,
    arrived,
    classify,
    fleet_commands,
    max_period,
    neighbour_pairs,
)
from utm.control.tube import lateral
from utm.control.vehicle import step
from utm.errors import ParameterError

P1, P2, R_T = np.array([0.0, 0.0]), np.array([500.0, 0.0]), 150.0
# Section VI-A parameters
PAPER = ControlParams(
    r_s=20.0, r_a=30.0, k1=1.0, k2=1.0, k3=1.0, eps_m=1e-6, eps_t=1e-6, eps_s=1e-6,
    r_b=30.0, r_sr=1e4, r_rt=1e4, eps_0=1.0,
)  # fmt: skip


def commands(xi, v_max, r_t, period, params=PAPER):
    pi, pj = neighbour_pairs(xi, params.r_a + params.r_s)
    return fleet_commands(xi, v_max, P1, P2, np.full(len(xi), r_t), pi, xi[pj], params, period)


def test_a_head_on_approach_is_limited_to_its_share():
    # UAV 0 flies at the finishing line; UAV 1 sits 0.5 m beyond 2 r_s ahead of it
    xi = np.array([[200.0, 0.0], [240.5, 0.0]])
    v_max = np.array([15.0, 1e-3])
    free, _ = commands(xi, v_max, R_T, None)
    assert 0.05 * free[0, 0] > 0.5  # the printed law would step into conflict
    v_c, _ = commands(xi, v_max, R_T, 0.05)
    np.testing.assert_allclose(v_c[0] / np.linalg.norm(v_c[0]), free[0] / np.linalg.norm(free[0]))
    assert 0.05 * v_c[0, 0] <= PAPER.margin_share * 0.5 / 2 + 1e-12
    after = xi + 0.05 * v_c
    assert np.linalg.norm(after[0] - after[1]) > 2 * PAPER.r_s


fleet = st.integers(min_value=2, max_value=8).flatmap(
    lambda n: st.tuples(
        arrays(float, (n, 2), elements=st.floats(-400.0, 700.0)),
        arrays(float, (n,), elements=st.floats(0.5, 15.0)),
    )
)


@settings(max_examples=80, deadline=None)
@given(fleet, st.sampled_from([0.01, 0.05, 0.2]))
def test_one_step_never_creates_a_conflict(data, h):
    # docs/control-law.md: if both UAVs of a pair use at most their share, d' > 2 r_s
    xi, v_max = data
    v_c, area = commands(xi, v_max, R_T, h)
    after = xi + h * v_c  # exact for the filtered position (specification §5)
    d0 = np.linalg.norm(xi[:, None] - xi[None], axis=-1)
    d1 = np.linalg.norm(after[:, None] - after[None], axis=-1)
    off = ~np.eye(len(xi), dtype=bool)
    was_safe = off & (d0 > 2 * PAPER.r_s)
    assert np.all(d1[was_safe] > 2 * PAPER.r_s)
    q1, q2, _, width = active_tube(area, P1, P2, np.full(len(xi), R_T), PAPER)
    _, e0 = lateral(xi, q1, q2)
    _, e1 = lateral(after, q1, q2)
    inside = e0 < width - PAPER.r_s
    assert np.all(e1[inside] < width[inside] - PAPER.r_s)


@settings(max_examples=60, deadline=None)
@given(fleet)
def test_the_remedy_vanishes_as_the_period_goes_to_zero(data):
    xi, v_max = data
    d = np.linalg.norm(xi[:, None] - xi[None], axis=-1) + np.eye(len(xi)) * 1e9
    area = classify(xi, P1, P2, np.full(len(xi), R_T))
    q1, q2, _, width = active_tube(area, P1, P2, np.full(len(xi), R_T), PAPER)
    _, e = lateral(xi, q1, q2)
    if d.min() <= 2 * PAPER.r_s + 1e-3 or np.any(e >= width - PAPER.r_s - 1e-3):
        return  # the remedy is meant for safe configurations
    free, _ = commands(xi, v_max, R_T, None)
    fine, _ = commands(xi, v_max, R_T, 1e-6)
    assert np.array_equal(fine, free)


def crowd_run(seed, period, steps=2400):
    """A one-lane crowd (r_t = 45 m < 2 r_a) of 10 UAVs at 2 to 15 m/s, h = 0.05 s, l = 5.

    Returns the smallest filtered separation, the smallest tube-edge distance r_t - e and the
    number of UAVs that passed, through the exact vehicle model.
    """
    rng = np.random.default_rng(seed)
    r_t, n, h, gain = 45.0, 10, 0.05, 5.0
    pts: list[np.ndarray] = []
    while len(pts) < n:
        q = np.array([rng.uniform(-400.0, 200.0), rng.uniform(-20.0, 20.0)])
        if all(np.linalg.norm(q - o) > 2 * PAPER.r_s + 1.0 for o in pts):
            pts.append(q)
    p, v = np.array(pts), np.zeros((n, 2))
    v_max = rng.uniform(2.0, 15.0, n)
    flying = np.ones(n, dtype=bool)
    worst_sep, worst_edge = np.inf, np.inf
    for _ in range(steps):
        idx = np.flatnonzero(flying)
        if idx.size == 0:
            break
        xi = p[idx] + v[idx] / gain
        d = np.linalg.norm(xi[:, None] - xi[None], axis=-1) + np.eye(idx.size) * 1e9
        worst_sep = min(worst_sep, d.min())
        worst_edge = min(worst_edge, (r_t - np.abs(xi[:, 1])).min())
        v_c, _ = commands(xi, v_max[idx], r_t, period)
        p[idx], v[idx] = step(p[idx], v[idx], v_c, gain, h)
        flying[idx[arrived(p[idx], P1, P2, r_t, PAPER.eps_0)]] = False
    return worst_sep, worst_edge, int(n - flying.sum())


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_crowd_in_one_tube_keeps_its_bounds_at_the_control_period(seed):
    worst_sep, worst_edge, passed = crowd_run(seed, 0.05)
    assert worst_sep > 2 * PAPER.r_s
    assert worst_edge > PAPER.r_s
    assert passed >= 5


def test_the_same_crowd_breaks_the_bounds_without_the_remedy():
    # specification §6 in miniature: the printed law at h = 0.05 s dips below both bounds
    worst_sep, worst_edge, _ = crowd_run(2, None)
    assert worst_sep < 2 * PAPER.r_s and worst_edge < PAPER.r_s


def test_period_checks():
    xi = np.array([[0.0, 0.0]])
    with pytest.raises(ParameterError, match="period"):
        commands(xi, np.array([10.0]), R_T, 0.0)
    assert max_period(PAPER, 15.0) == pytest.approx(10.0 / 30.0)
    with pytest.raises(ParameterError, match=r"period=0.4 s is too long"):
        commands(xi, np.array([15.0]), R_T, 0.4)
