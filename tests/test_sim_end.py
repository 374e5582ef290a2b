"""How a simulation ends: gridlock, Ctrl-C, the time limit, and bounded trajectory memory."""

from __future__ import annotations

import signal
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from utm.control import ControlParams
from utm.report import trajectories
from utm.report.trajectories import TrajectoryRecorder
from utm.scenario import load_scenario
from utm.sim import Status, simulate

ROOT = Path(__file__).resolve().parent.parent
CASES = Path(__file__).parent / "sim_cases"


@pytest.mark.parametrize("name", ["head_on_gridlock", "plus_gridlock"])
def test_gridlock_with_a_huge_time_limit_ends_in_seconds(name: str) -> None:
    # Both scenarios have time_limit 1e9 s: waiting it out would take years of wall time.
    # Ending "in seconds" means ending by the gridlock rule, a stall window after the stall
    # (t_end below), not at the time limit.
    sc = load_scenario(CASES / f"{name}.yaml")
    assert sc.time_limit == 1e9
    r = simulate(sc, junctions=False)
    m = r.metrics
    assert m["end_reason"] == "gridlock" == r.end_reason
    names = [u.name for u in sc.uavs]
    assert m["stalled_uavs"] == names == m["not_completed"]
    assert m["completed"] == 0 and not m["all_completed"]
    # Ended soon after the stall window, and the UAVs really were stuck: nobody arrived and
    # the last recorded stretch shows no motion to speak of.
    window = m["stall_window_s"]
    assert window < r.t_end < window + 120.0
    traj = r.trajectories
    late = traj.t >= traj.t[-1] - window / 2
    moved = np.nanmax(np.abs(traj.p[late] - traj.p[-1]), axis=(0, 2))
    assert np.all(moved < sc.params.r_s / 2)
    assert np.all(r.state.status == Status.FLYING)


def test_gridlock_is_real_the_uavs_stay_stuck_without_detection() -> None:
    # The head-on pair with stall detection off (a window longer than the run) sits still.
    sc = load_scenario(CASES / "head_on_gridlock.yaml")
    sc = replace(sc, stall_window=1e12).with_overrides(time_limit=150.0)
    r = simulate(sc, junctions=False)
    assert r.metrics["end_reason"] == "time_limit"
    assert r.metrics["completed"] == 0
    tube = sc.airspace.tube("WC")
    # Both stopped about 2 r_s apart, short of their finishing line at C.
    gap = np.linalg.norm(r.state.p[0] - r.state.p[1])
    assert 2 * sc.params.r_s <= gap < 3 * sc.params.r_s
    assert r.state.p[0, 0] < tube.end[0] - sc.params.eps_0


def test_waiting_uavs_do_not_hold_off_a_gridlock(tmp_path: Path) -> None:
    # A third UAV due long after the pair has locked: the run ends on the gridlock of the
    # flying ones, and the waiting UAV is reported not completed (and not stalled).
    f = tmp_path / "s.yaml"
    f.write_text(
        (CASES / "head_on_gridlock.yaml")
        .read_text()
        .replace("head_on_airspace.yaml", str(CASES / "head_on_airspace.yaml"))
        + "  - {name: late, start: [20, 0], route: [WC], departure: 1.0e6}\n"
    )
    r = simulate(load_scenario(f), junctions=False)
    m = r.metrics
    assert m["end_reason"] == "gridlock"
    assert m["stalled_uavs"] == ["uav1", "uav2"]
    assert m["not_completed"] == ["uav1", "uav2", "late"]
    assert r.state.status[2] == Status.WAITING


def test_one_stalled_uav_among_moving_ones_is_no_gridlock(tmp_path: Path) -> None:
    # The head-on pair locks, while a third UAV flies a long tube of its own: the run goes on
    # until that one has completed, and only then ends as a gridlock.
    airspace = tmp_path / "a.yaml"
    airspace.write_text(
        "nodes:\n  - {id: W, x: 0, y: 0}\n  - {id: C, x: 200, y: 0}\n"
        "  - {id: E, x: 400, y: 0}\n  - {id: F, x: 0, y: 500}\n  - {id: G, x: 400, y: 500}\n"
        "tubes:\n  - {id: WC, from: W, to: C, half_width: 30}\n"
        "  - {id: EC, from: E, to: C, half_width: 30}\n"
        "  - {id: FG, from: F, to: G, half_width: 30}\n"
    )
    f = tmp_path / "s.yaml"
    f.write_text(
        f"airspace: {airspace}\ntime_limit: 1.0e9\nstall_window: 20\n"
        "control: {r_s: 5, r_a: 10}\n"
        "vehicle: {l: 5, v_max: 10}\nuavs:\n"
        "  - {start: [150, 0], route: [WC]}\n  - {start: [250, 0], route: [EC]}\n"
        "  - {name: long, start: [10, 500], route: [FG], v_max: 5}\n"
    )
    r = simulate(load_scenario(f), junctions=False)
    m = r.metrics
    t_long = m["completion_times_s"][2]
    assert t_long is not None and t_long > 60.0 > 20.0 == m["stall_window_s"]
    assert m["end_reason"] == "gridlock"
    assert m["stalled_uavs"] == ["uav1", "uav2"]
    assert r.t_end >= t_long


def test_all_completed_and_time_limit(tmp_path: Path) -> None:
    sc = load_scenario(ROOT / "scenarios" / "experiment1.yaml")
    done = simulate(sc, junctions=False)
    assert done.metrics["end_reason"] == "all_completed" and done.metrics["all_completed"]
    cut = simulate(sc.with_overrides(time_limit=5.0), junctions=False)
    assert cut.metrics["end_reason"] == "time_limit"
    assert cut.metrics["steps"] == 100


def test_keyboard_interrupt_from_progress_ends_the_run_with_what_was_flown() -> None:
    sc = load_scenario(CASES / "head_on_gridlock.yaml")
    calls: list[float] = []

    def progress(t: float, completed: int, n: int) -> None:
        calls.append(t)
        if t >= 10.0:
            raise KeyboardInterrupt

    r = simulate(sc, progress=progress, junctions=False)
    m = r.metrics
    assert m["end_reason"] == "interrupted"
    assert r.t_end == pytest.approx(calls[-1])
    assert m["steps"] == round(r.t_end / sc.period)
    assert m["not_completed"] == ["uav1", "uav2"]
    assert r.trajectories.t[-1] == pytest.approx(r.t_end)
    assert len(r.trajectories.t) > 10


def test_sigint_during_a_run_finishes_the_step_then_ends() -> None:
    # SIGINT in the main thread is deferred to the end of the step in flight; the previous
    # handler is back afterwards.
    sc = load_scenario(CASES / "head_on_gridlock.yaml")
    before = signal.getsignal(signal.SIGINT)
    sent: list[float] = []

    def progress(t: float, completed: int, n: int) -> None:
        if t >= 5.0 and not sent:
            sent.append(t)
            signal.raise_signal(signal.SIGINT)

    r = simulate(sc, progress=progress, junctions=False)
    assert r.metrics["end_reason"] == "interrupted"
    assert r.t_end == pytest.approx(sent[0] + sc.period)  # one more step, then out
    assert signal.getsignal(signal.SIGINT) is before
    assert np.all(np.isfinite(r.state.p))


def test_law_is_recorded_and_checked() -> None:
    sc = load_scenario(CASES / "head_on_gridlock.yaml").with_overrides(time_limit=1.0)
    assert simulate(sc, junctions=False).metrics["law"] == "remedied"
    assert simulate(sc, law="printed", junctions=False).metrics["law"] == "printed"
    with pytest.raises(ValueError, match="law must be one of"):
        simulate(sc, law="paper", junctions=False)  # type: ignore[arg-type]


def test_printed_law_breaks_the_bound_the_remedy_keeps() -> None:
    # At h = 0.05 s the head-on pair under the law as printed overshoots into 2 r_s (the
    # barrier acts in continuous time); with the remedy it stops outside. The gain is that of
    # for_scale without a period (stand-off 0.15 m, thinner than a step): the period-aware
    # default's 0.6 m stand-off happens to stop this pair in time even without the remedy.
    sc = load_scenario(CASES / "head_on_gridlock.yaml").with_overrides(time_limit=40.0)
    sc = replace(sc, params=replace(sc.params, k2=ControlParams.for_scale(5.0, 10.0, 10.0).k2))
    printed = simulate(sc, law="printed", junctions=False).metrics
    remedied = simulate(sc, junctions=False).metrics
    two_rs = 2 * sc.params.r_s
    assert remedied["min_filtered_separation_m"] > two_rs
    assert remedied["separation_violations"] == 0
    assert printed["min_filtered_separation_m"] < two_rs
    assert printed["separation_violations"] > 0


def _offer(rec: TrajectoryRecorder, k: int, n: int = 3) -> None:
    status = np.ones(n, dtype=np.int8)
    p = np.full((n, 2), float(k))
    if rec.tick():
        rec.keep(k * 0.1, p, p, p, np.zeros(n, int), np.zeros(n, int), status)


def test_recorder_decimates_past_its_cap_and_doubles_its_interval() -> None:
    rec = TrajectoryRecorder(2, max_frames=10)
    for k in range(1000):
        _offer(rec, k)
    assert rec.n_frames <= 10
    assert rec.every == 128  # 2 -> 4 -> ... after five halvings
    t = rec.arrays()["t"]
    # Evenly spaced at the real interval, from the first offer.
    np.testing.assert_allclose(np.diff(t), rec.every * 0.1)
    assert t[0] == 0.0
    # The final state, off the grid, is kept as the last frame.
    status = np.ones(3, dtype=np.int8)
    end = np.full((3, 2), 999.0)
    rec.keep(99.95, end, end, end, np.zeros(3, int), np.zeros(3, int), status)
    assert rec.arrays()["t"][-1] == 99.95
    assert rec.n_frames <= 11


def test_recorder_cap_follows_the_byte_budget() -> None:
    rec = TrajectoryRecorder(1, max_frames=10_000, max_bytes=28 * 100 * 50)
    _offer(rec, 0, n=100)
    assert rec.cap is not None and rec.cap % 2 == 0 and rec.cap < 50


def test_long_run_keeps_a_bounded_record(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # A UAV that never departs: nothing flies, nothing stalls, the loop runs to the limit.
    # The default cap (20,000 frames) lowered to 100, so that 600 steps cross it twice.
    monkeypatch.setattr(trajectories, "MAX_FRAMES", 100)
    f = tmp_path / "s.yaml"
    f.write_text(
        f"airspace: {CASES / 'head_on_airspace.yaml'}\ntime_limit: 30\nrecord_every: 1\n"
        "control: {r_s: 5, r_a: 10}\nvehicle: {l: 5, v_max: 10}\n"
        "uavs:\n  - {start: [20, 0], route: [WC], departure: 1.0e6}\n"
    )
    r = simulate(load_scenario(f), junctions=False)
    traj = r.trajectories
    assert r.metrics["end_reason"] == "time_limit"
    assert len(traj.t) <= 101
    # 600 frames offered: halved at 101 and at 201 offers (one in 2, then in 4 steps) and
    # at 401 (one in 8).
    assert traj.record_period_s == pytest.approx(8 * 0.05)
    np.testing.assert_allclose(np.diff(traj.t[:-1]), traj.record_period_s)
    assert traj.t[-1] == pytest.approx(30.0)
