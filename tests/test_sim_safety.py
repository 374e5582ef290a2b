"""Safety and liveness over many seeds: separation, tube keeping, no deadlock (h = 0.05 s).

Trials of one kind are flown side by side in one simulation (``utm.sim.batch``), far apart,
so that each is an independent fair trial and the sweep stays fast.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from utm.scenario import Scenario, load_scenario
from utm.sim import simulate
from utm.sim.batch import side_by_side

ROOT = Path(__file__).resolve().parent.parent


def random_scenario(tmp_path: Path, seed: int, *, lab: bool) -> Scenario:
    """A small random scenario: N UAVs at random speeds anywhere around one tube."""
    rng = np.random.default_rng(1000 + seed)
    if lab:  # flight-experiment scale
        n, v = 7, rng.uniform(0.08, 0.3, 7)
        body = (
            f"airspace: {ROOT / 'airspaces' / 'experiment1.yaml'}\n"
            "time_limit: 400\ncontrol: {r_s: 0.16, r_a: 0.4}\nvehicle: {l: 5}\n"
            "uavs:\n  - count: 7\n"
            "    start: {x: [-2.5, 2.5], y: [-2, 2], min_spacing: 0.4, edge_clearance: 0.16}\n"
        )
    else:  # the paper's simulation scale and gains
        n, v = 12, rng.uniform(5, 15, 12)
        body = (
            f"airspace: {ROOT / 'airspaces' / 'single_tube.yaml'}\n"
            "time_limit: 400\nr_d: 80\n"
            "control: {r_s: 20, r_a: 30, k1: 1, k2: 1, k3: 1}\nvehicle: {l: 5}\n"
            "uavs:\n  - count: 12\n"
            "    start: {x: [-550, 650], y: [-400, 400], min_spacing: 45, edge_clearance: 20}\n"
        )
    # The fastest speed is the same in every trial, so the scale-aware gains and r_d are too.
    v[0] = 0.3 if lab else 15.0
    body += f"    v_max: [{', '.join(f'{x:.3f}' for x in v)}]\n    route: [tube]\nseed: {seed}\n"
    f = tmp_path / f"random_{'lab' if lab else 'paper'}_{seed}.yaml"
    f.write_text(body)
    sc = load_scenario(f)
    assert sc.n_uav == n
    return sc


def assert_safe_and_complete(metrics: dict[str, object]) -> None:
    assert metrics["separation_violations"] == 0
    assert metrics["tube_violations"] == 0
    assert metrics["not_completed"] == []
    assert metrics["all_completed"] is True
    r_s = metrics["safety_radius_m"]
    assert metrics["min_filtered_separation_after_recovery_m"] >= 2 * r_s  # type: ignore[operator]
    assert metrics["min_tube_edge_distance_after_recovery_m"] >= r_s  # type: ignore[operator]


@pytest.mark.parametrize("lab", [True, False], ids=["lab-scale", "paper-scale"])
def test_random_scenarios_keep_separation_and_tube(tmp_path: Path, lab: bool) -> None:
    trials = [random_scenario(tmp_path, seed, lab=lab) for seed in range(12 if lab else 8)]
    spacing = 20.0 if lab else 3000.0
    batch, _ = side_by_side(trials, spacing)
    assert_safe_and_complete(simulate(batch).metrics)


@pytest.mark.slow
def test_three_tube_loop_never_deadlocks_over_20_seeds() -> None:
    # Flight experiment 2 (specification §7): two laps clockwise, 20 fair trials of the starts.
    trials = [load_scenario(ROOT / "scenarios" / "three_tubes.yaml", seed=s) for s in range(20)]
    batch, slices = side_by_side(trials, 100.0)
    metrics = simulate(batch).metrics
    assert_safe_and_complete(metrics)
    times = metrics["completion_times_s"]
    for s in slices:
        t = np.array(times[s], dtype=float)
        # the slower UAVs 1 and 2 are the last home: the faster overtook them
        assert t[:2].min() > t[2:].max()


def test_side_by_side_trials_are_independent() -> None:
    path = ROOT / "scenarios" / "experiment1.yaml"
    alone = simulate(load_scenario(path, seed=3), max_steps=600).state
    batch, slices = side_by_side([load_scenario(path, seed=s) for s in (2, 3)], 20.0)
    together = simulate(batch, max_steps=600).state
    np.testing.assert_array_equal(together.status[slices[1]], alone.status)
    flying = alone.status == 1
    shifted = together.p[slices[1]] - [20.0, 0.0]
    np.testing.assert_allclose(shifted[flying], alone.p[flying], atol=1e-6)
