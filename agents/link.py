"""An agent's Zenoh side: its session, what it hears, what it says (docs/protocol.md).

The pieces any fleet process needs, whether it flies one UAV or a host's many:

- :func:`open_session` opens the session as docs/protocol.md "Sessions" says;
- :class:`StateGate` is the state callback's checks (rate budget before decoding, the key's
  sender, plausibility) in front of the :class:`~utm.fleet.uav.neighbours.Inbox`;
- :class:`RejectionLog` counts refused states and thins them into ``rejected`` events;
- :class:`TokenNews` hands liveliness news from Zenoh's threads to the loop;
- :class:`LastStates` does the same with the manager's last states, checked;
- :func:`matched` tells whether a publisher has a subscriber.

:class:`AgentLink` puts them together for a one-UAV agent: subscriptions by cell, its state
and event publishers, its route query and the manager's last states.
"""

from __future__ import annotations

import itertools
import math
import threading
import time
import zlib
from collections.abc import Callable, Collection, Mapping, Sequence
from dataclasses import replace
from typing import Any

import numpy as np
import zenoh
from numpy.typing import ArrayLike, NDArray

from agents.config import HANDSHAKE_TIMEOUT, ROUTE_TIMEOUT, AgentConfig
from utm.errors import FleetError
from utm.fleet.uav.neighbours import Inbox
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.last_states import ask_last, plausible_last
from utm.fleet.wire.plausibility import (
    RATE_LIMITED,
    RECORD_REASONS,
    TOO_OLD,
    Bounds,
    Rejections,
    SenderBudget,
    check_records,
    check_state,
)
from utm.fleet.wire.zenoh_config import Security, session_config

Vec = np.ndarray

MAX_LATENCIES = 1_000_000
"""Latency samples kept at most: a flood must not eat the memory."""


def open_session(
    mode: str, connect: tuple[str, ...], lease: float, security: Security | None
) -> zenoh.Session:
    """A fleet member's session: ``peer`` (listening on loopback, any free port) or
    ``client``, connected to ``connect``, mutual TLS with ``security``; FleetError if Zenoh
    cannot open it."""
    own = "tls/127.0.0.1:0" if security is not None else "tcp/127.0.0.1:0"
    conf = session_config(
        "peer" if mode == "peer" else "client",
        listen=[own] if mode == "peer" else [],
        connect=connect,
        lease=lease,
        security=security,
    )
    try:
        return zenoh.open(conf)
    except zenoh.ZError as error:
        raise FleetError(f"cannot open a Zenoh session to {', '.join(connect)}: {error}") from error


def matched(publisher: zenoh.Publisher | None) -> bool:
    """Someone subscribes to what ``publisher`` puts."""
    if publisher is None:
        return False
    # At run time a MatchingStatus with .matching (the 1.10 stub says bool).
    status = publisher.matching_status
    return bool(getattr(status, "matching", status))


class RejectionLog:
    """Refused states: all counted (:class:`~utm.fleet.wire.plausibility.Rejections`), a thinned
    few kept for the loop to publish as ``rejected`` events (Zenoh threads add, the loop
    drains)."""

    def __init__(self) -> None:
        self.rejections = Rejections()
        self._infos: list[dict[str, Any]] = []
        self._lock = threading.Lock()

    def add(self, sender: str, reason: str, t: float | None) -> None:
        n = self.rejections.add(sender, reason)
        # A state that is merely late is ordinary under load (it would have expired anyway):
        # counted, not published.
        if n is not None and reason != TOO_OLD:
            info = {"reason": reason, "sender": sender[: proto.MAX_NAME], "count": n, "t_msg": t}
            with self._lock:
                if len(self._infos) < 100:  # bounded even if the loop is stalled
                    self._infos.append(info)

    def drain(self) -> list[dict[str, Any]]:
        """The ``info`` of each ``rejected`` event to publish, since the last call."""
        with self._lock:
            infos, self._infos = self._infos, []
        return infos


class TokenNews:
    """``alive`` and ``done`` tokens that came or went, from Zenoh's threads to the loop.

    Parameters
    ----------
    fleet : str
    skip : str or None
        A UAV whose tokens are not news (an agent's own).
    """

    def __init__(self, fleet: str, skip: str | None = None) -> None:
        self.fleet = fleet
        self.skip = skip
        self._news: list[tuple[str, str, bool]] = []
        self._lock = threading.Lock()

    def on_token(self, sample: zenoh.Sample) -> None:
        """Zenoh callback thread: a liveliness sample."""
        try:
            kind, uav = proto.token_of_key(self.fleet, str(sample.key_expr))
        except FleetError:
            return
        if uav == self.skip:
            return
        with self._lock:
            if len(self._news) < 100_000:  # bounded even if the loop is stalled
                self._news.append((kind, uav, sample.kind == zenoh.SampleKind.PUT))

    def drain(self) -> list[tuple[str, str, bool]]:
        """``(kind, uav, present)`` of each change since the last call, in order."""
        with self._lock:
            news, self._news = self._news, []
        return news


class StateGate:
    """The checks every received state passes, on Zenoh's callback thread, before it reaches
    the inbox: the sender's rate budget (before decoding: a flood under one key costs a dict
    look-up each), the key's sender, then plausibility against ``bounds``.

    Parameters
    ----------
    epoch, speedup : float
        The run's clock (scenario time of a state's arrival).
    inbox : Inbox
    budget : SenderBudget
    log : RejectionLog
    latency : list of float
        Wall s from publishing to arrival of each accepted state, appended here.
    own : collection of str
        UAVs of this process: their states come back at once, so no latency is counted.
    batch_budget : SenderBudget, optional
        Each host's budget of batches (:meth:`on_batch`), spent before decoding.
    members : mapping of str to collection of str, optional
        The fleet's hosts and their UAVs (a batch holds only its host's); None: not known.
    """

    def __init__(
        self,
        epoch: float,
        speedup: float,
        inbox: Inbox,
        budget: SenderBudget,
        log: RejectionLog,
        latency: list[float],
        own: frozenset[str] | set[str] | dict[str, int] = frozenset(),
        batch_budget: SenderBudget | None = None,
        members: Mapping[str, Collection[str]] | None = None,
    ) -> None:
        self.epoch = epoch
        self.speedup = speedup
        self.inbox = inbox
        self.budget = budget
        self.log = log
        self.latency = latency
        self.own = own
        self.batch_budget = batch_budget
        self.members = members
        self.bounds: Bounds | None = None  # None: not checked (no route known yet)
        # Which of a batch's records to take (e.g. those in the cells listened to); None: all.
        self.select: Callable[[NDArray[Any]], NDArray[np.intp]] | None = None

    def on_state(self, sample: zenoh.Sample) -> None:
        """Zenoh callback thread: one State on its own key."""
        wall = time.time()
        t_now = (wall - self.epoch) * self.speedup
        key = str(sample.key_expr)
        sender = proto.uav_of_key(key)
        if not self.budget.take(sender, wall):
            self.log.add(sender, RATE_LIMITED, None)
            return
        try:
            state = proto.State.decode(sample.payload.to_bytes())
            proto.check_sender(state.uav, key)
        except FleetError:
            self.inbox.malformed()
            self.log.add(sender, "malformed", None)
            return
        self.take(state, wall, t_now)

    def on_batch(self, sample: zenoh.Sample) -> None:
        """Zenoh callback thread: a host's batch (docs/protocol.md, "Batches"): the host's
        budget before decoding, every state one of its UAVs, then the records
        :attr:`select` keeps, each as if it came alone (:meth:`take_records`)."""
        wall = time.time()
        t_now = (wall - self.epoch) * self.speedup
        key = str(sample.key_expr)
        host = proto.uav_of_key(key)
        if self.batch_budget is not None and not self.batch_budget.take(host, wall):
            self.log.add(host, RATE_LIMITED, None)
            return
        try:
            batch = proto.StateRecords.decode(sample.payload.to_bytes())
            proto.check_batch_sender(batch, key, self.members)
        except FleetError:
            self.inbox.malformed()
            self.log.add(host, "malformed", None)
            return
        rows = None if self.select is None else self.select(batch.rec)
        self.take_records(batch, rows, wall, t_now)

    def take_records(
        self, batch: proto.StateRecords, rows: NDArray[np.intp] | None, wall: float, t_now: float
    ) -> None:
        """Records ``rows`` of a checked batch (None: all): each UAV's budget, the checks of
        :meth:`take` on the arrays (``check_records``), then the plausible ones into the inbox
        as State objects."""
        rec = batch.rec if rows is None else batch.rec[rows]
        uavs = list(map(bytes.decode, rec["uav"].tolist()))
        fine = np.asarray(self.budget.take_each(uavs, wall), dtype=bool)
        for n in np.flatnonzero(~fine).tolist():
            self.log.add(uavs[n], RATE_LIMITED, None)
        keep = np.flatnonzero(fine)
        if self.bounds is not None:
            codes = check_records(rec[keep], t_now, self.bounds)
            for n in np.flatnonzero(codes >= 0).tolist():
                self.log.add(uavs[keep[n]], RECORD_REASONS[codes[n]], float(rec["t"][keep[n]]))
            keep = keep[codes < 0]
        states = proto.StateRecords(batch.host, rec).states(keep)
        room = MAX_LATENCIES - len(self.latency)
        if room > 0:
            others = [n for n, s in enumerate(states) if s.uav not in self.own]
            self.latency += (wall - rec["wall"][keep[others]]).tolist()[:room]
        self.inbox.put_many(states, t_now, wall)  # one lock and one queue item a batch

    def take(self, state: proto.State, wall: float, t_now: float) -> None:
        """A decoded state from its rightful sender: plausible, then into the inbox."""
        reason = None if self.bounds is None else check_state(state, t_now, self.bounds)
        if reason is not None:
            self.log.add(state.uav, reason, state.t)
            return
        if state.uav not in self.own and len(self.latency) < MAX_LATENCIES:
            self.latency.append(wall - state.wall)
        self.inbox.put(state, t_now, wall)


class LastStates:
    """The manager's last states (``utm.fleet.wire.last_states``), from Zenoh's threads to the
    loop, checked like any state against the gate's bounds (their age apart).

    Parameters
    ----------
    gate : StateGate
        Its clock, bounds and rejection log.
    own : collection of str
        UAVs of this process: the manager's word on them is not news.
    """

    def __init__(self, gate: StateGate, own: frozenset[str] | set[str] | dict[str, int]) -> None:
        self.gate = gate
        self.own = own
        self._states: list[proto.State] = []
        self._lock = threading.Lock()

    def on_last(self, states: list[proto.State] | None) -> None:
        """Zenoh callback thread: the manager's answer (None: it could not be read)."""
        gate = self.gate
        if states is None:
            gate.log.add("manager", "malformed", None)
            return
        now = (time.time() - gate.epoch) * gate.speedup
        fine = plausible_last(states, self.own, now, gate.bounds)
        with self._lock:
            self._states.extend(fine)

    def take(self) -> list[proto.State]:
        """The states received since the last call."""
        with self._lock:
            states, self._states = self._states, []
        return states


def uav_event(
    uav: str,
    kind: str,
    t: float,
    leg: int,
    tubes: Sequence[str],
    where: ArrayLike,
    info: Mapping[str, Any] | None = None,
) -> proto.Event:
    """UAV ``uav``'s event ``kind`` at t on leg ``leg`` of its route ``tubes`` (tube ids; -1:
    before departure, no tube), at position ``where``: an agent's and a host's."""
    tube = tubes[leg] if 0 <= leg < len(tubes) else None
    x, y = np.asarray(where, dtype=float).reshape(2)
    return proto.Event(uav=uav, kind=kind, t=t, wall=time.time(), leg=leg, tube=tube,
                       p=(float(x), float(y)), info=dict(info or {}))  # fmt: skip


class EventQueue:
    """One UAV's events, queued and put (BLOCK) once someone listens to its event key, so
    that they survive a manager outage.

    Parameters
    ----------
    stop : threading.Event
        Set to give up waiting for a listener.
    """

    def __init__(self, stop: threading.Event) -> None:
        self.stop = stop
        self.publisher: zenoh.Publisher | None = None  # declared once the session is open
        self.pending: list[proto.Event] = []

    def wait_matching(self, timeout: float) -> bool:
        """Wait up to ``timeout`` wall s for a subscriber of the events."""
        deadline = time.time() + timeout
        while not matched(self.publisher):
            if time.time() >= deadline or self.stop.wait(0.01):
                return False
        return True

    def flush(self, timeout: float) -> None:
        """Put the queued events if someone listens (waiting up to ``timeout`` s for one)."""
        if not self.pending or not self.wait_matching(timeout):
            return
        assert self.publisher is not None
        for event in self.pending:
            self.publisher.put(proto.encode(event))
        self.pending.clear()


class CellPublisher:
    """A UAV's state publisher on the key of the cell it is in (DROP, express: a lost state
    is superseded one period later, docs/protocol.md), declared anew when it changes cell."""

    def __init__(self, fleet: str, uav: str) -> None:
        self.fleet, self.uav = fleet, uav
        self.cell: tuple[int, int] | None = None
        self.publisher: zenoh.Publisher | None = None

    def put(self, session: zenoh.Session, cell: tuple[int, int], payload: bytes) -> None:
        """Put ``payload`` on the state key of ``cell``."""
        if self.publisher is None or self.cell != cell:
            self.undeclare()
            self.publisher = session.declare_publisher(
                proto.state_key(self.fleet, cell, self.uav), encoding=proto.ENCODING, express=True
            )
            self.cell = cell
        self.publisher.put(payload)

    def heard(self) -> bool:
        """Someone (the manager, a neighbour) subscribes to the current state key."""
        return matched(self.publisher)

    def undeclare(self) -> None:
        if self.publisher is not None:
            self.publisher.undeclare()
        self.publisher = None


def one_answer(replies: Sequence[zenoh.Reply], who: str) -> zenoh.Reply | None:
    """The one answer among all the ``replies`` to one route request (None: none came).

    The access rules let only the manager answer. The same answer more than once is one
    answer (a query may reach the route queryable by two routes of a router mesh); answers
    that differ mean someone else answered too, so none is believed: FleetError (``who``:
    whose request, for the message). An agent and a host both read their replies here.
    """
    if len({_reply_bytes(r) for r in replies}) > 1:
        raise FleetError(
            f"{len(replies)} different answers to one route request of {who}: refusing them all"
        )
    return replies[0] if replies else None


def _reply_bytes(reply: zenoh.Reply) -> tuple[bool, bytes]:
    """A reply as compared by :func:`one_answer`: ok or error, and its payload."""
    if reply.ok is not None:
        return True, reply.ok.payload.to_bytes()
    assert reply.err is not None  # a reply is either ok or err
    return False, reply.err.payload.to_bytes()


def route_of_reply(reply: zenoh.Reply, who: str) -> tuple[proto.TubeSpec, ...] | None:
    """The route in one reply of the route service; None for an error reply that is not the
    service's refusal (Zenoh's own, a time-out of a busy manager: ask again); FleetError for
    a refusal (``who``: whose mission, for the message)."""
    if reply.ok is not None:
        return proto.RouteReply.decode(reply.ok.payload.to_bytes()).tubes
    err = reply.err
    assert err is not None  # a reply is either ok or err
    try:
        message = proto.ErrorReply.decode(err.payload.to_bytes()).message
    except FleetError:
        return None
    raise FleetError(f"the route service refused {who}: {message}")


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


class AgentLink:
    """A one-UAV agent's Zenoh entities and what they heard.

    Parameters
    ----------
    config : AgentConfig
    stop : threading.Event
        Set to give up waiting (route, listeners).
    latency : list of float
        Where the state latencies go (the loop's statistics).
    """

    def __init__(self, config: AgentConfig, stop: threading.Event, latency: list[float]) -> None:
        self.cfg = config
        self.stop = stop
        seed = (config.seed * 1_000_003 + zlib.crc32(config.uav.encode())) % 2**32
        self.inbox = Inbox(config.drop_rate, config.delay, seed)
        self.log = RejectionLog()
        self.tokens = TokenNews(config.fleet, skip=config.uav)
        self.gate = StateGate(
            config.epoch,
            config.speedup,
            self.inbox,
            SenderBudget.for_states(config.rate_hz, config.speedup),
            self.log,
            latency,
            own={config.uav},
        )
        self.last = LastStates(self.gate, {config.uav})  # the manager's, for the loop
        self.session: zenoh.Session | None = None
        self._alive: zenoh.LivelinessToken | None = None
        self._done: zenoh.LivelinessToken | None = None
        self._subs: dict[tuple[int, int] | str | None, zenoh.Subscriber] = {}
        self._state = CellPublisher(config.fleet, config.uav)
        self.events = EventQueue(stop)

    @property
    def rejections(self) -> Rejections:
        return self.log.rejections

    @property
    def bounds(self) -> Bounds | None:
        return self.gate.bounds

    @bounds.setter
    def bounds(self, bounds: Bounds | None) -> None:
        self.gate.bounds = bounds

    # -- session ---------------------------------------------------------------------------

    def open(self) -> None:
        """Open the session, declare the alive token, hear tokens, declare the event
        publisher and wait (a little) for the manager to listen to it."""
        cfg = self.cfg
        session = open_session(cfg.mode, cfg.connect, cfg.lease, cfg.security)
        self.session = session
        self._alive = session.liveliness().declare_token(proto.alive_key(cfg.fleet, cfg.uav))
        # Who is alive and who has landed for good (history: those already there).
        for key in (proto.alive_wildcard(cfg.fleet), proto.done_wildcard(cfg.fleet)):
            self._subs[key] = session.liveliness().declare_subscriber(
                key, self.tokens.on_token, history=True
            )
        self.events.publisher = session.declare_publisher(
            proto.event_key(cfg.fleet, cfg.uav),
            encoding=proto.ENCODING,
            congestion_control=zenoh.CongestionControl.BLOCK,
        )
        self.events.wait_matching(HANDSHAKE_TIMEOUT)

    def close(self) -> None:
        """Undeclare everything and close the session (whatever was opened)."""
        for sub in self._subs.values():
            sub.undeclare()
        self._subs.clear()
        for token in (self._done, self._alive):
            if token is not None:
                token.undeclare()
        self._done = self._alive = None
        if self.session is not None:
            self.session.close()

    # -- route -----------------------------------------------------------------------------

    def ask_route(self) -> tuple[proto.TubeSpec, ...]:
        """The route service's answer to our mission, retried until ROUTE_TIMEOUT."""
        assert self.session is not None and self.cfg.mission is not None
        request = proto.encode(replace(self.cfg.mission, uav=self.cfg.uav))
        key = proto.route_key(self.cfg.fleet, self.cfg.uav)  # the only one our ACL allows
        deadline = time.time() + ROUTE_TIMEOUT
        while time.time() < deadline and not self.stop.is_set():
            # Every answer is read (the query ends once each route queryable has replied):
            # one_answer believes none if they differ.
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
            answer = one_answer(replies, self.cfg.uav)
            if answer is not None:  # an error that is not a refusal: ask again, as a host
                route = route_of_reply(answer, "the mission")
                if route is not None:
                    return route
            self.stop.wait(0.2)
        if self.stop.is_set():
            return ()
        raise FleetError(
            f"no route service answered on {key} within {ROUTE_TIMEOUT:.0f} s "
            f"(is the manager running at {', '.join(self.cfg.connect)}?)"
        )

    # -- hearing ---------------------------------------------------------------------------

    def subscribe_around(self, p: Vec, region: tuple[Vec, float] | None) -> None:
        """Subscribe to the cells within r_d of ``p`` and, for the junction rule, those of
        ``region`` (the listen region of the current tube's junction), new ones first; drop
        the others."""
        assert self.session is not None
        cfg = self.cfg
        wanted: set[tuple[int, int] | None]
        if math.isfinite(cfg.r_d):
            wanted = set(proto.cells_within(p, cfg.r_d, cfg.cell_side))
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
                key, self.gate.on_state, allowed_origin=zenoh.Locality.REMOTE
            )
        for cell in cells - wanted:
            self._subs.pop(cell).undeclare()

    def _ask_last(self, p: Vec, radius: float | None) -> None:
        """Ask the manager for the last states of the UAVs in the air within ``radius`` of
        ``p`` (``utm.fleet.wire.last_states``); the answer comes to :attr:`last`."""
        assert self.session is not None
        centre = (float(p[0]), float(p[1]))
        ask_last(self.session, self.cfg.fleet, self.cfg.uav, centre, radius, self.last.on_last)

    # -- saying ----------------------------------------------------------------------------

    def publish_state(self, state: proto.State, p: Vec) -> None:
        """Put our state on the key of the cell of ``p`` (DROP: a lost state is superseded
        one period later, docs/protocol.md)."""
        assert self.session is not None
        self._state.put(self.session, proto.cell_of(p, self.cfg.cell_side), proto.encode(state))

    def state_heard(self) -> bool:
        """Someone (the manager, a neighbour) subscribes to our current state key."""
        return self._state.heard()

    def declare_done(self) -> None:
        """Landed for good: the ``done`` token, for neighbours that miss the goodbyes."""
        if self._done is None and self.session is not None:
            self._done = self.session.liveliness().declare_token(
                proto.done_key(self.cfg.fleet, self.cfg.uav)
            )

    @property
    def pending(self) -> list[proto.Event]:
        """Events not sent yet."""
        return self.events.pending

    def send_event(self, event: proto.Event) -> None:
        """Queue an event; it is sent at once if a subscriber is there, else when one is."""
        self.events.pending.append(event)
        self.events.flush(0.0)

    def flush(self, timeout: float) -> None:
        """Send queued events (BLOCK) once someone listens: events survive a manager outage."""
        self.events.flush(timeout)
