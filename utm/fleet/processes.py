"""Child processes of a fleet run: spawn them, stop them for sure, find any left behind.

Every process is started with :mod:`subprocess` (a fresh interpreter, never a fork of a process
that holds a Zenoh session: Zenoh's runtime threads do not survive a fork). Stopping is
terminate (SIGTERM), wait a grace period, then kill (SIGKILL), so nothing outlives its run.

A child started with ``ready=True`` tells its parent over a pipe that it is up
(:func:`signal_ready` in the child, :func:`wait_ready` in the parent), and a child stops on
SIGTERM, SIGINT or the death of its parent through :class:`StopSignals`.
"""

from __future__ import annotations

import contextlib
import os
import select
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType

from utm.errors import FleetError

DEFAULT_GRACE = 3.0
"""Seconds a process gets to exit after SIGTERM before it is killed."""


@dataclass
class Child:
    """One process started by a fleet run.

    Attributes
    ----------
    name : str
        What it is, for messages (``"manager"``, ``"agent uav3"``).
    popen : subprocess.Popen
        The process.
    log : Path or None
        File receiving its stdout and stderr, if any.
    generation : int
        For a process restarted several times (the manager): which start this is.
    ready_fd : int or None
        Read end of the pipe on which it says it is up (started with ``ready=True``).
    """

    name: str
    popen: subprocess.Popen[bytes]
    log: Path | None = None
    generation: int = 0
    ready_fd: int | None = None
    _log_file: object = field(default=None, repr=False)

    @property
    def pid(self) -> int:
        """Its process id."""
        return self.popen.pid

    def alive(self) -> bool:
        """Whether it is still running."""
        return self.popen.poll() is None

    def tail(self, lines: int = 20) -> str:
        """The last ``lines`` lines it wrote (empty if it has no log file)."""
        if self.log is None or not self.log.is_file():
            return ""
        text = self.log.read_text(errors="replace").strip().splitlines()
        return "\n".join(text[-lines:])


def spawn(
    name: str,
    module: str,
    args: Sequence[str],
    *,
    log: Path | None = None,
    env: dict[str, str] | None = None,
    ready: bool = False,
    prefix: Sequence[str] = (),
) -> Child:
    """Start ``python -m module args...`` with this interpreter.

    Parameters
    ----------
    name : str
        Name for messages.
    module : str
        Module to run with ``-m``.
    args : sequence of str
        Its command-line arguments.
    log : Path or None
        Where its stdout and stderr go (appended); None: discarded.
    env : dict or None
        Extra environment variables.
    ready : bool
        Give it the write end of a pipe (``--ready-fd N`` is appended to ``args``) on which it
        says it is up; wait for that with :func:`wait_ready`.
    prefix : sequence of str
        A command the interpreter is run under (e.g. ``ip netns exec NS``).

    Raises
    ------
    FleetError
        If the interpreter cannot be started.
    """
    environment = dict(os.environ)
    environment["PYTHONUNBUFFERED"] = "1"
    if env:
        environment.update(env)
    read_end, write_end = os.pipe() if ready else (None, None)
    command = [*prefix, sys.executable, "-m", module, *args]
    if write_end is not None:
        command += ["--ready-fd", str(write_end)]
    out = open(log, "ab") if log is not None else subprocess.DEVNULL  # noqa: SIM115
    try:
        popen = subprocess.Popen(
            command,
            stdin=subprocess.DEVNULL,
            stdout=out,
            stderr=subprocess.STDOUT,
            env=environment,
            close_fds=True,
            pass_fds=() if write_end is None else (write_end,),
        )
    except OSError as error:
        if log is not None:
            out.close()  # type: ignore[union-attr]
        if read_end is not None:
            os.close(read_end)
        raise FleetError(f"cannot start {name}: {error}") from error
    finally:
        if write_end is not None:
            os.close(write_end)  # the child's now: its exit closes the pipe
    return Child(
        name=name,
        popen=popen,
        log=log,
        ready_fd=read_end,
        _log_file=out if log is not None else None,
    )


READY = b"ready\n"


def signal_ready(fd: int | None) -> None:
    """In a child started with ``ready=True``: tell the parent it is up (``--ready-fd``)."""
    if fd is None:
        return
    with contextlib.suppress(OSError):  # a parent that stopped waiting closed its end
        os.write(fd, READY)
    with contextlib.suppress(OSError):
        os.close(fd)


def wait_ready(
    child: Child, timeout: float, *, cancelled: Callable[[], bool] | None = None
) -> None:
    """Wait until ``child`` says it is up on its ready pipe.

    Parameters
    ----------
    child : Child
        Started with ``ready=True``.
    timeout : float
        Wall seconds.
    cancelled : callable, optional
        Polled every 50 ms; KeyboardInterrupt when it returns True (the runner was interrupted).

    Raises
    ------
    FleetError
        It exited (or closed the pipe) before, or did not say it within ``timeout``; the
        message holds the last lines of its log.
    """
    fd = child.ready_fd
    if fd is None:
        raise FleetError(f"{child.name} was not started with a ready pipe")
    deadline = time.monotonic() + timeout
    try:
        while True:
            if cancelled is not None and cancelled():
                raise KeyboardInterrupt
            left = deadline - time.monotonic()
            if left <= 0:
                raise FleetError(f"{child.name} did not start within {timeout:g} s")
            readable, _w, _x = select.select([fd], [], [], min(0.05, left))
            if readable:
                if os.read(fd, len(READY)) == READY:
                    return
                child.popen.wait(timeout=5.0)  # closed without a word: it is exiting
                raise FleetError(f"{child.name} did not start:\n{child.tail(20)}")
    finally:
        os.close(fd)
        child.ready_fd = None


class StopSignals:
    """Stop requests of a child process: SIGTERM, SIGINT, or its parent gone.

    The handlers only set a flag (no lock: a handler that takes a lock the interrupted main
    thread holds deadlocks it). :meth:`wait` polls that flag, and whether the parent that
    started this process (``exit_with_parent``) still is its parent: a runner killed with
    SIGKILL cannot stop its children, they notice that they were re-parented.
    """

    def __init__(self, exit_with_parent: int | None = None) -> None:
        self.parent = exit_with_parent
        self.signal: int | None = None
        for signum in (signal.SIGTERM, signal.SIGINT):
            signal.signal(signum, self._on_signal)

    def _on_signal(self, signum: int, _frame: FrameType | None) -> None:
        self.signal = signum

    @property
    def requested(self) -> bool:
        """Whether a stop was asked for (a signal, or the parent is gone)."""
        if self.signal is not None:
            return True
        return self.parent is not None and os.getppid() != self.parent

    def as_event(self, poll: float = 0.1) -> threading.Event:
        """An Event set (by a helper thread, never by the signal handler) once a stop is
        requested: for code that waits on an Event, such as the manager's loop."""
        event = threading.Event()

        def watch() -> None:
            while not self.requested:
                time.sleep(poll)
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


def stop(children: Iterable[Child], *, grace: float = DEFAULT_GRACE) -> dict[str, int]:
    """Terminate every child, wait up to ``grace`` s, kill the ones still running.

    Returns
    -------
    dict
        Exit code of each child by name (negative: killed by that signal).
    """
    children = list(children)
    for child in children:
        if child.alive():
            with contextlib.suppress(ProcessLookupError):
                child.popen.send_signal(signal.SIGTERM)
    deadline = time.monotonic() + grace
    for child in children:
        remaining = max(0.0, deadline - time.monotonic())
        try:
            child.popen.wait(timeout=remaining)
        except subprocess.TimeoutExpired:
            child.popen.kill()
            child.popen.wait()
    codes = {}
    for child in children:
        codes[child.name] = int(child.popen.returncode)
        if child._log_file is not None:
            child._log_file.close()  # type: ignore[attr-defined]
            child._log_file = None
        if child.ready_fd is not None:
            os.close(child.ready_fd)
            child.ready_fd = None
    return codes


def kill(child: Child) -> None:
    """SIGKILL one child now and reap it (fault injection)."""
    if child.alive():
        child.popen.kill()
    child.popen.wait()


def descendants(pid: int | None = None) -> list[int]:
    """Process ids of every living descendant of ``pid`` (default: this process), from /proc.

    Zombies (exited, not yet reaped) are not counted: they hold no resources but a table entry.

    Raises
    ------
    FleetError
        If /proc is not available (not Linux).
    """
    root = os.getpid() if pid is None else pid
    proc = Path("/proc")
    if not proc.is_dir():
        raise FleetError("listing child processes needs /proc (Linux)")
    parent_of: dict[int, int] = {}
    for entry in proc.iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        # The command name (field 2) may hold spaces and parentheses: split after the last ')'.
        fields = stat[stat.rindex(")") + 2 :].split()
        if fields[0] == "Z":
            continue
        parent_of[int(entry.name)] = int(fields[1])
    found: list[int] = []
    frontier = [root]
    while frontier:
        current = frontier.pop()
        for child, parent in parent_of.items():
            if parent == current:
                found.append(child)
                frontier.append(child)
    return sorted(found)
