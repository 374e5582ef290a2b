"""The traffic manager: the fleet's Zenoh router, its route service, its monitor and its log.

Run as its own process (``utm serve SCENARIO`` or ``python -m utm.fleet.manager``), so that it
can be killed and restarted while the agents fly on. One :class:`Manager`:

- opens a Zenoh session in ``router`` mode listening on ``listen`` (default
  ``tcp/127.0.0.1:7447``): agents connect to it (docs/protocol.md, "Sessions");
- answers the route service ``utm/<fleet>/route`` from ``utm.routing`` on the scenario's
  airspace;
- subscribes to every state, event and liveliness token of the fleet, feeds them to a
  :class:`~utm.fleet.manager.monitor.Monitor` and logs them all with a
  :class:`~utm.fleet.manager.recorder.Recorder` (SQLite, committed every 0.2 s);
- checks conflicts ten times a second and publishes the live
  :class:`~utm.fleet.wire.protocol.FleetStatus` on ``utm/<fleet>/status`` once a second
  (congestion control BLOCK).

A restarted manager appends to the same log (the recorder marks the outage) and replays the
agents' events logged before, so that completed, stopped and lost UAVs keep their status.
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import math
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import zenoh

from utm.errors import FleetError, NoRouteError, ParameterError, UnknownNameError
from utm.fleet.manager import recorder
from utm.fleet.manager.monitor import STATUSES, Monitor
from utm.fleet.manager.recorder import EventRow, Recorder, StateRow
from utm.fleet.run import processes
from utm.fleet.wire import credentials, protocol
from utm.fleet.wire.credentials import MANAGER, MEMBERS_FILE
from utm.fleet.wire.plausibility import (
    RATE_LIMITED,
    RECORD_REASONS,
    Bounds,
    Rejections,
    SenderBudget,
    check_event,
    check_records,
    check_state,
)
from utm.fleet.wire.protocol import (
    ErrorReply,
    Event,
    FleetStatus,
    LastReply,
    LastRequest,
    RouteReply,
    RouteRequest,
    State,
    TubeSpec,
)
from utm.fleet.wire.zenoh_config import DEFAULT_ENDPOINT, Security, session_config
from utm.routing import CapacityModel, Mission
from utm.routing import route as find_route
from utm.routing.decision import Judgement, ReroutePolicy
from utm.routing.live import LiveTraffic, Seen
from utm.scenario import Scenario, load_scenario

CONFLICT_CHECK_PERIOD = 0.1
"""Wall seconds between conflict checks."""

STATUS_PERIOD = 1.0
"""Wall seconds between status messages."""

EVENTS_PER_SECOND, EVENT_BURST = 20.0, 200.0
"""Events a UAV may send per wall second on average, and at once (it sends a few a leg)."""

LATE_STATE_WALL = 2.0
"""Oldest state the manager logs, wall seconds behind now (agents allow only their neighbour
time-out; the log takes late states too, but none from the far past)."""


@dataclass(frozen=True, slots=True)
class ManagerConfig:
    """Everything a manager process is told.

    Attributes
    ----------
    scenario : Path
        Scenario file: its airspace backs the route service, its r_s defines conflicts, its
        UAV count is the ``n_uav`` of the status.
    log : Path
        SQLite log file (created, or appended to).
    listen : str
        Zenoh endpoint to listen on.
    fleet : str
        Fleet name (the ``<fleet>`` of every key).
    epoch : float or None
        Unix time of scenario time 0 (None: the manager's start).
    speedup : float
        Scenario seconds per wall second.
    meta : dict
        Extra run settings to store in the log's ``meta`` table.
    credentials : Path or None
        The fleet's credentials directory (utm.fleet.wire.credentials): the router speaks mutual
        TLS as ``manager`` and enforces the fleet's ACL. None: plain TCP on loopback only.
    connect : tuple of str
        Endpoints of routers run apart (``utm router``, docs/deployment.md): the manager is
        then a Zenoh client of one of them (the next one if it dies) instead of the fleet's
        router, and ``listen`` is not used. Empty: the manager is the router.
    """

    scenario: Path
    log: Path
    listen: str = DEFAULT_ENDPOINT
    fleet: str = "utm"
    epoch: float | None = None
    speedup: float = 1.0
    meta: dict[str, Any] | None = None
    credentials: Path | None = None
    connect: tuple[str, ...] = ()


def _bound_to_key(request: RouteRequest, key: str, fleet: str) -> RouteRequest:
    """A request on ``route/<uav>`` is that UAV's (the ACL lets only its certificate query
    there): its ``uav`` field must agree, or is filled in; on the plain key it is as sent."""
    plain = protocol.route_key(fleet)
    if key == plain or not key.startswith(plain + "/"):
        return request
    uav = key[len(plain) + 1 :]
    if request.uav is not None and request.uav != uav:
        raise FleetError(f"a route request on {uav!r}'s key names another UAV, {request.uav!r}")
    return dataclasses.replace(request, uav=uav)


def _reason(error: FleetError) -> str:
    """A short, bounded reason for a malformed message (the first clause of the error)."""
    return "malformed: " + str(error).split(":", 2)[-1].strip()[:120]


def _guarded(callback: Any) -> Any:
    """Wrap a Zenoh callback so that no input can raise out of it: an unexpected error is
    counted in ``received["callback_errors"]`` and the message dropped."""

    @functools.wraps(callback)
    def guarded(self: Manager, arg: Any) -> None:
        try:
            callback(self, arg)
        except Exception:  # the manager must outlive any message
            self.received["callback_errors"] += 1

    return guarded


class Manager:
    """A running traffic manager (see the module docstring). Use :func:`serve` to run one."""

    def __init__(self, config: ManagerConfig, scenario: Scenario) -> None:
        protocol.check_name(config.fleet, "fleet name")
        if not config.speedup > 0:
            raise FleetError(f"the speed-up must be positive, got {config.speedup}")
        self.config = config
        self.scenario = scenario
        self.epoch = config.epoch if config.epoch is not None else time.time()
        self.monitor = Monitor(scenario.params.r_s, scenario.airspace.tubes)
        self._lock = threading.Lock()
        # Route queries may come on several Zenoh threads at once; the plans they read and
        # keep (self.traffic) are one at a time.
        self._route_lock = threading.Lock()
        self.recorder = Recorder(config.log, listen=config.listen)
        self.received = {"states": 0, "events": 0, "malformed": 0, "routes": 0, "last": 0,
                         "rejected": 0, "callback_errors": 0}  # fmt: skip
        self.rejections = Rejections()
        # Per-sender budgets, checked before decoding: a flood under one key is cut to that
        # UAV's own rate and cannot starve the callbacks of everyone else's messages.
        self.state_budget = SenderBudget.for_states(1.0 / scenario.period, config.speedup)
        # Hosts (several UAVs a process) and their UAVs, from the fleet's credentials; a host
        # sends at most one batch per UAV a period. None: a plain fleet, nothing to check.
        self.hosts: dict[str, tuple[str, ...]] | None = None
        if config.credentials is not None and (config.credentials / MEMBERS_FILE).is_file():
            self.hosts = credentials.hosts(config.credentials)
        self._host_sets = (
            None if self.hosts is None else {h: frozenset(g) for h, g in self.hosts.items()}
        )
        largest = max([len(g) for g in (self.hosts or {}).values()] or [scenario.n_uav, 1])
        per_second = largest / scenario.period * config.speedup
        self.batch_budget = SenderBudget(2.0 * per_second, max(20.0, per_second))
        self.event_budget = SenderBudget(EVENTS_PER_SECOND, EVENT_BURST)
        self.last_budget = SenderBudget(EVENTS_PER_SECOND, EVENT_BURST)
        self._served: dict[str, set[str]] = {}  # tube ids served to each UAV that said its name
        self._mismatched: set[tuple[str, str]] = set()
        # weight "capacity": routes against the occupancy the states show (utm.routing.live)
        self.traffic = LiveTraffic(
            scenario.airspace, CapacityModel(scenario.params.r_s, scenario.params.r_a)
        )
        self.reroute_policy = ReroutePolicy()  # re-routes in flight (RouteRequest.rest)
        uavs = scenario.uavs
        self.bounds = Bounds.of_fleet(
            [TubeSpec.from_tube(t) for t in scenario.airspace.tubes.values()],
            [u.start for u in uavs],
            r_a=scenario.params.r_a,
            r_s=scenario.params.r_s,
            r_d=scenario.r_d,
            v_max=max((u.v_max for u in uavs), default=0.0),
            timeout=max(5 * scenario.period, LATE_STATE_WALL * config.speedup),
            period=scenario.period,
        )
        self._replay()
        self.recorder.set_meta(
            {
                "fleet": config.fleet,
                "scenario": str(config.scenario.resolve()),
                "n_uav": scenario.n_uav,
                "uavs": [u.name for u in scenario.uavs],
                "epoch_wall": self.epoch,
                "speedup": config.speedup,
                "control_period_s": scenario.period,
                "r_s": scenario.params.r_s,
                **(config.meta or {}),
            }
        )
        self._session: zenoh.Session | None = None
        self._publisher: zenoh.Publisher | None = None
        # The status publisher is put on by the loop and by Zenoh's liveliness callbacks,
        # and undeclared by close(): a publisher undeclared while another thread is in its
        # put raised "Already borrowed" (PyO3) at close under load.
        self._publisher_lock = threading.Lock()
        self._entities: list[Any] = []

    def scenario_time(self, wall: float) -> float:
        """Scenario time of Unix time ``wall``, s."""
        return (wall - self.epoch) * self.config.speedup

    # ------------------------------------------------------------------ lifecycle
    def _replay(self) -> None:
        """Feed the agents' events of earlier sessions of this log to the monitor."""
        db = recorder.connect(self.config.log, readonly=True)
        try:
            for row in recorder.read_events(db):
                if row.kind in protocol.EVENT_KINDS and row.uav is not None:
                    detail = dict(row.detail or {})
                    self.monitor.agent_event(
                        Event(
                            uav=row.uav,
                            kind=row.kind,
                            t=row.t or 0.0,
                            wall=row.wall,
                            leg=int(detail.get("leg", -1)),
                            tube=detail.get("tube"),
                            p=tuple(detail.get("p", (0.0, 0.0))),
                            info=detail.get("info", {}),
                        )
                    )
                elif row.kind == "agent_lost" and row.uav is not None:
                    self.monitor.mark_lost(row.uav)
        finally:
            db.close()

    def open(self) -> None:
        """Open the router session and declare the route service and the subscriptions.

        Raises
        ------
        FleetError
            If the endpoint cannot be listened on (port in use, malformed endpoint).
        """
        security = None
        if self.config.credentials is not None:
            security = Security.load(self.config.credentials, MANAGER, self.config.fleet)
        if self.config.connect:
            config = session_config("client", connect=self.config.connect, security=security)
        else:
            config = session_config("router", listen=[self.config.listen], security=security)
        try:
            session = zenoh.open(config)
        except zenoh.ZError as error:
            if self.config.connect:
                where = ", ".join(self.config.connect)
                raise FleetError(f"cannot connect to a router at {where}") from error
            text = str(error)
            reason = "port in use" if "in use" in text else text.split(" at /")[0]
            raise FleetError(f"cannot listen on {self.config.listen}: {reason}") from error
        self._session = session
        fleet = self.config.fleet
        self._entities = [
            session.declare_queryable(protocol.route_key(fleet), self._on_route),
            session.declare_queryable(protocol.route_key(fleet, "*"), self._on_route),
            session.declare_queryable(protocol.last_key(fleet), self._on_last),
            session.declare_subscriber(protocol.state_wildcard(fleet), self._on_state),
            session.declare_subscriber(protocol.batch_wildcard(fleet), self._on_batch),
            session.declare_subscriber(protocol.event_wildcard(fleet), self._on_event),
            session.liveliness().declare_subscriber(
                protocol.alive_wildcard(fleet), self._on_alive, history=True
            ),
        ]
        self._publisher = session.declare_publisher(
            protocol.status_key(fleet),
            encoding=zenoh.Encoding(protocol.ENCODING),
            congestion_control=zenoh.CongestionControl.BLOCK,
        )

    def run(self, stop: threading.Event) -> None:
        """Check conflicts and publish the status until ``stop`` is set."""
        next_status = time.monotonic()
        while not stop.wait(CONFLICT_CHECK_PERIOD):
            wall = time.time()
            try:
                with self._lock:
                    events = self.monitor.check_conflicts(wall)
                self._log_events(events)
                if time.monotonic() >= next_status:
                    self.publish_status()
                    next_status += STATUS_PERIOD
            except (ArithmeticError, ValueError, TypeError, KeyError, FleetError):
                # Input that got past the checks must not end the manager: count it, go on.
                self.received["callback_errors"] += 1

    def close(self, clean: bool = True) -> None:
        """Publish a last status, close the session and the log (idempotent).

        ``clean=False`` (the manager is dying of an error) leaves the log's session open-ended,
        so that the manager restarted on it records an outage, as after a crash.
        """
        if self._session is not None:
            try:
                self.publish_status()
                for entity in self._entities:
                    entity.undeclare()
                with self._publisher_lock:
                    publisher, self._publisher = self._publisher, None
                    if publisher is not None:
                        publisher.undeclare()
            finally:
                self._session.close()
                self._session = None
        self.recorder.set_meta(
            {
                "manager_received": dict(self.received),
                "manager_rejected": self.rejections.summary(),
                "log_rows_dropped": self.recorder.dropped,
            }
        )
        self.recorder.close(clean=clean)

    # ------------------------------------------------------------------ status
    def status(self) -> FleetStatus:
        """The live summary now."""
        wall = time.time()
        with self._lock:
            counts = self.monitor.counts()
        return FleetStatus(
            t=self.scenario_time(wall),
            wall=wall,
            n_uav=self.scenario.n_uav,
            waiting=counts["waiting"],
            flying=counts["flying"],
            completed=counts["completed"],
            lost=counts["lost"],
            stopped=counts["stopped"] + counts["failed"],
            conflicts=counts["conflicts"],
            conflicts_total=counts["conflicts_total"],
            nonconforming=counts["nonconforming"],
        )

    def publish_status(self) -> None:
        """Publish :meth:`status` on the status key (until close)."""
        payload = protocol.encode(self.status())
        with self._publisher_lock:
            if self._publisher is not None:
                self._publisher.put(payload)

    # ------------------------------------------------------------------ callbacks
    def _log_events(self, events: Sequence[EventRow]) -> None:
        for event in events:
            self.recorder.event(event)

    def _reject(self, wall: float, key: str, sender: str, reason: str) -> None:
        """Count a refused message; log it as ``message_rejected`` (thinned out)."""
        self.received["rejected"] += 1
        n = self.rejections.add(sender, reason)
        if n is not None:
            detail = {"reason": reason, "key": key[:200], "count": n}
            t = self.scenario_time(wall)
            self.recorder.event(EventRow(wall, "message_rejected", t, sender[:64], detail))

    @_guarded
    def _on_state(self, sample: zenoh.Sample) -> None:
        wall = time.time()
        key = str(sample.key_expr)
        if not self.state_budget.take(protocol.uav_of_key(key), wall):
            self._reject(wall, key, protocol.uav_of_key(key), RATE_LIMITED)
            return
        try:
            state = State.decode(sample.payload.to_bytes())
            protocol.check_sender(state.uav, key)
        except FleetError as error:
            self.received["malformed"] += 1
            self._reject(wall, key, protocol.uav_of_key(key), _reason(error))
            return
        self._take_state(wall, key, state)

    def _take_state(self, wall: float, key: str, state: State) -> None:
        """A decoded state: plausibility, route check, monitor, log."""
        row = self._checked_row(wall, key, state)
        if row is None:
            return
        with self._lock:
            events = self.monitor.state(row)
        self.recorder.state(row)
        self._log_events(events)

    def _checked_row(self, wall: float, key: str, state: State) -> StateRow | None:
        """The log row of a plausible state (its flown route checked), None if refused."""
        reason = check_state(state, self.scenario_time(wall), self.bounds)
        if reason is not None:
            self._reject(wall, key, state.uav, reason)
            return None
        self._check_flown_route(wall, state)
        self.received["states"] += 1
        return StateRow.from_state(state, wall)

    @_guarded
    def _on_batch(self, sample: zenoh.Sample) -> None:
        """A host's batch of states (docs/protocol.md, "Batches"): its host's budget before
        decoding, then each state as if it came alone (its UAV's budget, the checks of
        ``check_state``), checked on the batch's arrays (``check_records``) and logged
        without a State object per record."""
        wall = time.time()
        key = str(sample.key_expr)
        host = protocol.uav_of_key(key)
        if not self.batch_budget.take(host, wall):
            self._reject(wall, key, host, RATE_LIMITED)
            return
        try:
            batch = protocol.StateRecords.decode(sample.payload.to_bytes())
            protocol.check_batch_sender(batch, key, self._host_sets)
        except FleetError as error:
            self.received["malformed"] += 1
            self._reject(wall, key, host, _reason(error))
            return
        uavs = batch.uavs
        budget = self.state_budget.take_each(uavs, wall)
        keep = np.flatnonzero(budget)
        for n in np.flatnonzero(~np.asarray(budget, dtype=bool)).tolist():
            self._reject(wall, key, uavs[n], RATE_LIMITED)
        codes = check_records(batch.rec[keep], self.scenario_time(wall), self.bounds)
        for n in np.flatnonzero(codes >= 0).tolist():
            self._reject(wall, key, uavs[keep[n]], RECORD_REASONS[codes[n]])
        rows = StateRow.of_records(batch.rec[keep[codes < 0]], wall)
        for row in rows:
            self._check_flown_route(wall, row)
        self.received["states"] += len(rows)
        events: list[EventRow] = []
        with self._lock:  # once a batch, not once a state
            for row in rows:
                events += self.monitor.state(row)
        self.recorder.states(rows)
        self._log_events(events)

    def _check_flown_route(self, wall: float, state: State | StateRow) -> None:
        """Log ``route_mismatch`` (once per UAV and tube) when a UAV flies a tube that is not
        on any route the manager served it."""
        served = self._served.get(state.uav)
        key = (state.uav, state.tube)
        if served is None or state.tube in served or key in self._mismatched:
            return
        if len(self._mismatched) < 10_000:  # bounded
            self._mismatched.add(key)
            detail = {"tube": state.tube, "served": sorted(served), "leg": state.leg}
            t = self.scenario_time(wall)
            self.recorder.event(EventRow(wall, "route_mismatch", t, state.uav, detail))

    @_guarded
    def _on_event(self, sample: zenoh.Sample) -> None:
        wall = time.time()
        key = str(sample.key_expr)
        if not self.event_budget.take(protocol.uav_of_key(key), wall):
            self._reject(wall, key, protocol.uav_of_key(key), RATE_LIMITED)
            return
        try:
            event = Event.decode(sample.payload.to_bytes())
            protocol.check_sender(event.uav, key)
        except FleetError as error:
            self.received["malformed"] += 1
            self._reject(wall, key, protocol.uav_of_key(key), _reason(error))
            return
        reason = check_event(event, self.scenario_time(wall), self.bounds)
        if reason is not None:
            self._reject(wall, key, event.uav, reason)
            return
        self.received["events"] += 1
        with self._lock:
            derived = self.monitor.agent_event(event)
        detail = {"leg": event.leg, "tube": event.tube, "p": list(event.p), "info": event.info}
        self.recorder.event(
            EventRow(wall=event.wall, kind=event.kind, t=event.t, uav=event.uav, detail=detail)
        )
        self._log_events(derived)

    @_guarded
    def _on_alive(self, sample: zenoh.Sample) -> None:
        wall = time.time()
        try:
            uav = protocol.uav_of_alive_key(self.config.fleet, str(sample.key_expr))
        except FleetError:
            self.received["malformed"] += 1
            return
        with self._lock:
            if sample.kind == zenoh.SampleKind.PUT:
                events = self.monitor.appeared(uav, wall)
            else:
                events = self.monitor.vanished(uav, wall)
        t = self.scenario_time(wall)
        self._log_events([EventRow(e.wall, e.kind, t, e.uav, e.detail) for e in events])
        if events:
            self.publish_status()  # losses and arrivals of agents are news: say it now

    @_guarded
    def _on_route(self, query: zenoh.Query) -> None:
        wall = time.time()
        self.received["routes"] += 1
        payload = query.payload
        try:
            request = RouteRequest.decode(payload.to_bytes() if payload is not None else b"")
            request = _bound_to_key(request, str(query.key_expr), self.config.fleet)
            with self._route_lock:
                answer, tubes, judged = self._answer(request)
        except (FleetError, NoRouteError, UnknownNameError, ParameterError) as error:
            reply = ErrorReply(type(error).__name__, str(error))
            query.reply_err(protocol.encode(reply), encoding=zenoh.Encoding(protocol.ENCODING))
            self.recorder.event(
                EventRow(wall, "route_refused", self.scenario_time(wall), None, reply.to_dict())
            )
            return
        query.reply(
            query.key_expr, protocol.encode(answer), encoding=zenoh.Encoding(protocol.ENCODING)
        )
        if request.uav is not None and protocol.is_name(request.uav) and len(self._served) < 10_000:
            # A union: a request in another's name can only widen what that UAV may fly.
            with self._route_lock:  # Manager.reroute reads it
                self._served.setdefault(request.uav, set()).update(t.id for t in tubes)
        detail: dict[str, Any] = {"request": request.to_dict(), "tubes": [t.id for t in tubes]}
        if judged is not None:  # a re-route: what the rule saw
            detail.update(expected_s=judged.new_s if judged.taken else judged.old_s,
                          rest_expected_s=judged.old_s, saturated=judged.saturated,
                          rerouted=judged.taken, congestion=judged.congestion)  # fmt: skip
        self.recorder.event(EventRow(wall, "route_served", self.scenario_time(wall), None, detail))

    @_guarded
    def _on_last(self, query: zenoh.Query) -> None:
        """A UAV asks for the last states near it (``last/<uav>``: the ACL lets only that
        UAV's certificate ask there): those of :meth:`Monitor.in_air`, nearest first; or of
        the UAVs it names (:meth:`Monitor.last_of`)."""
        wall = time.time()
        key = str(query.key_expr)
        asker = protocol.uav_of_key(key)
        if not self.last_budget.take(asker, wall):
            self._reject(wall, key, asker, RATE_LIMITED)
            return
        payload = query.payload
        try:
            request = LastRequest.decode(payload.to_bytes() if payload is not None else b"")
        except FleetError as error:
            self._reject(wall, key, asker, _reason(error))
            reply = ErrorReply(type(error).__name__, str(error))
            query.reply_err(protocol.encode(reply), encoding=zenoh.Encoding(protocol.ENCODING))
            return
        self.received["last"] += 1
        if request.uavs is not None:  # by name: a silent neighbour's newest word
            with self._lock:
                rows, down = self.monitor.last_of(request.uavs)
            answer = LastReply(tuple(r.to_state() for r in rows), tuple(down))
            query.reply(query.key_expr, protocol.encode(answer),
                        encoding=zenoh.Encoding(protocol.ENCODING))  # fmt: skip
            return
        with self._lock:
            rows = self.monitor.in_air()
        cx, cy = request.centre
        far = [math.hypot(r.px - cx, r.py - cy) for r in rows]
        near = sorted(
            (d, k) for k, d in enumerate(far) if request.radius is None or d <= request.radius
        )
        states = tuple(rows[k].to_state() for _, k in near[: protocol.MAX_LAST_STATES])
        query.reply(
            query.key_expr,
            protocol.encode(LastReply(states)),
            encoding=zenoh.Encoding(protocol.ENCODING),
        )

    def _answer(self, request: RouteRequest) -> tuple[RouteReply, list[Any], Judgement | None]:
        """The reply to a route request, its tubes, and for a re-route the rule's judgement."""
        if request.rest is None:
            tubes = self.route(request)
            return RouteReply(tuple(TubeSpec.from_tube(t) for t in tubes)), tubes, None
        judged = self.reroute(request)
        specs = tuple(TubeSpec.from_tube(t) for t in judged.rest)
        expected = judged.new_s if judged.taken else judged.old_s
        return RouteReply(specs, expected, judged.old_s), judged.rest, judged

    def reroute(self, request: RouteRequest) -> Judgement:
        """A UAV in flight asks whether to keep the rest of its route (``request.rest``,
        from node ``origin`` to ``destination``): the rule of ``utm sim --reroute`` against
        the occupancy now (``LiveTraffic.reroute``).

        Raises
        ------
        FleetError
            The request names no UAV, or its rest is not a route from ``origin`` to
            ``destination``, or not one the service served that UAV.
        UnknownNameError, NoRouteError, ParameterError
            From ``utm.routing``.
        """
        assert request.rest is not None and request.destination is not None
        uav = request.uav
        if uav is None or not protocol.is_name(uav):
            raise FleetError("a re-route request must name its UAV ('uav')")
        rest = self.route(RouteRequest(tubes=request.rest))
        if rest[0].from_node != request.origin or rest[-1].to_node != request.destination:
            raise FleetError(
                f"a re-route's rest must lead from {request.origin!r} to {request.destination!r}"
            )
        served = self._served.get(uav)
        if served is not None and not served.issuperset(request.rest):
            raise FleetError(f"a re-route's rest must be a route served to {uav!r}")
        now = self.scenario_time(time.time())
        with self._lock:
            rows = self.monitor.latest_states(now)
            finished = self.monitor.finished()
        spec = next((u for u in self.scenario.uavs if u.name == uav), None)
        speed = spec.v_max if spec is not None else max(u.v_max for u in self.scenario.uavs)
        # When it reaches the node: as it says (not in the past), else from its latest state.
        at = None if request.at is None else max(now, request.at)
        return self.traffic.reroute(uav, rest, request.destination, speed, now, _seen(rows),
                                    self.reroute_policy, finished, at)  # fmt: skip

    def route(self, request: RouteRequest) -> list[Any]:
        """The tubes of a route request on the scenario's airspace.

        Raises
        ------
        UnknownNameError, NoRouteError, ParameterError
            From ``utm.routing`` or for an unknown tube id.
        FleetError
            If explicit tubes do not join end to start.
        """
        airspace = self.scenario.airspace
        if request.tubes is None:
            assert request.origin is not None and request.destination is not None
            if request.weight == "capacity":
                return self._capacity_route(request.origin, request.destination, request.uav)
            return find_route(airspace, request.origin, request.destination, request.weight)
        tubes = [airspace.tube(t) for t in request.tubes]
        for a, b in itertools.pairwise(tubes):
            if a.to_node != b.from_node:
                raise FleetError(f"tube {b.id!r} does not start where tube {a.id!r} ends")
        spec = next((u for u in self.scenario.uavs if u.name == request.uav), None)
        if spec is not None:  # its plan, so that capacity routes and re-routes see it
            now = self.scenario_time(time.time())
            self.traffic.remember(
                spec.name, self.traffic.planned(tubes, max(now, spec.departure), spec.v_max)
            )
        return tubes

    def _capacity_route(self, origin: str, destination: str, uav: str | None) -> list[Any]:
        """The route against the tube occupancy now: the UAVs heard recently and the plans
        served before (``utm.routing.live``); a scenario UAV departs at its departure time."""
        now = self.scenario_time(time.time())
        with self._lock:
            rows = self.monitor.latest_states(now)
            finished = self.monitor.finished()
        seen = _seen(rows)
        spec = next((u for u in self.scenario.uavs if u.name == uav), None)
        speed = spec.v_max if spec is not None else max(u.v_max for u in self.scenario.uavs)
        departure = max(now, spec.departure) if spec is not None else now
        name = uav if uav is not None and protocol.is_name(uav) else None
        planned = self.traffic.route(
            Mission(origin, destination, departure, speed), now, seen, finished, uav=name
        )
        return list(planned.tubes)


def _seen(rows: Sequence[StateRow]) -> list[Seen]:
    """The traffic the route service sees in the latest states (``utm.routing.live``)."""
    return [Seen(r.uav, r.tube, (r.px, r.py), r.v_max, math.hypot(r.vx, r.vy)) for r in rows]


def serve(
    config: ManagerConfig,
    stop: threading.Event,
    *,
    ready_fd: int | None = None,
    go_fd: int | None = None,
) -> Manager | None:
    """Run a manager until ``stop`` is set; returns it (closed) for inspection.

    Parameters
    ----------
    config : ManagerConfig
    stop : threading.Event
        Set it (e.g. from a signal handler) to stop.
    ready_fd : int, optional
        Write end of the runner's ready pipe (``utm.fleet.run.processes``): told ``ready`` once
        the router listens and every declaration is made; a parent process waits for it.
    go_fd : int, optional
        Hot standby: load everything, say ``waiting`` on ``ready_fd`` (so the runner can time
        how long this machine takes to start a process), then wait for the go line on this
        pipe before opening the log and listening. A runner keeps one standby so that a dead
        manager is replaced in a fraction of a second instead of the seconds a fresh
        interpreter takes to start. If the go line holds a number, it is the epoch (the
        runner fixes the first epoch only once it knows that time). Returns None if ``stop``
        is set, or the runner goes, while waiting.

    Raises
    ------
    ScenarioError, AirspaceError
        The scenario cannot be loaded.
    FleetError
        The endpoint cannot be listened on, the log cannot be opened, or a standby started
        without an epoch got a go line without one.
    """
    scenario = load_scenario(config.scenario)
    if go_fd is not None:
        processes.tell(ready_fd, processes.WAITING)
        text = processes.wait_for_go(go_fd, lambda timeout: stop.wait(timeout))
        if text is None:
            return None
        if text or config.epoch is None:
            try:
                config = dataclasses.replace(config, epoch=float(text))
            except ValueError:
                raise FleetError(f"the go line is not an epoch: {text!r}") from None
    manager = Manager(config, scenario)
    try:
        manager.open()
        processes.signal_ready(ready_fd)
        processes.freeze_loaded()  # scenario, airspace, route service: they live to the end
        manager.run(stop)
    except Exception:
        manager.close(clean=False)  # a crash, even a caught one, is an outage in the log
        raise
    manager.close()
    return manager


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m utm.fleet.manager``: ``utm serve`` alone (``utm.cli.fleet_commands``), the
    way ``utm run`` starts its managers (with the hidden runner options --ready-fd, --go-fd,
    --exit-with-parent); the exit code."""
    from utm.cli.fleet_commands import run_serve

    return run_serve(argv)


__all__ = ["STATUSES", "Manager", "ManagerConfig", "main", "serve"]
