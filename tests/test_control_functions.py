"""sat, sigma, s, the barriers V_m, V_t and their coefficients b, c (specification §2)."""

from __future__ import annotations

import numpy as np
import pytest

from utm.control import ControlParams
from utm.control.barriers import V_m, V_t, b, c, dV_m, dV_t, line_potential
from utm.control.smooth import EPS_S_MAX, ds, dsigma, s, s_gap, sat, sigma


@pytest.fixture
def paper() -> ControlParams:
    """Section VI-A: r_s = 20, r_a = 30 m, k = 1, eps = 1e-6, r_b = r_a, r_sr = r_rt = 1e4."""
    return ControlParams(
        r_s=20.0, r_a=30.0, k1=1.0, k2=1.0, k3=1.0, eps_m=1e-6, eps_t=1e-6, eps_s=1e-6,
        r_b=30.0, r_sr=1e4, r_rt=1e4, eps_0=1.0,
    )  # fmt: skip


def central(f, x, h):
    return (f(x + h) - f(x - h)) / (2.0 * h)


def test_sat_keeps_direction_and_bounds_norm():
    v = np.array([[3.0, 4.0], [0.3, 0.4], [0.0, 0.0]])
    out = sat(v, np.array([1.0, 1.0, 1.0]))
    np.testing.assert_allclose(out, [[0.6, 0.8], [0.3, 0.4], [0.0, 0.0]], rtol=1e-15)


def test_sigma_ends_and_paper_polynomial():
    d1, d2 = 40.0, 50.0
    assert sigma(d1, d1, d2) == 1.0 and sigma(d2, d1, d2) == 0.0
    assert sigma(-1.0, d1, d2) == 1.0 and sigma(60.0, d1, d2) == 0.0
    assert dsigma(d1, d1, d2) == 0.0 and dsigma(d2, d1, d2) == 0.0
    # eq. zerofunction: A x^3 + B x^2 + C x + D with the paper's coefficients
    k = (d1 - d2) ** 3
    A, B, C, D = -2 / k, 3 * (d1 + d2) / k, -6 * d1 * d2 / k, d2**2 * (3 * d1 - d2) / k
    x = np.linspace(d1, d2, 11)
    np.testing.assert_allclose(sigma(x, d1, d2), A * x**3 + B * x**2 + C * x + D, atol=1e-9)
    np.testing.assert_allclose(dsigma(x, d1, d2), 3 * A * x**2 + 2 * B * x + C, atol=1e-9)


def test_sigma_derivative_against_finite_differences():
    x = np.linspace(40.5, 49.5, 19)
    np.testing.assert_allclose(
        dsigma(x, 40.0, 50.0), central(lambda y: sigma(y, 40.0, 50.0), x, 1e-5), rtol=1e-6
    )


@pytest.mark.parametrize("eps_s", [1e-6, 0.3, EPS_S_MAX])
def test_s_ends(eps_s):
    x2 = 1.0 + eps_s / np.tan(np.radians(67.5))  # eq. sat
    x1 = x2 - eps_s * np.sin(np.radians(45.0))
    assert s(0.0, eps_s) == 0.0
    np.testing.assert_allclose(s(x1, eps_s), x1, rtol=1e-14)
    np.testing.assert_allclose(s(x2, eps_s), 1.0, rtol=1e-14)
    assert s(x2 + 5.0, eps_s) == 1.0
    np.testing.assert_allclose([ds(x1, eps_s), ds(x2, eps_s)], [1.0, 0.0], atol=1e-7)
    x = np.linspace(0.0, x2 + 1.0, 201)
    assert np.all(s(x, eps_s) <= np.minimum(x, 1.0) + 1e-15)  # eq. satinequ


def test_s_derivative_and_gap_against_finite_differences():
    eps_s = 0.3  # wide arc, so finite differences resolve it
    x1 = 1.0 + eps_s * (1 / np.tan(np.radians(67.5)) - np.sin(np.radians(45.0)))
    x2 = 1.0 + eps_s / np.tan(np.radians(67.5))
    x = np.concatenate([np.linspace(0.1, x1 - 0.01, 5), np.linspace(x1 + 1e-3, x2 - 1e-3, 9)])
    x = np.concatenate([x, [x2 + 0.1, 2.0]])
    np.testing.assert_allclose(ds(x, eps_s), central(lambda y: s(y, eps_s), x, 1e-7), atol=1e-6)
    np.testing.assert_allclose(s_gap(x, eps_s), x - s(x, eps_s), atol=1e-15)


def test_worked_b_values(paper):
    # specification §2 (independent transcription of eqs. Vmij, bij)
    np.testing.assert_allclose(
        b(np.array([45.0, 40.5, 10.0]), paper), [1.11109756e-3, 9.94408921e-2, 1.0e3], rtol=1e-8
    )


def test_worked_c_values(paper):
    # specification §2; c(131) in the conflict region is exactly k3 / ((r_t - r_s) eps_t e)
    np.testing.assert_allclose(
        c(np.array([125.0, 129.0, 131.0]), 150.0, paper),
        [4.0e-4, 7.95348837e-3, 58.7199057],
        rtol=1e-8,
    )
    np.testing.assert_allclose(c(131.0, 150.0, paper), 1.0 / (130.0 * 1e-6 * 131.0), rtol=1e-13)


def test_conflict_region_closed_forms(paper):
    # Remark 3: for d < 2 r_s, V_m = k2 / (eps_m d) and b = k2 / (eps_m d^3), no lost digits
    d = np.array([0.2, 1.0, 10.0, 39.0])
    np.testing.assert_allclose(V_m(d, paper), 1.0 / (1e-6 * d), rtol=1e-13)
    np.testing.assert_allclose(b(d, paper), 1.0 / (1e-6 * d**3), rtol=1e-13)
    # Remark 4: for e > r_t - r_s, V_t = k3 (e + eps_t) / (eps_t (r_t - r_s))
    e = np.array([130.5, 140.0, 149.9])
    np.testing.assert_allclose(V_t(e, 150.0, paper), (e + 1e-6) / (1e-6 * 130.0), rtol=1e-12)


def test_barrier_derivatives_against_finite_differences(paper):
    # away from the conflict regions: plain central differences
    d = np.linspace(40.5, 49.9, 25)
    np.testing.assert_allclose(dV_m(d, paper), central(lambda y: V_m(y, paper), d, 1e-6), rtol=1e-5)
    e = np.linspace(120.1, 129.5, 25)
    np.testing.assert_allclose(
        dV_t(e, 150.0, paper), central(lambda y: V_t(y, 150.0, paper), e, 1e-6), rtol=1e-5
    )
    # in the conflict regions the functions are huge: relative steps, looser tolerance
    d = np.array([0.5, 5.0, 30.0, 39.9])
    np.testing.assert_allclose(
        dV_m(d, paper), central(lambda y: V_m(y, paper), d, 1e-5 * d), rtol=1e-6
    )
    e = np.array([130.5, 140.0, 149.0])
    np.testing.assert_allclose(
        dV_t(e, 150.0, paper), central(lambda y: V_t(y, 150.0, paper), e, 1e-3), rtol=1e-6
    )


def test_barriers_on_the_arc_of_s():
    # eps_s wide enough that the arc of s is resolved by finite differences
    p = ControlParams(
        r_s=20.0, r_a=30.0, k1=1.0, k2=1.0, k3=1.0, eps_m=1e-3, eps_t=1e-3, eps_s=0.05,
        r_b=30.0, r_sr=1e4, r_rt=1e4, eps_0=1.0,
    )  # fmt: skip
    d = np.linspace(40.0 * (1 - 0.012), 40.0 * (1 + 0.019), 9)  # 2 r_s [x1, x2]
    np.testing.assert_allclose(dV_m(d, p), central(lambda y: V_m(y, p), d, 1e-6), rtol=1e-4)
    e = np.linspace(127.0, 132.0, 11)
    np.testing.assert_allclose(
        dV_t(e, 150.0, p), central(lambda y: V_t(y, 150.0, p), e, 1e-6), rtol=1e-4
    )


def test_barrier_signs_and_support(paper):
    d = np.linspace(0.1, 60.0, 600)
    assert np.all(dV_m(d, paper) <= 0) and np.all(b(d, paper) >= 0)
    assert np.all(V_m(d[d >= 50.0], paper) == 0) and np.all(b(d[d >= 50.0], paper) == 0)
    e = np.linspace(0.0, 149.9, 600)
    assert np.all(dV_t(e, 150.0, paper) >= 0) and np.all(c(e, 150.0, paper) >= 0)
    assert np.all(V_t(e[e <= 120.0], 150.0, paper) == 0)


def test_line_potential_is_the_integral_of_sat():
    y = np.linspace(0.0, 40.0, 81)
    k1, vm = 0.5, 10.0
    grid = np.linspace(0.0, 40.0, 400001)
    integral = np.concatenate([[0.0], np.cumsum(np.minimum(k1 * grid, vm)[1:] * np.diff(grid))])
    np.testing.assert_allclose(line_potential(y, k1, vm), np.interp(y, grid, integral), atol=1e-3)
