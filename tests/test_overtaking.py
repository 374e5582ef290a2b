"""Fast UAVs overtake slow ones with the default gains (issue 9; benchmarks/overtaking.py).

A small loop of four 200 m tubes, 50 m wide, one lap: two fast UAVs (15 m/s) start 20 m
behind two slow ones (7.5 m/s), 0.3 m off their line. With the period-aware default k2 the
fast ones steer round and finish near their free-flow time; with the gain of before (no
period term) the remedy holds them behind the slow ones, at the slow ones' pace.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from utm.control import ControlParams
from utm.scenario import Scenario, load_scenario
from utm.sim import simulate
from utm.sim.batch import free_flow

AIRSPACE = """\
name: small_loop
defaults: {half_width: 25}
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 0, y: 200}
  - {id: C, x: 200, y: 200}
  - {id: D, x: 200, y: 0}
tubes:
  - {id: AB, from: A, to: B}
  - {id: BC, from: B, to: C}
  - {id: CD, from: C, to: D}
  - {id: DA, from: D, to: A}
"""

LAP = "{loop: [AB, BC, CD, DA], laps: 1}"
SCENARIO = f"""\
name: small_loop
airspace: loop.yaml
period: 0.05
time_limit: 300
control: {{r_s: 2, r_a: 5}}
vehicle: {{l: 5}}
uavs:
  - {{start: [0, 60], v_max: 7.5, route: {LAP}}}
  - {{start: [0.3, 40], v_max: 15, route: {LAP}}}
  - {{start: [200, 140], v_max: 7.5, route: {LAP}}}
  - {{start: [199.7, 160], v_max: 15, route: {LAP}}}
"""


@pytest.fixture(scope="module")
def loop(tmp_path_factory: pytest.TempPathFactory) -> Scenario:
    d: Path = tmp_path_factory.mktemp("loop")
    (d / "loop.yaml").write_text(AIRSPACE)
    (d / "sc.yaml").write_text(SCENARIO)
    return load_scenario(d / "sc.yaml")


def fast_median_over_free_flow(sc: Scenario, alone: np.ndarray) -> tuple[float, dict]:
    m = simulate(sc).metrics
    assert m["completed"] == sc.n_uav, m["not_completed"]
    done = np.array(m["completion_times_s"], dtype=float)
    fast = np.array([u.v_max for u in sc.uavs]) == 15.0
    return float(np.median(done[fast]) / np.median(alone[fast])), m


def test_fast_uavs_overtake_with_the_default_gain_and_platoon_with_the_old(loop: Scenario) -> None:
    alone = free_flow(loop)
    assert np.all(np.isfinite(alone))
    # the default: k2 from for_scale at the file's period
    assert loop.params.k2 == pytest.approx(15.0 * (0.3 * 2 * 0.05 * 15.0 / 0.5) ** 2)
    new, m = fast_median_over_free_flow(loop, alone)
    assert new <= 1.10, f"fast UAVs platoon again: median {new:.2f} x free flow"
    assert m["separation_violations"] == 0 and m["tube_violations"] == 0
    assert m["physical_separation_violations"] == 0
    assert m["unrecovered_uavs"] == [] and m["stalled_uavs"] == []
    # the gain before the period term: the fast UAVs queue behind the slow ones
    old_k2 = ControlParams.for_scale(2.0, 5.0, 15.0).k2
    old = dataclasses.replace(loop, params=dataclasses.replace(loop.params, k2=old_k2))
    queued, _ = fast_median_over_free_flow(old, alone)
    assert queued >= 1.6, f"the old gain no longer shows the platoon ({queued:.2f} x)"
