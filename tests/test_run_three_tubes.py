"""The shipped three-tube scenario as 7 processes ends as ``utm sim`` ends it (slow: ~70 s).

The full two laps at the demo's 3x take two minutes, and a higher speed-up is more than two
shared cores can run (6 agents x 20 Hz x K steps of 2 to 4 ms each): this test flies one lap
of the same scenario at 3x; docs/fleet.md has the measured two-lap runs."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.fleet_support import assert_states_kept, free_port, wait_no_descendants
from utm.fleet.manager import recorder
from utm.fleet.run.runner import RunOptions, run_fleet
from utm.scenario import load_scenario
from utm.sim import simulate


@pytest.mark.slow
def test_three_tubes_under_run_ends_like_under_sim(root: Path, tmp_path: Path) -> None:
    shipped = root / "scenarios" / "three_tubes.yaml"
    text = shipped.read_text()
    assert "laps: 2" in text and "airspace: ../airspaces/three_tubes.yaml" in text
    path = tmp_path / "three_tubes_one_lap.yaml"
    path.write_text(
        text.replace("laps: 2", "laps: 1").replace("../airspaces/", f"{root / 'airspaces'}/")
    )
    fleet = run_fleet(
        RunOptions(path, tmp_path / "run", speedup=3.0, listen=f"tls/127.0.0.1:{free_port()}",
                   figures=False)
    ).metrics  # fmt: skip
    assert wait_no_descendants() == []
    scenario = load_scenario(path)
    sim = simulate(scenario).metrics
    v_max = [u.v_max for u in scenario.uavs]
    for m in (sim, fleet):
        assert m["all_completed"] and m["not_completed"] == []
        times = m["completion_times_s"]
        slow = [t for t, v in zip(times, v_max, strict=True) if v < 0.15]
        fast = [t for t, v in zip(times, v_max, strict=True) if v >= 0.15]
        # The faster UAVs overtake the slower: all four are done before either slow one.
        assert max(fast) < min(slow)
        assert m["tube_violations"] == 0
        assert m["separation_violations"] == 0
        assert m["min_filtered_separation_after_recovery_m"] > 2 * scenario.params.r_s
    assert fleet["n_lost"] == 0
    assert_states_kept(fleet)
    # Same law, same scenario: the last completion within a few percent of the simulator's,
    # provided the agents kept real time. On a machine loaded by other work they miss
    # deadlines, and a UAV whose command times out brakes (v_c = 0, agents/vehicle.py): later,
    # still safe; the loop statistics in the log say which case this run was.
    db = recorder.connect(tmp_path / "run" / "fleet.sqlite", readonly=True)
    missed = max(
        e.detail["info"]["missed_fraction"]
        for e in recorder.read_events(db, "completed")
        if e.detail is not None
    )
    db.close()
    if missed < 0.05:
        assert fleet["t_all_completed_s"] == pytest.approx(sim["t_all_completed_s"], rel=0.06)
