"""Goodbyes: a landed UAV says so in states of area ``landed`` (docs/protocol.md, "States").

A UAV that lands (completed, stopped, or at its time limit) sends ``GOODBYE_PERIODS`` landed
states, one a control step, so that its neighbours forget it on the first they get (any may
be lost); told to exit, it sends at most ``GOODBYE_ON_EXIT`` more, at once. The first waits
(at most ``GOODBYE_WAIT`` wall s) until someone listens to its state key, as a goodbye nobody
hears leaves a ghost its neighbours hold: after a link outage the listeners come back late.

:class:`Goodbyes` is the one schedule of an agent (M = 1, ``agents/agent.py``) and a host
(M UAVs, ``agents/host.py``): their fixed-rate loop asks it each step which rows say goodbye
now and publishes their landed states (:meth:`Goodbyes.step`); once its control loop has ended
(completed, time limit or a signal), :meth:`Goodbyes.finish` says the rest.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from agents.clock import Clock, fixed_rate
from agents.config import GOODBYE_PERIODS, GOODBYE_WAIT
from agents.statistics import LoopStats

GOODBYE_ON_EXIT = 2
"""Landed states a UAV still sends, at once, when its process is told to exit."""

IntArray = NDArray[np.intp]

Say = Callable[[float, IntArray], None]
"""``say(t, rows)``: publish the landed states of ``rows`` at scenario time t."""


class Goodbyes:
    """The goodbyes of M UAVs (rows), counted per row.

    Parameters
    ----------
    m : int
        Rows.
    periods : int
        Landed states each row sends, one a step.
    wait : float
        Wall s a row's first goodbye waits for a listener of its state key.
    """

    def __init__(self, m: int, periods: int = GOODBYE_PERIODS, wait: float = GOODBYE_WAIT) -> None:
        self.periods, self.wait = int(periods), float(wait)
        self.left = np.zeros(m, dtype=np.int64)  # landed states still to send
        self.begun = np.zeros(m, dtype=bool)  # landed (whether or not done)
        self._until = np.full(m, -math.inf)  # wall time the first goodbye waits until

    def land(self, rows: IntArray, wall: float) -> None:
        """``rows`` landed at wall time ``wall`` (rows that landed before are left as they are)."""
        new = rows[~self.begun[rows]]
        self.begun[new] = True
        self.left[new] = self.periods
        self._until[new] = wall + self.wait

    def due(self, wall: float, listened: bool = True) -> IntArray:
        """The rows that say goodbye this step: landed with states still to send; a row's first
        one once someone listens (``listened``) or its wait is over."""
        rows = np.flatnonzero(self.left > 0)
        if listened:
            return rows
        first = self.left[rows] == self.periods
        return rows[~first | (self._until[rows] <= wall)]

    def said(self, rows: IntArray) -> IntArray:
        """Each of ``rows`` sent one landed state; the rows done now."""
        self.left[rows] -= 1
        return rows[self.left[rows] == 0]

    def on_exit(self, rows: IntArray) -> None:
        """The process is told to exit: ``rows`` (landing now or before) send at most
        ``GOODBYE_ON_EXIT`` more, at once (:meth:`due` with ``listened``)."""
        fresh = rows[~self.begun[rows]]
        self.begun[fresh] = True
        self.left[fresh] = GOODBYE_ON_EXIT
        self.left[rows] = np.minimum(self.left[rows], GOODBYE_ON_EXIT)

    @property
    def done(self) -> bool:
        """Every landed row has said all its goodbyes."""
        return not bool((self.left > 0).any())

    def step(self, t: float, say: Say, listened: bool = True) -> IntArray:
        """One control step's goodbyes at scenario time t: the due rows say them (``say``);
        the rows done now."""
        rows = self.due(time.time(), listened)
        if rows.size:
            say(t, rows)
        return self.said(rows)

    def finish(
        self,
        clock: Clock,
        stop: threading.Event,
        say: Say,
        listened: Callable[[], bool] = lambda: True,
    ) -> None:
        """After the control loop: the landed rows say the rest of their goodbyes, one a step
        on the loop's clock (``agents.clock.fixed_rate``, steps not counted in the loop's
        statistics), or at most ``GOODBYE_ON_EXIT`` at once when ``stop`` is set."""
        if not self.done and not stop.is_set():
            fixed_rate(clock, stop, LoopStats(), math.inf,
                       lambda _, t: (self.step(t, say, listened()), self.done)[1])  # fmt: skip
        if self.done:
            return
        self.on_exit(np.flatnonzero(self.left > 0))
        t = max(0.0, math.floor(clock.now() / clock.period) * clock.period)
        while not self.done:
            self.step(t, say)
