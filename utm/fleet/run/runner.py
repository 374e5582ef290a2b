"""``utm run``: a whole fleet as OS processes, from start to report.

:class:`FleetRun` checks its input (scenario, port, output directory) before it starts
anything, then:

1. with ``routers = N > 0``, starts N Zenoh routers of its own (``python -m utm.fleet.run.router``,
   linked as a mesh) and waits until they listen; then starts the traffic manager
   (``python -m utm.fleet.manager``, a client of those routers, or else the fleet's router)
   and waits until it is up;
2. picks the run epoch (scenario t = 0) a moment ahead, so every agent has started before it,
   and starts one agent process per UAV (``python -m agents.agent``), each told the scenario,
   its index, the epoch, the speed-up and the injected loss and delay (with routers, every
   agent is a Zenoh client of them, each starting at a different one);
3. watches: the manager's status messages (over its own Zenoh client session) for progress,
   the agent processes for exits, and the clock for faults to inject and for the time limit;
   a manager that dies is restarted on the same log (after the planned outage, if the death was
   an injected fault), so the agents reconnect to it by themselves; a router that dies is
   restarted too (unless a fault killed it for good): its clients meanwhile use another;
4. when every agent has exited (completed, stopped or lost) or the time limit has passed, stops
   every process it started (SIGTERM, then SIGKILL after a grace period; the same on Ctrl-C or
   SIGTERM to the runner), writes ``run.json`` and turns the log into the report
   (:func:`utm.fleet.run.logreport.write_log_report`).

Processes are spawned, never forked (Zenoh's threads do not survive a fork); the runner opens
its own Zenoh session only after the manager is up and closes it before it returns.
"""

from __future__ import annotations

import contextlib
import errno
import json
import math
import os
import re
import socket
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import zenoh

from utm.control.kernel import warm_up
from utm.errors import FleetError
from utm.fleet.run import processes
from utm.fleet.run.logreport import LOG_FILE, RUN_FILE, write_log_report
from utm.fleet.run.processes import Child
from utm.fleet.wire import credentials, protocol
from utm.fleet.wire.protocol import FleetStatus
from utm.fleet.wire.zenoh_config import (
    DEFAULT_ENDPOINT,
    Security,
    is_loopback,
    session_config,
    split_endpoint,
)
from utm.routing.detour import DETOUR_AFTER_S
from utm.scenario import Scenario, load_scenario
from utm.stop_signals import StopSignals

MANAGER_READY_TIMEOUT = 20.0
"""Wall seconds the manager gets to start listening."""

ROUTER_READY_TIMEOUT = 20.0
"""Wall seconds a router gets to start listening."""

MAX_ROUTERS = 16
"""Most routers ``utm run`` starts (each one more process on this machine)."""

_REPORT_FILES = (
    *(LOG_FILE + suffix for suffix in ("", "-wal", "-shm")),
    RUN_FILE,
    "metrics.json",
    "trajectories.npz",
    "routes.json",
    "motion.png",
    "distance.png",
    "speed.png",
)

CREDENTIALS_DIR = "credentials"
"""Sub-directory of a run's output with its fleet credentials (the observer's among them)."""

POLL = 0.05
"""Wall seconds between checks of the processes and the faults."""


@dataclass(frozen=True, slots=True)
class Fault:
    """A fault to inject, at scenario time ``at`` (s).

    ``kill-agent:UAV@T``: SIGKILL the agent of UAV (its name, or its 0-based index) at T.
    ``kill-manager@T:D``: SIGKILL the manager at T and start it again D scenario seconds later.
    ``kill-router:I@T``: SIGKILL router I (0-based, of ``--routers``) at T, for good;
    ``kill-router:I@T:D``: and start it again D scenario seconds later.
    ``stall-agent:UAV@T:D``: stall the control loop of the process flying UAV (an agent, or
    its host) from T for D scenario seconds, its session and tokens alive (starved of CPU).
    """

    kind: str
    at: float
    uav: str | None = None
    down: float | None = 0.0
    router: int | None = None

    @classmethod
    def parse(cls, text: str) -> Fault:
        """Parse the command-line form (above); FleetError if malformed."""
        m = re.fullmatch(r"kill-agent:([A-Za-z0-9_.\-]+)@([0-9.eE+]+)", text.strip())
        if m:
            return cls("kill-agent", _number(m.group(2), text), uav=m.group(1))
        m = re.fullmatch(r"stall-agent:([A-Za-z0-9_.\-]+)@([0-9.eE+]+):([0-9.eE+]+)", text.strip())
        if m:
            return cls("stall-agent", _number(m.group(2), text), uav=m.group(1),
                       down=_number(m.group(3), text))  # fmt: skip
        m = re.fullmatch(r"kill-manager@([0-9.eE+]+)(?::([0-9.eE+]+))?", text.strip())
        if m:
            down = _number(m.group(2), text) if m.group(2) else 0.0
            return cls("kill-manager", _number(m.group(1), text), down=down)
        m = re.fullmatch(r"kill-router:(\d+)@([0-9.eE+]+)(?::([0-9.eE+]+))?", text.strip())
        if m:
            back = _number(m.group(3), text) if m.group(3) else None
            return cls("kill-router", _number(m.group(2), text), down=back, router=int(m.group(1)))
        raise FleetError(
            f"malformed fault {text!r}: use kill-agent:UAV@T, kill-manager@T:DOWN, "
            "kill-router:I@T[:DOWN] or stall-agent:UAV@T:FOR (T, DOWN, FOR in scenario seconds)"
        )


def _number(text: str, whole: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise FleetError(f"malformed fault {whole!r}: {text!r} is not a number") from None
    if not (math.isfinite(value) and value >= 0):
        raise FleetError(f"malformed fault {whole!r}: times must be >= 0")
    return value


@dataclass(frozen=True)
class RunOptions:
    """What ``utm run`` is asked to do.

    Attributes
    ----------
    scenario : Path
    out : Path
        Report directory (created): ``metrics.json``, ``fleet.sqlite``, ``run.json``,
        ``trajectories.npz``, ``routes.json``, figures, ``logs/`` (one file per process).
    speedup : float
        K: scenario seconds per wall second.
    listen : str
        The manager's Zenoh endpoint.
    drop_rate : float
        Fraction of received neighbour states every agent drops (0..1).
    delay_ms : float
        Delay every agent adds to received neighbour states, ms of scenario time.
    faults : tuple of Fault
    time_limit : float or None
        Scenario seconds (default: the scenario's).
    fleet : str
        Fleet name (key prefix).
    figures : bool
        Draw the figures.
    grace : float
        Wall seconds a process gets after SIGTERM.
    secure : bool
        Create the fleet's credentials in ``out/credentials`` and run every session with
        mutual TLS and the fleet's ACL (the default; ``listen`` is then a ``tls/`` endpoint).
        False: plain TCP, loopback only (to measure what security costs).
    junction_rule : bool
        Every agent applies the junction rule (docs/junctions.md), as ``utm sim`` does by
        default; False: the law alone (``--no-junction-rule``).
    routers : int
        0: the manager is the fleet's router and agents are its peers (the default). N > 0:
        N routers of their own (``utm router``), linked as a mesh, listening on ``listen``'s
        port and the N - 1 next ones; the manager and every agent are their clients.
    uavs_per_process : int
        1: one agent process per UAV (``agents.agent``). K > 1: hosts (``agents.host``),
        each flying up to K UAVs, with a certificate of its own that speaks only for them.
    partition : {"index", "region"}
        How UAVs are given to hosts: ``index``, K consecutive ones of the scenario;
        ``region``, by where they start (:func:`partition`).
    cell_size : float or None
        Side of the fleet's state cells, m, given to every agent or host (None: r_d). Larger
        cells mean fewer subscriptions to declare as UAVs move, and more states heard.
    reroute : bool
        Every origin/destination mission asks the route service again at each leg and may
        be re-routed in flight (``agents.agent --reroute``, utm.fleet.uav.reroute); one agent
        process per UAV only (hosts do not re-route).
    detour_after : float
        A UAV held for room in its exit this long (s) takes another exit, and departures
        from a cluster node wait for room (``--detour-after`` of every agent and host, as
        ``utm sim --detour-after``); 0: neither.
    """

    scenario: Path
    out: Path
    speedup: float = 1.0
    listen: str = DEFAULT_ENDPOINT
    drop_rate: float = 0.0
    delay_ms: float = 0.0
    faults: tuple[Fault, ...] = ()
    time_limit: float | None = None
    fleet: str = "utm"
    figures: bool = True
    grace: float = processes.DEFAULT_GRACE
    secure: bool = True
    junction_rule: bool = True
    routers: int = 0
    uavs_per_process: int = 1
    partition: str = "index"
    cell_size: float | None = None
    reroute: bool = False
    detour_after: float = DETOUR_AFTER_S


PARTITIONS = ("index", "region")


def partition(scenario: Scenario, k: int, how: str = "index") -> list[list[int]]:
    """The UAV indices of each host, ``k`` UAVs a host (the last may have fewer).

    ``index``: consecutive indices. ``region``: by start, in strips of the airspace (a
    snake over ceil(sqrt(hosts)) columns of equal width, by x, then y), so that a host's UAVs
    start near each other and UAVs that share a start share a host (a boundary that would
    part them moves on), as the simulator orders departures from one start.

    Raises
    ------
    FleetError
        ``k`` < 1 or an unknown ``how``.
    """
    if k < 1:
        raise FleetError(f"--uavs-per-process must be >= 1, got {k}")
    n = scenario.n_uav
    if how == "index":
        return [list(range(i, min(i + k, n))) for i in range(0, n, k)]
    if how != "region":
        raise FleetError(f"unknown partition {how!r} (use {' or '.join(PARTITIONS)})")
    starts = scenario.starts()
    columns = max(1, math.ceil(math.sqrt(math.ceil(n / k))))
    x0, x1 = float(starts[:, 0].min()), float(starts[:, 0].max())
    width = (x1 - x0) / columns or 1.0
    col = [min(columns - 1, int((x - x0) / width)) for x in starts[:, 0]]
    order = sorted(
        range(n),
        key=lambda i: (col[i], starts[i, 1] * (1 if col[i] % 2 == 0 else -1), starts[i, 0], i),
    )
    groups: list[list[int]] = [[]]
    for pos, i in enumerate(order):
        group = groups[-1]
        same = pos > 0 and tuple(starts[order[pos - 1]]) == tuple(starts[i])
        if len(group) >= k and not same:
            groups.append(group := [])
        group.append(i)
    return groups


def host_name(index: int) -> str:
    """The name (certificate CN) of host ``index`` of a run."""
    return f"host-{index}"


@dataclass
class RunProgress:
    """What the runner shows while it runs (passed to the progress callback)."""

    t: float
    t_limit: float
    n_uav: int
    agents_running: int
    status: FleetStatus | None = None
    notes: list[str] = field(default_factory=list)


@dataclass
class RunResult:
    """The outcome of a run: the metrics written and where."""

    metrics: dict[str, Any]
    out: Path
    wall_s: float


def router_endpoints(listen: str, n: int) -> list[str]:
    """The endpoints of ``n`` routers: ``listen`` and the next ``n - 1`` ports on its host.

    Raises
    ------
    FleetError
        A port beyond 65535.
    """
    kind, host, port = split_endpoint(listen)
    if port + n - 1 > 65535:
        raise FleetError(f"{n} routers from {listen} need ports beyond 65535")
    shown = f"[{host}]" if ":" in host else host
    return [f"{kind}/{shown}:{port + i}" for i in range(n)]


def router_name(index: int) -> str:
    """The name (certificate CN) of router ``index`` of a run."""
    return f"router-{index}"


def check_endpoint_free(endpoint: str) -> None:
    """Raise FleetError if a TCP endpoint's port is already taken on its host.

    Checked before any process starts, so a port in use costs nothing to clean up; the manager
    checks again when it listens (another program may take the port in between).
    """
    _kind, host, port = split_endpoint(endpoint)
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as s:
        # As Zenoh does: connections of a previous run still in TIME_WAIT do not hold the port,
        # a listener does.
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind((host, port))
        except OSError as error:
            reason = "port in use" if error.errno == errno.EADDRINUSE else str(error.strerror)
            raise FleetError(f"cannot listen on {endpoint}: {reason}") from None


def startup_margin(n_agents: int, process_start_s: float) -> float:
    """Wall seconds from now to the epoch, for ``n_agents`` agents to be up by then.

    ``process_start_s`` is how long the manager took to start just now (interpreter, imports,
    scenario): the agents take about as long each, and this machine's cores start them a few
    at a time. Agents late anyway start late; the report says by how much
    (``late_start_max_s``).
    """
    cores = max(1, os.cpu_count() or 1)
    return 0.5 + 2.5 * process_start_s * max(1.0, n_agents / cores)


class FleetRun:
    """One ``utm run`` (see the module docstring).

    Parameters
    ----------
    options : RunOptions
    progress : callable, optional
        Called about ten times a second with a :class:`RunProgress`.
    """

    def __init__(
        self, options: RunOptions, progress: Callable[[RunProgress], None] | None = None
    ) -> None:
        if not options.speedup > 0:
            raise FleetError(f"--speedup must be positive, got {options.speedup}")
        if not 0.0 <= options.drop_rate <= 1.0:
            raise FleetError(f"--drop-rate must be in [0, 1], got {options.drop_rate}")
        if not options.delay_ms >= 0:
            raise FleetError(f"--delay-ms must be >= 0, got {options.delay_ms}")
        protocol.check_name(options.fleet, "fleet name")
        kind, host, _port = split_endpoint(options.listen)
        if options.secure and kind != "tls":
            raise FleetError(
                f"--listen {options.listen}: every session of a fleet is mutual TLS, "
                f"use tls/{options.listen.split('/', 1)[1]} (or --insecure, loopback only)"
            )
        if not options.secure and (kind != "tcp" or not is_loopback(host)):
            raise FleetError(
                f"--insecure runs listen only on tcp/ loopback endpoints, not {options.listen}"
            )
        self.options = options
        self.progress = progress
        self.scenario: Scenario = load_scenario(options.scenario)
        self.t_limit = (
            options.time_limit if options.time_limit is not None else self.scenario.time_limit
        )
        names = [u.name for u in self.scenario.uavs]
        if not 0 <= options.routers <= MAX_ROUTERS:
            raise FleetError(f"--routers must be in 0..{MAX_ROUTERS}, got {options.routers}")
        self.router_endpoints = router_endpoints(options.listen, options.routers)
        for fault in options.faults:
            if fault.router is not None and fault.router >= options.routers:
                raise FleetError(
                    f"fault kill-router:{fault.router}: this run has {options.routers} "
                    "router(s) of its own (--routers)"
                )
            uav = fault.uav
            if (
                uav is not None
                and uav not in names
                and not (uav.isdigit() and int(uav) < len(names))
            ):
                raise FleetError(
                    f"fault {fault.kind}: no UAV {fault.uav!r} in the scenario "
                    f"(names {names[0]}..{names[-1]}, or indices 0..{len(names) - 1})"
                )
        if options.cell_size is not None and not (
            options.cell_size > 0 and math.isfinite(options.cell_size)
        ):
            raise FleetError(f"--cell-size must be a finite number > 0, got {options.cell_size}")
        if options.uavs_per_process < 1:
            raise FleetError(f"--uavs-per-process must be >= 1, got {options.uavs_per_process}")
        if options.reroute and options.uavs_per_process > 1:
            raise FleetError("--reroute needs one agent process per UAV (hosts do not re-route)")
        self.groups: dict[str, list[int]] = {}
        if options.uavs_per_process > 1:
            parts = partition(self.scenario, options.uavs_per_process, options.partition)
            self.groups = {host_name(i): g for i, g in enumerate(parts)}
            taken = set(names) & set(self.groups)
            if taken:
                raise FleetError(f"UAVs named like hosts ({', '.join(sorted(taken))}): rename them")
        self.out = options.out
        self.logs = self.out / "logs"
        self.credentials = self.out / CREDENTIALS_DIR if options.secure else None
        self.manager: Child | None = None
        self.standby: Child | None = None
        self.routers: dict[int, Child] = {}
        self._generation = 0
        self.process_start_s = float("nan")
        self.agents: dict[str, Child] = {}
        self.epoch = 0.0
        self.applied: list[dict[str, Any]] = []
        self.exited: dict[str, dict[str, Any]] = {}
        self._status: FleetStatus | None = None
        self._stop: StopSignals | None = None  # Ctrl-C or SIGTERM, while run() runs

    # ------------------------------------------------------------------ public
    def run(self) -> RunResult:
        """Run the fleet and write the report; KeyboardInterrupt after cleaning up if
        interrupted (Ctrl-C, SIGTERM).

        Raises
        ------
        FleetError
            Port in use, manager or agents failed to start, output not writable.
        """
        for endpoint in self.router_endpoints or [self.options.listen]:
            check_endpoint_free(endpoint)
        # Every kernel compiled once, here, before any process needs it: with a cold cache
        # (a fresh checkout) the manager and every host compiled them at once on the same
        # cores, and started late (flight 2 of stop 18: a host 10 s after the epoch).
        warm_up()
        self._prepare_out()
        began = time.time()
        self._stop = StopSignals()  # Ctrl-C and SIGTERM stop the run: report written
        with self._stop:
            try:
                self._start_routers()
                self._start_manager()
                with self._watch() as _session:
                    self._start_agents()
                    self._supervise()
            finally:
                codes = processes.stop(self._children(), grace=self.options.grace)
                self._write_run_file(codes, began)
        metrics = write_log_report(self.out, figures=self.options.figures)
        if self._interrupted():
            raise KeyboardInterrupt
        return RunResult(metrics=metrics, out=self.out, wall_s=time.time() - began)

    def scenario_time(self) -> float:
        """Scenario time now, s."""
        return (time.time() - self.epoch) * self.options.speedup

    # ------------------------------------------------------------------ steps
    def _prepare_out(self) -> None:
        try:
            self.logs.mkdir(parents=True, exist_ok=True)
            # A new run, a new log and report: nothing of an earlier run in DIR may pass for
            # this one's if it fails half-way.
            for name in _REPORT_FILES:
                (self.out / name).unlink(missing_ok=True)
            # (.manager-* : the hand-shake files of runs before the pipes, issue 11.)
            for old in [*self.logs.glob("*.log"), *self.logs.glob("*.states"),
                        *self.out.glob(".manager-*")]:  # fmt: skip
                old.unlink()
        except OSError as error:
            raise FleetError(f"cannot write the report to {self.out}: {error}") from error
        if self.credentials is not None:
            # New keys for every run; the CA key is dropped, so nobody can mint more.
            names = [u.name for u in self.scenario.uavs]
            routers: dict[str, list[str]] = {
                router_name(i): [] for i in range(self.options.routers)
            }
            uav_hosts = {host: [names[i] for i in group] for host, group in self.groups.items()}
            credentials.create_fleet(
                self.credentials, self.options.fleet, names, routers=routers, uav_hosts=uav_hosts
            )

    def _manager_args(self, generation: int, standby: bool) -> list[str]:
        o = self.options
        args = [
            str(o.scenario),
            "--log", str(self.out / LOG_FILE),
            "--listen", o.listen,
            "--fleet", o.fleet,
            "--speedup", repr(o.speedup),
            "--exit-with-parent", str(os.getpid()),
        ]  # fmt: skip
        # ``utm serve``'s options (python -m utm.fleet.manager runs that command alone).
        if self.credentials is not None:
            args += ["--credentials", str(self.credentials)]
        else:
            args.append("--insecure")
        for endpoint in self.router_endpoints:
            args += ["--connect", endpoint]
        if math.isfinite(self.epoch):  # else its go line will say it
            args += ["--epoch", repr(self.epoch)]
        return args

    def _spawn_manager(self, standby: bool) -> Child:
        """A manager process; a standby waits for its go (``processes.go``) to listen. It
        says ``waiting`` (standby) and ``ready`` (listening) on its ready pipe."""
        self._generation += 1
        g = self._generation
        child = processes.spawn(
            f"manager-{g}",
            "utm.fleet.manager",
            self._manager_args(g, standby),
            log=self.logs / "manager.log",
            ready=True,
            go=standby,
        )
        child.generation = g
        return child

    def _wait_manager(self, child: Child, word: bytes, what: str) -> None:
        """Wait for the manager to say ``word`` on its ready pipe; FleetError with its errors
        if it exits first or takes longer than MANAGER_READY_TIMEOUT."""
        try:
            processes.wait_word(child, word, MANAGER_READY_TIMEOUT, cancelled=self._interrupted)
        except processes.ChildExitedError:
            raise FleetError(f"the manager did not {what}:\n{_errors(child)}") from None
        except FleetError:
            raise FleetError(
                f"the manager did not {what} within {MANAGER_READY_TIMEOUT} s"
            ) from None

    def _wait_ready(self, child: Child, what: str) -> None:
        self._wait_manager(child, processes.READY, what)

    def _spawn_router(self, index: int) -> Child:
        o = self.options
        args = [
            "--name", router_name(index),
            "--listen", self.router_endpoints[index],
            "--fleet", o.fleet,
            "--exit-with-parent", str(os.getpid()),
        ]  # fmt: skip
        for j, other in enumerate(self.router_endpoints):
            if j != index:
                args += ["--connect", other]
        if self.credentials is not None:
            args += ["--credentials", str(self.credentials)]
        else:
            args += ["--insecure"]  # utm run --insecure: plain TCP on loopback
        child = processes.spawn(
            router_name(index),
            "utm.fleet.run.router",
            args,
            log=self.logs / f"{router_name(index)}.log",
            ready=True,
        )
        self.routers[index] = child
        return child

    def _start_routers(self) -> None:
        started = [self._spawn_router(i) for i in range(self.options.routers)]
        for child in started:  # they start side by side
            processes.wait_ready(child, ROUTER_READY_TIMEOUT, cancelled=self._interrupted)

    def _start_manager(self) -> None:
        # The first manager starts as a standby, which times how long this machine takes to
        # start a process now; the epoch (given to the manager through its go file, and to
        # every agent) is then fixed far enough ahead for all agents to be up by then.
        self.epoch = float("nan")
        began = time.monotonic()
        child = self._spawn_manager(standby=True)
        self._wait_manager(child, processes.WAITING, "start")
        self.process_start_s = time.monotonic() - began
        processes_n = len(self.groups) or self.scenario.n_uav
        self.epoch = time.time() + startup_margin(processes_n, self.process_start_s)
        # One line in one write on a pipe: the manager reads it whole or not at all.
        processes.go(child, repr(self.epoch))
        self.manager = child
        self._wait_ready(child, "start")
        # A hot standby (imports done, scenario loaded) replaces a dead manager at once.
        self.standby = self._spawn_manager(standby=True)

    def _start_agents(self) -> None:
        o = self.options
        common = [
            "--fleet", o.fleet,
            "--scenario", str(o.scenario),
            "--epoch", repr(self.epoch),
            "--speedup", repr(o.speedup),
            "--drop-rate", repr(o.drop_rate),
            "--delay-ms", repr(o.delay_ms),
            "--time-limit", repr(self.t_limit),
            "--exit-with-parent", str(os.getpid()),
        ]  # fmt: skip
        if self.credentials is not None:
            common += ["--credentials", str(self.credentials)]
        if not o.junction_rule:
            common.append("--no-junction-rule")
        if o.reroute:
            common.append("--reroute")
        common += ["--detour-after", repr(o.detour_after)]
        if o.cell_size is not None:
            common += ["--cell-size", repr(o.cell_size)]
        if self.groups:
            self._start_hosts(common)
            return
        for i, uav in enumerate(self.scenario.uavs):
            # Each agent starts at another router and fails over to the next ones.
            args = [uav.name, "--index", str(i), "--seed", str(i), *common, *self._connect_args(i)]
            self.agents[uav.name] = processes.spawn(
                f"agent {uav.name}", "agents.agent", args, log=self.logs / f"{uav.name}.log"
            )
        if time.time() > self.epoch:
            self._note(f"agents started {time.time() - self.epoch:.1f} s after the epoch")

    def _connect_args(self, i: int) -> list[str]:
        """Process ``i``'s endpoints: every router from its own on, as a client; else the
        manager's, as a peer."""
        if not self.router_endpoints:
            return ["--connect", self.options.listen]
        n = len(self.router_endpoints)
        args = ["--mode", "client"]
        for j in range(n):
            args += ["--connect", self.router_endpoints[(i + j) % n]]
        return args

    def _start_hosts(self, common: list[str]) -> None:
        for i, (name, group) in enumerate(self.groups.items()):
            args = [
                name, "--indices", ",".join(map(str, group)), "--seed", str(i),
                "--print-stats", "--flight-log", str(self.logs / f"{name}.states"),
                *common, *self._connect_args(i),
            ]  # fmt: skip
            self.agents[name] = processes.spawn(
                f"host {name}", "agents.host", args, log=self.logs / f"{name}.log"
            )
        if time.time() > self.epoch:
            self._note(f"hosts started {time.time() - self.epoch:.1f} s after the epoch")

    def _supervise(self) -> None:
        o = self.options
        pending = sorted(o.faults, key=lambda f: f.at)
        restart_at: float | None = None
        router_back: dict[int, float | None] = {}  # router -> wall time to restart it
        deadline = self.epoch + self.t_limit / o.speedup + 2.0 * o.grace
        while not self._interrupted():
            now = time.time()
            t = self.scenario_time()
            while pending and t >= pending[0].at:
                fault = pending.pop(0)
                if fault.kind == "kill-router":
                    assert fault.router is not None
                    router_back[fault.router] = self._kill_router(fault, now)
                    continue
                if fault.kind in ("stall-agent", "resume-agent"):
                    resume = self._stall(fault)
                    if resume is not None:
                        pending = sorted([*pending, resume], key=lambda f: f.at)
                    continue
                restart_at = self._inject(fault, now) or restart_at
            for index, router in self.routers.items():
                if not router.alive() and index not in router_back:
                    self._note(f"{router.name} exited ({router.popen.returncode}); restarting it")
                    router_back[index] = now
            for index, when in list(router_back.items()):
                if when is not None and now >= when:
                    self._restart_router(index)
                    del router_back[index]
            manager = self.manager
            if manager is not None and not manager.alive() and restart_at is None:
                code = manager.popen.returncode
                self._note(f"the manager exited ({code}); restarting it")
                restart_at = now
            if restart_at is not None and now >= restart_at:
                self._restart_manager()
                restart_at = None
            for name, agent in self.agents.items():
                if name not in self.exited and not agent.alive():
                    self.exited[name] = {"wall": now, "t_s": t, "code": agent.popen.returncode}
            running = len(self.agents) - len(self.exited)
            if self.progress is not None:
                self.progress(
                    RunProgress(t, self.t_limit, self.scenario.n_uav, running, self._status)
                )
            if running == 0:
                return
            if now > deadline:
                self._note("time limit passed: stopping the agents still flying")
                return
            time.sleep(POLL)

    def _inject(self, fault: Fault, now: float) -> float | None:
        """Apply one fault; the wall time to restart the manager at, if it killed it."""
        record: dict[str, Any] = {**asdict(fault), "wall": now, "t_s": self.scenario_time()}
        self.applied.append(record)
        if fault.kind == "kill-agent":
            assert fault.uav is not None
            name = fault.uav
            names = [u.name for u in self.scenario.uavs]
            if name not in names:
                name = names[int(name)]
            record["uav"] = name
            process = name
            if self.groups:  # the host flying that UAV, with all its UAVs
                process = next(h for h, g in self.groups.items() if name in (names[i] for i in g))
                record["host"] = process
            processes.kill(self.agents[process])
            self._note(f"fault: killed {process} at t = {record['t_s']:.2f} s")
            return None
        if self.manager is not None:
            processes.kill(self.manager)
        self._note(f"fault: killed the manager at t = {record['t_s']:.2f} s")
        return now + (fault.down or 0.0) / self.options.speedup

    def _stall(self, fault: Fault) -> Fault | None:
        """Stall (or resume) the process flying ``fault.uav`` (``processes.STALL_SIGNAL``);
        the fault that resumes it."""
        record: dict[str, Any] = {**asdict(fault), "wall": time.time(), "t_s": self.scenario_time()}
        self.applied.append(record)
        process = record["process"] = self._process_of(fault.uav or "")
        child = self.agents[process]
        if child.alive():
            os.kill(child.popen.pid, processes.STALL_SIGNAL)
        if fault.kind == "resume-agent":
            self._note(f"fault: {process} resumed at t = {record['t_s']:.2f} s")
            return None
        self._note(f"fault: stalled {process} at t = {record['t_s']:.2f} s")
        return Fault("resume-agent", fault.at + (fault.down or 0.0), uav=fault.uav)

    def _process_of(self, uav: str) -> str:
        """The process flying ``uav`` (its name or 0-based index): its agent, or its host."""
        names = [u.name for u in self.scenario.uavs]
        name = uav if uav in names else names[int(uav)]
        if not self.groups:
            return name
        return next(h for h, g in self.groups.items() if name in (names[i] for i in g))

    def _kill_router(self, fault: Fault, now: float) -> float | None:
        """Kill a router (fault); the wall time to restart it at, None for never."""
        assert fault.router is not None
        t = self.scenario_time()
        self.applied.append({**asdict(fault), "wall": now, "t_s": t})
        processes.kill(self.routers[fault.router])
        self._note(f"fault: killed {router_name(fault.router)} at t = {t:.2f} s")
        return None if fault.down is None else now + fault.down / self.options.speedup

    def _restart_router(self, index: int) -> None:
        old = self.routers[index]
        processes.stop([old], grace=0.0)
        child = self._spawn_router(index)
        processes.wait_ready(child, ROUTER_READY_TIMEOUT, cancelled=self._interrupted)
        t = self.scenario_time()
        self.applied.append({"kind": "router-restarted", "router": index, "wall": time.time(),
                             "t_s": t})  # fmt: skip
        self._note(f"{child.name} restarted at t = {t:.2f} s")

    def _restart_manager(self) -> None:
        old = self.manager
        if old is not None:
            processes.stop([old], grace=0.0)
        standby = self.standby
        if standby is not None and standby.alive():
            processes.go(standby)  # its epoch is on its command line
            self.manager = standby
        else:
            self.manager = self._spawn_manager(standby=False)
        self.standby = None
        self._wait_ready(self.manager, "restart")
        self.applied.append(
            {"kind": "manager-restarted", "wall": time.time(), "t_s": self.scenario_time()}
        )
        self._note(f"manager restarted at t = {self.scenario_time():.2f} s")
        self.standby = self._spawn_manager(standby=True)

    def _write_run_file(self, codes: dict[str, int], began: float) -> None:
        ended = time.time()
        o = self.options
        document = {
            "scenario": str(o.scenario.resolve()),
            "speedup": o.speedup,
            "listen": o.listen,
            "routers": self.router_endpoints,
            "fleet": o.fleet,
            "secure": o.secure,
            "drop_rate": o.drop_rate,
            "delay_ms": o.delay_ms,
            "junction_rule": o.junction_rule,
            "reroute": o.reroute,
            "detour_after_s": o.detour_after,
            "time_limit_s": self.t_limit,
            "epoch_wall": self.epoch,
            "process_start_s": self.process_start_s,
            "wall_s": ended - began,
            "t_end_s": max(0.0, min(self.t_limit, (ended - self.epoch) * o.speedup)),
            "faults": self.applied,
            "agent_exit_codes": {
                name.removeprefix("agent "): code
                for name, code in codes.items()
                if name.startswith("agent ")
            },
            "agents_exited_by_themselves": self._exited_by_themselves(),
            "uavs_per_process": o.uavs_per_process,
            "partition": o.partition if self.groups else None,
            "cell_size_m": o.cell_size,
            "hosts": {
                host: [self.scenario.uavs[i].name for i in group]
                for host, group in self.groups.items()
            },
            "host_exit_codes": {
                name.removeprefix("host "): code
                for name, code in codes.items()
                if name.startswith("host ")
            },
            "manager_exit_codes": {k: v for k, v in codes.items() if k.startswith("manager")},
            "router_exit_codes": {k: v for k, v in codes.items() if k.startswith("router")},
            "interrupted": self._interrupted(),
        }
        try:
            (self.out / RUN_FILE).write_text(json.dumps(document, indent=2) + "\n")
        except OSError as error:
            raise FleetError(f"cannot write {self.out / RUN_FILE}: {error}") from error

    def _exited_by_themselves(self) -> dict[str, dict[str, Any]]:
        """UAV name -> how its process exited 0 by itself (a host's for each of its UAVs)."""
        done = {name: e for name, e in self.exited.items() if e["code"] == 0}
        if not self.groups:
            return done
        names = [u.name for u in self.scenario.uavs]
        return {names[i]: done[h] for h, g in self.groups.items() if h in done for i in g}

    # ------------------------------------------------------------------ helpers
    def _children(self) -> list[Child]:
        # Agents first, so the manager still logs their last events; the manager, then the
        # routers that carry its traffic, last.
        managers = [m for m in (self.manager, self.standby) if m is not None]
        return [*self.agents.values(), *managers, *self.routers.values()]

    def _note(self, text: str) -> None:
        if self.progress is not None:
            self.progress(
                RunProgress(self.scenario_time(), self.t_limit, self.scenario.n_uav,
                         sum(1 for a in self.agents.values() if a.alive()), self._status,
                         notes=[text])
            )  # fmt: skip

    @contextlib.contextmanager
    def _watch(self) -> Iterator[zenoh.Session]:
        """A client session subscribed to the manager's status (reconnects by itself)."""
        security = None
        if self.credentials is not None:
            security = Security.load(self.credentials, credentials.OBSERVER, self.options.fleet)
        where = self.router_endpoints or [self.options.listen]
        conf = session_config("client", connect=where, security=security)
        try:
            session = zenoh.open(conf)
        except zenoh.ZError as error:
            raise FleetError(f"cannot connect to the fleet at {', '.join(where)}") from error
        try:
            session.declare_subscriber(protocol.status_key(self.options.fleet), self._on_status)
            yield session
        finally:
            session.close()

    def _on_status(self, sample: zenoh.Sample) -> None:
        with contextlib.suppress(FleetError):
            self._status = FleetStatus.decode(sample.payload.to_bytes())

    def _interrupted(self) -> bool:
        """Whether Ctrl-C or SIGTERM asked this run to stop."""
        return self._stop is not None and self._stop.requested


def _errors(child: Child) -> str:
    """The error lines of a child's log (its last lines if none look like errors)."""
    text = child.tail(40)
    errors = [line for line in text.splitlines() if line.startswith("error")]
    return "\n".join(errors) if errors else text


def run_fleet(
    options: RunOptions, progress: Callable[[RunProgress], None] | None = None
) -> RunResult:
    """Run a fleet (see :class:`FleetRun`)."""
    return FleetRun(options, progress).run()


__all__ = ["Fault", "FleetRun", "RunOptions", "RunProgress", "RunResult", "run_fleet"]


def parse_faults(texts: Sequence[str]) -> tuple[Fault, ...]:
    """Parse ``--fault`` options."""
    return tuple(Fault.parse(t) for t in texts)
