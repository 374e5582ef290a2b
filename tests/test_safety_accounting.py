"""The safety accounting of issue 7: recovery windows that end, physical separation judged,
stall detection and bounded series (utm.report.metrics).

Each test feeds synthetic snapshots to the one accumulator ``utm sim``, ``utm run`` and
``utm report`` share; each fails on the accounting before issue 7 (no deadlines, no pair
counted with an unrecovered UAV, no measure outside the band, no physical count, no stalls).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pytest

from utm.report.metrics import (
    RECOVERY_FACTOR,
    STALL_FACTOR,
    MetricsAccumulator,
    default_recovery_deadlines,
    default_stall_window,
)
from utm.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
P_T1, P_T2 = np.array([0.0, 0.0]), np.array([500.0, 0.0])


def feed(
    acc: MetricsAccumulator,
    t: float,
    xi: Sequence[Sequence[float]],
    *,
    p: Sequence[Sequence[float]] | None = None,
    leg: list[int] | None = None,
    r_t: float = 150.0,
) -> None:
    """One snapshot of len(xi) flying UAVs, all on a leg (0, 0) -> (500, 0) of half-width r_t."""
    x = np.array(xi, dtype=float)
    n = len(x)
    acc.update(
        t, x if p is None else np.array(p, dtype=float), x, np.ones(n, bool),
        np.tile(P_T1, (n, 1)), np.tile(P_T2, (n, 1)), np.full(n, r_t),
        np.array(leg or [0] * n),
    )  # fmt: skip


def test_case_a_a_pair_with_a_never_recovered_uav_counts_after_its_deadline() -> None:
    """Case A: A and B stay 1.6 m apart (2 r_s = 2 m) and never recover; C, recovered, flies
    through A at 0.5 m after A's deadline (5 s). Before issue 7: 0 violations, A excluded from
    every pair, after-recovery separation null. Now: A and B unrecovered (one violation
    each, at the deadline), the C-A episode counted, and the after-recovery minimum is 0.5 m."""
    acc = MetricsAccumulator(3, 1.0, control_period_s=1.0, names=["A", "B", "C"],
                             recovery_deadline_s=5.0)  # fmt: skip
    for t in range(7):
        feed(acc, t, [[0, 0], [0, -1.6], [100, 0]])
    feed(acc, 7, [[0, 0], [0, -1.6], [0, 0.5]])  # |C - A| 0.5, |C - B| 2.1
    feed(acc, 8, [[0, 0], [0, -1.6], [-100, 0.5]])
    m = acc.result(steps=9, wall_s=0.0)
    assert m["unrecovered_uavs"] == ["A", "B"]
    assert m["separation_violations"] == 3  # A, B at the deadline; C-A at t = 7
    assert m["first_violation_s"] == 5.0
    assert m["min_filtered_separation_after_recovery_m"] == pytest.approx(0.5)


def test_a_recovered_uav_protects_its_pairs_while_the_other_is_still_recovering() -> None:
    """After C's window closed, a pair with C counts even if the other UAV (A, still in its
    initial conflict with B) has not recovered yet."""
    acc = MetricsAccumulator(3, 1.0, control_period_s=1.0, recovery_deadline_s=50.0)
    feed(acc, 0, [[0, 0], [0, -1.6], [100, 0]])
    feed(acc, 1, [[0, 0], [0, -1.6], [0, 0.5]])
    m = acc.result(steps=2, wall_s=0.0)
    assert m["separation_violations"] == 1 and m["unrecovered_uavs"] == []


def test_case_b_a_whole_leg_in_the_edge_zone_then_out_of_the_band() -> None:
    """Case B: a UAV flies its whole leg in the edge zone (|y| = 140 m, r_t 150 m, r_s 20 m)
    and then leaves the band (|y| = 200 m). Before issue 7: 0 tube violations (never
    recovered on the leg, and outside the band nothing was measured). Now: its tube window
    closes at the deadline (one violation, the UAV unrecovered), and the offset outside the
    band is measured: edge distance after recovery 150 - 200 = -50 m."""
    acc = MetricsAccumulator(1, 20.0, control_period_s=1.0, names=["u"], recovery_deadline_s=5.0)
    for t in range(10):
        feed(acc, t, [[50.0 * t, 140]])
    feed(acc, 10, [[499, 200]])
    m = acc.result(steps=11, wall_s=0.0)
    assert m["tube_violations"] == 1  # one episode, from the deadline on
    assert m["unrecovered_uavs"] == ["u"]
    assert m["first_violation_s"] == 5.0
    assert m["min_tube_edge_distance_after_recovery_m"] == pytest.approx(-50.0)
    assert m["min_tube_edge_distance_m"] == pytest.approx(10.0)  # in the band only


def test_the_tube_window_opens_when_xi_reaches_the_band() -> None:
    """Outside the band (coming from a standby or ready area) the tube clock does not run:
    100 s beside the band, then in the safe part within the deadline, is no violation."""
    acc = MetricsAccumulator(1, 20.0, control_period_s=1.0, recovery_deadline_s=5.0)
    for t in range(100):
        feed(acc, t, [[-10, 300]])
    feed(acc, 100, [[-10, 145]])  # enters at the edge (by design of the law)
    feed(acc, 103, [[0, 100]])
    m = acc.result(steps=3, wall_s=0.0)
    assert m["tube_violations"] == 0 and m["unrecovered_uavs"] == []
    assert m["max_tube_recovery_s"] == 3.0


def test_case_c_a_recovered_uav_leaving_its_band_between_snapshots() -> None:
    """Case C: a recovered UAV (y = 0, r_t 25 m) is at |y| = 500 m at the next snapshot.
    Before issue 7: 0 violations and after-recovery edge distance 25 m. Now: one violation
    per excursion, edge distance after recovery 25 - 500 = -475 m."""
    acc = MetricsAccumulator(1, 5.0, control_period_s=1.0)
    feed(acc, 0, [[0, 0]], r_t=25.0)
    feed(acc, 1, [[10, 500]], r_t=25.0)
    feed(acc, 2, [[20, 0]], r_t=25.0)
    feed(acc, 3, [[30, -500]], r_t=25.0)
    m = acc.result(steps=4, wall_s=0.0)
    assert m["tube_violations"] == 2
    assert m["min_tube_edge_distance_after_recovery_m"] == pytest.approx(-475.0)
    assert m["unrecovered_uavs"] == []


def test_physical_separation_is_judged_against_each_pairs_bound() -> None:
    """r_s 20 m, r_v = (5, 1, 0) m: pair bounds 2 r_s - r_v,i - r_v,j = 34 (0-1), 39 (1-2),
    35 (0-2) m; the reported bound is the smallest, 34 m. Filtered separation holds (xi 45 m
    apart); positions 35 m apart (0-1: above its bound) and 38.5 m apart (1-2: below)."""
    acc = MetricsAccumulator(3, 20.0, control_period_s=1.0, r_v=[5.0, 1.0, 0.0])
    xi = [[0, 0], [45, 0], [90, 0]]
    feed(acc, 0, xi, p=[[0, 0], [35, 0], [73.5, 0]])
    feed(acc, 1, xi, p=[[0, 0], [35, 0], [73.5, 0]])  # the same episode
    feed(acc, 2, xi)
    feed(acc, 3, xi, p=[[0, 0], [45, 0], [83, 0]])  # 1-2 at 38 m: a second episode
    m = acc.result(steps=4, wall_s=0.0)
    assert m["physical_separation_violations"] == 2
    assert m["physical_separation_bound_m"] == pytest.approx(34.0)
    assert m["min_separation_after_recovery_m"] == pytest.approx(35.0)
    assert m["separation_violations"] == 0


def test_a_uav_with_no_progress_for_the_window_is_stalled_until_it_progresses() -> None:
    """Stall window 10 s, r_s 20 m: progress is a drop of r_s / 2 = 10 m in distance-to-go.
    Creeping 5 m does not count; at 10 s without progress the UAV is stalled; 20 m on it is
    not; a leg switch is progress too."""
    acc = MetricsAccumulator(1, 20.0, control_period_s=0.5, names=["u"], stall_window_s=10.0)
    feed(acc, 0.0, [[0, 0]])
    for t in np.arange(0.5, 10.0, 0.5):
        feed(acc, float(t), [[5, 0]])
        assert not acc.stalled[0], t
    feed(acc, 10.0, [[5, 0]])
    assert acc.stalled[0]
    assert acc.result(steps=1, wall_s=0.0)["stalled_uavs"] == ["u"]
    feed(acc, 10.5, [[20, 0]])
    assert not acc.stalled[0]
    feed(acc, 20.5, [[20, 0]])
    assert acc.stalled[0]
    feed(acc, 21.0, [[20, 0]], leg=[1])
    assert not acc.stalled[0]
    m = acc.result(steps=1, wall_s=0.0)
    assert m["stalled_uavs"] == [] and m["stall_window_s"] == 10.0
    assert m["max_no_progress_s"] == 10.0


def test_flying_back_from_a_standby_area_is_progress() -> None:
    """Beside the band at x > 0 (a standby area) the law sends a UAV back to the ready area
    (x <= 0) first: x decreasing there is progress, x increasing is not."""
    acc = MetricsAccumulator(2, 20.0, control_period_s=1.0, stall_window_s=10.0)
    for t in range(12):
        feed(acc, t, [[400 - 20 * t, 300], [100 + 20 * t, 300]])
    assert acc.stalled.tolist() == [False, True]


def test_stalls_need_a_window_and_completion_ends_one() -> None:
    acc = MetricsAccumulator(1, 20.0, control_period_s=1.0)  # no window: never stalled
    feed(acc, 0, [[0, 0]])
    feed(acc, 1000, [[0, 0]])
    assert not acc.stalled[0]
    acc = MetricsAccumulator(1, 20.0, control_period_s=1.0, stall_window_s=1.0)
    feed(acc, 0, [[0, 0]])
    feed(acc, 5, [[0, 0]])
    acc.complete([0], 5.0)
    assert not acc.stalled[0]


def test_series_is_pooled_past_its_cap_and_keeps_the_global_minimum() -> None:
    """series_cap 8 over 101 snapshots: at most 8 entries; pooled entries keep the min over
    their snapshots, the earliest t and the largest n_flying."""
    acc = MetricsAccumulator(3, 1.0, control_period_s=1.0, series_cap=8)
    for t in range(101):
        gap = 3.0 if t == 37 else 10.0 + t
        xi = [[0, 0], [gap, 0]] + ([[500, 0]] if t == 60 else [])
        x = np.array(xi + [[np.nan, np.nan]] * (3 - len(xi)))
        flying = ~np.isnan(x[:, 0])
        acc.update(t, x, x, flying, np.tile(P_T1, (3, 1)), np.tile(P_T2, (3, 1)),
                   np.full(3, 150.0), np.zeros(3, int))  # fmt: skip
    s = acc.series
    assert set(s) >= {"t", "n_flying", "min_filtered_separation", "min_separation",
                      "min_tube_edge_distance", "min_tube_edge_distance_after_recovery",
                      "min_filtered_separation_after_recovery"}  # fmt: skip
    assert 2 <= len(s["t"]) <= 8
    assert s["t"][0] == 0.0 and np.all(np.diff(s["t"]) > 0)
    assert s["min_filtered_separation"].min() == 3.0 == acc.min_filtered_separation
    assert s["n_flying"].max() == 3
    assert all(len(v) == len(s["t"]) for v in s.values())


def test_result_keys_and_end_reason() -> None:
    acc = MetricsAccumulator(2, 1.0, control_period_s=0.1, names=["a", "b"])
    m = acc.result(steps=0, wall_s=0.0)
    assert "deadlocked" not in m
    for key in ("unrecovered_uavs", "stalled_uavs", "not_completed", "end_reason",
                "physical_separation_violations", "physical_separation_bound_m",
                "recovery_deadline_s", "stall_window_s"):  # fmt: skip
        assert key in m, key
    assert m["end_reason"] == "time_limit" and m["not_completed"] == ["a", "b"]
    assert m["recovery_deadline_s"] == {"min": None, "max": None}  # inf: no deadline
    acc.complete([0, 1], 3.0)
    assert acc.result(steps=0, wall_s=0.0)["end_reason"] == "all_completed"
    assert acc.result(steps=0, wall_s=0.0, end_reason="interrupted")["end_reason"] == "interrupted"
    with pytest.raises(ValueError, match="end_reason"):
        acc.result(steps=0, wall_s=0.0, end_reason="deadlock")


def test_for_scenario_defaults_and_overrides() -> None:
    """paper_40: r_a 30 m, v_m,i = 5 + i/4 m/s, l 5 1/s."""
    sc = load_scenario(ROOT / "scenarios" / "paper_40_uavs.yaml")
    v = np.array([u.v_max for u in sc.uavs])
    acc = MetricsAccumulator.for_scenario(sc)
    np.testing.assert_allclose(acc.recovery_deadline_s, RECOVERY_FACTOR * 30.0 / v)
    np.testing.assert_allclose(default_recovery_deadlines(sc), acc.recovery_deadline_s)
    assert acc.stall_window_s == pytest.approx(STALL_FACTOR * 30.0 / v.min())
    assert default_stall_window(sc) == acc.stall_window_s
    np.testing.assert_allclose(acc.r_v, v / 5.0)
    assert acc.names == [u.name for u in sc.uavs]
    m = acc.result(steps=0, wall_s=0.0)
    assert m["physical_separation_bound_m"] == pytest.approx(40.0 - 2 * np.sort(v)[-2:].sum() / 10)
    assert m["recovery_deadline_s"]["max"] == pytest.approx(RECOVERY_FACTOR * 30.0 / v.min())
    own = MetricsAccumulator.for_scenario(
        dataclasses.replace(sc, recovery_deadline=12.0, stall_window=99.0)
    )
    assert np.all(own.recovery_deadline_s == 12.0) and own.stall_window_s == 99.0


def test_replay_and_fleet_report_use_the_same_definitions() -> None:
    """``utm run`` / ``utm report`` replay frames through ``for_scenario`` (the scenario's
    deadlines and stall window) and take the end reason from the runner's run.json."""
    from utm.fleet.run.logreport import end_reason
    from utm.report.trajectories import replay_metrics
    from utm.sim import simulate

    sc = dataclasses.replace(
        load_scenario(ROOT / "scenarios" / "experiment1.yaml"), recovery_deadline=7.0
    )
    r = simulate(sc, max_steps=40)
    acc = replay_metrics(r.trajectories, sc.airspace, sc)
    m = acc.result(steps=0, wall_s=0.0)
    assert m["recovery_deadline_s"] == {"min": 7.0, "max": 7.0}
    assert m["stall_window_s"] == r.metrics["stall_window_s"] == default_stall_window(sc)
    assert m["physical_separation_bound_m"] == r.metrics["physical_separation_bound_m"]
    bare = replay_metrics(r.trajectories, sc.airspace).result(steps=0, wall_s=0.0)
    assert bare["recovery_deadline_s"]["min"] == pytest.approx(RECOVERY_FACTOR * 0.4 / 0.2)
    assert end_reason(acc, {"interrupted": True}) == "interrupted"
    assert end_reason(acc, {}) == "time_limit"
    acc.complete(list(range(sc.n_uav)), 2.0)
    assert end_reason(acc, {"interrupted": False}) == "all_completed"
