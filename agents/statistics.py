"""The control loop's statistics: deadlines, jitter, work, latency, what the table held.

An agent (and a host, ``agents/host.py``) reports them in the ``info`` of its ``completed`` or
``stopped`` event; the manager's log report sums them over the fleet (``utm.fleet.run.logreport``).
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from utm.fleet.uav.neighbours import Inbox, NeighbourTable
from utm.fleet.wire.plausibility import Rejections

WINDOW_STEPS = 200
"""Steps per window of the deadline counts per window (10 s at 20 Hz)."""
SLOWEST = 10
"""How many of the longest steps the statistics keep."""


@dataclass
class LoopStats:
    """Timing of the control loop, in wall time.

    A step misses its deadline when its work ends after the next step is due, or when it is
    skipped because the loop fell more than a period behind.
    """

    steps: int = 0
    missed: int = 0
    skipped: int = 0
    lateness: list[float] = field(default_factory=list)
    work: list[float] = field(default_factory=list)
    latency: list[float] = field(default_factory=list)
    max_neighbours: int = 0
    max_silent: int = 0
    window_steps: int = WINDOW_STEPS
    windows: dict[int, list[int]] = field(default_factory=dict)
    """Window w (steps ``w * window_steps`` on) -> [steps due, missed] in it."""
    slowest: list[tuple[float, int, float, dict[str, float]]] = field(default_factory=list)
    """The ``SLOWEST`` longest steps: a heap of (work, step, lateness, its parts), wall s."""
    parts: dict[str, float] = field(default_factory=dict)
    """The wall time of each named part of the step running now (:meth:`phase`)."""
    _mark: float = 0.0

    def phase(self, name: str) -> None:
        """Called by a step between its parts: the time since the last call is part
        ``name``'s (``""``: the step begins). Kept with the step if it is one of the slowest:
        which part of a long step took the time."""
        now = time.perf_counter()
        if name:
            self.parts[name] = self.parts.get(name, 0.0) + now - self._mark
        else:
            self.parts = {}
        self._mark = now

    def timed(
        self, due: float, begin: float, end: float, h_wall: float, k: int | None = None
    ) -> None:
        """Count one step (step ``k`` of the run, if given: counted in its window) due at
        wall time ``due`` that ran from ``begin`` to ``end``: its lateness, its work, and a
        miss if it ended after the next step was due."""
        self.steps += 1
        self.lateness.append(begin - due)
        self.work.append(end - begin)
        missed = end > due + h_wall
        if missed:
            self.missed += 1
        if k is not None:
            self._count(k, k + 1, missed)
            if len(self.slowest) < SLOWEST or end - begin > self.slowest[0][0]:
                entry = (end - begin, k, begin - due, self.parts)  # k is unique: no dict compared
                if len(self.slowest) < SLOWEST:
                    heapq.heappush(self.slowest, entry)
                else:
                    heapq.heapreplace(self.slowest, entry)

    def catch_up(self, k: int, epoch: float, h_wall: float) -> int:
        """The step to run after step ``k - 1``: ``k``, or, more than a whole period late, the
        latest due step (the ones passed over are counted as skipped, so missed)."""
        behind = math.floor((time.time() - epoch) / h_wall)
        if behind > k:
            self.skipped += behind - k
            self._count(k, behind, True)
            return behind
        return k

    def _count(self, first: int, end: int, missed: bool) -> None:
        """Steps ``first`` to ``end - 1`` due, and missed if ``missed``, in their windows."""
        n = self.window_steps
        while first < end:
            w = first // n
            upto = min(end, (w + 1) * n)
            counts = self.windows.setdefault(w, [0, 0])
            counts[0] += upto - first
            if missed:
                counts[1] += upto - first
            first = upto

    def by_window(self) -> dict[str, Any]:
        """The steps due and missed per window of ``window_steps`` steps (``[first step,
        due, missed]``, windows with steps only): where in the run the misses were (the
        start-up, a peak), which the run's totals hide."""
        return {
            "window_steps": self.window_steps,
            "windows": [[w * self.window_steps, *self.windows[w]] for w in sorted(self.windows)],
            # [step, work ms, lateness ms, {part: ms}] of the longest steps, in step order:
            # when a loop stalled, whether in its own work or before it began, and where.
            "slowest_steps": [
                [k, _ms(work), _ms(late), {name: _ms(x) for name, x in parts.items()}]
                for work, k, late, parts in sorted(self.slowest, key=lambda e: e[1])
            ],
        }

    def summary(
        self,
        inbox: Inbox,
        table: NeighbourTable,
        rejections: Rejections | None = None,
        timings: bool = True,
    ) -> dict[str, Any]:
        """The statistics as a JSON-ready dict (the ``info`` of a completed/stopped event).

        ``timings=False`` leaves out the quantiles of jitter, work and latency: over a long
        flight they are quantiles of up to a million samples, 40-50 ms of a host's step, too
        much to compute for each of its UAVs' completions (the counts are what the log report
        reads, ``utm.fleet.run.logreport.loop_metrics``)."""

        def ms(values: list[float], q: float) -> float | None:
            values = list(values)  # the latency list grows on Zenoh's threads
            return round(float(np.quantile(values, q)) * 1e3, 4) if values else None

        due = self.steps + self.skipped
        counts: dict[str, Any] = {
            "steps": self.steps,
            "missed_deadlines": self.missed + self.skipped,
            "skipped_steps": self.skipped,
            "missed_fraction": (self.missed + self.skipped) / due if due else 0.0,
        }
        if timings:
            counts |= {
                "missed_by_window": self.by_window(),
                "jitter_p50_ms": ms(self.lateness, 0.5),
                "jitter_p99_ms": ms(self.lateness, 0.99),
                "jitter_max_ms": ms(self.lateness, 1.0),
                "work_p50_ms": ms(self.work, 0.5),
                "work_p99_ms": ms(self.work, 0.99),
                "latency_p50_ms": ms(self.latency, 0.5),
                "latency_p99_ms": ms(self.latency, 0.99),
            }
        return counts | {
            "states_received": inbox.counts.received,
            "states_dropped": inbox.counts.dropped,
            "states_malformed": inbox.counts.malformed,
            "states_duplicate": table.duplicates,
            "neighbours_expired": table.expired,
            "neighbours_silent_max": self.max_silent,
            "neighbours_landed": table.landed,
            "neighbours_left": table.left,
            "neighbours_reinstated": table.reinstated,
            "neighbours_from_manager": table.from_manager,
            "neighbours_recalled": table.recalled,
            "neighbours_news": table.news,
            "neighbours_asked": table.asked,
            "states_late": table.late,
            "max_neighbours": self.max_neighbours,
            "neighbours_refused": table.refused,
            "states_rejected": rejections.summary() if rejections is not None else {},
        }


def _ms(seconds: float) -> float:
    """Seconds as milliseconds, to 0.1 ms."""
    return round(seconds * 1e3, 1)
