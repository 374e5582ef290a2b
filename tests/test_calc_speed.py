"""The calculation-speed comparison: its sweep file, its trials, and ``utm calc-speed``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from utm.cli import app
from utm.errors import ScenarioError
from utm.planning.calc_speed import (
    LAW,
    Setting,
    initial_state,
    make_controller,
    methods,
    run_trial,
    settings,
)
from utm.planning.sweep_file import load_calc_speed

runner = CliRunner()


@pytest.fixture
def shipped(root: Path) -> Path:
    return root / "scenarios" / "calc_speed.yaml"


def test_shipped_sweep_is_the_papers_set_up(shipped: Path) -> None:
    c = load_calc_speed(shipped)
    # Section VI-A-2: 10 UAVs, r_s = 5, r_a = 7.5, r_d = 20 m, tube (0,0)->(100,0), 2 r_t = 200 m.
    assert (c.n_uav, c.r_s, c.r_a, c.r_d, c.r_t) == (10, 5.0, 7.5, 20.0, 100.0)
    assert (c.p_t1, c.p_t2, c.others_velocity) == ((0.0, 0.0), (100.0, 0.0), (1.0, 0.0))
    assert c.full.trials == 10
    assert settings(c.full) == [
        Setting(5, 5.0),
        Setting(10, 5.0),
        Setting(15, 5.0),
        Setting(20, 5.0),
        Setting(10, 2.0),
        Setting(10, 3.0),
        Setting(10, 4.0),
    ]
    assert methods(c) == [LAW, "planner_centralised", "planner_sequential"]


BROKEN = """\
name: broken
trails: 3
control_period: fast
tube:
  start: [0, 0]
  end: [0, 0]
  half_width: 100
radii: {r_s: 5, r_a: 4, r_d: 20}
vehicle:
  v_max: 5
  l: 5
  others_velocity: [1, 0, 0]
sweep:
  n_uav: [5, ten]
  r_s: []
planner:
  horizon: 0
  couplings: [centralised, magic]
"""


def test_broken_sweep_file_reports_every_problem_with_file_place_and_line(tmp_path: Path) -> None:
    path = tmp_path / "broken.yaml"
    path.write_text(BROKEN)
    with pytest.raises(ScenarioError) as info:
        load_calc_speed(path)
    found = {(p.place, p.line) for p in info.value.problems}
    assert {
        ("trails", 2),
        ("control_period", 3),
        ("tube.end", 6),
        ("vehicle.others_velocity", 12),
        ("sweep.n_uav[1]", 14),
        ("sweep.r_s", 15),
        ("planner.horizon", 17),
        ("planner.couplings[1]", 18),
    } <= found
    text = str(info.value)
    assert f"{path}:2:1: trails: unknown key 'trails'; did you mean 'trials'?" in text
    assert "must differ from tube.start" in text
    assert "unknown coupling 'magic'" in text
    assert all(p.file == str(path) for p in info.value.problems)


def test_r_a_must_exceed_every_swept_r_s(shipped: Path, tmp_path: Path) -> None:
    path = tmp_path / "r_a.yaml"
    path.write_text(shipped.read_text().replace("r_s: [2, 3, 4, 5]", "r_s: [2, 3, 8]"))
    with pytest.raises(ScenarioError, match=r"radii.r_a: must be > every r_s of the sweep"):
        load_calc_speed(path)


def test_control_period_too_long_for_the_law_is_rejected(shipped: Path, tmp_path: Path) -> None:
    path = tmp_path / "period.yaml"
    path.write_text(shipped.read_text().replace("control_period: 0.1 ", "control_period: 0.3 "))
    with pytest.raises(
        ScenarioError,
        match=r"period.yaml:7:\d+: control_period: the control period 0.3 s must be <",
    ):
        load_calc_speed(path)


def test_initial_states_are_seeded_separated_and_inside_the_tube(shipped: Path) -> None:
    c = load_calc_speed(shipped)
    s = Setting(20, 5.0)
    p, v = initial_state(c, s, trial=3)
    p2, _ = initial_state(c, s, trial=3)
    np.testing.assert_array_equal(p, p2)
    assert not np.array_equal(p, initial_state(c, s, trial=4)[0])
    np.testing.assert_array_equal(p[0], c.p_t1)  # UAV 1 at p_t1, at rest
    np.testing.assert_array_equal(v[0], [0.0, 0.0])
    np.testing.assert_array_equal(v[1:], np.tile(c.others_velocity, (19, 1)))
    d = np.linalg.norm(p[:, None] - p[None, :], axis=2)[np.triu_indices(20, 1)]
    assert d.min() > 2 * s.r_s + c.clearance
    assert np.all((p[:, 0] >= 0) & (p[:, 0] <= 100) & (np.abs(p[:, 1]) <= c.r_t - s.r_s))


@pytest.mark.parametrize("method", [LAW, "planner_centralised", "planner_sequential"])
def test_each_method_brings_uav_1_through_without_violations(shipped: Path, method: str) -> None:
    c = load_calc_speed(shipped)
    s = Setting(6, 5.0)
    p, v = initial_state(c, s, trial=0)
    controller, fleet = make_controller(method, c, s)
    result = run_trial(controller, p, v, fleet)
    assert result.passed
    assert result.t_pass_s is not None and result.t_pass_s < c.time_limit
    assert result.min_filtered_separation_m > 2 * s.r_s
    assert result.max_lateral_m < c.r_t - s.r_s
    assert len(result.step_times_s) == result.steps
    assert np.all(result.step_times_s > 0)


@pytest.mark.slow
def test_cli_quick_mode_writes_json_and_figure(shipped: Path, tmp_path: Path) -> None:
    result = runner.invoke(app, ["calc-speed", str(shipped), "--out", str(tmp_path), "--quick"])
    assert result.exit_code == 0, result.output
    doc = json.loads((tmp_path / "calc_speed.json").read_text())
    assert (tmp_path / "calc_speed.png").stat().st_size > 10_000
    assert doc["quick"] is True and doc["trials"] == 1
    assert doc["methods"] == [LAW, "planner_centralised", "planner_sequential"]
    assert [(r["n_uav"], r["r_s"]) for r in doc["settings"]] == [(3, 5), (6, 5), (4, 3), (4, 5)]
    for row in doc["settings"]:
        for stats in row["methods"].values():
            assert stats["passed"] == stats["trials"] == 1
            assert stats["mean_step_s"] > 0 and stats["mean_steps"] > 0
            assert stats["min_filtered_separation_m"] > 2 * row["r_s"]
    assert "controller time per control step" in result.output


def test_cli_reports_a_broken_file_with_exit_1(tmp_path: Path) -> None:
    path = tmp_path / "broken.yaml"
    path.write_text(BROKEN)
    result = runner.invoke(app, ["calc-speed", str(path), "--out", str(tmp_path / "out")])
    assert result.exit_code == 1
    assert "unknown key 'trails'; did you mean 'trials'?" in result.output
    assert "Traceback" not in result.output
    assert not (tmp_path / "out").exists()


def test_cli_rejects_zero_trials_as_usage_error(shipped: Path, tmp_path: Path) -> None:
    result = runner.invoke(
        app, ["calc-speed", str(shipped), "--out", str(tmp_path), "--trials", "0"]
    )
    assert result.exit_code == 2
