"""The fixed-rate loop keeps the GIL through a step: the interpreter's switch interval is
``LOOP_SWITCH_INTERVAL`` while it runs (Zenoh's callback threads took it from a host's loop
every 5 ms by default), and what it was before once it ends, however it ends."""

from __future__ import annotations

import sys
import threading
import time

import pytest

from agents.clock import LOOP_SWITCH_INTERVAL, Clock, fixed_rate
from agents.statistics import LoopStats


def _clock() -> Clock:
    return Clock(epoch=time.time(), speedup=1.0, period=0.01)


def test_the_loop_runs_with_the_long_switch_interval_and_restores_it() -> None:
    before = sys.getswitchinterval()
    assert before < LOOP_SWITCH_INTERVAL  # Python's default is 5 ms
    seen: list[float] = []

    def step(k: int, t: float) -> bool:
        seen.append(sys.getswitchinterval())
        return len(seen) == 3

    assert fixed_rate(_clock(), threading.Event(), LoopStats(), 10.0, step) == "completed"
    assert seen == pytest.approx([LOOP_SWITCH_INTERVAL] * 3)  # microseconds inside
    assert sys.getswitchinterval() == before


def test_the_interval_is_restored_when_a_step_fails() -> None:
    before = sys.getswitchinterval()

    def step(k: int, t: float) -> bool:
        raise RuntimeError("boom")

    with pytest.raises(RuntimeError):
        fixed_rate(_clock(), threading.Event(), LoopStats(), 10.0, step)
    assert sys.getswitchinterval() == before
