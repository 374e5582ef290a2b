"""The fleet-wide loop statistics of ``metrics.json`` (``utm.fleet.run.logreport.loop_metrics``),
from the reports agents and hosts put in their ``completed`` and ``stopped`` events."""

from __future__ import annotations

from typing import Any

import pytest

from utm.fleet.manager.recorder import EventRow
from utm.fleet.run.logreport import loop_metrics


def _report(kind: str, uav: str, steps: int, skipped: int, missed: int, **more: Any) -> EventRow:
    info = {"steps": steps, "skipped_steps": skipped, "missed_deadlines": missed, **more}
    return EventRow(wall=0.0, kind=kind, t=1.0, uav=uav, detail={"info": info})


def test_agents_add_up_and_a_host_counts_once_with_its_latest_report() -> None:
    events = [
        _report("completed", "a1", 90, 10, 20),  # an agent: 20 of 100 due
        _report("stopped", "a2", 100, 0, 0, reason="signal"),
        # A host's UAVs report the host's growing counts; the latest is the host's whole.
        _report("completed", "h1", 40, 0, 4, host="host-0", host_uavs=3),
        _report("completed", "h2", 100, 0, 10, host="host-0", host_uavs=3),
        _report("stopped", "h3", 80, 0, 8, host="host-0", host_uavs=3),
        EventRow(wall=0.0, kind="departed", t=0.0, uav="a3", detail={"info": {"steps": 5}}),
    ]
    m = loop_metrics(["a1", "a2", "a3", "h1", "h2", "h3"], events)
    assert m["loop_processes_reported"] == 3
    assert m["deadline_steps_due"] == 100 + 100 + 100
    assert m["deadline_misses"] == 20 + 0 + 10
    assert m["deadline_miss_fraction"] == pytest.approx(30 / 300)
    assert m["deadline_miss_fraction_worst"] == pytest.approx(0.2)
    assert m["loop_unreported_uavs"] == ["a3"]  # killed before it could say


def test_no_report_is_none_not_zero_and_garbage_is_left_out() -> None:
    garbled = [
        EventRow(wall=0.0, kind="completed", t=1.0, uav="a1", detail={"info": "x"}),
        _report("completed", "a1", -5, 0, 0),
        _report("completed", "a1", True, 0, 0),  # type: ignore[arg-type]
        EventRow(wall=0.0, kind="completed", t=1.0, uav="a1", detail=None),
    ]
    m = loop_metrics(["a1"], garbled)
    assert m["deadline_miss_fraction"] is None and m["deadline_miss_fraction_worst"] is None
    assert m["deadline_steps_due"] == 0 and m["loop_processes_reported"] == 0
    assert m["loop_unreported_uavs"] == ["a1"]
