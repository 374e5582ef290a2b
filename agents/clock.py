"""The fleet's clock and fixed-rate control loop, for an agent (one UAV) and a host (many).

Scenario time is ``(wall - epoch) * K`` (K the speed-up); step k is due at wall time
``epoch + k h / K``. :func:`fixed_rate` runs the steps on that grid, counts each one's
deadline (``LoopStats.timed``) and skips the steps it fell more than a period behind on
(``LoopStats.catch_up``): the same loop for every fleet process, so that their loop
statistics mean the same thing (docs/agents.md). While it runs, the loop's thread keeps the
GIL through a step (:data:`LOOP_SWITCH_INTERVAL`).
"""

from __future__ import annotations

import math
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

from agents.statistics import LoopStats

LOOP_SWITCH_INTERVAL = 0.05
"""The interpreter's thread switch interval while :func:`fixed_rate` runs, s (Python's
default: 5 ms). Zenoh's threads run our callbacks (states heard, the manager's answers) in
Python; at the default, each of them waiting for the GIL takes it from the loop every 5 ms, and
a host's step of about 5 ms of CPU took 20-25 ms of wall time at 1,000 UAVs (py-spy of a
host of 500). With 50 ms the loop keeps the GIL through its step (a callback still gets it as
soon as the loop waits for its next step, or calls into Zenoh)."""


@dataclass(frozen=True)
class Clock:
    """A run's clock.

    Attributes
    ----------
    epoch : float
        Unix time of scenario t = 0.
    speedup : float
        K: scenario seconds per wall second.
    period : float
        Control period h, scenario s.
    """

    epoch: float
    speedup: float
    period: float

    def now(self) -> float:
        """Scenario time now, s."""
        return (time.time() - self.epoch) * self.speedup

    @property
    def h_wall(self) -> float:
        """The control period in wall s."""
        return self.period / self.speedup

    def wall_of_step(self, k: int) -> float:
        """Wall time step k is due."""
        return self.epoch + k * self.h_wall


def fixed_rate(
    clock: Clock,
    stop: threading.Event,
    stats: LoopStats,
    time_limit: float,
    step: Callable[[int, float], bool],
) -> str:
    """Call ``step(k, t)`` at each due step (t = k h) from now on until it returns True
    (``completed``), ``stop`` is set (``signal``) or t passes ``time_limit``
    (``time_limit``); the outcome. Steps the loop fell more than a period behind on are
    skipped (counted in ``stats``)."""
    previous = sys.getswitchinterval()
    sys.setswitchinterval(LOOP_SWITCH_INTERVAL)
    try:
        return _steps(clock, stop, stats, time_limit, step)
    finally:
        sys.setswitchinterval(previous)


def _steps(
    clock: Clock,
    stop: threading.Event,
    stats: LoopStats,
    time_limit: float,
    step: Callable[[int, float], bool],
) -> str:
    """:func:`fixed_rate`'s loop."""
    h_wall = clock.h_wall
    k = max(0, math.ceil(clock.now() / clock.period))
    while not stop.is_set():
        due = clock.wall_of_step(k)
        if stop.wait(max(0.0, due - time.time())):
            break
        begin = time.time()
        t = k * clock.period
        if t > time_limit:
            return "time_limit"
        done = step(k, t)
        stats.timed(due, begin, time.time(), h_wall, k)
        if done:
            return "completed"
        k = stats.catch_up(k + 1, clock.epoch, h_wall)
    return "signal"
