"""Several UAVs in one process: ``python -m agents.host NAME --scenario S --indices I,J,...``.

A host flies a partition of a scenario's fleet (``utm run --uavs-per-process K``) as one
vectorised control loop, where one agent process (``agents/agent.py``) flies one UAV. On the
wire nothing changes: each UAV holds its own liveliness token, asks the route service on its
own key, publishes its own state every period on the key of its cell and its own events
(docs/protocol.md). A host hears its neighbours **only through Zenoh**, its own UAVs among
them: it subscribes (any origin) to the cells its UAVs need and keeps one neighbour table of
what it heard, so UAV i of a host sees UAV j of the same host exactly as a one-UAV agent
would, from j's last published state; no UAV reads another's state from memory.

Each step, for the M UAVs flying (docs/agents.md for the agent's same rules):

1. arrivals: ``utm.control.arrived`` on the current leg (``utm.sim.legs.Legs``, the
   simulator's leg frames), one leg per step; after the last the UAV has completed;
2. departures: due UAVs whose starts are clear of every heard neighbour
   (``utm.sim.departures.clear_to_enter``, with the entry margin of ``utm.sim.link_faults``);
3. neighbours heard (``utm.fleet.uav.pilot.heard_pairs``, ``aged_pairs``) and the junction rule
   (``utm.sim.junction_rule.junction_walls`` on the states heard);
4. commands: ``utm.sim.step.commands(..., heard=...)``, the simulator's step, with the
   discrete-time remedy; the vehicles are simulated exactly (``utm.control.vehicle.step``,
   with the agents' command time-out of one period on a skipped step);
5. every flying UAV's state is published.

Exit codes: 0 every UAV completed (or stopped on request); 1 could not fly or time limit
passed; 2 wrong usage.
"""

from __future__ import annotations

import argparse
import contextlib
import faulthandler
import json
import math
import signal
import sys
import threading
import time
import zlib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import zenoh
from numpy.typing import NDArray

from agents.clock import Clock, fixed_rate
from agents.config import (
    FLUSH_TIMEOUT,
    HANDSHAKE_TIMEOUT,
    LOST_SLACK,
    PLAIN_ENDPOINT,
    ROUTE_TIMEOUT,
)
from agents.flight_log import FlightLog
from agents.goodbye import Goodbyes
from agents.link import (
    CellPublisher,
    EventQueue,
    LastStates,
    RejectionLog,
    StateGate,
    TokenNews,
    check_route_against,
    one_answer,
    open_session,
    route_of_reply,
    uav_event,
)
from agents.statistics import LoopStats
from utm.control import Area
from utm.control.kernel import warm_up
from utm.control.vehicle import filtered_position
from utm.control.vehicle import step as vehicle_step
from utm.errors import FleetError, UTMError
from utm.fleet.run.processes import freeze_loaded, stall_on_signal
from utm.fleet.uav.neighbours import DEFAULT_TIMEOUT_PERIODS, LANDED, Heard, Inbox, NeighbourTable
from utm.fleet.uav.pilot import DONE, FLYING, LANDING, WAITING, Pilot, PilotUAV, junctions_of
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.last_states import ASK_SILENT_EVERY, SilentQuestions, ask_last
from utm.fleet.wire.plausibility import Bounds, Rejections, SenderBudget
from utm.fleet.wire.zenoh_config import DEFAULT_ENDPOINT, DEFAULT_LEASE, Security
from utm.routing.detour import DETOUR_AFTER_S, DetourPlanner
from utm.scenario import Scenario, load_scenario
from utm.sim.junction_rule import listen_region
from utm.sim.link_faults import LinkFaults, entry_margin
from utm.stop_signals import StopSignals

FloatArray = NDArray[np.float64]


PUBLISHER_IDLE_STEPS = 40
"""A batch publisher of a cell none of the host's UAVs has been in for this many steps is
undeclared."""

ASK_AGAIN_AFTER = 2.0
"""Wall s before a host asks the manager again for the last states of a cell it listens to
anew (UAVs crossing back and forth at a cell's edge asked every step)."""

ROUTE_SECONDS_PER_UAV = 0.02
"""Extra time a host gives the route service per UAV, s, on top of an agent's time-out."""

SUBSCRIBE_AHEAD = 2.0
"""Scenario s before its departure at which a waiting UAV's cells are subscribed (its start
must be heard clear when it is due)."""


@dataclass(frozen=True)
class HostConfig:
    """What a host needs, from its command line.

    Attributes
    ----------
    name : str
        The host's name (its certificate's CN with security).
    fleet : str
    scenario : Path
    indices : tuple of int
        0-based indices of its UAVs in the scenario.
    connect : tuple of str
    mode : str
        ``peer`` or ``client``.
    epoch, speedup : float
        Unix time of scenario t = 0, and K.
    drop_rate, delay : float
        Injected loss (per state the host receives) and delay (scenario s).
    seed : int
    time_limit : float or None
        Scenario s (default: the scenario's).
    lease : float
    security : Security or None
    junction_rule : bool
    detour_after : float
        A UAV held for room in its exit this long (s) takes another exit, and departures
        from a cluster node wait for room, as ``utm sim --detour-after``; 0: neither.
    local_route : bool
        Take the routes' geometry from the scenario instead of asking the route service.
    print_stats : bool
        Print the loop statistics as one JSON line at exit.
    flight_log : Path or None
        Append every state it publishes to this file (``agents.flight_log``: its UAVs'
        onboard log, for the states the manager's log misses); None: none.
    cell_side : float or None
        Side of the fleet's state cells, m (docs/protocol.md, "Cells"; one number for the
        whole fleet); None: r_d, as the agents' default.
    batch : bool
        Publish the states of its UAVs in one cell as one message (``StateBatch`` on
        ``batch/<cx>/<cy>/<host>``; default) and hear others' batches; False: one State per
        UAV on its own key, as agents do (a fleet mixing hosts and agents).
    """

    name: str
    fleet: str
    scenario: Path
    indices: tuple[int, ...]
    connect: tuple[str, ...]
    mode: str = "peer"
    epoch: float = 0.0
    speedup: float = 1.0
    drop_rate: float = 0.0
    delay: float = 0.0
    seed: int = 0
    time_limit: float | None = None
    lease: float = DEFAULT_LEASE
    security: Security | None = None
    junction_rule: bool = True
    detour_after: float = DETOUR_AFTER_S
    local_route: bool = False
    print_stats: bool = False
    flight_log: Path | None = None
    cell_side: float | None = None
    batch: bool = True


class Host:
    """A host's UAVs, its neighbour table and its Zenoh entities; :meth:`run` is its life."""

    def __init__(self, config: HostConfig, scenario: Scenario, stop: threading.Event) -> None:
        self.cfg = config
        self.scenario = scenario
        self.stop = stop
        n = scenario.n_uav
        bad = [i for i in config.indices if not 0 <= i < n]
        if bad or not config.indices or len(set(config.indices)) != len(config.indices):
            raise FleetError(
                f"host {config.name}: --indices must be distinct UAV indices in 0..{n - 1}, "
                f"got {','.join(map(str, config.indices))}"
            )
        self.rows = np.asarray(config.indices, dtype=np.intp)
        self.uavs = [scenario.uavs[i] for i in config.indices]
        self.names = [u.name for u in self.uavs]
        for name in self.names:
            proto.check_name(name, "UAV id")
        self.own = {name: k for k, name in enumerate(self.names)}
        m = len(self.uavs)
        self.h = scenario.period
        self.params = scenario.params
        self.r_d = scenario.r_d
        self.cell_side = config.cell_side or (
            scenario.r_d
            if math.isfinite(scenario.r_d)
            else 4.0 * (self.params.r_a + self.params.r_s)
        )
        self.time_limit = (
            config.time_limit if config.time_limit is not None else (scenario.time_limit)
        )
        self.timeout = DEFAULT_TIMEOUT_PERIODS * self.h + config.delay
        fastest = max(u.v_max for u in scenario.uavs)
        faults = LinkFaults(config.drop_rate, config.delay)
        # The mission logic of our UAVs around the law (utm.fleet.uav.pilot): only our own
        # routes are resolved; the junctions are the airspace's.
        geometry = junctions_of(scenario) if config.junction_rule else None
        self.pilot = Pilot(
            [PilotUAV.of_scenario(scenario, i) for i in config.indices],
            self.params,
            self.r_d,
            self.h,
            entry_margin(faults, self.h, fastest),
            geometry,
            2 + math.ceil(self.timeout / self.h),
            neighbour_timeout=self.timeout,  # a state older is of a hung, braked neighbour
            # Detours out of full exits, as utm sim (utm.routing.detour).
            detours=(
                None
                if geometry is None or config.detour_after <= 0
                else DetourPlanner(scenario.airspace, geometry)
            ),
            detour_after=config.detour_after if config.detour_after > 0 else DETOUR_AFTER_S,
        )
        # The pilot's arrays, updated in place by it (phase, leg) or read only.
        self.phase, self.leg = self.pilot.phase, self.pilot.leg
        self.l, self.departure = self.pilot.l, self.pilot.departure
        self.tube_ids = self.pilot.tube_ids
        self.p = self.pilot.starts.copy()
        self.v = self.pilot.v0.copy()
        self.v_c = np.zeros((m, 2))
        self.goodbyes = Goodbyes(m)  # landed UAVs' landed states (agents.goodbye)
        self.seq = np.zeros(m, dtype=np.int64)
        seed = (config.seed * 1_000_003 + zlib.crc32(config.name.encode())) % 2**32
        self.inbox = Inbox(config.drop_rate, config.delay, seed)
        # The agents' table (hold silent neighbours; alive/done tokens), one for the host's
        # UAVs: it listens where any of them is (listen() with their positions).
        self.table = NeighbourTable(
            self.timeout,
            max(n, 1),
            period=self.h,
            hold_silent=True,
            lost_within=(2.0 * config.lease + LOST_SLACK) * config.speedup,
            ask_every=ASK_SILENT_EVERY * config.speedup,
        )
        self.silent = SilentQuestions(config.fleet)  # the manager's word on silent ones
        # Our own UAVs' tokens are news too: they are each other's neighbours.
        self.tokens = TokenNews(config.fleet)
        self.log = RejectionLog()
        self.budget = SenderBudget.for_states(1.0 / self.h, config.speedup)
        # The fleet's hosts (from its credentials): a batch holds only its host's UAVs.
        self.groups = (
            {h: frozenset(g) for h, g in config.security.hosts}
            if config.security is not None
            else None
        )
        largest = max([len(g) for g in (self.groups or {}).values()] or [n, 1])
        per_second = largest / self.h * config.speedup
        self.batch_budget = SenderBudget(2.0 * per_second, max(20.0, per_second))
        self._outbox: list[NDArray[Any]] = []  # this step's states, as records
        self._uav_bytes = np.array(
            [name.encode() for name in self.names], dtype=f"S{proto.MAX_NAME}"
        )
        # The fine cells our UAVs listen to (codes, see _cell_codes), read by the callbacks:
        # a batch cell's states outside them are dropped before any per-state work.
        self._listening: NDArray[np.int64] | None = None
        # Fine cells listened to at the last step, and when each was last asked about.
        self._listened: set[tuple[int, int]] = set()
        self._asked: dict[tuple[int, int], float] = {}
        self._wanted_signature: tuple[bytes, bytes, bytes] | None = None
        self._wanted: frozenset[tuple[int, int] | None] = frozenset()
        self._batch_pubs: dict[tuple[int, int], list[Any]] = {}  # cell -> [publisher, last]
        self._sends = 0
        uavs = scenario.uavs
        self.bounds = Bounds.of_fleet(
            [proto.TubeSpec.from_tube(t) for t in scenario.airspace.tubes.values()],
            [u.start for u in uavs],
            r_a=self.params.r_a,
            r_s=self.params.r_s,
            r_d=self.r_d,
            v_max=fastest,
            timeout=self.timeout,
            period=self.h,
        )
        self.stats = LoopStats()
        self.clock = Clock(config.epoch, config.speedup, self.h)
        # The agent's checks of every state heard, then the inbox (agents.link).
        self.gate = StateGate(config.epoch, config.speedup, self.inbox, self.budget, self.log,
                              self.stats.latency, own=self.own, batch_budget=self.batch_budget,
                              members=self.groups)  # fmt: skip
        self.gate.bounds = self.bounds
        self.gate.select = self._in_listened_cells
        self.last = LastStates(self.gate, self.own)  # the manager's answers, for the loop
        self.session: zenoh.Session | None = None
        self._tokens: list[Any] = []
        self._subs_tokens: list[Any] = []
        self._done: dict[int, Any] = {}  # done/<uav> tokens of UAVs that landed
        self._events = [EventQueue(stop) for _ in self.names]  # each UAV's
        self._state_pubs: dict[int, CellPublisher] = {}  # with --single-states
        self._subs: dict[tuple[int, int] | None, zenoh.Subscriber] = {}
        self._asks = 0
        self._cells_of: dict[tuple[tuple[int, int], int], frozenset[tuple[int, int]]] = {}
        self._region_cells: dict[str, frozenset[tuple[int, int]]] = {}
        self._region_disks: dict[str, tuple[tuple[float, float], float] | None] = {}
        # Each row's route as its last event said it (reroutes counted: Pilot.route_changes).
        self._routes_said = self.pilot.route_changes.copy()
        self._route_said = [list(r) for r in self.tube_ids]
        self._regions_signature: tuple[bytes, bytes] | None = None  # of _regions_now
        self._regions_now: tuple[FloatArray, FloatArray] | None = None
        self.flight_log: FlightLog | None = None  # opened by run()

    # -- clock -----------------------------------------------------------------------------

    def now(self) -> float:
        """Scenario time now, s."""
        return self.clock.now()

    @property
    def rejections(self) -> Rejections:
        return self.log.rejections

    # -- life ------------------------------------------------------------------------------

    def run(self) -> int:
        """Open the session, fly every UAV, close; the exit code."""
        cfg = self.cfg
        warm_up(law_only=True)
        if cfg.flight_log is not None:
            self.flight_log = FlightLog(cfg.flight_log)
        session = open_session(cfg.mode, cfg.connect, cfg.lease, cfg.security)
        self.session = session
        try:
            for name, events in zip(self.names, self._events, strict=True):
                self._tokens.append(
                    session.liveliness().declare_token(proto.alive_key(cfg.fleet, name))
                )
                events.publisher = session.declare_publisher(
                    proto.event_key(cfg.fleet, name),
                    encoding=proto.ENCODING,
                    congestion_control=zenoh.CongestionControl.BLOCK,
                )
            for key in (proto.alive_wildcard(cfg.fleet), proto.done_wildcard(cfg.fleet)):
                self._subs_tokens.append(
                    session.liveliness().declare_subscriber(key, self.tokens.on_token, history=True)
                )
            self._events[0].wait_matching(HANDSHAKE_TIMEOUT)
            return self._fly()
        finally:
            for sub in [*self._subs.values(), *self._subs_tokens]:
                sub.undeclare()
            self._subs.clear()
            for token in [*self._done.values(), *self._tokens]:
                if token is not None:
                    token.undeclare()
            session.close()
            if self.flight_log is not None:
                self.flight_log.close()

    def _fly(self) -> int:
        try:
            self._routes()
        except UTMError as error:
            for k in range(len(self.names)):
                self._event(k, "failed", self.now(), info={"message": str(error)})
            self._flush(FLUSH_TIMEOUT)
            raise
        if self.stop.is_set():
            return 0
        for k, u in enumerate(self.uavs):
            info = {"route": list(u.route), "departure": u.departure, "host": self.cfg.name}
            self._event(k, "ready", self.now(), info=info)
        self._flush(0.0)
        self._subscribe()
        freeze_loaded()  # what exists now lives to the end
        outcome = self._loop()
        t = self.now()
        info = self._summary()
        left = np.flatnonzero((self.phase == WAITING) | (self.phase == FLYING))
        flying = np.flatnonzero(self.phase == FLYING)
        for k in map(int, flying):  # it lands where it is
            self._declare_done(k)
        self.v_c[flying] = 0.0
        self.phase[flying] = LANDING
        self.goodbyes.land(flying, time.time())
        self.goodbyes.finish(self.clock, self.stop, self._say_and_send)  # as an agent's
        for row in left:
            self._event(int(row), "stopped", t, info={**info, "reason": outcome})
        self._flush(FLUSH_TIMEOUT if outcome != "signal" else 0.2)
        if self.cfg.print_stats:
            print(json.dumps({"host": self.cfg.name, "uavs": len(self.names), **info}), flush=True)
        return 1 if outcome == "time_limit" else 0

    def _routes(self) -> None:
        """Each UAV's route: asked of the route service on its own key (all at once), checked
        against the scenario's airspace and its own route; or the scenario's (local)."""
        airspace = self.scenario.airspace
        specs = tuple(proto.TubeSpec.from_tube(t) for t in airspace.tubes.values())
        if self.cfg.local_route:
            return
        assert self.session is not None
        pending = dict(enumerate(self.uavs))
        # A host asks for all its UAVs at once: the route service answers them one by one.
        wait = max(2.0, ROUTE_SECONDS_PER_UAV * len(pending))
        deadline = time.time() + ROUTE_TIMEOUT + ROUTE_SECONDS_PER_UAV * len(pending)
        while pending and time.time() < deadline and not self.stop.is_set():
            asked = []
            for k, u in pending.items():
                request = proto.encode(proto.RouteRequest(tubes=tuple(u.route), uav=u.name))
                replies = self.session.get(
                    proto.route_key(self.cfg.fleet, u.name),
                    payload=request,
                    encoding=proto.ENCODING,
                    timeout=wait,
                    consolidation=zenoh.ConsolidationMode.NONE,
                )
                asked.append((k, u, replies))
            for k, u, replies in asked:
                answer = one_answer(list(replies), u.name)
                if answer is None:
                    continue
                route = route_of_reply(answer, f"{u.name}'s mission")
                if route is None:  # not the manager's refusal (a time-out): ask again
                    continue
                if tuple(t.id for t in route) != tuple(u.route):
                    raise FleetError(f"the route service served {u.name} another route")
                check_route_against(route, specs)
                del pending[k]
            if pending:
                self.stop.wait(0.2)
        if pending and not self.stop.is_set():
            raise FleetError(
                f"no route service answered for {len(pending)} UAVs within "
                f"{ROUTE_TIMEOUT + ROUTE_SECONDS_PER_UAV * len(self.uavs):.0f} s"
            )

    def _loop(self) -> str:
        """The fixed-rate loop (``agents.clock.fixed_rate``, as an agent's); ``completed``,
        ``signal`` or ``time_limit``."""
        last = max(0, math.ceil(self.now() / self.h)) - 1

        def step(k: int, t: float) -> bool:
            nonlocal last
            self._advance(k - last)
            last = k
            self._step(k, t)
            return bool(np.all(self.phase == DONE))

        return fixed_rate(self.clock, self.stop, self.stats, self.time_limit, step)

    def _advance(self, n: int) -> None:
        """The vehicles over n periods: the held command for one (then, on skipped steps,
        zero: the command time-out of ``agents.vehicle.SimulatedVehicle``)."""
        air = np.flatnonzero((self.phase == FLYING) | (self.phase == LANDING))
        if n <= 0 or air.size == 0:
            return
        p, v = vehicle_step(self.p[air], self.v[air], self.v_c[air], self.l[air], self.h)
        if n > 1:
            p, v = vehicle_step(p, v, np.zeros_like(v), self.l[air], (n - 1) * self.h)
            self.v_c[air] = 0.0
        self.p[air], self.v[air] = p, v

    # -- one step --------------------------------------------------------------------------

    def _step(self, k: int, t: float) -> None:
        phase = self.stats.phase  # each part's wall time, kept with the slowest steps
        phase("")
        for kind, uav, present in self.tokens.drain():
            self.table.token(kind, uav, present, t)
        for state in self.last.take():
            self.table.offer_last(state, t)
        for state, _ in self.inbox.take(t):
            self.table.offer(state, t)
        phase("table")
        self.silent.step(self.table, self.session, self.names[k % len(self.names)], t, self.bounds)
        for info in self.log.drain():  # logged as events (thinned out: RejectionLog)
            self._event(0, "rejected", t, info=info)
        self._arrivals(t)
        self._goodbye(t)  # from the step it lands in, as an agent
        phase("arrivals")
        heard = self._heard(t)
        phase("heard")
        for row in map(int, self.pilot.departures(t, heard)):
            self.p[row] = self.pilot.starts[row]
            self.v[row] = self.pilot.v0[row]
            self._event(row, "departed", t)
        self.stats.max_neighbours = max(self.stats.max_neighbours, len(heard.xi))
        self.stats.max_silent = max(self.stats.max_silent, self.table.silent)
        phase("departures")
        got = self.pilot.commands(k, t, self.p, self.v, heard)
        self._say_detours(t)
        self.v_c[got.rows] = got.v_c
        rows = got.rows
        phase("commands")
        self._publish_rows(rows, t, self.p[rows], self.v[rows], got.xi, got.v_c, got.area)
        self._send()
        phase("send")
        self._subscribe()
        phase("subscribe")
        self._flush(0.0)
        phase("events")

    def _say_detours(self, t: float) -> None:
        """A ``rerouted`` event for each row whose route the pilot changed since the last
        step (a detour out of a full exit, ``Pilot._detour``), as an agent says a re-route
        taken: the whole new route, the node at the end of the current leg, the rests before
        and after. The log report measures a UAV against the route of its latest one."""
        changed = np.flatnonzero(self.pilot.route_changes != self._routes_said)
        for k in changed.tolist():
            old, new = self._route_said[k], list(self.tube_ids[k])
            leg = int(self.leg[k])
            info = {
                "route": new,
                "node": self.scenario.airspace.tube(new[leg]).to_node,
                "old_rest": old[leg + 1 :],
                "new_rest": new[leg + 1 :],
                "expected_old_s": None,
                "expected_new_s": None,
                "detour": True,  # the junction rule's (utm sim's detours), not the manager's
            }
            self._event(k, "rerouted", t, info=info)
            self._route_said[k] = new
        self._routes_said[changed] = self.pilot.route_changes[changed]

    def _heard(self, t: float) -> Heard:
        """The table's neighbours now; it listens within r_d of each of our UAVs in the air
        (or about to depart) and to the junction regions of their current tubes: a silent
        neighbour is let go once it may have left earshot of all of them, as an agent lets
        it go once it may have left its own."""
        air = (self.phase == FLYING) | (self.phase == LANDING)
        soon = (self.phase == WAITING) & (self.departure <= t + SUBSCRIBE_AHEAD)
        live = np.flatnonzero(air | soon)
        self.table.listen(self.p[live], self.r_d, self._listen_regions(live))
        return self.table.heard(t)

    def _listen_regions(self, live: NDArray[np.intp]) -> tuple[FloatArray, FloatArray] | None:
        """The distinct listen regions of the current tubes of own ``live`` rows, as
        ``NeighbourTable.listen`` takes them; found again only when those rows or their legs
        change (a reroute keeps the current leg's tube)."""
        signature = (live.tobytes(), self.leg[live].tobytes())
        if signature != self._regions_signature:
            disks = [self._region_disk(tube) for tube in self.pilot.tubes(live)]
            found = list(dict.fromkeys((d[0][0], d[0][1], d[1]) for d in disks if d is not None))
            self._regions_signature = signature
            self._regions_now = (
                (np.array([d[:2] for d in found]), np.array([d[2] for d in found]))
                if found
                else None
            )
        return self._regions_now

    def _region_disk(self, tube: str) -> tuple[tuple[float, float], float] | None:
        """The junction rule's listen region of ``tube`` (centre, radius), if any (cached)."""
        if tube not in self._region_disks:
            got = None
            if self.pilot.geometry is not None:
                region = listen_region(self.pilot.geometry, tube)
                if region is not None:
                    got = ((float(region[0][0]), float(region[0][1])), float(region[1]))
            self._region_disks[tube] = got
        return self._region_disks[tube]

    def _arrivals(self, t: float) -> None:
        done = self.pilot.arrivals(self.p)
        completed = set(map(int, done.completed))
        # The quantiles of the loop's timings only in the host's last completion (and at
        # exit): computed for each UAV's, they made a step miss each time.
        busy = np.any((self.phase == WAITING) | (self.phase == FLYING))
        last = -1 if busy else max(completed, default=-1)
        for k, left in zip(map(int, done.arrived), map(int, done.left), strict=True):
            self._event(k, "arrived", t, p=self.p[k], leg=left)  # the leg it finished
            if k in completed:
                self.v_c[k] = 0.0
                info = self._summary(timings=k == last)
                self._event(k, "completed", t, p=self.p[k], info=info)
                self._declare_done(k)
            else:
                self._event(k, "leg", t, p=self.p[k])
        self.goodbyes.land(done.completed, time.time())

    # -- Zenoh -----------------------------------------------------------------------------

    def _in_listened_cells(self, rec: NDArray[Any]) -> NDArray[np.intp]:
        """Zenoh callback thread: the records of a batch in the cells our UAVs listen to
        (a batch cell holds many more), found on the array before any work per state."""
        listening = self._listening
        if listening is None:
            return np.arange(len(rec), dtype=np.intp)
        codes = _cell_codes(np.floor(rec["p"] / self.cell_side).astype(np.int64))
        at = np.minimum(np.searchsorted(listening, codes), listening.size - 1)
        return np.flatnonzero(listening[at] == codes)

    def _wanted_cells(self) -> set[tuple[int, int] | None]:
        """The cells within r_d of every UAV in the air or about to depart, and the junction
        rule's listen regions of their current tubes."""
        if not math.isfinite(self.r_d):
            return {None}
        wanted: set[tuple[int, int] | None] = set()
        soon = self.departure <= self.now() + SUBSCRIBE_AHEAD
        # Landing UAVs too: their goodbyes must come back, or the host would hold them.
        air = (self.phase == FLYING) | (self.phase == LANDING)
        live = np.flatnonzero(air | ((self.phase == WAITING) & soon))
        # Once per distinct cell and tube (``proto.cell_of``'s cells, on the array), and not
        # at all while no UAV changed cells, legs or phase.
        codes = np.unique(_cell_codes(np.floor(self.p[live] / self.cell_side).astype(np.int64)))
        signature = (codes.tobytes(), live.tobytes(), self.leg[live].tobytes())
        if signature == self._wanted_signature:
            return set(self._wanted)
        for code in codes.tolist():
            wanted |= self._cells_near(_cell_of_code(code))
        for tube in set(self.pilot.tubes(live)):
            wanted |= self._region(tube)
        self._wanted_signature, self._wanted = signature, frozenset(wanted)
        return wanted

    def _cells_near(self, cell: tuple[int, int]) -> frozenset[tuple[int, int]]:
        """Every cell within r_d of any point of ``cell`` (cached per cell)."""
        key = (cell, 0)
        got = self._cells_of.get(key)
        if got is None:
            side = self.cell_side
            centre = ((cell[0] + 0.5) * side, (cell[1] + 0.5) * side)
            got = frozenset(proto.cells_within(centre, self.r_d + side / math.sqrt(2), side))
            self._cells_of[key] = got
        return got

    def _region(self, tube: str) -> frozenset[tuple[int, int]]:
        got = self._region_cells.get(tube)
        if got is None:
            got = frozenset()
            if self.pilot.geometry is not None:
                region = listen_region(self.pilot.geometry, tube)
                if region is not None:
                    got = frozenset(proto.cells_within(region[0], region[1], self.cell_side))
            self._region_cells[tube] = got
        return got

    def _subscribe(self) -> None:
        """Subscribe to the wanted cells (new ones first), drop the others. Any origin: the
        host hears its own UAVs' states back like anyone else's."""
        assert self.session is not None
        fine = self._wanted_cells()
        cells = [c for c in fine if c is not None]
        if cells and len(cells) == len(fine):  # a batch's states outside these: not for us
            self._listening = np.sort(_cell_codes(np.array(cells, dtype=np.int64).reshape(-1, 2)))
        now = time.time()
        fresh = [c for c in cells if c not in self._listened
                 and now - self._asked.get(c, -math.inf) >= ASK_AGAIN_AFTER]  # fmt: skip
        self._listened = set(cells)
        for c in fresh:
            self._asked[c] = now
        if len(self._asked) > 100_000:  # bounded: forget the oldest
            self._asked = dict(sorted(self._asked.items(), key=lambda x: x[1])[-50_000:])
        if fresh:  # who hung there before we listened? (asynchronous, as an agent asks)
            self._ask_last(fresh)
        wanted: set[tuple[int, int] | None] = (
            {(c[0] // proto.BATCH_CELLS, c[1] // proto.BATCH_CELLS) for c in cells}
            if self.cfg.batch and len(cells) == len(fine)
            else fine
        )
        have = set(self._subs)
        if wanted == have:
            return
        fleet = self.cfg.fleet
        for cell in wanted - have:
            if self.cfg.batch:
                key = (
                    proto.batch_wildcard(fleet)
                    if cell is None
                    else proto.batch_cell_key(fleet, cell) + "/*"
                )
            else:
                key = (
                    proto.state_wildcard(fleet)
                    if cell is None
                    else proto.cell_key(fleet, cell) + "/*"
                )
            callback = self.gate.on_batch if self.cfg.batch else self.gate.on_state
            # Direct (not indirect): no Python thread per subscriber, the callback runs on
            # Zenoh's own receive thread (a host declares a few cells every step).
            self._subs[cell] = self.session.declare_subscriber(
                key, zenoh.handlers.Callback(callback, indirect=False)
            )
        for cell in have - wanted:
            self._subs.pop(cell).undeclare()

    def _ask_last(self, cells: list[tuple[int, int]]) -> None:
        """Ask the manager (``utm.fleet.wire.last_states``) for the last states of the UAVs in
        the air in each of ``cells`` (the circle around it), in our UAVs' names in turn (the
        manager's per-UAV answer budget, docs/protocol.md)."""
        assert self.session is not None
        side = self.cell_side
        for cx, cy in cells:
            centre = ((cx + 0.5) * side, (cy + 0.5) * side)
            asker = self.names[self._asks % len(self.names)]
            self._asks += 1
            ask_last(self.session, self.cfg.fleet, asker, centre, side / math.sqrt(2.0),
                     self.last.on_last)  # fmt: skip

    def _publish_rows(
        self, rows: NDArray[np.intp], t: float, p: FloatArray, v: FloatArray, xi: FloatArray,
        v_c: FloatArray, area: NDArray[np.intp],
    ) -> None:  # fmt: skip
        """The states of own ``rows`` now, as records (``protocol.RECORD``; their sequence
        numbers counted), sent by :meth:`_send`."""
        if rows.size == 0:
            return
        rec = np.zeros(rows.size, proto.RECORD)
        rec["uav"] = self._uav_bytes[rows]
        rec["seq"] = self.seq[rows]
        self.seq[rows] += 1
        rec["t"] = t
        rec["wall"] = time.time()
        rec["p"], rec["v"], rec["xi"], rec["v_c"] = p, v, xi, v_c
        rec["l"] = self.l[rows]
        rec["v_max"] = self.pilot.v_max[rows]
        rec["leg"] = named = self.pilot.named_legs(rows)  # a landing UAV's: its last
        rec["tube"] = self.pilot.encoded_tubes[rows, named]  # renewed by a detour
        rec["area"] = AREA_BYTES[area]
        self._outbox.append(rec)

    def _send(self) -> None:
        """Publish this step's states: one batch per batch cell (``protocol.BATCH_CELLS``
        state cells a side; DROP, express: as a single state), on publishers declared per
        cell and kept while used (a ``Session.put`` costs a host about 1 ms, a declared
        publisher's a quarter of that); or, with ``--single-states``, one JSON state per UAV
        on its own key."""
        assert self.session is not None
        self._sends += 1
        if not self._outbox:
            return
        rec = np.concatenate(self._outbox) if len(self._outbox) > 1 else self._outbox[0]
        self._outbox = []
        if self.flight_log is not None:
            self.flight_log.append(rec)  # as published (a writer thread writes it)
        fine = np.floor(rec["p"] / self.cell_side).astype(np.int64)
        if not self.cfg.batch:
            for n, state in enumerate(proto.StateRecords(self.cfg.name, rec).states()):
                self._put_single(self.own[state.uav], (int(fine[n, 0]), int(fine[n, 1])), state)
            return
        coarse = np.floor_divide(fine, proto.BATCH_CELLS)
        cells, which = np.unique(coarse, axis=0, return_inverse=True)
        which = which.reshape(-1)
        order = np.argsort(which, kind="stable")
        bounds = np.searchsorted(which[order], np.arange(len(cells) + 1))
        for c in range(len(cells)):
            cell = (int(cells[c, 0]), int(cells[c, 1]))
            held = self._batch_pubs.get(cell)
            if held is None:
                pub = self.session.declare_publisher(
                    proto.batch_key(self.cfg.fleet, cell, self.cfg.name),
                    encoding=proto.BATCH_ENCODING,
                    express=True,
                )
                held = self._batch_pubs[cell] = [pub, self._sends]
            held[1] = self._sends
            part = rec[order[bounds[c] : bounds[c + 1]]]
            for i in range(0, len(part), proto.MAX_BATCH):
                held[0].put(
                    proto.StateRecords(self.cfg.name, part[i : i + proto.MAX_BATCH]).encode()
                )
        if self._sends % PUBLISHER_IDLE_STEPS == 0:  # cells left a while ago
            for cell in [c for c, (_, last) in self._batch_pubs.items()
                         if self._sends - last >= PUBLISHER_IDLE_STEPS]:  # fmt: skip
                self._batch_pubs.pop(cell)[0].undeclare()

    def _put_single(self, k: int, cell: tuple[int, int], state: proto.State) -> None:
        """UAV k's state alone on its own key (JSON, as an agent's)."""
        assert self.session is not None
        held = self._state_pubs.get(k)
        if held is None:
            held = self._state_pubs[k] = CellPublisher(self.cfg.fleet, self.names[k])
        held.put(self.session, cell, proto.encode(state))

    def _goodbye(self, t: float) -> None:
        """This step's goodbyes of landed UAVs (``agents.goodbye``, as an agent's); a UAV
        done with them is DONE: its token goes."""
        for k in map(int, self.goodbyes.step(t, self._say_landed)):
            self.phase[k] = DONE
            token = self._tokens[k]
            if token is not None:
                token.undeclare()
                self._tokens[k] = None
            held = self._state_pubs.pop(k, None)
            if held is not None:
                held.undeclare()

    def _say_landed(self, t: float, rows: NDArray[np.intp]) -> None:
        """The landed states of ``rows`` at t (``v_c = 0``), sent with this step's."""
        xi = filtered_position(self.p[rows], self.v[rows], self.l[rows])
        landed = np.full(rows.size, AREA_CODES[LANDED], dtype=np.intp)
        self._publish_rows(rows, t, self.p[rows], self.v[rows], xi, np.zeros((rows.size, 2)),
                           landed)  # fmt: skip

    def _say_and_send(self, t: float, rows: NDArray[np.intp]) -> None:
        """:meth:`_say_landed`, sent at once (after the control loop)."""
        self._say_landed(t, rows)
        self._send()

    def _declare_done(self, k: int) -> None:
        """UAV k landed for good: its ``done`` token, declared before its ``alive`` token
        goes, tells neighbours that miss its goodbye states not to hold it (as an agent)."""
        if k not in self._done and self.session is not None:
            key = proto.done_key(self.cfg.fleet, self.names[k])
            self._done[k] = self.session.liveliness().declare_token(key)

    def _event(
        self,
        k: int,
        kind: str,
        t: float,
        *,
        p: FloatArray | None = None,
        info: dict[str, Any] | None = None,
        leg: int | None = None,
    ) -> None:
        """Queue UAV k's event (on its current leg, or ``leg``)."""
        where = self.p[k] if p is None else p
        if leg is None:
            started = self.phase[k] != WAITING
            leg = int(self.pilot.named_legs(np.array([k]))[0]) if started else -1
        event = uav_event(self.names[k], kind, t, leg, self.tube_ids[k], where, info)
        self._events[k].pending.append(event)

    def _flush(self, timeout: float) -> None:
        """Send queued events (BLOCK) of the UAVs whose event key someone listens to (waiting
        up to ``timeout`` s in all for listeners)."""
        deadline = time.time() + timeout
        for events in self._events:
            if events.pending:
                events.flush(max(0.0, deadline - time.time()))

    def _summary(self, timings: bool = True) -> dict[str, Any]:
        """The host's loop statistics (``LoopStats.summary``), for all its UAVs."""
        info = self.stats.summary(self.inbox, self.table, self.rejections, timings)
        if self.flight_log is not None:
            log = self.flight_log
            info["flight_log"] = {"written": log.written, "dropped": log.dropped,
                                  "failed": log.failed}  # fmt: skip
        info["host"] = self.cfg.name
        info["host_uavs"] = len(self.names)
        return info


def _cell_codes(cells: NDArray[np.int64]) -> NDArray[np.int64]:
    """One integer per cell ``(cx, cy)`` (|cx|, |cy| < 2**31), for ``numpy.isin``."""
    return cells[:, 0] * (1 << 32) + cells[:, 1]


def _cell_of_code(code: int) -> tuple[int, int]:
    """The cell of one of :func:`_cell_codes`' integers."""
    cy = (code + (1 << 31)) % (1 << 32) - (1 << 31)
    return (code - cy) >> 32, cy


_AREAS = [Area(i).label for i in range(len(Area))] + [LANDED]
AREA_CODES = {label: i for i, label in enumerate(_AREAS)}
"""Area label -> code: ``Area``'s, then ``landed``."""
AREA_BYTES = np.array([label.encode() for label in _AREAS], dtype="S16")
"""Code -> the label as a record holds it."""


# -- command line ---------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    """The host's argument parser (``python -m agents.host --help``)."""
    ap = argparse.ArgumentParser(
        prog="python -m agents.host",
        description="Fly several UAVs of a scenario in one process, each on the fleet protocol.",
    )
    ap.add_argument("name", help="host name (its certificate's CN; letters, digits, _ . -)")
    ap.add_argument("--scenario", type=Path, required=True, help="scenario YAML")
    ap.add_argument(
        "--indices", required=True, help="0-based indices of its UAVs in the scenario: I,J,..."
    )
    ap.add_argument("--fleet", default="utm", help="fleet name (utm)")
    ap.add_argument("--connect", action="append", metavar="ENDPOINT", help="repeatable")
    ap.add_argument("--mode", choices=("peer", "client"), default="peer")
    ap.add_argument("--credentials", type=Path, metavar="DIR", help="mutual TLS as host NAME")
    ap.add_argument("--epoch", type=float, help="Unix time of scenario t = 0 (default: now)")
    ap.add_argument("--speedup", type=float, default=1.0)
    ap.add_argument("--drop-rate", type=float, default=0.0)
    ap.add_argument("--delay-ms", type=float, default=0.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--time-limit", type=float)
    ap.add_argument("--lease", type=float, default=DEFAULT_LEASE)
    ap.add_argument("--cell-size", type=float, help="state cell side, m (default: r_d)")
    ap.add_argument(
        "--single-states",
        action="store_true",
        help="one state message per UAV on its own key (as agents), not a batch per cell",
    )
    ap.add_argument("--no-junction-rule", action="store_true")
    ap.add_argument(
        "--detour-after",
        type=float,
        default=DETOUR_AFTER_S,
        metavar="S",
        help=f"held for room S s: take another exit ({DETOUR_AFTER_S:g}; 0: never), as utm sim",
    )
    ap.add_argument("--local-route", action="store_true", help="do not ask the route service")
    ap.add_argument("--exit-with-parent", type=int, metavar="PID")
    ap.add_argument("--print-stats", action="store_true", help="print loop statistics at exit")
    ap.add_argument("--flight-log", type=Path, metavar="FILE",
                    help="append every state published to FILE (an onboard log)")  # fmt: skip
    return ap


def config_from_args(args: argparse.Namespace) -> HostConfig:
    """The :class:`HostConfig` of a parsed command line (FleetError on bad values)."""
    try:
        indices = tuple(int(x) for x in args.indices.split(",") if x.strip())
    except ValueError:
        raise FleetError(f"--indices: expected I,J,... (integers), got {args.indices!r}") from None
    proto.check_name(args.name, "host name")
    proto.check_name(args.fleet, "fleet name")
    if not (args.speedup > 0 and math.isfinite(args.speedup)):
        raise FleetError(f"--speedup must be a finite number > 0, got {args.speedup}")
    if not 0.0 <= args.drop_rate <= 1.0:
        raise FleetError(f"--drop-rate must be in [0, 1], got {args.drop_rate}")
    if args.cell_size is not None and not (args.cell_size > 0 and math.isfinite(args.cell_size)):
        raise FleetError(f"--cell-size must be a finite number > 0, got {args.cell_size}")
    if not (args.delay_ms >= 0 and math.isfinite(args.delay_ms)):
        raise FleetError(f"--delay-ms must be a finite number >= 0, got {args.delay_ms}")
    if not (args.detour_after >= 0 and math.isfinite(args.detour_after)):
        raise FleetError(f"--detour-after must be a finite number >= 0, got {args.detour_after}")
    default = DEFAULT_ENDPOINT if args.credentials is not None else PLAIN_ENDPOINT
    return HostConfig(
        name=args.name,
        fleet=args.fleet,
        scenario=args.scenario,
        indices=indices,
        connect=tuple(args.connect or [default]),
        mode=args.mode,
        epoch=time.time() if args.epoch is None else args.epoch,
        speedup=args.speedup,
        drop_rate=args.drop_rate,
        delay=args.delay_ms / 1e3,
        seed=args.seed,
        time_limit=args.time_limit,
        lease=args.lease,
        security=(
            None
            if args.credentials is None
            else Security.load(args.credentials, args.name, args.fleet)
        ),
        junction_rule=not args.no_junction_rule,
        detour_after=args.detour_after,
        local_route=args.local_route,
        print_stats=bool(args.print_stats),
        flight_log=args.flight_log,
        cell_side=args.cell_size,
        batch=not args.single_states,
    )


def main(argv: Sequence[str] | None = None) -> int:
    """Run one host; the process exit code (see the module docstring)."""
    args = build_parser().parse_args(argv)
    signals = StopSignals(args.exit_with_parent)
    stop = signals.as_event(poll=0.02)
    with contextlib.suppress(ValueError, OSError):
        faulthandler.register(signal.SIGUSR1, all_threads=True)
    stall_on_signal(lambda: signals.requested)  # fault injection: --fault stall-agent:...
    try:
        config = config_from_args(args)
        host = Host(config, load_scenario(config.scenario), stop)
        return host.run()
    except UTMError as error:
        print(f"host {args.name}: {error}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    import os as _os

    if _os.environ.get("UTM_HOST_PROFILE"):
        import cProfile

        prof = cProfile.Profile()
        code = prof.runcall(main)
        prof.dump_stats(_os.environ["UTM_HOST_PROFILE"] + f"/{_os.getpid()}.prof")
        sys.exit(code)
    sys.exit(main())


__all__ = ["Host", "HostConfig", "main"]
