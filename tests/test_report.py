"""Metrics accumulator, trajectory files, figures and the ``utm sim`` command."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from utm.cli import app
from utm.errors import InputError
from utm.report.figures import write_figures
from utm.report.metrics import MetricsAccumulator, nearest_distances
from utm.report.trajectories import load_trajectories, replay_metrics
from utm.scenario import load_scenario
from utm.sim import simulate

ROOT = Path(__file__).resolve().parent.parent
KEYS = {
    "n_uav", "completed", "all_completed", "t_all_completed_s", "completion_times_s",
    "min_filtered_separation_m", "min_filtered_separation_after_recovery_m", "min_separation_m",
    "min_tube_edge_distance_m", "min_tube_edge_distance_after_recovery_m",
    "separation_violations", "tube_violations", "not_completed", "control_period_s", "steps",
    "wall_s",
}  # fmt: skip
TUBE = (np.array([0.0, 0.0]), np.array([500.0, 0.0]), 150.0)


def feed(acc: MetricsAccumulator, t: float, xi: list[list[float]], leg: list[int] | None = None):  # type: ignore[no-untyped-def]
    x = np.array(xi, dtype=float)
    n = len(x)
    acc.update(
        t, x, x, np.ones(n, bool), np.tile(TUBE[0], (n, 1)), np.tile(TUBE[1], (n, 1)),
        np.full(n, TUBE[2]), np.array(leg or [0] * n),
    )  # fmt: skip


def test_separation_violations_count_episodes_after_recovery() -> None:
    acc = MetricsAccumulator(3, 20.0, control_period_s=0.05)
    feed(acc, 0.0, [[0, 0], [0, 0.2], [300, 0]])  # initial conflict (the paper's UAVs 2, 3)
    feed(acc, 1.0, [[0, 0], [0, 50], [300, 0]])  # resolved: both recovered
    feed(acc, 2.0, [[0, 0], [0, 30], [300, 0]])  # a violation starts
    feed(acc, 3.0, [[0, 0], [0, 31], [300, 0]])  # the same episode
    feed(acc, 4.0, [[0, 0], [0, 45], [300, 0]])
    feed(acc, 5.0, [[0, 0], [0, 35], [300, 0]])  # a second episode
    m = acc.result(steps=6, wall_s=0.0)
    assert m["separation_violations"] == 2
    assert m["min_filtered_separation_m"] == pytest.approx(0.2)
    assert m["min_filtered_separation_after_recovery_m"] == pytest.approx(30.0)
    assert m["first_violation_s"] == 2.0
    assert set(m) >= KEYS


def test_initial_conflict_alone_is_no_violation() -> None:
    acc = MetricsAccumulator(2, 20.0, control_period_s=0.05)
    feed(acc, 0.0, [[0, 0], [0, 0.2]])
    feed(acc, 1.0, [[0, 0], [0, 10]])  # still resolving: not yet recovered
    feed(acc, 2.0, [[0, 0], [0, 41]])
    m = acc.result(steps=3, wall_s=0.0)
    assert m["separation_violations"] == 0
    assert m["min_filtered_separation_after_recovery_m"] == pytest.approx(41.0)


def test_tube_violations_are_per_uav_and_leg() -> None:
    acc = MetricsAccumulator(1, 20.0, control_period_s=0.05)
    feed(acc, 0.0, [[0, 149.9]])  # the paper's UAV 1: in conflict with the edge
    feed(acc, 1.0, [[10, 100]])  # recovered
    feed(acc, 2.0, [[20, 140]])  # violation
    feed(acc, 3.0, [[30, 100]])
    feed(acc, 4.0, [[40, 145]], leg=[1])  # a new leg opens a new tube window: no violation
    feed(acc, 5.0, [[50, 200]], leg=[1])  # window still open (no deadline): not counted
    m = acc.result(steps=6, wall_s=0.0)
    assert m["tube_violations"] == 1
    assert m["min_tube_edge_distance_m"] == pytest.approx(0.1)
    assert m["min_tube_edge_distance_after_recovery_m"] == pytest.approx(10.0)


def test_completions_and_deadlocks() -> None:
    acc = MetricsAccumulator(3, 1.0, control_period_s=0.1)
    acc.complete([1], 4.0)
    acc.complete([1, 2], 6.0)  # a completion is recorded once
    m = acc.result(steps=60, wall_s=1.5)
    assert m["completion_times_s"] == [None, 4.0, 6.0]
    assert (m["completed"], m["all_completed"], m["t_all_completed_s"]) == (2, False, None)
    assert m["not_completed"] == ["uav1"]
    acc.complete([0], 7.5)
    assert acc.result(steps=75, wall_s=1.5)["t_all_completed_s"] == 7.5


def test_nearest_distances_table_and_tree_agree() -> None:
    pts = np.random.default_rng(3).uniform(0, 100, (200, 2))
    d = np.linalg.norm(pts[:, None] - pts[None], axis=-1)
    np.fill_diagonal(d, np.inf)
    np.testing.assert_allclose(nearest_distances(pts), d.min(axis=1))
    np.testing.assert_allclose(nearest_distances(pts[:10]), d[:10, :10].min(axis=1))


def test_trajectories_round_trip_and_replay(tmp_path: Path) -> None:
    sc = load_scenario(ROOT / "scenarios" / "experiment1.yaml")
    sc = type(sc)(**{**sc.__dict__, "record_period": sc.period})  # record every step
    r = simulate(sc, max_steps=400)
    r.trajectories.save(tmp_path)
    tr = load_trajectories(tmp_path)
    assert tr.p.shape == (401, 6, 2) and tr.leg.shape == (401, 6)
    np.testing.assert_array_equal(tr.status, r.trajectories.status)
    assert [u.route for u in tr.uavs] == [u.route for u in sc.uavs]
    # Replayed from every recorded frame, the minima are the simulator's own (float32 aside).
    m = replay_metrics(tr, sc.airspace).result(steps=0, wall_s=0.0)
    for key in ("min_filtered_separation_m", "min_tube_edge_distance_m", "min_separation_m"):
        assert m[key] == pytest.approx(r.metrics[key], abs=1e-5), key
    paths = write_figures(tr, sc.airspace, tmp_path)
    assert [p.name for p in paths] == ["motion.png", "distance.png", "speed.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)


def test_unreadable_trajectories(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="not a readable trajectory record"):
        load_trajectories(tmp_path)


runner = CliRunner()


def test_utm_sim_writes_the_report(tmp_path: Path) -> None:
    out = tmp_path / "run"
    res = runner.invoke(
        app, ["sim", str(ROOT / "scenarios" / "experiment1.yaml"), "--out", str(out),
              "--time-limit", "3", "--seed", "4"],
    )  # fmt: skip
    assert res.exit_code == 0, res.output
    assert "report written to" in res.output
    m = json.loads((out / "metrics.json").read_text())
    assert set(m) >= KEYS
    assert m["steps"] == 60 and m["n_uav"] == 6
    assert len(m["not_completed"]) == 6 - m["completed"] > 0
    for name in ("trajectories.npz", "routes.json", "motion.png", "distance.png", "speed.png"):
        assert (out / name).is_file(), name


def test_utm_sim_bad_input_exits_1(tmp_path: Path) -> None:
    case = ROOT / "tests" / "scenario_cases" / "unknown_tube.yaml"
    res = runner.invoke(app, ["sim", str(case), "--out", str(tmp_path)])
    assert res.exit_code == 1
    text = " ".join(res.output.split())  # the console wraps long lines
    assert "unknown_tube.yaml:7:38: uavs[0].route[1]: unknown tube 'tubee'" in text
    res = runner.invoke(app, ["sim", str(tmp_path / "missing.yaml"), "--out", str(tmp_path)])
    assert res.exit_code == 1 and "cannot read the file" in res.output
    res = runner.invoke(
        app, ["sim", str(ROOT / "scenarios" / "experiment1.yaml"), "--out", str(tmp_path),
              "--period", "5"],
    )  # fmt: skip
    assert res.exit_code == 1 and "control period 5 s is too long" in res.output
    res = runner.invoke(
        app, ["sim", str(ROOT / "scenarios" / "experiment1.yaml"), "--out", str(tmp_path),
              "--time-limit", "-3"],
    )  # fmt: skip
    assert res.exit_code == 1 and "time limit must be a finite number > 0" in res.output
    assert not (tmp_path / "metrics.json").exists()
