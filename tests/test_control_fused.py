"""The compiled law (``utm.control.kernel``) against the NumPy law as it was.

``_reference_commands`` is the implementation before issue 10 (np.add.at, np.minimum.at,
np.linalg.norm, the pair offsets computed twice), on the NumPy barriers and areas of
``tests/reference_law.py``, kept here only as a reference. On random
configurations (conflicts, exact coincidences, every area, walls as one-way pairs, mutual
pairs given once) the commands must agree bit for bit: the scatter-sums add in the same
order and the norms sum the same squares, which is what keeps metrics.json identical.
"""

from __future__ import annotations

import numpy as np
import pytest

from utm.control import ControlParams, barriers, fleet_commands, kernel
from utm.control.areas import active_tube as kernel_active_tube
from utm.control.areas import classify as kernel_classify
from utm.control.law import mutual_pairs, neighbour_pairs
from utm.control.smooth import sat
from utm.control.tube import scatter_min

from . import reference_law
from .reference_law import V_m, V_t, active_tube, classify, dV_m, dV_t

_HUGE = 1.0e150


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, n, out=np.zeros_like(v), where=n > 0)


def _remove_along(v: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    u = _unit(a - b)
    return v - np.sum(v * u, axis=-1, keepdims=True) * u


def _reference_commands(xi, v_max, p1, p2, r_t, pair_i, xi_j, params, period):  # type: ignore[no-untyped-def]
    area = classify(xi, p1, p2, r_t)
    q1, q2, q3, width = active_tube(area, p1, p2, r_t, params)
    w = xi[pair_i] - xi_j
    d = np.linalg.norm(w, axis=-1)
    mag = np.minimum(-dV_m(d, params), _HUGE)
    push = _unit(w) * np.where(d > 0, mag, 0.0)[:, None]
    avoid = np.zeros_like(xi)
    np.add.at(avoid, pair_i, push)
    rel = xi - q2
    xi_l = _remove_along(rel, q2, q3)
    xi_t = _remove_along(rel, q1, q2)
    line = _remove_along(sat(params.k1 * xi_l, v_max), q2, q3)
    e = np.linalg.norm(xi_t, axis=-1)
    mag_t = np.minimum(dV_t(e, width, params), _HUGE)
    keep = _unit(xi_t) * np.where(e > 0, mag_t, 0.0)[:, None]
    v_c = -sat(line - avoid + keep, v_max)
    if period is None:
        return v_c, area
    gamma = params.margin_share
    factor = np.ones(len(xi))
    w2 = xi_j - xi[pair_i]
    d2 = np.linalg.norm(w2, axis=-1)
    gap = d2 - 2.0 * params.r_s
    safe = (gap > 0) & (d2 > 0)
    step = period * np.sum(v_c[pair_i] * _unit(w2), axis=-1)
    limit = 0.5 * gamma * gap
    bind = safe & (step > limit)
    np.minimum.at(factor, pair_i[bind], limit[bind] / step[bind])
    xi_t2 = _remove_along(xi - q2, q1, q2)
    e2 = np.linalg.norm(xi_t2, axis=-1)
    margin = width - params.r_s - e2
    out = period * np.sum(v_c * _unit(xi_t2), axis=-1)
    limit_t = gamma * margin
    bind_t = (margin > 0) & (e2 > 0) & (out > limit_t)
    factor[bind_t] = np.minimum(factor[bind_t], limit_t[bind_t] / out[bind_t])
    return v_c * factor[:, None], area


def _configuration(seed: int, m: int):  # type: ignore[no-untyped-def]
    """m UAVs crowded around a few short tubes: conflicts, every area, coincidences."""
    rng = np.random.default_rng(seed)
    params = ControlParams.for_scale(2.0, 5.0, 15.0)
    span = float(rng.uniform(8.0, 60.0))
    xi = rng.uniform(-span, span, (m, 2))
    xi[rng.random(m) < 0.05] = xi[0]  # exact coincidences: no direction, no push
    angle = rng.uniform(0, 2 * np.pi, m)
    p1 = rng.uniform(-20, 20, (m, 2))
    p2 = p1 + rng.uniform(5, 80, m)[:, None] * np.stack([np.cos(angle), np.sin(angle)], 1)
    r_t = rng.uniform(params.r_s + 1.0, 12.0, m)
    v_max = rng.uniform(3.0, 15.0, m)
    return params, xi, v_max, p1, p2, r_t


@pytest.mark.parametrize("seed", range(40))
@pytest.mark.parametrize("period", [None, 0.05, 0.01])
def test_fused_law_matches_reference_bit_for_bit(seed: int, period: float | None) -> None:
    m = [1, 2, 7, 60, 300][seed % 5]
    params, xi, v_max, p1, p2, r_t = _configuration(seed, m)
    a, b = mutual_pairs(xi, params.r_a + params.r_s)
    rng = np.random.default_rng(1000 + seed)
    walls_i = rng.integers(0, m, m // 3).astype(np.intp)
    walls_xi = xi[walls_i] + rng.normal(0, 5.0, (walls_i.size, 2))
    pair_i = np.concatenate([a, b, walls_i])
    xi_j = np.concatenate([xi[b], xi[a], walls_xi])
    ref, ref_area = _reference_commands(xi, v_max, p1, p2, r_t, pair_i, xi_j, params, period)
    flat, area = fleet_commands(xi, v_max, p1, p2, r_t, pair_i, xi_j, params, period=period)
    both, area2 = fleet_commands(
        xi, v_max, p1, p2, r_t, walls_i, walls_xi, params, period=period, mutual=(a, b)
    )
    np.testing.assert_array_equal(flat, ref)
    np.testing.assert_array_equal(both, ref)
    np.testing.assert_array_equal(area, ref_area)
    np.testing.assert_array_equal(area2, ref_area)


def test_neighbour_pairs_are_the_mutual_pairs_both_ways() -> None:
    rng = np.random.default_rng(3)
    xi = rng.uniform(0, 50, (200, 2))
    p = xi + rng.normal(0, 1, xi.shape)
    a, b = mutual_pairs(xi, 7.0, p, 8.0)
    i, j = neighbour_pairs(xi, 7.0, p, 8.0)
    np.testing.assert_array_equal(i, np.concatenate([a, b]))
    np.testing.assert_array_equal(j, np.concatenate([b, a]))
    assert np.all(a != b)


@pytest.mark.parametrize("seed", range(20))
def test_scatter_min_is_minimum_at(seed: int) -> None:
    rng = np.random.default_rng(seed)
    rows = rng.integers(0, 30, rng.integers(0, 200)).astype(np.intp)
    values = rng.uniform(0, 2, rows.size)
    want = np.ones(30)
    np.minimum.at(want, rows, values)
    got = np.ones(30)
    scatter_min(got, rows, values)
    np.testing.assert_array_equal(got, want)


def test_mutual_pairs_validated() -> None:
    params, xi, v_max, p1, p2, r_t = _configuration(0, 5)
    none = np.zeros(0, np.intp)
    from utm.errors import ParameterError

    with pytest.raises(ParameterError, match="mutual"):
        fleet_commands(xi, v_max, p1, p2, r_t, none, np.zeros((0, 2)), params,
                       mutual=(np.array([0, 1]), np.array([7, 2])))  # fmt: skip
    with pytest.raises(ParameterError, match="as many"):
        fleet_commands(xi, v_max, p1, p2, r_t, none, np.zeros((0, 2)), params,
                       mutual=(np.array([0, 1]), np.array([2])))  # fmt: skip


@pytest.mark.parametrize("seed", range(10))
def test_kernel_barriers_and_areas_match_numpy_bit_for_bit(seed: int) -> None:
    params, xi, _, p1, p2, r_t = _configuration(seed, 300)
    rng = np.random.default_rng(seed)
    two_rs, top = 2.0 * params.r_s, params.r_a + params.r_s
    # Both sides of every branch: the arc of s, the stand-off, the bump's ends, d = 0.
    d = np.concatenate([rng.uniform(0, 1.5 * top, 2000), two_rs * rng.uniform(0.99, 1.01, 500),
                        [0.0, two_rs, top, 1e-300]])  # fmt: skip
    e = rng.uniform(0, 12.0, d.size)
    rt = rng.uniform(params.r_s + 0.5, 12.5, d.size)
    e[:500] = rt[:500] - params.r_s - rng.uniform(-1e-3, 1e-3, 500)  # near the edge bound
    with np.errstate(all="ignore"):
        np.testing.assert_array_equal(barriers.V_m(d, params), V_m(d, params))
        np.testing.assert_array_equal(barriers.dV_m(d, params), dV_m(d, params))
        np.testing.assert_array_equal(barriers.V_t(e, rt, params), V_t(e, rt, params))
        np.testing.assert_array_equal(barriers.dV_t(e, rt, params), dV_t(e, rt, params))
    area = classify(xi, p1, p2, r_t)
    np.testing.assert_array_equal(kernel_classify(xi, p1, p2, r_t), area)
    for got, want in zip(
        kernel_active_tube(area, p1, p2, r_t, params),
        active_tube(area, p1, p2, r_t, params),
        strict=True,
    ):
        np.testing.assert_array_equal(got, want)
    assert kernel.constants(params) is kernel.constants(params)  # cached, read-only


@pytest.mark.parametrize("seed", range(10))
def test_arrival_matches_reference(seed: int) -> None:
    """Assumption 4 compiled against its NumPy form, with ties on the band's edge and the
    finishing line (axis-aligned tubes, exact frames) and tubes of length 0."""
    from utm.control import arrived

    rng = np.random.default_rng(seed)
    m = 300
    p1 = rng.uniform(-50, 50, (m, 2))
    p2 = p1 + rng.normal(0, 20, (m, 2)) * (rng.random((m, 1)) > 0.05)
    p = p2 + rng.normal(0, 3, (m, 2))
    r_t = rng.choice([1.0, 2.0, 4.0], m)
    tie = rng.random(m) < 0.4
    p1[tie], p2[tie] = [0.0, 0.0], [10.0, 0.0]
    p[tie] = np.c_[10.0 - rng.choice([0.0, 0.5, 1.0], int(tie.sum())),
                   rng.choice([-1.0, 1.0], int(tie.sum())) * r_t[tie]]  # fmt: skip
    for eps_0 in (0.0, 0.5, 1.0):
        got, want = arrived(p, p1, p2, r_t, eps_0), reference_law.arrived(p, p1, p2, r_t, eps_0)
        np.testing.assert_array_equal(got, want)
    assert arrived(p[:1], p1[0], p2[0], 2.0, 0.5).shape == (1,)  # one tube for all rows
