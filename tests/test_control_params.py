"""ControlParams validation and the scale-aware default gains."""

from __future__ import annotations

import dataclasses

import pytest

from utm.control import ControlParams
from utm.errors import ParameterError

GOOD = dict(
    r_s=20.0, r_a=30.0, k1=1.0, k2=1.0, k3=1.0, eps_m=1e-6, eps_t=1e-6, eps_s=1e-6,
    r_b=30.0, r_sr=1e4, r_rt=1e4, eps_0=1.0,
)  # fmt: skip


def test_paper_parameters_are_accepted_and_frozen():
    p = ControlParams(**GOOD)
    assert p.margin_share == 0.5
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.k1 = 2.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("name", "value", "message"),
    [
        ("r_a", 20.0, "r_a must be > r_s"),
        ("r_a", 10.0, "r_a must be > r_s"),
        ("k1", 0.0, "k1 must be > 0, got 0.0"),
        ("k2", -1.0, "k2 must be > 0, got -1.0"),
        ("k3", 0.0, "k3 must be > 0"),
        ("eps_m", 0.0, "eps_m must be > 0"),
        ("eps_t", -1e-6, "eps_t must be > 0"),
        ("eps_s", 0.0, "eps_s must be > 0"),
        ("eps_s", 3.5, r"eps_s must be in \(0, 3.414214\]"),
        ("r_b", 0.0, "r_b must be > 0, got 0.0"),
        ("r_sr", 25.0, "r_sr must be > r_a"),
        ("r_rt", 30.0, "r_rt must be > r_a"),
        ("eps_0", 0.0, "eps_0 must be > 0"),
        ("r_s", float("nan"), "r_s must be finite, got nan"),
        ("k1", "fast", "k1 must be a number, got 'fast'"),
        ("margin_share", 1.0, r"margin_share must be in \(0, 1\), got 1.0"),
    ],
)
def test_impossible_values_are_rejected_by_name(name, value, message):
    with pytest.raises(ParameterError, match=message):
        ControlParams(**{**GOOD, name: value})


def test_for_scale_gives_about_one_at_the_paper_scale():
    # Section VI-A uses k1 = k2 = k3 = 1 with r_s = 20, r_a = 30 m, v_m = 5.25 to 15 m/s
    p = ControlParams.for_scale(r_s=20.0, r_a=30.0, v_max=15.0)
    assert 0.5 <= p.k1 <= 2.0 and 0.5 <= p.k2 <= 2.0 and p.k3 == p.k2
    assert p.r_b == p.r_a and p.eps_0 == pytest.approx(2.0)
    assert (p.eps_m, p.eps_t, p.eps_s, p.r_sr, p.r_rt) == (1e-6, 1e-6, 1e-6, 1e4, 1e4)


def test_for_scale_is_small_at_laboratory_scale():
    # flight experiments: r_s = 0.16, r_a = 0.4 m, v_m = 0.1 to 0.2 m/s; specification §6:
    # k = 1 deadlocks there, k2 = k3 = 1e-3 works
    p = ControlParams.for_scale(r_s=0.16, r_a=0.4, v_max=0.2)
    assert p.k2 <= 1e-3 and p.k3 <= 1e-3
    # the stand-off gap sqrt(k2 / v_max) is the same fraction of the band at both scales
    q = ControlParams.for_scale(r_s=20.0, r_a=30.0, v_max=15.0)
    frac = lambda c, v: (c.k2 / v) ** 0.5 / (c.r_a - c.r_s)  # noqa: E731
    assert frac(p, 0.2) == pytest.approx(frac(q, 15.0))
    assert p.eps_0 == pytest.approx(0.016)


def test_for_scale_with_a_period_keeps_the_stand_off_at_a_share_of_the_remedy_hold_gap():
    # issue 9's loop: r_s = 2, r_a = 5 m, 15 m/s, h = 0.05 s, gamma = 0.5: the remedy holds a
    # UAV at 2 h v / gamma = 3 m behind another as fast; the stand-off is 0.3 of that
    p = ControlParams.for_scale(r_s=2.0, r_a=5.0, v_max=15.0, period=0.05)
    assert p.k2 == pytest.approx(15.0 * 0.9**2)
    q = ControlParams.for_scale(r_s=2.0, r_a=5.0, v_max=15.0)
    assert q.k2 == pytest.approx(15.0 * (0.03 * 3.0) ** 2)
    assert (p.k1, p.k3) == (q.k1, q.k3) and p.k3 == q.k2  # only the UAV barrier's gain moves
    # a smaller share of the margin per step is a longer hold gap, so a larger gain
    r = ControlParams.for_scale(r_s=2.0, r_a=5.0, v_max=15.0, period=0.05, margin_share=0.25)
    assert r.k2 == pytest.approx(4.0 * p.k2)
    # a short period: the band's stand-off (3 % of it) is the larger, as without a period
    s = ControlParams.for_scale(r_s=2.0, r_a=5.0, v_max=15.0, period=1e-4)
    assert s.k2 == q.k2


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"period": 0.0}, "period must be a finite number > 0"),
        ({"period": float("inf")}, "period must be a finite number > 0"),
        ({"period": 0.05, "margin_share": 1.0}, r"margin_share must be in \(0, 1\)"),
        ({"hold_fraction": 0.0}, r"hold_fraction must be in \(0, 1\]"),
    ],
)
def test_for_scale_rejects_a_bad_period_or_share(kwargs, message):
    with pytest.raises(ParameterError, match=message):
        ControlParams.for_scale(r_s=2.0, r_a=5.0, v_max=15.0, **kwargs)


def test_for_scale_rejects_bad_inputs():
    with pytest.raises(ParameterError, match="v_max must be"):
        ControlParams.for_scale(r_s=20.0, r_a=30.0, v_max=0.0)
    with pytest.raises(ParameterError, match="r_a must be > r_s"):
        ControlParams.for_scale(r_s=20.0, r_a=20.0, v_max=5.0)
