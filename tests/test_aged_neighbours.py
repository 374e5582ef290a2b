"""The remedy on aged neighbour states (utm/control/remedy.py AgedPairs) and the fast-time
link model that produces them (utm/sim/link_faults.py, ``utm sim --drop-rate --delay-ms``)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from utm.cli import app
from utm.control import ControlParams, fleet_commands
from utm.control.remedy import AgedPairs, gap_floor, reach_of
from utm.scenario import load_scenario
from utm.sim import simulate
from utm.sim.link_faults import AgedLinks, LinkFaults, uniform

P1, P2, R_T = np.array([0.0, 0.0]), np.array([500.0, 0.0]), 150.0
PAPER = ControlParams(
    r_s=20.0, r_a=30.0, k1=1.0, k2=1.0, k3=1.0, eps_m=1e-6, eps_t=1e-6, eps_s=1e-6,
    r_b=30.0, r_sr=1e4, r_rt=1e4, eps_0=1.0,
)  # fmt: skip
H = 0.05


def one_command(xi_i, xi_j, v_max, aged=None):
    v_c, _ = fleet_commands(
        np.array([xi_i]), np.array([v_max]), P1, P2, np.array([R_T]),
        np.array([0]), np.array([xi_j]), PAPER, period=H, aged=aged,
    )  # fmt: skip
    return v_c[0]


@settings(max_examples=300, deadline=None)
@given(
    xi_i=st.tuples(st.floats(100.0, 300.0), st.floats(-50.0, 50.0)),
    offset=st.tuples(st.floats(-60.0, 60.0), st.floats(-60.0, 60.0)),
    reach=st.floats(0.0, 8.0),
    angle=st.floats(0.0, 2 * np.pi),
    frac=st.floats(0.0, 1.0),
    v_max=st.floats(1.0, 60.0),
)
def test_the_own_share_holds_against_anywhere_within_reach(xi_i, offset, reach, angle, frac, v_max):
    # UAV i sees its neighbour at xi_j, truly anywhere within reach of it: its step never
    # closes more than gamma / 2 of the TRUE gap along the TRUE direction (docs/control-law.md).
    xi_i, seen = np.array(xi_i), np.array(xi_i) + np.array(offset)
    true = seen + frac * reach * np.array([np.cos(angle), np.sin(angle)])
    d_true = np.linalg.norm(true - xi_i)
    if np.linalg.norm(seen - xi_i) <= 2 * PAPER.r_s or d_true <= 2 * PAPER.r_s:
        return  # pairs seen in conflict are left to the law's escape
    v_c = one_command(xi_i, seen, v_max, AgedPairs(np.array([reach]), np.array([0.0])))
    u_true = (true - xi_i) / d_true
    assert H * v_c @ u_true <= 0.5 * PAPER.margin_share * (d_true - 2 * PAPER.r_s) + 1e-9


def test_a_fresh_state_is_the_exact_remedy_bit_for_bit():
    xi_i, xi_j = np.array([200.0, 0.0]), np.array([240.5, 0.0])
    exact = one_command(xi_i, xi_j, 15.0)
    aged = one_command(xi_i, xi_j, 15.0, AgedPairs.exact(1))
    assert np.array_equal(exact, aged)
    assert H * exact[0] <= PAPER.margin_share * 0.5 / 2 + 1e-12  # the remedy binds here


def test_within_its_reach_of_contact_no_approach_is_allowed_but_a_floor_restores_it():
    xi_i, xi_j = np.array([200.0, 0.0]), np.array([241.0, 0.0])  # gap 1 m, ahead
    stuck = one_command(xi_i, xi_j, 15.0, AgedPairs(np.array([2.0]), np.array([0.0])))
    assert np.all(stuck == 0.0)  # it could be in contact: wait
    # the remedy's own guarantee since the gap was last known exactly (2 steps at gamma)
    floor = gap_floor(np.array([1.0]), np.array([2]), PAPER)
    assert floor[0] == pytest.approx((1 - PAPER.margin_share) ** 2)
    slow = one_command(xi_i, xi_j, 15.0, AgedPairs(np.array([2.0]), floor))
    assert 0.0 < H * slow[0] <= 0.5 * PAPER.margin_share * floor[0] + 1e-12


def test_reach_counts_only_the_time_beyond_the_held_period():
    np.testing.assert_allclose(reach_of([0.0, 0.05, 0.1, 0.3], [2.0] * 4, 0.05), [0, 0, 0.1, 0.5])


def test_aged_pairs_must_match_the_one_way_pairs():
    from utm.errors import ParameterError

    with pytest.raises(ParameterError, match="one reach and floor per one-way pair"):
        one_command(np.array([0.0, 0.0]), np.array([50.0, 0.0]), 10.0, AgedPairs.exact(2))


def test_loss_draws_are_reproducible_and_at_the_rate():
    i, j, m = np.arange(200)[:, None, None], np.arange(20)[None, :, None], np.arange(50)
    u = uniform(7, i, j, m)
    assert np.array_equal(u, uniform(7, i, j, m)) and not np.array_equal(u, uniform(8, i, j, m))
    assert abs(np.mean(u < 0.3) - 0.3) < 0.01


def heard_after_four_steps(faults):
    links = AgedLinks(faults, 2, H, np.array([3.0, 3.0]))
    rows = np.array([0, 1])
    for k in range(4):
        xi = np.array([[0.0, 0.0], [1.0 + k, 0.0]])
        links.publish(k, rows, xi, np.array([[0.0, 0.0], [2.0, 0.0]]), xi)
    return links, links.heard(4, rows, np.zeros((2, 2)), np.zeros((2, 2)), 10.0, np.inf, PAPER)


def test_a_receiver_hears_a_state_after_the_delay_with_its_reach():
    links, (owner, centre, aged) = heard_after_four_steps(LinkFaults(0.0, 0.1, 0))
    assert links.lag == 3  # published at step m, taken at step m + 1 + floor(D / h)
    mine = owner == 0
    # step 1's state (age 3 h), moved on by its held command for one period; it may have
    # flown the other 2 h at its v_max of 3 m/s
    np.testing.assert_allclose(centre[mine][0], [2.0 + 2.0 * H, 0.0])
    np.testing.assert_allclose(aged.reach[mine], [3.0 * 2 * H])


def test_a_receiver_that_loses_every_state_hears_nothing():
    links, (owner, _, _) = heard_after_four_steps(LinkFaults(1.0, 0.0, 0))
    assert owner.size == 0 and links.lost == 2 * 4


def test_utm_sim_flies_the_same_law_on_aged_states(tmp_path):
    sc = load_scenario("scenarios/three_tubes.yaml").with_overrides(time_limit=20.0)
    plain = simulate(sc)
    lossy = simulate(sc, links=LinkFaults(0.3, 0.2, 1))
    assert "link_faults" not in plain.metrics
    faults = lossy.metrics["link_faults"]
    assert faults["drop_rate"] == 0.3 and faults["delay_ms"] == 200.0 and faults["states_lost"] > 0
    assert not np.array_equal(plain.state.p, lossy.state.p)  # the UAVs did see other states
    perfect = simulate(sc, links=LinkFaults())  # no faults: exactly the plain run
    assert np.array_equal(plain.state.p, perfect.state.p)


def test_utm_sim_fault_options(tmp_path):
    runner = CliRunner()
    bad = runner.invoke(app, ["sim", "scenarios/three_tubes.yaml", "--out", str(tmp_path / "a"),
                              "--drop-rate", "1.5"])  # fmt: skip
    assert bad.exit_code == 2 and "fraction" in bad.output
    ok = runner.invoke(app, ["sim", "scenarios/three_tubes.yaml", "--out", str(tmp_path / "b"),
                             "--time-limit", "5", "--no-figures", "--delay-ms", "100"])  # fmt: skip
    assert ok.exit_code == 0, ok.output
    assert "100 ms delay" in ok.output
    metrics = json.loads((tmp_path / "b" / "metrics.json").read_text())
    assert metrics["link_faults"]["delay_ms"] == 100.0


@pytest.mark.slow
@pytest.mark.parametrize("drop_rate, delay", [(0.3, 0.0), (0.0, 0.2)])
def test_loss_and_delay_keep_the_bound_and_complete(drop_rate, delay):
    # The lab runs in fast time: 6/6 complete, filtered separation >= 2 r_s.
    sc = load_scenario("scenarios/three_tubes.yaml")
    result = simulate(sc, links=LinkFaults(drop_rate, delay, 1))
    m = result.metrics
    assert m["end_reason"] == "all_completed"
    assert m["min_filtered_separation_m"] >= 2 * sc.params.r_s
    assert m["separation_violations"] == 0
