"""The loop's deadlines per window of steps (``LoopStats.by_window``): where in a run the
misses were. A run's total hides a start-up burst (flight 2 of stop 18: 17-25 % of the steps
before the first landing, 0.2 % after t = 350 s, 9.5 % in all)."""

from __future__ import annotations

import time

import numpy as np
import pytest

from agents.statistics import LoopStats


def test_steps_run_and_skipped_are_counted_in_their_windows() -> None:
    stats = LoopStats(window_steps=10)
    for k in range(3, 25):  # a loop that began at step 3; steps 12 and 20 end late
        due = 100.0 + k
        stats.timed(due, due, due + (1.5 if k in (12, 20) else 0.1), 1.0, k)
    # Then more than a period behind: steps 25 to 36 are skipped, 37 is run next.
    assert stats.catch_up(25, time.time() - 37.5, 1.0) == 37
    stats.timed(137.0, 137.0, 137.1, 1.0, 37)
    got = stats.by_window()
    assert got["window_steps"] == 10
    assert got["windows"] == [[0, 7, 0], [10, 10, 1], [20, 10, 6], [30, 8, 7]]
    due = sum(w[1] for w in got["windows"])
    missed = sum(w[2] for w in got["windows"])
    assert (due, missed) == (stats.steps + stats.skipped, stats.missed + stats.skipped)


def test_steps_without_an_index_count_in_the_totals_only() -> None:
    stats = LoopStats()
    stats.timed(0.0, 0.0, 2.0, 1.0)
    assert stats.missed == 1 and stats.by_window()["windows"] == []


def test_the_longest_steps_are_kept_with_their_index() -> None:
    stats = LoopStats()
    for k in range(100):
        work = 0.5 if k in (7, 40, 93) else 0.001 * (k % 5)
        stats.timed(float(k), float(k) + 0.002, float(k) + 0.002 + work, 1.0, k)
    slow = stats.by_window()["slowest_steps"]
    assert len(slow) == 10 and [s[0] for s in slow] == sorted(s[0] for s in slow)
    assert {7, 40, 93} <= {s[0] for s in slow}
    assert [s[1:] for s in slow if s[0] == 40] == [[500.0, 2.0, {}]]


def test_a_slow_step_keeps_the_time_of_each_of_its_parts(monkeypatch: pytest.MonkeyPatch) -> None:
    clock = iter(np.arange(0.0, 100.0, 0.001))  # perf_counter: 1 ms a call, then jumps
    now = [0.0]
    monkeypatch.setattr("agents.statistics.time.perf_counter", lambda: now[0])
    stats = LoopStats()
    for k in range(30):
        now[0] = next(clock)
        stats.phase("")
        now[0] += 0.002
        stats.phase("table")
        now[0] += 0.300 if k == 12 else 0.001  # step 12 stalls sending
        stats.phase("send")
        now[0] += 0.001
        stats.phase("table")  # a part named twice adds up
        stats.timed(float(k), float(k), float(k) + (0.304 if k == 12 else 0.004), 1.0, k)
    twelve = [s for s in stats.by_window()["slowest_steps"] if s[0] == 12]
    assert twelve == [[12, 304.0, 0.0, {"table": 3.0, "send": 300.0}]]
