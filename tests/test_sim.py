"""The simulator: neighbours, departures, legs, completion, and agreement with the law."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from utm.control import general_commands
from utm.scenario import load_scenario
from utm.sim import Status, simulate
from utm.sim.departures import clear_to_enter
from utm.sim.neighbour_pairs import neighbour_pairs
from utm.sim.step import commands

ROOT = Path(__file__).resolve().parent.parent


def write(tmp_path: Path, airspace: str, body: str) -> Path:
    f = tmp_path / "s.yaml"
    f.write_text(f"airspace: {ROOT / 'airspaces' / airspace}\n" + body)
    return f


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(0, 60),
    seed=st.integers(0, 2**32 - 1),
    r_avoid=st.floats(0.5, 30),
    r_d=st.one_of(st.just(np.inf), st.floats(1, 40)),
)
def test_neighbour_pairs_match_all_pairs(n: int, seed: int, r_avoid: float, r_d: float) -> None:
    rng = np.random.default_rng(seed)
    xi = rng.uniform(0, 60, (n, 2))
    p = xi + rng.normal(0, 3, (n, 2))
    pi, pj = neighbour_pairs(xi, p, r_avoid, r_d)
    got = set(zip(pi.tolist(), pj.tolist(), strict=True))
    want = {
        (i, j)
        for i in range(n)
        for j in range(n)
        if i != j
        and np.linalg.norm(xi[i] - xi[j]) <= r_avoid
        and np.linalg.norm(p[i] - p[j]) <= r_d
    }
    assert got == want


def test_departure_waits_for_a_clear_start() -> None:
    starts = np.array([[0.0, 0.0], [100.0, 0.0], [101.0, 0.0], [300.0, 0.0]])
    xi_flying = np.array([[30.0, 0.0], [300.0, 45.0]])
    # r_s = 20: the first start is 30 m from a flying xi (< 40), the third conflicts with
    # the second candidate (listed before it), the fourth is 45 m clear.
    np.testing.assert_array_equal(
        clear_to_enter(starts, xi_flying, 20.0), [False, True, False, True]
    )


def test_one_tube_commands_agree_with_general_commands() -> None:
    # The simulator's command path (k-d tree neighbours, r_d) on a one-tube snapshot is the
    # reference general controller: exactly with the law as printed, and within the remedy's
    # vanishing effect as the period shrinks.
    sc = load_scenario(ROOT / "scenarios" / "paper_40_uavs.yaml")
    state = simulate(sc, max_steps=400).state
    rows = np.flatnonzero(state.status == Status.FLYING)
    tube = sc.airspace.tube("tube")
    p, v, gain = state.p[rows], state.v[rows], state.l[rows]
    xi = p + v / gain[:, None]
    m = len(rows)
    p1, p2 = np.tile(tube.start, (m, 1)), np.tile(tube.end, (m, 1))
    r_t = np.full(m, tube.half_width)
    v_max = state.v_max[rows]
    want, labels = general_commands(xi, v_max, tube.start, tube.end, tube.half_width, sc.params)
    got, area = commands(p, v, gain, v_max, p1, p2, r_t, sc.params, np.inf, None)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
    from utm.control import Area

    assert [Area(a).label for a in area] == list(labels)
    small, _ = commands(p, v, gain, v_max, p1, p2, r_t, sc.params, np.inf, 1e-6)
    np.testing.assert_allclose(small, want, rtol=0, atol=1e-6)
    # The paper's r_d = 80 m > r_s + r_a + 2 r_v hides no neighbour the law needs.
    seen, _ = commands(p, v, gain, v_max, p1, p2, r_t, sc.params, sc.r_d, None)
    np.testing.assert_allclose(seen, want, rtol=0, atol=1e-12)


def test_legs_switch_in_order_and_completed_uavs_leave(tmp_path: Path) -> None:
    f = write(
        tmp_path,
        "three_tubes.yaml",
        "time_limit: 200\nrecord_every: 1\ncontrol: {r_s: 0.16, r_a: 0.4}\n"
        "vehicle: {l: 5, v_max: 0.2}\n"
        "uavs:\n"
        "  - {start: [-1.9, -1.3], route: [AB, BC, CA]}\n"
        "  - {start: [0.0, 1.6], route: [BC]}\n",
    )
    r = simulate(load_scenario(f))
    m, tr = r.metrics, r.trajectories
    assert m["all_completed"] and m["not_completed"] == []
    assert np.all(np.diff(tr.leg, axis=0) >= 0)
    assert list(tr.leg[-1]) == [3, 1]
    # UAV 2 completes first; after that it is nowhere (NaN), flagged completed.
    t2 = m["completion_times_s"][1]
    after = tr.t > t2 + 1e-9
    assert np.all(tr.status[after, 1] == Status.COMPLETED)
    assert np.all(np.isnan(tr.xi[after, 1]))
    assert t2 < m["completion_times_s"][0] == m["t_all_completed_s"]


def test_scheduled_departure_enters_when_clear(tmp_path: Path) -> None:
    # Two UAVs share a start: the second is due at 1 s but must wait until the first has
    # left its safety area behind.
    f = write(
        tmp_path,
        "single_tube.yaml",
        "time_limit: 60\nrecord_every: 1\ncontrol: {r_s: 20, r_a: 30}\n"
        "vehicle: {l: 5, v_max: 10}\n"
        "uavs:\n"
        "  - {start: [50, 0], route: [tube]}\n"
        "  - {start: [50, 0], route: [tube], departure: 1}\n",
    )
    r = simulate(load_scenario(f))
    tr = r.trajectories
    entered = int(np.argmax(tr.status[:, 1] == Status.FLYING))
    assert tr.t[entered] > 1.0
    assert np.all(tr.status[:entered, 1] == Status.WAITING)
    gap = np.linalg.norm(tr.xi[entered, 0] - tr.xi[entered, 1])
    assert gap >= 2 * 20 - 10 * 0.05  # clear when it entered, up to one step of motion
    assert r.metrics["all_completed"]
    assert r.metrics["separation_violations"] == 0


def test_runs_are_reproducible() -> None:
    sc = load_scenario(ROOT / "scenarios" / "experiment1.yaml")
    a, b = simulate(sc, max_steps=300), simulate(sc, max_steps=300)
    np.testing.assert_array_equal(a.state.p, b.state.p)
    keep = {k: v for k, v in a.metrics.items() if k != "wall_s"}
    assert keep == {k: v for k, v in b.metrics.items() if k != "wall_s"}
