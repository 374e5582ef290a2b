"""The shipped three-tube scenario as 7 processes ends as ``utm sim`` ends it (slow: ~70 s)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.fleet_support import free_port, wait_no_descendants
from utm.fleet.runner import RunOptions, run_fleet
from utm.scenario import load_scenario
from utm.sim import simulate


@pytest.mark.slow
def test_three_tubes_under_run_ends_like_under_sim(root: Path, tmp_path: Path) -> None:
    path = root / "scenarios" / "three_tubes.yaml"
    # 6x rather than the demo's 3x, to fit a test; the agents still keep 20 Hz of scenario time.
    fleet = run_fleet(
        RunOptions(path, tmp_path / "run", speedup=6.0, listen=f"tcp/127.0.0.1:{free_port()}",
                   figures=False)
    ).metrics  # fmt: skip
    assert wait_no_descendants() == []
    scenario = load_scenario(path)
    sim = simulate(scenario).metrics
    v_max = [u.v_max for u in scenario.uavs]
    for m in (sim, fleet):
        assert m["all_completed"] and m["deadlocked"] == []
        times = m["completion_times_s"]
        slow = [t for t, v in zip(times, v_max, strict=True) if v < 0.15]
        fast = [t for t, v in zip(times, v_max, strict=True) if v >= 0.15]
        # The faster UAVs overtake the slower: all four are done before either slow one.
        assert max(fast) < min(slow)
        assert m["tube_violations"] == 0
    assert sim["separation_violations"] == 0
    # At 6x on two shared cores the agents miss a few percent of their deadlines, and the
    # filtered separation may dip a few millimetres below 2 r_s (none at the demo's 3x, see
    # docs/fleet.md); the physical bound of Proposition 1, 2 r_s - 2 r_v, must hold.
    two_rs = 2 * scenario.params.r_s
    assert fleet["min_filtered_separation_after_recovery_m"] > 0.95 * two_rs
    assert fleet["min_separation_m"] > two_rs - 2 * scenario.r_v
    assert fleet["n_lost"] == 0 and fleet["states_missing_outside_outages"] == 0
    # Same law, same scenario: the last completion within a few percent of the simulator's.
    assert fleet["t_all_completed_s"] == pytest.approx(sim["t_all_completed_s"], rel=0.06)
