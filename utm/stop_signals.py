"""Stop signals, one helper for every process of the project: SIGTERM and SIGINT (and, for a
child process, its parent gone) become a flag, never an Event set inside a signal handler.

Python runs a handler in the main thread between two bytecodes, possibly inside
``Event.wait()`` while that holds the Event's lock: ``Event.set()`` from the handler then
waits for that lock for ever (one agent in 50 hung so). The handler here only records the
signal and writes one byte to a pipe (both need no lock); code that waits on an Event gets one
set by a helper thread that the byte wakes at once (:meth:`StopSignals.as_event`).

Used by ``utm sim`` (Ctrl-C ends the run after the step in flight), ``utm run``'s runner, the
manager (``utm serve``), ``utm router``, agents and hosts.
"""

from __future__ import annotations

import contextlib
import os
import select
import signal
import threading
import time
from collections.abc import Callable, Sequence
from types import FrameType, TracebackType

STOP_SIGNALS = (signal.SIGTERM, signal.SIGINT)


class StopSignals:
    """Stop requests: one of ``signals``, or the parent that started this process gone.

    The handlers are installed at once, in the main thread only (Python delivers signals
    there; elsewhere nothing is installed and only the parent is watched). Used as a context
    manager, or by :meth:`restore`, the previous handlers come back.

    Parameters
    ----------
    exit_with_parent : int, optional
        The pid of this process's parent: once it is no longer the parent (a runner killed
        with SIGKILL cannot stop its children: they are re-parented), a stop is requested.
    signals : sequence of int
        The signals that request a stop (default SIGTERM and SIGINT).
    on_signal : callable, optional
        Called with the signal number inside the handler, at the first signal only: for what
        must happen even if no other thread gets to run (an agent's exit backstop). It must
        not take a lock the main thread may hold (no ``Event.set``, no logging).
    """

    def __init__(
        self,
        exit_with_parent: int | None = None,
        signals: Sequence[int] = STOP_SIGNALS,
        on_signal: Callable[[int], None] | None = None,
    ) -> None:
        self.parent = exit_with_parent
        self.signal: int | None = None
        self._on_signal = on_signal
        self._wake: int | None = None  # write end of the pipe of as_event, once made
        self._previous: dict[int, Callable[[int, FrameType | None], object] | int] = {}
        if threading.current_thread() is threading.main_thread():
            for signum in signals:
                previous = signal.signal(signum, self._handle)
                self._previous[signum] = signal.SIG_DFL if previous is None else previous

    def _handle(self, signum: int, _frame: FrameType | None) -> None:
        first = self.signal is None
        self.signal = signum
        if self._wake is not None:
            with contextlib.suppress(OSError):  # the pipe full: the watcher is awake anyway
                os.write(self._wake, b"\0")
        if first and self._on_signal is not None:
            self._on_signal(signum)

    @property
    def requested(self) -> bool:
        """Whether a stop was asked for (a signal, or the parent is gone)."""
        if self.signal is not None:
            return True
        return self.parent is not None and os.getppid() != self.parent

    def as_event(self, poll: float = 0.1) -> threading.Event:
        """An Event set (by a helper thread, never by the signal handler) once a stop is
        requested: for code that waits on an Event, such as a fleet process's loop. A signal
        sets it at once; the parent is looked at every ``poll`` s. The helper's pipe lives as
        long as the process (closing it could hand its number to another file the handler
        would then write to)."""
        event = threading.Event()
        read, write = os.pipe()
        os.set_blocking(write, False)
        self._wake = write

        def watch() -> None:
            while not self.requested:
                ready, _, _ = select.select([read], [], [], poll)
                if ready:
                    os.read(read, 512)
            event.set()

        threading.Thread(target=watch, name="utm-stop-signals", daemon=True).start()
        return event

    def wait(self, timeout: float | None = None, poll: float = 0.1) -> bool:
        """Sleep until a stop is requested (True) or ``timeout`` s have passed (False)."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while not self.requested:
            if deadline is not None and time.monotonic() >= deadline:
                return False
            time.sleep(poll)
        return True

    def restore(self) -> None:
        """Put back the handlers there were before (a stop already requested stays so)."""
        for signum, previous in self._previous.items():
            signal.signal(signum, previous)
        self._previous = {}

    def __enter__(self) -> StopSignals:
        return self

    def __exit__(
        self,
        _type: type[BaseException] | None,
        _value: BaseException | None,
        _traceback: TracebackType | None,
    ) -> None:
        self.restore()
