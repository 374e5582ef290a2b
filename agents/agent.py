"""One UAV as its own process: ``python -m agents.agent UAV [options]`` (docs/agents.md).

The agent opens a Zenoh peer session (docs/protocol.md, "Sessions"), declares its liveliness
token, gets its route (from the manager's route service, or given), waits for its departure
time and a clear start, then runs a fixed-rate control loop in scenario time with the same law
as ``utm sim`` (``utm.control.fleet_commands`` with M = 1), on its own state and the latest
states of the neighbours it hears in the cells within its detection radius. It publishes its
state every period and its events with congestion control BLOCK; on completing its last leg it
publishes ``completed`` and exits 0. SIGTERM or SIGINT: it lands, says ``stopped``, closes its
session and exits 0 within a second.

Exit codes: 0 completed or stopped on request; 1 could not fly (bad input, no route, manager
unreachable, time limit passed); 2 wrong usage.
"""

from __future__ import annotations

import argparse
import contextlib
import faulthandler
import itertools
import json
import math
import os
import signal
import sys
import threading
import time
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import FrameType
from typing import Any

import numpy as np
import zenoh
from scipy.spatial import cKDTree

from agents.vehicle import SimulatedVehicle, Vehicle
from utm.airspace.junctions import JunctionGeometry
from utm.control import Area, ControlParams, arrived, fleet_commands
from utm.control.kernel import warm_up
from utm.control.remedy import AgedPairs
from utm.errors import FleetError, UTMError
from utm.fleet import protocol as proto
from utm.fleet.last_states import ask_last, plausible_last
from utm.fleet.neighbours import (
    DEFAULT_TIMEOUT_PERIODS,
    LANDED,
    Heard,
    Inbox,
    NeighbourTable,
)
from utm.fleet.pilot import OwnHistory, aged_pairs, heard_pairs
from utm.fleet.plausibility import (
    RATE_LIMITED,
    TOO_OLD,
    Bounds,
    Rejections,
    SenderBudget,
    check_state,
)
from utm.fleet.zenoh_config import DEFAULT_ENDPOINT, DEFAULT_LEASE, Security, session_config
from utm.sim.junction_rule import agent_wall, listen_region
from utm.sim.link_faults import LinkFaults, entry_margin

Vec = np.ndarray
VehicleFactory = Callable[[Vec, Vec, float, float, float], Vehicle]
"""``factory(p, v, l, t0, hold)``: the vehicle at its start at departure, with a command
time-out ``hold`` (the control period)."""

PLAIN_ENDPOINT = "tcp/127.0.0.1:7447"
"""The manager's endpoint for an agent without credentials (a plain, loopback-only fleet)."""

ROUTE_TIMEOUT = 10.0
"""Wall seconds to wait for the route service before giving up (it may be starting)."""

HANDSHAKE_TIMEOUT = 3.0
"""Wall seconds to wait for a subscriber of our events (the manager) before going on."""

GOODBYE_PERIODS = 10
"""A landed agent sends this many ``landed`` states, a period apart (each may be lost)."""

GOODBYE_WAIT = 5.0
"""Wall seconds a landed agent waits for a listener of its state key before saying goodbye."""

LOST_SLACK = 1.0
"""Wall seconds, beyond two leases, within which a neighbour's alive token may go after its
last state for it to count as hung where it was last heard (NeighbourTable.lost_within)."""

FLUSH_TIMEOUT = 0.5
"""Wall seconds to wait at exit for queued events to reach a subscriber."""

EXIT_DEADLINE = 0.9
"""Wall seconds after SIGTERM/SIGINT within which the process is gone, whatever happens: if
the orderly stop (land, ``stopped`` event, session close) has not finished by then, a watchdog
thread ends the process (exit 1), and 0.08 s later SIGALRM does if even that thread did not
run; its links close and its liveliness token vanishes with it."""


@dataclass(frozen=True)
class AgentConfig:
    """Everything an agent needs, resolved from its command line (and scenario).

    Times are scenario time (s) unless named ``wall``; lengths m; speeds m/s.

    Attributes
    ----------
    uav, fleet : str
        UAV id and fleet name (key chunks, docs/protocol.md).
    connect : tuple of str
        Zenoh endpoints to connect to (the manager's router).
    mode : str
        Zenoh mode of the agent's session, ``peer`` (default) or ``client``.
    start, velocity : (float, float)
        Position and velocity at departure.
    v_max, l : float
        Maximum speed v_m (m/s) and autopilot gain l (1/s).
    params : ControlParams
    r_d : float
        Detection radius; inf: hear the whole fleet.
    cell_side : float
        Side of the fleet's state cells (docs/protocol.md, "Cells").
    mission : RouteRequest or None
        Asked of the route service when ``route`` is None.
    route : tuple of TubeSpec or None
        The legs, when given.
    departure : float
        Scheduled departure; <= 0: in the air at t = 0 (no clear-start check, as ``utm sim``).
    epoch : float
        Unix time of scenario t = 0 (shared by every process of a run).
    speedup : float
        K: scenario time runs K times faster than the wall clock.
    rate_hz : float
        Control rate in scenario time; the period is h = 1 / rate_hz.
    neighbour_timeout : float
        Neighbour states older than this are dropped (default: 5 periods plus the injected
        delay, so that a delayed link still delivers states within the time-out).
    drop_rate, delay : float
        Injected loss probability and delay (scenario s) of received states.
    seed : int
        Seed of the injected loss (mixed with the UAV id).
    time_limit : float
        Scenario time after which the agent stops and exits 1 (inf: none).
    lease : float
        Zenoh link lease, wall s: the manager declares a hung agent gone after it.
    security : Security or None
        The agent's certificate and the fleet's ACL (mutual TLS); None: plain TCP on loopback.
    airspace : tuple of TubeSpec or None
        Every tube of the airspace, if known (from the scenario): received states must lie
        in its bounds (utm.fleet.plausibility). None: the bounds of the route.
    starts : tuple of (float, float)
        The fleet's start positions (they may lie outside every tube), for those bounds.
    fleet_v_max : float or None
        The fleet's largest v_m: faster states are refused. None: this UAV's own v_max.
    fleet_size : int or None
        Most neighbours the table holds (the fleet's size); None: 1024.
    junctions : JunctionGeometry or None
        The junction rule's geometry (docs/junctions.md), compiled as ``utm sim`` does
        (``JunctionRule.for_scenario``), identical in every agent; None: the law alone.
    """

    uav: str
    fleet: str
    connect: tuple[str, ...]
    mode: str
    start: tuple[float, float]
    velocity: tuple[float, float]
    v_max: float
    l: float  # noqa: E741 (the paper's l_i)
    params: ControlParams
    r_d: float
    cell_side: float
    mission: proto.RouteRequest | None
    route: tuple[proto.TubeSpec, ...] | None
    departure: float
    epoch: float
    speedup: float = 1.0
    rate_hz: float = 20.0
    neighbour_timeout: float = DEFAULT_TIMEOUT_PERIODS / 20.0
    drop_rate: float = 0.0
    delay: float = 0.0
    seed: int = 0
    time_limit: float = math.inf
    lease: float = DEFAULT_LEASE
    security: Security | None = None
    airspace: tuple[proto.TubeSpec, ...] | None = None
    starts: tuple[tuple[float, float], ...] = ()
    fleet_v_max: float | None = None
    fleet_size: int | None = None
    junctions: JunctionGeometry | None = None

    @property
    def period(self) -> float:
        """Control period h, s of scenario time."""
        return 1.0 / self.rate_hz


# -- loop statistics ----------------------------------------------------------------------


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

    def summary(
        self, inbox: Inbox, table: NeighbourTable, rejections: Rejections | None = None
    ) -> dict[str, Any]:
        """The statistics as a JSON-ready dict (the ``info`` of a completed/stopped event)."""

        def ms(values: list[float], q: float) -> float | None:
            values = list(values)  # the latency list grows on Zenoh's threads
            return round(float(np.quantile(values, q)) * 1e3, 4) if values else None

        due = self.steps + self.skipped
        return {
            "steps": self.steps,
            "missed_deadlines": self.missed + self.skipped,
            "skipped_steps": self.skipped,
            "missed_fraction": (self.missed + self.skipped) / due if due else 0.0,
            "jitter_p50_ms": ms(self.lateness, 0.5),
            "jitter_p99_ms": ms(self.lateness, 0.99),
            "jitter_max_ms": ms(self.lateness, 1.0),
            "work_p50_ms": ms(self.work, 0.5),
            "work_p99_ms": ms(self.work, 0.99),
            "latency_p50_ms": ms(self.latency, 0.5),
            "latency_p99_ms": ms(self.latency, 0.99),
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
            "max_neighbours": self.max_neighbours,
            "neighbours_refused": table.refused,
            "states_rejected": rejections.summary() if rejections is not None else {},
        }


# -- the agent ----------------------------------------------------------------------------


class Agent:
    """The agent's state and its Zenoh entities; :meth:`run` is the whole life of the process.

    Parameters
    ----------
    config : AgentConfig
    stop : threading.Event
        Set (by a signal handler) to make the agent land and exit.
    vehicle_factory : callable
        Builds the vehicle at departure (default :class:`SimulatedVehicle`).
    """

    def __init__(
        self,
        config: AgentConfig,
        stop: threading.Event,
        vehicle_factory: VehicleFactory = SimulatedVehicle,
    ) -> None:
        self.cfg = config
        self.stop = stop
        self.vehicle_factory = vehicle_factory
        seed = (config.seed * 1_000_003 + zlib.crc32(config.uav.encode())) % 2**32
        self.inbox = Inbox(config.drop_rate, config.delay, seed)
        self.table = NeighbourTable(
            config.neighbour_timeout,
            config.fleet_size or 1024,
            period=config.period,
            hold_silent=True,
            # A hung agent's alive token goes a lease after its last state (wall s), and we
            # hear of it a little later: scenario s (docs/protocol.md).
            lost_within=(2.0 * config.lease + LOST_SLACK) * config.speedup,
        )
        # Liveliness changes and the manager's last states, from Zenoh threads to the loop.
        self._tokens: list[tuple[str, str, bool]] = []
        self._last: list[proto.State] = []
        self._heard_lock = threading.Lock()
        self._done_token: zenoh.LivelinessToken | None = None
        self.rejections = Rejections()
        # Checked before decoding: a flood under one UAV's key costs a dict look-up each.
        self.budget = SenderBudget.for_states(config.rate_hz, config.speedup)
        self.bounds: Bounds | None = None
        self._rejected: list[dict[str, Any]] = []  # from Zenoh threads, published by the loop
        self._rejected_lock = threading.Lock()
        self.stats = LoopStats()
        self.route: tuple[proto.TubeSpec, ...] = ()
        self.leg = -1
        self.vehicle: Vehicle | None = None
        self.seq = 0
        self.session: zenoh.Session | None = None
        self._subs: dict[tuple[int, int] | str | None, zenoh.Subscriber] = {}
        self._state_pub: tuple[tuple[int, int], zenoh.Publisher] | None = None
        self._event_pub: zenoh.Publisher | None = None
        self._pending: list[proto.Event] = []
        self._last_p = np.asarray(config.start, dtype=float)
        # Our xi at the last steps, for the gap floors of aged neighbours.
        self.history = OwnHistory(1, 2 + math.ceil(config.neighbour_timeout / config.period))
        g = config.junctions
        self._core_tree = cKDTree(g.core_xy) if g is not None and g.n_clusters > 0 else None

    # -- clock ---------------------------------------------------------------------------

    def now(self) -> float:
        """Scenario time now, s: ``(wall - epoch) * K``."""
        return (time.time() - self.cfg.epoch) * self.cfg.speedup

    def _wall_of_step(self, k: int) -> float:
        return self.cfg.epoch + k * self.cfg.period / self.cfg.speedup

    # -- life --------------------------------------------------------------------------------

    def run(self) -> int:
        """Open the session, fly, close; the process exit code."""
        cfg = self.cfg
        # Load the law's compiled kernels now, before the epoch, not in the first step.
        warm_up(law_only=True)
        own = "tls/127.0.0.1:0" if cfg.security is not None else "tcp/127.0.0.1:0"
        conf = session_config(
            "peer" if cfg.mode == "peer" else "client",
            listen=[own] if cfg.mode == "peer" else [],
            connect=cfg.connect,
            lease=cfg.lease,
            security=cfg.security,
        )
        try:
            session = zenoh.open(conf)
        except zenoh.ZError as error:
            raise FleetError(
                f"cannot open a Zenoh session to {', '.join(cfg.connect)}: {error}"
            ) from error
        self.session = session
        token = None
        try:
            token = session.liveliness().declare_token(proto.alive_key(cfg.fleet, cfg.uav))
            # Who is alive and who has landed for good (history: those already there).
            for key in (proto.alive_wildcard(cfg.fleet), proto.done_wildcard(cfg.fleet)):
                self._subs[key] = session.liveliness().declare_subscriber(
                    key, self._on_token, history=True
                )
            self._event_pub = session.declare_publisher(
                proto.event_key(cfg.fleet, cfg.uav),
                encoding=proto.ENCODING,
                congestion_control=zenoh.CongestionControl.BLOCK,
            )
            self._wait_matching(HANDSHAKE_TIMEOUT)
            return self._fly()
        finally:
            for sub in self._subs.values():
                sub.undeclare()
            self._subs.clear()
            if self._done_token is not None:
                self._done_token.undeclare()
            if token is not None:
                token.undeclare()
            session.close()

    def _fly(self) -> int:
        cfg = self.cfg
        try:
            self.route = cfg.route if cfg.route is not None else self._ask_route()
            self._check_route()
        except UTMError as error:
            self._event("failed", self.now(), info={"message": str(error)})
            self._flush(FLUSH_TIMEOUT)
            raise
        if self.stop.is_set():
            return 0
        self._event(
            "ready",
            self.now(),
            info={"route": [t.id for t in self.route], "departure": cfg.departure},
        )
        self.bounds = self._bounds()
        self._subscribe_around(np.asarray(cfg.start, dtype=float))
        try:
            outcome = self._loop()
        except UTMError as error:
            self._event("failed", self.now(), info={"message": str(error)})
            self._flush(FLUSH_TIMEOUT)
            raise
        t = self.now()
        if self.vehicle is not None and outcome != "completed":
            self.vehicle.land(t)
        if self.vehicle is not None:
            self._goodbye(t, repeats=2 if outcome == "signal" else GOODBYE_PERIODS)
        info = self.stats.summary(self.inbox, self.table, self.rejections)
        if outcome == "completed":
            self._flush(FLUSH_TIMEOUT)
            return 0
        info["reason"] = outcome
        self._event("stopped", t, info=info)
        self._flush(FLUSH_TIMEOUT if outcome == "time_limit" else 0.2)
        return 1 if outcome == "time_limit" else 0

    def _loop(self) -> str:
        """The fixed-rate loop; returns ``completed``, ``signal`` or ``time_limit``."""
        cfg = self.cfg
        h_wall = cfg.period / cfg.speedup
        k = max(0, math.ceil(self.now() / cfg.period))
        while not self.stop.is_set():
            due = self._wall_of_step(k)
            if self.stop.wait(max(0.0, due - time.time())):
                break
            begin = time.time()
            t = k * cfg.period
            if t > cfg.time_limit:
                return "time_limit"
            done = self._step(t)
            end = time.time()
            self.stats.steps += 1
            self.stats.lateness.append(begin - due)
            self.stats.work.append(end - begin)
            if end > due + h_wall:
                self.stats.missed += 1
            if done:
                return "completed"
            k += 1
            behind = math.floor((time.time() - cfg.epoch) / h_wall)
            if behind > k:  # more than a whole period late: run the latest due step now
                self.stats.skipped += behind - k
                k = behind
        return "signal"

    # -- one control step ------------------------------------------------------------------

    def _step(self, t: float) -> bool:
        """Control step at scenario time ``t``; True once the mission is completed."""
        cfg = self.cfg
        self._ingest(t)
        self._flush(0.0)
        if self.vehicle is None:
            if not self._may_depart(t):
                return False
            self.vehicle = self.vehicle_factory(
                np.asarray(cfg.start, dtype=float),
                np.asarray(cfg.velocity, dtype=float),
                cfg.l,
                t,
                cfg.period,
            )
            self.leg = 0
            self._event("departed", t)
            p, v = self.vehicle.state(t)
        else:
            p, v = self.vehicle.state(t)
            if self._arrival(t, p):
                return True
        self._last_p = p
        xi = p + v / cfg.l
        self._subscribe_around(p)
        tube = self.route[self.leg]
        near, heard = self._neighbours(t, p, xi)
        xi_j, aged = near.xi, self._aged(t, xi, near)
        g = cfg.junctions
        if g is not None:
            ahead = [u.id for u in self.route[self.leg + 1 :]]  # its exit: room there?
            wall = agent_wall(g, t, xi, tube.id, heard.xi, heard.tubes, self._core_tree, ahead)
            if wall is not None:  # a fixed point: known exactly
                xi_j = np.vstack([xi_j, wall[None]])
                aged = AgedPairs.concat(aged, AgedPairs.exact(1))
        v_max = min(cfg.v_max, tube.max_speed) if tube.max_speed is not None else cfg.v_max
        v_c, area = fleet_commands(
            xi[None],
            np.array([v_max]),
            np.array([tube.start]),
            np.array([tube.end]),
            np.array([tube.half_width]),
            np.zeros(len(xi_j), dtype=np.intp),
            xi_j,
            cfg.params,
            period=cfg.period,
            aged=aged,
        )
        self.history.keep(round(t / cfg.period), np.zeros(1, dtype=np.intp), xi[None])
        self.vehicle.command(t, v_c[0])
        self._publish_state(t, p, v, xi, v_c[0], tube.id, Area(int(area[0])).label)
        return False

    def _arrival(self, t: float, p: Vec) -> bool:
        """Leg switching on Assumption 4 (one leg per step, as ``utm sim``); True if completed."""
        tube = self.route[self.leg]
        ends = (np.array([tube.start]), np.array([tube.end]), np.array([tube.half_width]))
        if not arrived(p[None], *ends, self.cfg.params.eps_0)[0]:
            return False
        self._event("arrived", t, p=p)
        self.leg += 1
        if self.leg >= len(self.route):
            self.leg = len(self.route) - 1
            if self.vehicle is not None:
                self.vehicle.land(t)
            info = self.stats.summary(self.inbox, self.table, self.rejections)
            self._event("completed", t, p=p, info=info)
            return True
        self._event("leg", t, p=p)
        return False

    def _may_depart(self, t: float) -> bool:
        """Due, and (unless departing at t = 0, as ``utm sim``) the start is clear."""
        cfg = self.cfg
        if t < cfg.departure - 1e-9:
            return False
        if cfg.departure <= 0.0:
            return True
        heard = self.table.heard(t)
        start = np.asarray(cfg.start, dtype=float)
        # The others have not heard us yet: clear by 2 r_s, plus what they may close unaware
        # (utm.sim.link_faults.entry_margin, as utm sim), plus where each may be unseen.
        fastest = max(cfg.fleet_v_max or cfg.v_max, cfg.v_max)
        margin = entry_margin(LinkFaults(cfg.drop_rate, cfg.delay), cfg.period, fastest)
        gap = np.sqrt(np.sum((heard.xi - start) ** 2, axis=1)) - heard.reach
        return bool(np.all(gap >= 2.0 * cfg.params.r_s + margin))

    def _neighbours(self, t: float, p: Vec, xi: Vec) -> tuple[Heard, Heard]:
        """The neighbours the law must see (as ``utm sim``: xi within r_a + r_s, or within it
        once their reach is counted), and every state the table holds (for the junction rule)."""
        self.table.listen(p, self.cfg.r_d)  # within r_d of p every cell is subscribed
        heard = self.table.heard(t)
        self.stats.max_neighbours = max(self.stats.max_neighbours, len(heard.xi))
        self.stats.max_silent = max(self.stats.max_silent, self.table.silent)
        if not len(heard.xi):
            return heard, heard
        r_avoid = self.cfg.params.r_a + self.cfg.params.r_s
        others = np.full(len(heard.xi), -1, dtype=np.intp)  # we never hear ourselves (REMOTE)
        _, j = heard_pairs(xi[None], p[None], heard.xi, heard.reach, heard.p, others, r_avoid,
                           self.cfg.r_d)  # fmt: skip
        keep = np.zeros(len(heard.xi), dtype=bool)
        keep[j] = True
        return heard.where(keep), heard

    def _aged(self, t: float, xi: Vec, near: Heard) -> AgedPairs:
        """What the remedy may assume of aged neighbours (``utm.fleet.pilot.aged_pairs``, as
        a host's: their reach, and the gap floor from our xi when each was last exact)."""
        e = len(near.xi)
        h = self.cfg.period
        return aged_pairs(round(t / h), h, np.tile(xi, (e, 1)), np.zeros(e, dtype=np.intp),
                          near.xi, near.age, near.reach, self.history, self.cfg.params)  # fmt: skip

    # -- Zenoh -----------------------------------------------------------------------------

    def _ask_route(self) -> tuple[proto.TubeSpec, ...]:
        """The route service's answer to our mission, retried until ROUTE_TIMEOUT."""
        assert self.session is not None and self.cfg.mission is not None
        request = proto.encode(replace(self.cfg.mission, uav=self.cfg.uav))
        key = proto.route_key(self.cfg.fleet, self.cfg.uav)  # the only one our ACL allows
        deadline = time.time() + ROUTE_TIMEOUT
        while time.time() < deadline and not self.stop.is_set():
            # Every answer is read (the query ends once each route queryable has replied):
            # the ACL lets only the manager answer, and more than one answer means someone
            # else did, so none is believed.
            replies = list(
                self.session.get(
                    key,
                    payload=request,
                    encoding=proto.ENCODING,
                    timeout=2,
                    # No consolidation: Zenoh would otherwise keep one answer per key.
                    consolidation=zenoh.ConsolidationMode.NONE,
                )
            )
            if len(replies) > 1:
                raise FleetError(
                    f"{len(replies)} answers to one route request on {key}: refusing them all"
                )
            for reply in replies:
                if reply.ok is not None:
                    return proto.RouteReply.decode(reply.ok.payload.to_bytes()).tubes
                err = reply.err
                assert err is not None  # a reply is either ok or err
                try:
                    message = proto.ErrorReply.decode(err.payload.to_bytes()).message
                except FleetError:
                    message = err.payload.to_string()
                raise FleetError(f"the route service refused the mission: {message}")
            self.stop.wait(0.2)
        if self.stop.is_set():
            return ()
        raise FleetError(
            f"no route service answered on {key} within {ROUTE_TIMEOUT:.0f} s "
            f"(is the manager running at {', '.join(self.cfg.connect)}?)"
        )

    def _check_route(self) -> None:
        if self.stop.is_set() and not self.route:
            return
        if not self.route:
            raise FleetError("the route is empty")
        mission = self.cfg.mission
        if mission is not None and mission.tubes is not None and self.cfg.route is None:
            served = tuple(t.id for t in self.route)
            if served != mission.tubes:
                raise FleetError(
                    f"the route service served {served}, not the asked {mission.tubes}"
                )
        check_route_against(self.route, self.cfg.airspace)
        for tube in self.route:
            if tube.half_width <= self.cfg.params.r_s:
                raise FleetError(
                    f"tube {tube.id!r} is too narrow: half-width {tube.half_width} m "
                    f"<= r_s = {self.cfg.params.r_s} m"
                )

    def _on_state(self, sample: zenoh.Sample) -> None:
        """Zenoh callback thread: decode, then hand over through the inbox."""
        wall = time.time()
        t_now = (wall - self.cfg.epoch) * self.cfg.speedup
        key = str(sample.key_expr)
        sender = proto.uav_of_key(key)
        if not self.budget.take(sender, wall):
            self._reject(sender, RATE_LIMITED, None)
            return
        try:
            state = proto.State.decode(sample.payload.to_bytes())
            proto.check_sender(state.uav, key)
        except FleetError:
            self.inbox.malformed()
            self._reject(proto.uav_of_key(key), "malformed", None)
            return
        reason = None if self.bounds is None else check_state(state, t_now, self.bounds)
        if reason is not None:
            self._reject(state.uav, reason, state.t)
            return
        if len(self.stats.latency) < 1_000_000:  # bounded: a flood must not eat the memory
            self.stats.latency.append(wall - state.wall)
        self.inbox.put(state, t_now, wall)

    def _on_token(self, sample: zenoh.Sample) -> None:
        """Zenoh callback thread: an ``alive`` or ``done`` token of another UAV came or went."""
        try:
            kind, uav = proto.token_of_key(self.cfg.fleet, str(sample.key_expr))
        except FleetError:
            return
        if uav == self.cfg.uav:
            return
        with self._heard_lock:
            if len(self._tokens) < 100_000:  # bounded even if the loop is stalled
                self._tokens.append((kind, uav, sample.kind == zenoh.SampleKind.PUT))

    def _ask_last(self, p: Vec, radius: float | None) -> None:
        """Ask the manager for the last states of the UAVs in the air within ``radius`` of
        ``p`` (``utm.fleet.last_states``); the answer comes to :meth:`_on_last`."""
        assert self.session is not None
        centre = (float(p[0]), float(p[1]))
        ask_last(self.session, self.cfg.fleet, self.cfg.uav, centre, radius, self._on_last)

    def _on_last(self, states: list[proto.State] | None) -> None:
        """Zenoh callback thread: the manager's last states, checked like any state."""
        if states is None:
            self._reject("manager", "malformed", None)
            return
        fine = plausible_last(states, {self.cfg.uav}, self.now(), self.bounds)
        with self._heard_lock:
            self._last.extend(fine)

    def _ingest(self, t: float) -> None:
        with self._heard_lock:
            tokens, self._tokens = self._tokens, []
            last, self._last = self._last, []
        for kind, uav, present in tokens:
            self.table.token(kind, uav, present, t)
        for state in last:
            self.table.offer_last(state, t)
        for state, _ in self.inbox.take(t):
            self.table.offer(state, t)
        with self._rejected_lock:
            rejected, self._rejected = self._rejected, []
        for info in rejected:  # logged as events (thinned out: plausibility.Rejections)
            self._event("rejected", t, info=info)

    def _bounds(self) -> Bounds:
        """Where received states may lie: the known airspace (or route) and the fleet's
        starts, plus a margin of the detection radius (at least 2 (r_a + r_s)): a neighbour
        that matters to this UAV, which flies inside these bounds, is never refused."""
        cfg = self.cfg
        margin = 2.0 * (cfg.params.r_a + cfg.params.r_s)
        if math.isfinite(cfg.r_d):
            margin = max(margin, cfg.r_d)
        return Bounds.of_tubes(
            cfg.airspace or self.route,
            [cfg.start, *cfg.starts],
            margin=margin,
            v_max=max(cfg.fleet_v_max or cfg.v_max, cfg.v_max),
            timeout=cfg.neighbour_timeout,
            period=cfg.period,
        )

    def _reject(self, sender: str, reason: str, t: float | None) -> None:
        n = self.rejections.add(sender, reason)
        # A state that is merely late is ordinary under load (it would have expired anyway):
        # counted, not published.
        if n is not None and reason != TOO_OLD:
            info = {"reason": reason, "sender": sender[: proto.MAX_NAME], "count": n, "t_msg": t}
            with self._rejected_lock:
                if len(self._rejected) < 100:  # bounded even if the loop is stalled
                    self._rejected.append(info)

    def _subscribe_around(self, p: Vec) -> None:
        """Subscribe to the cells within r_d of ``p`` and, for the junction rule, those of
        the listen region of the current tube's junction (new ones first), drop the others."""
        assert self.session is not None
        cfg = self.cfg
        wanted: set[tuple[int, int] | None]
        if math.isfinite(cfg.r_d):
            wanted = set(proto.cells_within(p, cfg.r_d, cfg.cell_side))
            region = self._listen_region()
            if region is not None:
                centre, radius = region
                wanted |= set(proto.cells_within(centre, radius, cfg.cell_side))
        else:
            wanted = {None}
        cells = {c for c in self._subs if not isinstance(c, str)}  # str: liveliness keys
        if wanted == cells:
            return
        if wanted - cells:  # new cells: who hung there before we listened? (asynchronous)
            # Every point of a cell within r_d of p is within r_d + its diagonal.
            reach = cfg.r_d + math.sqrt(2.0) * cfg.cell_side
            self._ask_last(p, reach if math.isfinite(cfg.r_d) else None)
        for cell in wanted - cells:
            key = (
                proto.state_wildcard(cfg.fleet)
                if cell is None
                else proto.cell_key(cfg.fleet, cell) + "/*"
            )
            # REMOTE: our own states are not neighbours (no identity needed to tell).
            self._subs[cell] = self.session.declare_subscriber(
                key, self._on_state, allowed_origin=zenoh.Locality.REMOTE
            )
        for cell in cells - wanted:
            self._subs.pop(cell).undeclare()

    def _listen_region(self) -> tuple[np.ndarray, float] | None:
        """The disk the junction rule needs heard for the current (or first) tube, if any."""
        g = self.cfg.junctions
        if g is None or g.n_clusters == 0 or not self.route:
            return None
        tube = self.route[self.leg if 0 <= self.leg < len(self.route) else 0]
        return listen_region(g, tube.id)

    def _publish_state(
        self, t: float, p: Vec, v: Vec, xi: Vec, v_c: Vec, tube: str, area: str
    ) -> None:
        assert self.session is not None
        cell = proto.cell_of(p, self.cfg.cell_side)
        if self._state_pub is None or self._state_pub[0] != cell:
            if self._state_pub is not None:
                self._state_pub[1].undeclare()
            # DROP (default): a lost state is superseded one period later (docs/protocol.md).
            pub = self.session.declare_publisher(
                proto.state_key(self.cfg.fleet, cell, self.cfg.uav),
                encoding=proto.ENCODING,
                express=True,
            )
            self._state_pub = (cell, pub)
        state = proto.State(
            uav=self.cfg.uav,
            seq=self.seq,
            t=t,
            wall=time.time(),
            p=(float(p[0]), float(p[1])),
            v=(float(v[0]), float(v[1])),
            xi=(float(xi[0]), float(xi[1])),
            v_c=(float(v_c[0]), float(v_c[1])),
            l=self.cfg.l,
            v_max=self.cfg.v_max,
            leg=self.leg,
            tube=tube,
            area=area,
        )
        self.seq += 1
        self._state_pub[1].put(proto.encode(state))

    def _goodbye(self, t: float, repeats: int) -> None:
        """Landed: say so in ``repeats`` states a period apart (area ``LANDED``), so that the
        neighbours stop holding this UAV as a silent obstacle; several, as any may be lost."""
        assert self.vehicle is not None and self.session is not None
        h = self.cfg.period
        if self._done_token is None:  # landed for good: neighbours that miss the goodbye know
            self._done_token = self.session.liveliness().declare_token(
                proto.done_key(self.cfg.fleet, self.cfg.uav)
            )
        # A goodbye nobody hears leaves a ghost its neighbours hold for ever: after a link
        # outage, wait (a little) for a listener of our state key first.
        deadline = time.time() + GOODBYE_WAIT
        while not self._state_heard() and time.time() < deadline and not self.stop.wait(0.05):
            pass
        for n in range(repeats):
            if n and self.stop.wait(h / self.cfg.speedup):
                repeats = min(repeats, n + 2)  # asked to exit: one more, then go
            at = max(t, math.floor(self.now() / h) * h)
            p, v = self.vehicle.state(at)
            xi = p + v / self.cfg.l
            tube = self.route[self.leg].id if 0 <= self.leg < len(self.route) else ""
            self._publish_state(at, p, v, xi, np.zeros(2), tube, LANDED)

    def _event(
        self, kind: str, t: float, *, p: Vec | None = None, info: dict[str, Any] | None = None
    ) -> None:
        """Queue an event; it is sent at once if a subscriber is there, else when one is."""
        where = self._last_p if p is None else p
        tube = self.route[self.leg].id if 0 <= self.leg < len(self.route) else None
        self._pending.append(
            proto.Event(
                uav=self.cfg.uav,
                kind=kind,
                t=t,
                wall=time.time(),
                leg=self.leg,
                tube=tube,
                p=(float(where[0]), float(where[1])),
                info=info or {},
            )
        )
        self._flush(0.0)

    def _state_heard(self) -> bool:
        """Someone (the manager, a neighbour) subscribes to our current state key."""
        if self._state_pub is None:
            return False
        status = self._state_pub[1].matching_status
        return bool(getattr(status, "matching", status))

    def _matching(self) -> bool:
        if self._event_pub is None:
            return False
        # At run time a MatchingStatus with .matching (the 1.10 stub says bool).
        status = self._event_pub.matching_status
        return bool(getattr(status, "matching", status))

    def _wait_matching(self, timeout: float) -> bool:
        deadline = time.time() + timeout
        while not self._matching():
            if time.time() >= deadline or self.stop.wait(0.01):
                return False
        return True

    def _flush(self, timeout: float) -> None:
        """Send queued events (BLOCK) once someone listens: events survive a manager outage."""
        if not self._pending or not self._wait_matching(timeout):
            return
        assert self._event_pub is not None
        for event in self._pending:
            self._event_pub.put(proto.encode(event))
        self._pending.clear()


def check_route_against(
    route: Sequence[proto.TubeSpec], airspace: Sequence[proto.TubeSpec] | None
) -> None:
    """FleetError unless consecutive legs join (each starts at the node, and the point, where
    the previous ends) and, if the airspace is known, every leg is one of its tubes with the
    same geometry (to 1 mm): a served route cannot send a UAV where no tube is."""
    for a, b in itertools.pairwise(route):
        if a.to_node != b.from_node or math.dist(a.end, b.start) > 1e-3:
            raise FleetError(f"route: tube {b.id!r} does not start where tube {a.id!r} ends")
    if airspace is None:
        return
    known = {t.id: t for t in airspace}
    for tube in route:
        mine = known.get(tube.id)
        if mine is None:
            raise FleetError(f"route: tube {tube.id!r} is not in the airspace")
        same = (
            mine.from_node == tube.from_node
            and mine.to_node == tube.to_node
            and math.dist(mine.start, tube.start) <= 1e-3
            and math.dist(mine.end, tube.end) <= 1e-3
            and abs(mine.half_width - tube.half_width) <= 1e-3
            and mine.max_speed == tube.max_speed
        )
        if not same:
            raise FleetError(f"route: tube {tube.id!r} differs from the airspace's")


# -- command line -------------------------------------------------------------------------


def _pair(text: str) -> tuple[float, float]:
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"expected X,Y (two numbers), got {text!r}") from error
    if not (math.isfinite(x) and math.isfinite(y)):
        raise argparse.ArgumentTypeError(f"expected finite numbers, got {text!r}")
    return (x, y)


def _number(accept: Callable[[float], bool], expected: str) -> Callable[[str], float]:
    """An argparse ``type`` reading a float that ``accept`` admits, else "expected ..."."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError as error:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from error
        if not accept(value):
            raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}")
        return value

    return parse


_positive = _number(lambda x: x > 0 and math.isfinite(x), "a finite number > 0")
_fraction = _number(lambda x: 0.0 <= x <= 1.0, "a probability in [0, 1]")
_nonnegative = _number(lambda x: x >= 0 and math.isfinite(x), "a finite number >= 0")


def build_parser() -> argparse.ArgumentParser:
    """The agent's argument parser (``python -m agents.agent --help``)."""
    ap = argparse.ArgumentParser(
        prog="python -m agents.agent",
        description="Fly one UAV as a Zenoh agent with the virtual-tube control law.",
    )
    ap.add_argument(
        "uav", help="UAV id (letters, digits, _ . -); with --scenario, default: its name"
    )
    ap.add_argument("--fleet", default="utm", help="fleet name, the key prefix utm/<fleet>/")
    ap.add_argument(
        "--connect",
        action="append",
        metavar="ENDPOINT",
        help=f"Zenoh endpoint of the manager's router (repeatable; default {DEFAULT_ENDPOINT})",
    )
    ap.add_argument(
        "--mode",
        choices=("peer", "client"),
        default="peer",
        help="peer (default: keeps hearing neighbours while the manager is down) or client",
    )
    ap.add_argument(
        "--credentials",
        type=Path,
        metavar="DIR",
        help="the fleet's credentials directory: ca.pem, fleet.json, UAV.pem, UAV.key "
        "(mutual TLS as this UAV; default: plain TCP on loopback)",
    )
    src = ap.add_argument_group("mission from a scenario file")
    src.add_argument("--scenario", type=Path, help="scenario YAML (docs/scenario-format.md)")
    src.add_argument("--index", type=int, help="0-based index of this UAV in the scenario")
    src.add_argument(
        "--local-route",
        action="store_true",
        help="take the route's geometry from the scenario's airspace, not the route service",
    )
    exp = ap.add_argument_group("explicit mission (without --scenario)")
    exp.add_argument("--start", type=_pair, metavar="X,Y", help="start position, m")
    exp.add_argument("--velocity", type=_pair, default=(0.0, 0.0), metavar="VX,VY", help="m/s")
    exp.add_argument("--v-max", type=_positive, help="maximum speed v_m, m/s")
    exp.add_argument("--l", type=_positive, default=5.0, help="autopilot gain l, 1/s (5)")
    exp.add_argument("--r-s", type=_positive, help="safety radius r_s, m")
    exp.add_argument("--r-a", type=_positive, help="avoidance radius r_a, m")
    exp.add_argument("--r-d", type=_positive, help="detection radius r_d, m (default: no limit)")
    exp.add_argument(
        "--scale-v-max",
        type=_positive,
        help="the fleet's largest v_m, for the scale-aware gains (default: --v-max)",
    )
    exp.add_argument("--tubes", help="route as tube ids t1,t2,... asked of the route service")
    exp.add_argument("--origin", help="route from this node (with --destination), via the service")
    exp.add_argument("--destination", help="route to this node")
    exp.add_argument(
        "--weight",
        choices=("length", "time", "capacity"),
        default="length",
        help="route weight asked of the service with --origin/--destination: length (default), "
        "time, or capacity (against the occupancy the manager hears, utm.routing.live)",
    )
    exp.add_argument(
        "--route-json", help="the route itself: a route reply JSON object (docs/protocol.md)"
    )
    exp.add_argument("--departure", type=float, default=0.0, help="departure time, s (0)")
    run = ap.add_argument_group("clock, rate and faults")
    run.add_argument("--epoch", type=float, help="Unix time of scenario t = 0 (default: now)")
    run.add_argument("--speedup", type=_positive, default=1.0, help="K, scenario/wall time (1)")
    run.add_argument(
        "--rate-hz",
        type=_positive,
        help="control rate, Hz of scenario time (20, or the scenario's)",
    )
    run.add_argument("--cell-size", type=_positive, help="state cell side, m (default: r_d)")
    run.add_argument(
        "--neighbour-timeout",
        type=_positive,
        help=f"drop neighbour states older than this, s ({DEFAULT_TIMEOUT_PERIODS} periods "
        "plus --delay-ms)",
    )
    run.add_argument("--drop-rate", type=_fraction, default=0.0, help="injected loss, 0..1")
    run.add_argument(
        "--delay-ms", type=_nonnegative, default=0.0, help="injected delay, ms of scenario time"
    )
    run.add_argument(
        "--no-junction-rule",
        action="store_true",
        help="fly the law alone at junctions (as utm sim --no-junction-rule)",
    )
    run.add_argument("--seed", type=int, default=0, help="seed of the injected loss (0)")
    run.add_argument("--time-limit", type=_positive, help="stop and exit 1 after this time, s")
    run.add_argument(
        "--lease",
        type=_positive,
        default=DEFAULT_LEASE,
        help=f"Zenoh link lease, s: a hung agent is declared gone after it ({DEFAULT_LEASE:g})",
    )
    run.add_argument(
        "--exit-with-parent",
        type=int,
        metavar="PID",
        help="land and exit when process PID (the runner that started this agent) is no "
        "longer its parent: a runner killed with SIGKILL leaves no agent flying",
    )
    run.add_argument(
        "--print-stats", action="store_true", help="print the loop statistics as JSON at exit"
    )
    return ap


def config_from_args(args: argparse.Namespace) -> AgentConfig:
    """Resolve the parsed command line (and scenario file) into an :class:`AgentConfig`.

    Raises
    ------
    UTMError
        Bad scenario, unknown index or tube, inconsistent options.
    """
    epoch = time.time() if args.epoch is None else args.epoch
    default = DEFAULT_ENDPOINT if args.credentials is not None else PLAIN_ENDPOINT
    connect = tuple(args.connect or [default])
    if args.scenario is not None:
        cfg = _from_scenario(args, epoch, connect)
    else:
        cfg = _from_explicit(args, epoch, connect)
    rate = args.rate_hz if args.rate_hz is not None else cfg.rate_hz
    timeout = args.neighbour_timeout or DEFAULT_TIMEOUT_PERIODS / rate + args.delay_ms / 1e3
    cell = args.cell_size or cfg.cell_side
    cfg = replace(
        cfg,
        speedup=args.speedup,
        rate_hz=rate,
        neighbour_timeout=timeout,
        cell_side=cell,
        drop_rate=args.drop_rate,
        delay=args.delay_ms / 1e3,
        seed=args.seed,
        time_limit=args.time_limit or cfg.time_limit,
        lease=args.lease,
        security=(
            None
            if args.credentials is None
            else Security.load(args.credentials, cfg.uav, cfg.fleet)
        ),
    )
    proto.check_name(cfg.uav, "UAV id")
    proto.check_name(cfg.fleet, "fleet name")
    return cfg


def _default_cell(r_d: float, params: ControlParams) -> float:
    # With r_d infinite the cells only shape the keys (everyone subscribes to state/**).
    return r_d if math.isfinite(r_d) else 4.0 * (params.r_a + params.r_s)


def _from_scenario(args: argparse.Namespace, epoch: float, connect: tuple[str, ...]) -> AgentConfig:
    from utm.scenario import load_scenario  # only agents started from a scenario need it
    from utm.sim.junction_rule import JunctionRule  # compiles the scenario's junctions

    if args.index is None:
        raise FleetError("--scenario needs --index I (0-based) to pick this UAV")
    scenario = load_scenario(args.scenario)
    if not 0 <= args.index < scenario.n_uav:
        raise FleetError(
            f"{args.scenario}: --index {args.index} is out of range: the scenario has "
            f"{scenario.n_uav} UAVs (0..{scenario.n_uav - 1})"
        )
    spec = scenario.uavs[args.index]
    route = None
    if args.local_route:
        route = tuple(proto.TubeSpec.from_tube(scenario.airspace.tube(t)) for t in spec.route)
    return AgentConfig(
        uav=args.uav,
        fleet=args.fleet,
        connect=connect,
        mode=args.mode,
        start=spec.start,
        velocity=spec.velocity,
        v_max=spec.v_max,
        l=spec.l,
        params=scenario.params,
        r_d=scenario.r_d,
        cell_side=_default_cell(scenario.r_d, scenario.params),
        mission=proto.RouteRequest(tubes=spec.route),
        route=route,
        departure=spec.departure,
        epoch=epoch,
        rate_hz=1.0 / scenario.period,
        time_limit=scenario.time_limit,
        airspace=tuple(proto.TubeSpec.from_tube(t) for t in scenario.airspace.tubes.values()),
        starts=tuple(u.start for u in scenario.uavs),
        fleet_v_max=max(u.v_max for u in scenario.uavs),
        fleet_size=scenario.n_uav,
        junctions=None if args.no_junction_rule else JunctionRule.for_scenario(scenario).geometry,
    )


def _from_explicit(args: argparse.Namespace, epoch: float, connect: tuple[str, ...]) -> AgentConfig:
    missing = [
        opt
        for opt, value in (
            ("--start", args.start),
            ("--v-max", args.v_max),
            ("--r-s", args.r_s),
            ("--r-a", args.r_a),
        )
        if value is None
    ]
    if missing:
        raise FleetError(f"without --scenario, give {', '.join(missing)}")
    ways = [x for x in (args.route_json, args.tubes, args.origin or args.destination) if x]
    if len(ways) != 1:
        raise FleetError(
            "give the route one way: --route-json, --tubes, or --origin and --destination"
        )
    route = None
    mission = None
    if args.route_json:
        route = proto.RouteReply.decode(args.route_json).tubes
    elif args.tubes:
        mission = proto.RouteRequest(tubes=tuple(t for t in args.tubes.split(",") if t))
    else:
        if not (args.origin and args.destination):
            raise FleetError("--origin and --destination go together")
        mission = proto.RouteRequest(
            origin=args.origin, destination=args.destination, weight=args.weight
        )
    params = ControlParams.for_scale(
        r_s=args.r_s, r_a=args.r_a, v_max=args.scale_v_max or args.v_max
    )
    r_d = args.r_d if args.r_d is not None else math.inf
    return AgentConfig(
        uav=args.uav,
        fleet=args.fleet,
        connect=connect,
        mode=args.mode,
        start=args.start,
        velocity=args.velocity,
        v_max=args.v_max,
        l=args.l,
        params=params,
        r_d=r_d,
        cell_side=_default_cell(r_d, params),
        mission=mission,
        route=route,
        departure=args.departure,
        epoch=epoch,
        fleet_v_max=args.scale_v_max,
    )


def _hard_exit(uav: str, running: dict[str, Agent], print_stats: bool) -> None:
    agent = running.get("agent")
    if print_stats and agent is not None:
        summary = agent.stats.summary(agent.inbox, agent.table, agent.rejections)
        print(json.dumps({"uav": uav, **summary, "hard_exit": True}), flush=True)
    print(
        f"agent {uav}: did not stop within {EXIT_DEADLINE} s of the signal; exiting",
        file=sys.stderr,
    )
    sys.stderr.flush()
    os._exit(1)


def _watch_parent(stop: threading.Event, parent: int) -> None:
    """Set ``stop`` once ``parent`` is no longer this process's parent (as the manager does):
    the agent then lands and exits as on SIGTERM."""

    def watch() -> None:
        while os.getppid() == parent:
            if stop.wait(0.25):
                return
        stop.set()

    threading.Thread(target=watch, name="agent-parent-watch", daemon=True).start()


def main(argv: Sequence[str] | None = None) -> int:
    """Run one agent; the process exit code (see the module docstring)."""
    args = build_parser().parse_args(argv)
    stop = threading.Event()
    running: dict[str, Agent] = {}  # for the watchdog's last statistics

    signalled: list[int] = []

    def on_signal(signum: int, frame: FrameType | None) -> None:
        if signalled:
            return
        signalled.append(signum)
        # Backstop that needs no Python thread to be scheduled (a starved, overloaded host):
        # the kernel ends the process with SIGALRM's default action.
        signal.signal(signal.SIGALRM, signal.SIG_DFL)
        signal.setitimer(signal.ITIMER_REAL, EXIT_DEADLINE + 0.08)
        watchdog = threading.Timer(
            EXIT_DEADLINE, _hard_exit, args=(args.uav, running, args.print_stats)
        )
        watchdog.daemon = True
        watchdog.start()
        # Never stop.set() here: the handler may run inside stop.wait() while that holds the
        # event's lock, and set() would wait for it for ever (seen: 1 agent in 50). A thread
        # sets it as soon as the lock is free.
        threading.Thread(target=stop.set, daemon=True).start()

    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGTERM, signal.SIGINT)}
    # `kill -USR1 PID` prints every thread's stack to stderr, even if the process is stuck.
    with contextlib.suppress(ValueError, OSError):  # stderr without a file descriptor
        faulthandler.register(signal.SIGUSR1, all_threads=True)
    if args.exit_with_parent is not None:
        _watch_parent(stop, args.exit_with_parent)
    try:
        config = config_from_args(args)
        agent = Agent(config, stop)
        running["agent"] = agent
        code = agent.run()
    except UTMError as error:
        print(f"agent {args.uav}: {error}", file=sys.stderr)
        return 1
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    if args.print_stats:
        print(
            json.dumps(
                {
                    "uav": config.uav,
                    **agent.stats.summary(agent.inbox, agent.table, agent.rejections),
                }
            )
        )
    return code


if __name__ == "__main__":
    sys.exit(main())
