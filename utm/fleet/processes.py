"""Child processes of a fleet run: spawn them, stop them for sure, find any left behind.

Every process is started with :mod:`subprocess` (a fresh interpreter, never a fork of a process
that holds a Zenoh session: Zenoh's runtime threads do not survive a fork). Stopping is
terminate (SIGTERM), wait a grace period, then kill (SIGKILL), so nothing outlives its run.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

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
    """

    name: str
    popen: subprocess.Popen[bytes]
    log: Path | None = None
    generation: int = 0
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

    Raises
    ------
    FleetError
        If the interpreter cannot be started.
    """
    environment = dict(os.environ)
    environment["PYTHONUNBUFFERED"] = "1"
    if env:
        environment.update(env)
    out = open(log, "ab") if log is not None else subprocess.DEVNULL  # noqa: SIM115
    try:
        popen = subprocess.Popen(
            [sys.executable, "-m", module, *args],
            stdin=subprocess.DEVNULL,
            stdout=out,
            stderr=subprocess.STDOUT,
            env=environment,
            close_fds=True,
        )
    except OSError as error:
        if log is not None:
            out.close()  # type: ignore[union-attr]
        raise FleetError(f"cannot start {name}: {error}") from error
    return Child(name=name, popen=popen, log=log, _log_file=out if log is not None else None)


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
