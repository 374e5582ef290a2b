"""A host's loop statistics in its UAVs' ``completed`` events: the counts in each, the
quantiles of the timings only in its last (computed for each completion they cost 40-50 ms
of a host's step at 1,000 UAVs, a missed deadline per UAV landing)."""

from __future__ import annotations

import threading
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from agents.host import Host, build_parser, config_from_args
from agents.statistics import LoopStats
from utm.fleet.uav.neighbours import Inbox, NeighbourTable
from utm.fleet.uav.pilot import DONE, FLYING, LANDING
from utm.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios" / "junctions" / "plus.yaml"
TIMINGS = {"jitter_p50_ms", "jitter_p99_ms", "jitter_max_ms", "work_p50_ms", "work_p99_ms",
           "latency_p50_ms", "latency_p99_ms", "missed_by_window"}  # fmt: skip


def test_the_summary_without_timings_keeps_every_count() -> None:
    stats = LoopStats(steps=10, missed=2, skipped=1, work=[0.01] * 10, latency=[0.002] * 5)
    table = NeighbourTable(0.25)
    full = stats.summary(Inbox(), table)
    short = stats.summary(Inbox(), table, timings=False)
    assert set(full) >= TIMINGS and not TIMINGS & set(short)
    assert {k: v for k, v in full.items() if k not in TIMINGS} == short
    assert short["missed_deadlines"] == 3 and short["steps"] == 10


def test_only_the_hosts_last_completion_carries_the_timings() -> None:
    args = build_parser().parse_args(["h0", "--scenario", str(SCENARIO), "--indices", "0,1"])
    host = Host(config_from_args(args), load_scenario(SCENARIO), threading.Event())
    host.stats.work.extend([0.004] * 100)
    order = iter([0, 1])

    def arrivals(_p: np.ndarray) -> SimpleNamespace:
        k = next(order)
        host.phase[k] = LANDING
        row = np.array([k], dtype=np.intp)
        return SimpleNamespace(arrived=row, completed=row, left=host.leg[row].copy())

    host.pilot.arrivals = arrivals  # type: ignore[method-assign,assignment]
    host.phase[:] = FLYING
    host._arrivals(10.0)
    host.phase[0] = DONE
    host._arrivals(20.0)
    done = [e for q in host._events for e in q.pending if e.kind == "completed"]
    assert [e.uav for e in done] == host.names
    first, last = (e.info for e in done)
    assert not TIMINGS & set(first) and first["steps"] == 0 and first["host"] == "h0"
    assert set(last) >= TIMINGS and last["work_p50_ms"] == 4.0
