"""Tests written to kill mutants of utm/control that survived the rest of the suite (issue 7).

Each test names in its docstring the mutation it kills; ``python tools/mutation_check.py``
applies those mutations (and more) in a throw-away copy and checks that they are killed.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from utm.control import ControlParams, arrived, fleet_commands, neighbour_pairs
from utm.control.geometry import to_tube_frame
from utm.control.remedy import check_period, remedy_factor
from utm.errors import ParameterError
from utm.scenario import load_scenario
from utm.sim import Status, simulate

# Section VI-A parameters and tube (as tests/test_control_remedy.py)
PAPER = ControlParams(
    r_s=20.0, r_a=30.0, k1=1.0, k2=1.0, k3=1.0, eps_m=1e-6, eps_t=1e-6, eps_s=1e-6,
    r_b=30.0, r_sr=1e4, r_rt=1e4, eps_0=1.0,
)  # fmt: skip
P1, P2, R_T = np.array([0.0, 0.0]), np.array([500.0, 0.0]), 150.0


def _factor(v_c, xi, pair_i, xi_j, h):
    m = len(xi)
    return remedy_factor(
        np.asarray(v_c, dtype=float),
        np.asarray(xi, dtype=float),
        np.tile(P1, (m, 1)),
        np.tile(P2, (m, 1)),
        np.full(m, R_T),
        np.asarray(pair_i, dtype=np.intp),
        np.asarray(xi_j, dtype=float),
        PAPER,
        h,
    )


@pytest.mark.parametrize("tight_first", [True, False])
def test_the_tightest_of_several_binding_neighbours_sets_the_factor(tight_first: bool) -> None:
    """Kills: remedy.py ``np.minimum.at(factor, pair_i[bind], limit[bind] / step[bind])``
    replaced by ``factor[pair_i[bind]] = limit[bind] / step[bind]`` (fancy-index assignment:
    the last listed binding neighbour wins, not the tightest; 15 new conflicts on paper_40 at
    h = 0.1 s). Also kills ``np.maximum.at`` and a "first one wins" variant.

    UAV 0 flies at 10 m/s along +x. Neighbour A is straight ahead with a 1 m gap beyond 2 r_s
    (share 0.25 m, step 1 m: ratio 0.25); neighbour B is 30 deg off with a 2 m gap (share
    0.5 m, step 0.866 m: ratio 0.577). Both bind; the factor must be A's, in either order.
    """
    h = 0.1
    xi = np.array([[200.0, 0.0]])
    v_c = np.array([[10.0, 0.0]])
    a = xi[0] + 41.0 * np.array([1.0, 0.0])
    b = xi[0] + 42.0 * np.array([np.cos(np.pi / 6), np.sin(np.pi / 6)])
    xi_j = np.array([a, b]) if tight_first else np.array([b, a])
    factor = _factor(v_c, xi, [0, 0], xi_j, h)
    assert factor[0] == pytest.approx(0.25, rel=1e-12)
    # every pair keeps to its share of the margin: h (f v_c . u)_+ <= gamma (d - 2 r_s) / 2
    for j in xi_j:
        w = j - xi[0]
        d = np.linalg.norm(w)
        assert h * factor[0] * (v_c[0] @ w) / d <= 0.5 * PAPER.margin_share * (d - 40.0) + 1e-12


def test_several_owners_each_get_their_own_tightest_factor() -> None:
    """Kills the same ``np.minimum.at`` -> assignment mutant with interleaved owners: each
    owner's factor is the minimum over its own binding pairs only; a non-binding owner (or one
    without pairs beside the tube edge) keeps 1."""
    h = 0.1
    xi = np.array([[0.0, 0.0], [0.0, 300.0], [0.0, -300.0]])
    v_c = np.array([[10.0, 0.0], [10.0, 0.0], [-10.0, 0.0]])
    # owner 0: ratios 0.25 (gap 1) and 0.5 (gap 2, straight ahead); owner 1: 0.75 (gap 3);
    # owner 2 flies away from its neighbour (does not bind).
    pair_i = [0, 1, 0, 2, 0]
    xi_j = np.array([[41.0, 0.0], [43.0, 300.0], [42.0, 0.0], [41.0, -300.0], [60.0, 0.0]])
    factor = _factor(v_c, xi, pair_i, xi_j, h)
    np.testing.assert_allclose(factor, [0.25, 0.75, 1.0], rtol=1e-12)


def test_a_pair_already_in_conflict_is_not_constrained() -> None:
    """Kills: remedy.py ``safe = (gap > 0) & (d > 0)`` replaced by ``safe = d > 0`` (a pair
    already closer than 2 r_s constrained too: its negative share gives a factor <= 0, which
    stops or reverses the UAV and blocks the paper's escape, Remarks 3 and 4).

    UAV 0 is 1 m inside 2 r_s of a neighbour beside it and its command has a small component
    towards it; a second, safe neighbour far behind does not bind. The factor stays 1.
    """
    xi = np.array([[200.0, 0.0]])
    v_c = np.array([[10.0, 1.0]])
    xi_j = np.array([[200.0, 39.0], [100.0, 0.0]])
    np.testing.assert_array_equal(_factor(v_c, xi, [0, 0], xi_j, 0.1), [1.0])


def test_a_period_that_crosses_the_safe_half_width_in_one_step_is_refused() -> None:
    """Kills: remedy.py ``period * v_max >= half_width - params.r_s`` with the ``- r_s``
    dropped (a step at v_max could carry a UAV from the centreline past r_t - r_s).

    r_a = 60 m so that max_period (1.33 s at 15 m/s) is not what refuses the period.
    """
    params = ControlParams.for_scale(20.0, 60.0, 15.0)
    v_max, width = np.array([15.0]), np.array([25.0])  # safe half-width 5 m
    check_period(0.3, v_max, width, params)  # 4.5 m per step: fine
    for h in (1.0 / 3.0, 0.5, 1.2):  # 5, 7.5 and 18 m per step: r_t - r_s <= h v < r_t too
        with pytest.raises(ParameterError, match="safe half-width"):
            check_period(h, v_max, width, params)


def test_a_two_uav_squeeze_does_not_push_a_uav_over_the_edge_bound() -> None:
    """Kills: remedy.py's tube-edge constraint deleted (the ``bind_t`` lines: the factor no
    longer limits the outward step ``h (v_c . n)_+`` to ``gamma (r - r_s - e)``).

    UAV 0 is 0.5 m inside the edge bound r_t - r_s = 130 m; UAV 1 is just beside it on the
    inside, 0.1 m beyond 2 r_s, so avoidance beats tube keeping and the law as printed
    commands almost v_max outwards. Moving apart, the pair constraint does not bind: only the
    edge constraint keeps UAV 0 within 130 m after one step of h = 0.05 s.
    """
    h = 0.05
    xi = np.array([[200.0, 129.5], [200.0, 129.5 - 40.1]])
    v_max = np.array([15.0, 15.0])
    pi, pj = neighbour_pairs(xi, PAPER.r_a + PAPER.r_s)
    r_t = np.full(2, R_T)
    printed, _ = fleet_commands(xi, v_max, P1, P2, r_t, pi, xi[pj], PAPER)
    assert (xi + h * printed)[0, 1] > R_T - PAPER.r_s  # the squeeze is real without a remedy
    v_c, _ = fleet_commands(xi, v_max, P1, P2, r_t, pi, xi[pj], PAPER, period=h)
    after = xi + h * v_c  # exact for the filtered position (specification §5)
    assert after[0, 1] <= 129.5 + PAPER.margin_share * 0.5 + 1e-9
    assert np.all(np.abs(after[:, 1]) < R_T - PAPER.r_s)
    assert np.linalg.norm(after[0] - after[1]) > 2 * PAPER.r_s
    # the command keeps the law's direction (the remedy only scales)
    cross = v_c[0, 0] * printed[0, 1] - v_c[0, 1] * printed[0, 0]
    assert abs(cross) <= 1e-9 * np.linalg.norm(printed[0]) ** 2


def test_the_edge_constraint_only_limits_outward_motion_inside_the_bound() -> None:
    """Kills mutants of the edge constraint's guards in remedy.py: outward motion limited to
    ``gamma (r - r_s - e) / h``, inward motion and a UAV already beyond the bound untouched."""
    h = 0.05
    xi = np.array([[200.0, 129.5], [200.0, 129.5], [200.0, 135.0], [300.0, -129.0]])
    v_c = np.array([[0.0, 10.0], [0.0, -10.0], [0.0, 10.0], [0.0, -10.0]])
    factor = _factor(v_c, xi, [], np.zeros((0, 2)), h)
    want = [PAPER.margin_share * 0.5 / (h * 10.0), 1.0, 1.0, PAPER.margin_share * 1.0 / 0.5]
    np.testing.assert_allclose(factor, want, rtol=1e-12)


def _two_leg_scenario(tmp_path: Path) -> Path:
    (tmp_path / "line.yaml").write_text(
        "name: line\nnodes:\n"
        "  - {id: a, x: 0, y: 0}\n  - {id: b, x: 120, y: 0}\n  - {id: c, x: 240, y: 0}\n"
        "tubes:\n"
        "  - {id: ab, from: a, to: b, half_width: 60}\n"
        "  - {id: bc, from: b, to: c, half_width: 60}\n"
    )
    f = tmp_path / "s.yaml"
    # l = 0.5 1/s: xi = p + v / l leads p by 2 s of flight, several times eps_0 = 2 m.
    f.write_text(
        "airspace: line.yaml\nperiod: 0.1\ntime_limit: 120\nrecord_every: 1\n"
        "control: {r_s: 20, r_a: 30}\nvehicle: {l: 0.5, v_max: 10}\n"
        "uavs:\n  - {start: [10, 0], route: [ab, bc]}\n"
    )
    return f


def test_legs_switch_and_complete_when_the_position_reaches_the_finishing_line(
    tmp_path: Path,
) -> None:
    """Kills: arrival tested on xi instead of p (utm/sim/engine.py passing the filtered
    position ``p + v / l`` to ``utm.control.arrived``, or ``arrived`` measuring xi), and
    off-by-sign mutants of the ``- length >= -eps_0`` test.

    One UAV flies two collinear legs with a slow autopilot (xi leads p by v / l, metres).
    At its leg switch and at its completion its *position* p is within eps_0 of the
    finishing line (Assumption 4 is about p), and in the frame before the switch it was not.
    """
    sc = load_scenario(_two_leg_scenario(tmp_path))
    eps_0 = sc.params.eps_0
    r = simulate(sc)
    assert r.metrics["all_completed"]
    tr = r.trajectories
    legs = tr.leg[:, 0]
    k = int(np.argmax(legs == 1))  # first frame on leg 2: p is the state that switched
    assert k > 0 and np.all(legs[:k] == 0)
    a, b, c = np.array([0.0, 0.0]), np.array([120.0, 0.0]), np.array([240.0, 0.0])
    x_switch = to_tube_frame(tr.p[k, 0][None], a[None], b[None])[0, 0]
    x_before = to_tube_frame(tr.p[k - 1, 0][None], a[None], b[None])[0, 0]
    assert x_switch >= 120.0 - eps_0 > x_before
    # xi was across the line before p was: the test is on p, not on xi
    xi_before = to_tube_frame(tr.xi[k - 1, 0][None], a[None], b[None])[0, 0]
    assert xi_before >= 120.0 - eps_0
    # completion: the final position (kept when the UAV leaves) has reached c's line
    assert r.state.status[0] == Status.COMPLETED
    p_end = r.state.p[0]
    assert arrived(p_end[None], b, c, 60.0, eps_0)[0]
    assert p_end[0] >= 240.0 - eps_0
