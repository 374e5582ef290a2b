"""The compiled per-leg bookkeeping of the metrics (utm.report.leg_windows) against the NumPy
code it replaced (tests/reference_leg_windows.py): the same numbers, bit for bit."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest

from tests import reference_leg_windows as ref
from utm.control.geometry import to_tube_frame
from utm.report.metrics import MetricsAccumulator
from utm.scenario import load_scenario
from utm.shipped import shipped_file
from utm.sim import simulate


def _reference_legs(
    self: MetricsAccumulator, t: float, rows: Any, xi: Any, p_t1: Any, p_t2: Any, r_t: Any,
    new_leg: Any,
) -> tuple[float, float]:  # fmt: skip
    frame = to_tube_frame(xi, p_t1, p_t2)
    edge = ref.tube(self, t, rows, np.abs(frame[:, 1]), r_t, new_leg)
    ref.progress(self, t, rows, frame, p_t1, p_t2, r_t, new_leg)
    return edge


_STATE = ("_tube_open_t", "_tube_closed", "_tube_in_violation", "_tube_recovery_s",
          "_tube_unrecovered", "_best_to_go", "_progress_t", "_idle_max_s", "_stalled")  # fmt: skip


@pytest.mark.parametrize("seed", range(12))
def test_random_snapshots_give_the_reference_bookkeeping(seed: int) -> None:
    """UAVs in and out of their bands, switching legs, stalling, with zero-length legs."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 40))
    window = None if seed % 3 == 0 else float(rng.uniform(0.2, 3.0))
    # deadlines on the snapshot grid half the time: the 1e-9 tolerance then decides
    deadline = rng.integers(1, 20, n) * 0.1 if seed % 2 else rng.uniform(0.1, 2.0, n)
    kw: dict[str, Any] = dict(recovery_deadline_s=deadline, stall_window_s=window)
    kw["control_period_s"] = 0.1
    compiled, numpy = MetricsAccumulator(n, 1.0, **kw), MetricsAccumulator(n, 1.0, **kw)
    leg = np.zeros(n, np.int64)
    p1 = rng.uniform(-50, 50, (n, 2))
    p2 = p1 + rng.normal(0, 20, (n, 2)) * (rng.random((n, 1)) > 0.1)  # some of length 0
    for k in range(60):
        t = 0.1 * k
        switch = rng.random(n) < 0.05
        leg[switch] += 1
        p1[switch] = rng.uniform(-50, 50, (int(switch.sum()), 2))
        p2[switch] = p1[switch] + rng.normal(0, 20, (int(switch.sum()), 2))
        rows = np.flatnonzero(rng.random(n) < 0.8)
        xi = p1[rows] + rng.normal(0, 8, (len(rows), 2)) * rng.choice([0.0, 0.2, 1.0])
        r_t = rng.choice([2.0, 3.0, 4.0], len(rows))
        # some exactly on the band's edge or r_s = 1 m inside it, on axis-aligned legs
        # (exact frames), where the comparisons' ties decide
        edge = rng.random(len(rows)) < 0.3
        p1[rows[edge]] = 0.0
        p2[rows[edge]] = [10.0, 0.0]
        inside = rng.choice([0.0, 1.0], int(edge.sum()))
        xi[edge] = np.c_[rng.uniform(0, 10, int(edge.sum())), r_t[edge] - inside]
        args = (t, rows, xi - 0.01, xi, p1[rows], p2[rows], r_t, leg[rows])  # p, xi
        compiled.update_rows(*args)
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(MetricsAccumulator, "_legs", _reference_legs)
            numpy.update_rows(*args)
        for name in _STATE:
            np.testing.assert_array_equal(getattr(compiled, name), getattr(numpy, name), name)
    assert compiled.result(steps=60, wall_s=0.0) == numpy.result(steps=60, wall_s=0.0)


@pytest.mark.parametrize("name", ["three_tubes.yaml", "paper_40_uavs.yaml"])
def test_shipped_scenarios_give_the_reference_metrics(
    name: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    sc = load_scenario(shipped_file("scenarios", name)).with_overrides(time_limit=60.0)
    compiled = simulate(sc).metrics
    monkeypatch.setattr(MetricsAccumulator, "_legs", _reference_legs)
    numpy = simulate(sc).metrics
    for m in (compiled, numpy):
        m.pop("wall_s")
    assert json.dumps(compiled, sort_keys=True) == json.dumps(numpy, sort_keys=True)
