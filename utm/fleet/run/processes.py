"""Child processes of a fleet run: spawn them, stop them for sure, find any left behind.

Every process is started with :mod:`subprocess` (a fresh interpreter, never a fork of a process
that holds a Zenoh session: Zenoh's runtime threads do not survive a fork). Stopping is
terminate (SIGTERM), wait a grace period, then kill (SIGKILL), so nothing outlives its run.

A child started with ``ready=True`` tells its parent over a pipe how far it got (:func:`tell`
and :func:`signal_ready` in the child; :func:`wait_word` and :func:`wait_ready` in the parent);
one started with ``go=True`` also waits for a word of its parent on a second pipe (:func:`go`
in the parent, :func:`wait_for_go` in the child). A line on a pipe is written in one
``write`` of less than ``PIPE_BUF`` bytes, so it is read whole or not at all, and a pipe
closes when either side exits: no file to poll, none half-written, none left behind. A child
stops on SIGTERM, SIGINT or the death of its parent through
:class:`~utm.stop_signals.StopSignals` (the one helper for stop signals).
"""

from __future__ import annotations

import contextlib
import gc
import os
import select
import signal
import subprocess
import sys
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
        Read end of the pipe on which it says how far it got (started with ``ready=True``).
    go_fd : int or None
        Write end of the pipe on which it waits for its go (started with ``go=True``).
    """

    name: str
    popen: subprocess.Popen[bytes]
    log: Path | None = None
    generation: int = 0
    ready_fd: int | None = None
    go_fd: int | None = None
    _log_file: object = field(default=None, repr=False)
    _heard: bytes = field(default=b"", repr=False)  # what it said on ready_fd, not yet read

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
    go: bool = False,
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
    go : bool
        Give it the read end of a pipe (``--go-fd N`` is appended) on which it waits for a
        word of ours (:func:`go`).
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
    go_read, go_write = os.pipe() if go else (None, None)
    command = [*prefix, sys.executable, "-m", module, *args]
    if write_end is not None:
        command += ["--ready-fd", str(write_end)]
    if go_read is not None:
        command += ["--go-fd", str(go_read)]
    theirs = tuple(fd for fd in (write_end, go_read) if fd is not None)
    out = open(log, "ab") if log is not None else subprocess.DEVNULL  # noqa: SIM115
    try:
        popen = subprocess.Popen(
            command,
            stdin=subprocess.DEVNULL,
            stdout=out,
            stderr=subprocess.STDOUT,
            env=environment,
            close_fds=True,
            pass_fds=theirs,
        )
    except OSError as error:
        if log is not None:
            out.close()  # type: ignore[union-attr]
        for fd in (read_end, go_write):
            if fd is not None:
                os.close(fd)
        raise FleetError(f"cannot start {name}: {error}") from error
    finally:
        for fd in theirs:
            os.close(fd)  # the child's now: its exit closes the pipe
    return Child(
        name=name,
        popen=popen,
        log=log,
        ready_fd=read_end,
        go_fd=go_write,
        _log_file=out if log is not None else None,
    )


READY = b"ready"
"""What a child says on its ready pipe once it is up (its last word there)."""

WAITING = b"waiting"
"""What a child started with ``go=True`` says once it waits for its go."""


class ChildExitedError(FleetError):
    """A child closed its ready pipe (it exited) before it said what was waited for."""


def tell(fd: int | None, word: bytes) -> None:
    """In a child started with ``ready=True``: say ``word`` to the parent (``--ready-fd``)."""
    if fd is None:
        return
    with contextlib.suppress(OSError):  # a parent that stopped waiting closed its end
        os.write(fd, word + b"\n")


def signal_ready(fd: int | None) -> None:
    """In a child started with ``ready=True``: tell the parent it is up, and close the pipe."""
    if fd is None:
        return
    tell(fd, READY)
    with contextlib.suppress(OSError):
        os.close(fd)


def go(child: Child, text: str = "") -> None:
    """Give ``child`` (started with ``go=True``) its go, with ``text`` (one line), once."""
    if child.go_fd is None:
        raise FleetError(f"{child.name} was not started with a go pipe, or has had its go")
    line = (text.strip() + "\n").encode()
    if len(line) > select.PIPE_BUF:
        raise FleetError(f"go line for {child.name} too long ({len(line)} bytes)")
    try:
        with contextlib.suppress(BrokenPipeError):  # it exited: wait_ready will say why
            os.write(child.go_fd, line)
    finally:
        os.close(child.go_fd)
        child.go_fd = None


def wait_for_go(fd: int, stopped: Callable[[float], bool]) -> str | None:
    """In a child started with ``go=True``: the line of its go (stripped; may be empty), or
    None if ``stopped(timeout)`` (polled every 50 ms) says stop first, or the parent closed
    the pipe without a word (it exited)."""
    heard = b""
    try:
        while b"\n" not in heard:
            readable, _w, _x = select.select([fd], [], [], 0.05)
            if readable:
                chunk = os.read(fd, 4096)
                if not chunk:
                    return None
                heard += chunk
            elif stopped(0.0):
                return None
        return heard.split(b"\n", 1)[0].decode(errors="replace").strip()
    finally:
        with contextlib.suppress(OSError):
            os.close(fd)


def wait_ready(
    child: Child, timeout: float, *, cancelled: Callable[[], bool] | None = None
) -> None:
    """Wait until ``child`` says it is up on its ready pipe (then close it): see
    :func:`wait_word`."""
    wait_word(child, READY, timeout, cancelled=cancelled)


def wait_word(
    child: Child,
    word: bytes,
    timeout: float,
    *,
    cancelled: Callable[[], bool] | None = None,
) -> None:
    """Wait until ``child`` says ``word`` on its ready pipe (words before it are passed
    over); after :data:`READY`, its last word, the pipe is closed.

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
    done = False
    try:
        while True:
            lines = child._heard.split(b"\n")
            for n, line in enumerate(lines[:-1]):
                if line == word:
                    child._heard = b"\n".join(lines[n + 1 :])
                    done = word == READY
                    return
            child._heard = lines[-1]
            if cancelled is not None and cancelled():
                raise KeyboardInterrupt
            left = deadline - time.monotonic()
            if left <= 0:
                raise FleetError(f"{child.name} did not start within {timeout:g} s")
            readable, _w, _x = select.select([fd], [], [], min(0.05, left))
            if readable:
                chunk = os.read(fd, 4096)
                if not chunk:  # closed without the word: it is exiting
                    done = True
                    with contextlib.suppress(subprocess.TimeoutExpired):
                        child.popen.wait(timeout=5.0)
                    raise ChildExitedError(f"{child.name} did not start:\n{child.tail(20)}")
                child._heard += chunk
    except BaseException:
        done = True
        raise
    finally:
        if done:
            os.close(fd)
            child.ready_fd = None


def freeze_loaded() -> None:
    """Put what a fleet process has loaded before its loop (scenario, airspace, junctions:
    ~170k objects at 1,000 UAVs) out of the garbage collector's sight for good: a full
    collection then takes ~0.01 ms instead of 30-40 ms, a pause that made steps miss their
    deadline. Call it once, after loading, before the loop."""
    gc.collect()
    gc.freeze()


STALL_SIGNAL = signal.SIGUSR2
"""Fault injection (``utm run --fault stall-agent:UAV@T:D``): the first of two stalls a fleet
process's main thread, the second ends the stall (:func:`stall_on_signal`)."""


def stall_on_signal(stopped: Callable[[], bool]) -> None:
    """Let :data:`STALL_SIGNAL` stall this process's main thread (its control loop) until the
    next one, or until ``stopped()``: Zenoh's own threads, the session and its liveliness
    tokens live on and states are still received, as in a process starved of CPU (SIGSTOP
    instead stops every thread, and the tokens go a lease later). Call it in the main thread."""
    stalled = [False]

    def on_stall(_signum: int, _frame: FrameType | None) -> None:
        if stalled[0]:  # the second signal, run inside the first one's wait
            stalled[0] = False
            return
        stalled[0] = True
        while stalled[0] and not stopped():
            time.sleep(0.01)
        stalled[0] = False

    signal.signal(STALL_SIGNAL, on_stall)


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
        for fd in (child.ready_fd, child.go_fd):
            if fd is not None:
                os.close(fd)
        child.ready_fd = child.go_fd = None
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
