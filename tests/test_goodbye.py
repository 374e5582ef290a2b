"""``agents.goodbye.Goodbyes``: the one goodbye schedule of an agent (one row) and a host (many)."""

from __future__ import annotations

import itertools
import threading
import time

import numpy as np

from agents.clock import Clock
from agents.config import GOODBYE_PERIODS
from agents.goodbye import GOODBYE_ON_EXIT, Goodbyes


def _said(goodbyes: Goodbyes, steps: int, listened: bool = True) -> list[list[int]]:
    """The rows saying goodbye at each of ``steps`` steps."""
    out: list[list[int]] = []
    for k in range(steps):
        goodbyes.step(k * 0.05, lambda _t, rows: out.append(rows.tolist()), listened)
    return out


def test_a_landed_row_says_goodbye_once_a_step_for_goodbye_periods() -> None:
    g = Goodbyes(3)
    g.land(np.array([1]), time.time())
    assert _said(g, 2) == [[1], [1]]
    g.land(np.array([1, 2]), time.time())  # row 1 landed before: not begun again
    said = _said(g, GOODBYE_PERIODS + 2)
    assert sum(1 in rows for rows in said) == GOODBYE_PERIODS - 2
    assert sum(2 in rows for rows in said) == GOODBYE_PERIODS
    assert g.done and not g.begun[0]


def test_the_rows_done_are_answered_on_their_last_goodbye() -> None:
    g = Goodbyes(2, periods=2)
    g.land(np.array([0, 1]), time.time())
    assert g.step(0.0, lambda *_: None).tolist() == []
    assert g.step(0.05, lambda *_: None).tolist() == [0, 1]
    assert g.step(0.1, lambda *_: None).tolist() == [] and g.done


def test_the_first_goodbye_waits_for_a_listener_at_most_the_wait() -> None:
    g = Goodbyes(1, periods=3, wait=60.0)
    g.land(np.array([0]), time.time())
    assert _said(g, 5, listened=False) == []  # nobody listens: it waits
    assert _said(g, 1, listened=True) == [[0]]
    assert _said(g, 2, listened=False) == [[0], [0]]  # begun: no more waiting
    late = Goodbyes(1, periods=1, wait=0.0)
    late.land(np.array([0]), time.time())
    assert _said(late, 1, listened=False) == [[0]]  # the wait is over


def test_told_to_exit_a_row_says_at_most_two_more() -> None:
    g = Goodbyes(3)
    g.land(np.array([0, 1]), time.time())
    for _ in range(GOODBYE_PERIODS - 1):
        g.step(0.0, lambda *_: None)
    g.on_exit(np.array([0, 1, 2]))  # 0 and 1 have one left, 2 never landed before
    assert g.left.tolist() == [1, 1, GOODBYE_ON_EXIT]


def test_finish_says_the_rest_one_a_step_or_at_once_on_exit() -> None:
    clock = Clock(time.time(), 100.0, 0.05)  # a step every 0.5 ms of wall time
    g = Goodbyes(2, periods=4)
    g.land(np.array([0, 1]), time.time())
    said: list[tuple[float, list[int]]] = []
    g.finish(clock, threading.Event(), lambda t, rows: said.append((t, rows.tolist())))
    assert [rows for _, rows in said] == [[0, 1]] * 4 and g.done
    times = [t for t, _ in said]
    assert all(b - a >= 0.05 - 1e-9 for a, b in itertools.pairwise(times))
    stop = threading.Event()
    stop.set()
    g = Goodbyes(1)
    g.land(np.array([0]), time.time())
    said.clear()
    g.finish(clock, stop, lambda t, rows: said.append((t, rows.tolist())))
    assert [rows for _, rows in said] == [[0]] * GOODBYE_ON_EXIT and g.done
