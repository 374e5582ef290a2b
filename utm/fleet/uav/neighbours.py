"""What an agent knows of its neighbours: received states, fault injection, and expiry.

Two pieces, split by thread. :class:`Inbox` is fed from Zenoh's callback threads; it applies the
injected faults (seeded message loss and delay, docs/agents.md) and hands states over to the
control loop when they are due. :class:`NeighbourTable` belongs to the control loop alone: it
keeps the latest state per sender, and takes a sender from which nothing has arrived for the
time-out to be silent (held or forgotten), all in scenario time.
"""

from __future__ import annotations

import heapq
import itertools
import math
import threading
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from utm.control.remedy import heard_now, heard_reach
from utm.errors import FleetError
from utm.fleet.wire.plausibility import oldest_age
from utm.fleet.wire.protocol import LANDED, State

DEFAULT_TIMEOUT_PERIODS = 5
"""Default neighbour time-out in control periods (docs/protocol.md, "Neighbour time-out")."""

ASK_BACKOFF = 8
"""A silent neighbour the manager had no news of is asked about again after twice the
interval, up to this many times ``ask_every`` (:meth:`NeighbourTable.no_news`): when a host
stalls, its neighbours' tables hold all its UAVs silent, and the manager, which hears it no
more than they do, has nothing newer to say about any of them."""

LAG_MEMORY_TIMEOUTS = 4
"""A sender's lag (:meth:`NeighbourTable.lag`) is the largest of its states' over this many
time-outs (1 s at 20 Hz): a host's step times vary from one step to the next."""


@dataclass
class InboxCounts:
    """What happened to received state messages.

    Attributes
    ----------
    received : int
        Well-formed states that arrived.
    dropped : int
        Of those, discarded by the injected loss (``drop_rate``).
    malformed : int
        Messages that failed to decode (never acted upon).
    """

    received: int = 0
    dropped: int = 0
    malformed: int = 0


class Inbox:
    """Thread-safe hand-over of received states from Zenoh callbacks to the control loop.

    Parameters
    ----------
    drop_rate : float
        Probability in [0, 1] that a received state is discarded (fault injection).
    delay : float
        Extra delay, s of scenario time, before a received state is handed over (fault
        injection); 0 for none.
    seed : int
        Seed of the loss draws (``numpy.random.default_rng``).
    """

    def __init__(self, drop_rate: float = 0.0, delay: float = 0.0, seed: int = 0) -> None:
        if not 0.0 <= drop_rate <= 1.0:
            raise FleetError(f"the drop rate must be in [0, 1], got {drop_rate}")
        if not delay >= 0.0:
            raise FleetError(f"the injected delay must be >= 0 s, got {delay}")
        self.drop_rate = float(drop_rate)
        self.delay = float(delay)
        self.counts = InboxCounts()
        self._rng = np.random.default_rng(seed)
        self._lock = threading.Lock()
        self._order = itertools.count()  # tie-breaker: the heap never compares States
        # (due, order, a State or the list of one message's States, wall received)
        self._due: list[tuple[float, int, State | list[State], float]] = []

    def put(self, state: State, t_received: float, wall_received: float) -> bool:
        """Accept one state received at scenario time ``t_received``; False if dropped."""
        with self._lock:
            self.counts.received += 1
            if self.drop_rate > 0.0 and self._rng.random() < self.drop_rate:
                self.counts.dropped += 1
                return False
            item = (t_received + self.delay, next(self._order), state, wall_received)
            heapq.heappush(self._due, item)
            return True

    def put_many(self, states: list[State], t_received: float, wall_received: float) -> int:
        """Accept the states of one message (a host's batch), all received at scenario time
        ``t_received``: as :meth:`put` of each in turn (the same loss draws, the same order),
        under one lock and as one item of the queue; how many were kept."""
        if not states:
            return 0
        with self._lock:
            self.counts.received += len(states)
            if self.drop_rate > 0.0:
                lost = self._rng.random(len(states)) < self.drop_rate
                self.counts.dropped += int(np.count_nonzero(lost))
                states = [s for s, gone in zip(states, lost.tolist(), strict=True) if not gone]
                if not states:
                    return 0
            item = (t_received + self.delay, next(self._order), states, wall_received)
            heapq.heappush(self._due, item)
            return len(states)

    def malformed(self) -> None:
        """Count a message that could not be decoded."""
        with self._lock:
            self.counts.malformed += 1

    def take(self, t_now: float) -> list[tuple[State, float]]:
        """Every state due by scenario time ``t_now``, with its wall receive time, in order."""
        out: list[tuple[State, float]] = []
        with self._lock:
            while self._due and self._due[0][0] <= t_now:
                _, _, got, wall = heapq.heappop(self._due)
                if isinstance(got, list):
                    out += zip(got, itertools.repeat(wall))
                else:
                    out.append((got, wall))
        return out


@dataclass(frozen=True)
class Heard:
    """What the table holds at one time, one row per neighbour (same order everywhere).

    Attributes
    ----------
    xi : (P, 2) float
        Each neighbour's filtered position moved on by its held command for at most one
        period (exact while the neighbour is still on the step it published), m.
    reach : (P,) float
        How far its true filtered position may be from ``xi`` (``remedy.reach_of``): what it
        could have flown since on commands not heard, m.
    age : (P,) float
        Scenario time since each state's time stamp, s.
    p : (P, 2) float
        Positions as last published, m (only compared with the detection radius).
    tubes : list of str
        Each neighbour's current tube (``State.tube``; the junction rule reads them).
    uavs : list of str
    braked : (P,) bool or None
        Each neighbour is taken to be hung and braked: nothing has arrived from it for the
        time-out, so its reach no longer grows (:meth:`NeighbourTable.heard`). A late state
        of a sender whose states still arrive is not braked, however old. None: not known
        (the age alone then says it, against the time-out).
    """

    xi: NDArray[np.float64]
    reach: NDArray[np.float64]
    age: NDArray[np.float64]
    p: NDArray[np.float64]
    tubes: list[str]
    uavs: list[str]
    braked: NDArray[np.bool_] | None = None

    def where(self, keep: NDArray[np.bool_]) -> Heard:
        """The rows where ``keep`` is true."""
        rows = np.flatnonzero(keep)
        return Heard(
            self.xi[rows],
            self.reach[rows],
            self.age[rows],
            self.p[rows],
            [self.tubes[k] for k in rows],
            [self.uavs[k] for k in rows],
            None if self.braked is None else self.braked[rows],
        )


class NeighbourTable:
    """The latest state of each neighbour, silent once nothing arrived from it for ``timeout``
    s of scenario time.

    A state is taken if it is newer, by (t, seq), than the one held of its sender and younger
    than ``oldest``, even if older than the time-out: a host whose step takes longer than the
    time-out publishes nothing younger, and a receiver whose callbacks wait behind its own step
    hears nothing younger. Its *lag*, how old it was when it came (:meth:`lag`), moves the
    time-out on: a sender is silent (hung, or out of earshot) once its latest state is older
    than ``timeout`` plus its lag, i.e. once nothing arrived from it for the time-out; until
    then its reach grows from the stamp (:meth:`heard`), after it stops there, as a braked
    vehicle's (docs/protocol.md, "Late states").

    Parameters
    ----------
    timeout : float
        A neighbour from which no state has arrived for ``timeout`` s (its latest state older
        than ``timeout`` plus its lag) is silent: dropped, or held (``hold_silent``)
        (s, scenario time, > 0).
    max_size : int
        Most senders held at once: a state of a new sender beyond that is refused (counted in
        ``refused``), so that a flood of made-up senders cannot grow the table or the law's
        work without bound.
    period : float
        How long a neighbour holds each published command (the fleet's control period h,
        s): a state is extrapolated for at most that long; beyond, its age is its
        :attr:`Heard.reach` (inf: extrapolated for ever, reach 0).
    hold_silent : bool
        Keep a neighbour whose states stop (docs/protocol.md, "A silent neighbour stays an
        obstacle"): at its last state, with its reach grown to at most ``v_max (timeout - h)``
        (a sender silent for longer is hung or starved of CPU, braked by its vehicle's command
        time-out), until positive news lets it go: it landed (a state of area :data:`LANDED`,
        its ``done`` token: :meth:`token`, or the manager's word: :meth:`landed_news`), or,
        while its ``alive`` token lives, its newest state (heard, or the manager's:
        :meth:`offer_news`, asked for by :meth:`asking`) puts all of where it may be outside
        every disk this table listens to (:meth:`listen`). A neighbour whose ``alive`` token
        has gone without a landing (hung beyond the lease, or dead) is held wherever it is.
        False: forget it after the time-out.
    lost_within : float
        A neighbour let go as out of earshot whose ``alive`` token goes within this long of
        its last state (scenario s: the lease and the time to hear of it) may have hung there
        unheard: it is held again (``reinstated``). 0: never.
    ask_every : float
        Scenario s between two questions to the manager about one silent neighbour
        (:meth:`asking`); inf: never ask.
    oldest : float, optional
        A state older than this (s, scenario time) when it is offered is refused; default
        ``plausibility.oldest_age(timeout, period)``: the time-out, and at least 40 periods.
    """

    def __init__(
        self,
        timeout: float,
        max_size: int = 1024,
        period: float = np.inf,
        hold_silent: bool = False,
        lost_within: float = 0.0,
        ask_every: float = math.inf,
        oldest: float | None = None,
    ) -> None:
        if not timeout > 0:
            raise FleetError(f"the neighbour time-out must be > 0 s, got {timeout}")
        if not max_size >= 1:
            raise FleetError(f"the neighbour table needs room for one, got {max_size}")
        if not period > 0:
            raise FleetError(f"the neighbours' control period must be > 0 s, got {period}")
        self.timeout = float(timeout)
        self.max_size = int(max_size)
        self.period = float(period)
        self.hold_silent = bool(hold_silent)
        self.lost_within = float(lost_within)
        if not ask_every > 0:
            raise FleetError(f"the interval between questions must be > 0 s, got {ask_every}")
        self.ask_every = float(ask_every)
        self.oldest = oldest_age(self.timeout, self.period) if oldest is None else float(oldest)
        if not self.oldest >= self.timeout:
            raise FleetError(f"the oldest state taken must be >= the time-out, got {oldest}")
        # Per sender: the largest lag of its recent states (arrival - stamp, s) and when it
        # was measured (LAG_MEMORY_TIMEOUTS).
        self._lag: dict[str, tuple[float, float]] = {}
        self._asked: dict[str, float] = {}  # silent neighbour -> when we last asked about it
        self._ask_interval: dict[str, float] = {}  # longer than ask_every after no news
        self._latest: dict[str, State] = {}
        self._released: dict[str, State] = {}  # let go as out of earshot, while alive
        self._dormant: tuple[list[State], NDArray[np.float64], NDArray[np.float64]] | None = None
        self._alive: dict[str, bool] = {}  # its alive token, as last heard of (absent: unknown)
        self._silent: set[str] = set()
        self._landed: dict[str, tuple[float, int]] = {}  # newest landed (t, seq) per sender
        self._here: NDArray[np.float64] | None = None  # (N, 2): where it listens
        self._regions: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
        self._radius = np.inf
        self._here_tree: cKDTree | None = None  # of _here, built when first needed
        self.duplicates = 0
        self.expired = 0
        self.refused = 0
        self.landed = 0
        self.left = 0
        self.reinstated = 0
        self.from_manager = 0
        self.news = 0
        self.recalled = 0
        self.late = 0
        self.asked = 0

    def __len__(self) -> int:
        return len(self._latest)

    def offer(self, state: State, t_now: float) -> bool:
        """Keep ``state``, heard at ``t_now``, if it is newer than what is held for its sender
        and not older than ``oldest``; a state older than the time-out is late (counted in
        ``late``) and its age on arrival becomes its sender's lag (:meth:`lag`).

        Returns
        -------
        bool
            True if kept; False for a state older than ``oldest``, a duplicate or
            out-of-order state, or a new sender while the table is full.
        """
        age = t_now - state.t
        if age > self.oldest:
            return False
        if not self._take(state, t_now):
            return False
        if state.area != LANDED:
            self._note_lag(state.uav, age, t_now)
            if age > self.timeout:
                self.late += 1
        return True

    def _take(self, state: State, t_now: float) -> bool:
        """:meth:`offer` but for its age: heard, or the manager's newer word."""
        gone = self._landed.get(state.uav)
        if gone is not None and (state.t, state.seq) <= gone:
            return False  # older than its landing (a late message): it must not come back
        if state.area == LANDED:
            self._gone(state.uav, (state.t, state.seq))
            return True
        self._unrelease(state.uav)
        held = self._latest.get(state.uav)
        if held is not None and (state.t, state.seq) <= (held.t, held.seq):
            self.duplicates += 1
            return False
        if held is None and len(self._latest) >= self.max_size:
            self.expire(t_now)
            if len(self._latest) >= self.max_size:
                self.refused += 1
                return False
        self._latest[state.uav] = state
        self._silent.discard(state.uav)
        return True

    def _note_lag(self, uav: str, age: float, t_now: float) -> None:
        """A state of ``uav`` came ``age`` s after its stamp, at ``t_now``: its lag is the
        largest such age over the last ``LAG_MEMORY_TIMEOUTS`` time-outs."""
        lag = max(age, 0.0)
        held = self._lag.get(uav)
        if held is not None and held[0] >= lag and t_now - held[1] <= self._lag_memory:
            return
        self._lag.pop(uav, None)
        self._lag[uav] = (lag, t_now)
        if len(self._lag) > 2 * self.max_size:  # bounded: forget senders no longer known
            for k in [k for k in self._lag if k not in self._latest and k not in self._released]:
                del self._lag[k]

    @property
    def _lag_memory(self) -> float:
        return LAG_MEMORY_TIMEOUTS * self.timeout

    def lag(self, uav: str) -> float:
        """How late ``uav``'s states arrive: the largest age on arrival of its states heard
        over the last second or so (s; 0 if none was heard, e.g. a state the manager gave)."""
        held = self._lag.get(uav)
        return 0.0 if held is None else held[0]

    def _horizon(self, uav: str) -> float:
        """The age of ``uav``'s latest state at which it turns silent: the time-out after its
        arrival (its lag), s."""
        return self.timeout + self.lag(uav)

    def _gone(self, uav: str, last: tuple[float, int]) -> None:
        """``uav`` landed (``last``: its landing's (t, seq); nothing older is taken again)."""
        self._landed[uav] = last
        while len(self._landed) > self.max_size:
            del self._landed[next(iter(self._landed))]
        if self._latest.pop(uav, None) is not None:
            self.landed += 1
        self._unrelease(uav)
        self._silent.discard(uav)

    def token(self, kind: str, uav: str, present: bool, t_now: float) -> None:
        """A liveliness token of ``uav`` appeared (``present``) or went, at ``t_now``.

        ``done`` appearing: it landed for good (as a landing state, which may be lost or out
        of earshot). ``alive`` going without that: its session ended unannounced (hung beyond
        the lease, or dead), its vehicle is where it was last heard, braked: a neighbour let
        go as out of earshot shortly before (``lost_within``) is held again.
        """
        if kind == "done":
            if present:
                self._gone(uav, (math.inf, 0))
            return
        self._alive.pop(uav, None)
        self._alive[uav] = present
        while len(self._alive) > self.max_size:
            del self._alive[next(iter(self._alive))]
        if present:
            return
        s = self._unrelease(uav)
        if s is None or uav in self._latest or t_now - s.t > self.lost_within:
            return
        if len(self._latest) < self.max_size:
            self._latest[uav] = s
            self.reinstated += 1

    def offer_last(self, state: State, t_now: float) -> bool:
        """Keep ``state``, a last state the manager keeps of a UAV in the air (docs/protocol.md,
        "Last states"), unless this table knows that sender already (held, landed, or let go
        as out of earshot at a state as new): it adds UAVs never heard, such as one hung
        before we listened to its cell."""
        uav = state.uav
        if uav in self._latest or uav in self._landed:
            return False
        gone = self._released.get(uav)
        if gone is not None and (state.t, state.seq) <= (gone.t, gone.seq):
            return False
        self._unrelease(uav)
        if len(self._latest) >= self.max_size:
            self.refused += 1
            return False
        self._latest[uav] = state
        self.from_manager += 1
        return True

    def listen(
        self,
        here: ArrayLike,
        radius: float,
        regions: tuple[ArrayLike, ArrayLike] | None = None,
    ) -> None:
        """This UAV now hears every state published within ``radius`` of ``here`` (its
        detection radius r_d around its position; inf: everything).

        ``here`` may also be ``(N, 2)``: the positions of the N UAVs of a host sharing this
        table; a silent neighbour is then let go once it may have left earshot of all of
        them (none of those disks holds all of where it may be).

        ``regions``, ``((R, 2) centres, (R,) radii)``: further disks heard whole, the junction
        rule's cluster regions this UAV subscribes to (``utm.sim.junction_rule.listen_region``):
        the rule needs everyone in them, so a silent neighbour that may be in one is held."""
        xy = np.asarray(here, dtype=float).reshape(-1, 2)
        self._here, self._radius = xy, float(radius)
        self._here_tree = None
        self._regions = None
        if regions is not None:
            centres = np.asarray(regions[0], dtype=float).reshape(-1, 2)
            radii = np.asarray(regions[1], dtype=float).reshape(-1)
            self._regions = (centres, radii) if radii.size else None

    def _in_regions(
        self, where: NDArray[np.float64], cap: NDArray[np.float64]
    ) -> NDArray[np.bool_]:
        """Per point of ``where`` (K, 2): may a neighbour within ``cap`` (K,) of it be inside
        a region disk this table listens to?"""
        if self._regions is None:
            return np.zeros(len(where), dtype=bool)
        centres, radii = self._regions
        gap = np.hypot(
            where[:, None, 0] - centres[None, :, 0], where[:, None, 1] - centres[None, :, 1]
        )
        return np.any(gap - radii[None, :] <= cap[:, None], axis=1)

    def expire(self, t_now: float) -> int:
        """Apply the time-out at ``t_now`` (see ``hold_silent``); how many were dropped.

        ``expired`` counts neighbours whose states stopped for longer than the time-out
        (held or not), ``left`` those dropped as out of earshot.
        """
        if self.hold_silent:
            self._recall()
        old = [k for k, s in self._latest.items() if t_now - s.t > self._horizon(k)]
        gone: list[str] = []
        for k in old:
            if k not in self._silent:
                self._silent.add(k)
                self.expired += 1
        if not self.hold_silent:
            gone = old
        elif self._here is not None and np.isfinite(self._radius):
            # Silent and alive: starved of CPU (braked, within _caps of s) or gone where we do
            # not hear it. Let it go only once all of where it may be is out of every disk we
            # listen to; else hold it (a newer state, heard or the manager's, moves it on). A
            # session that ended unannounced keeps it here (token()). On arrays: a host may
            # hold hundreds of silent neighbours and listen around hundreds of UAVs.
            held = [self._latest[k] for k in old if self._alive.get(k, True)]
            if held:
                where = np.array([s.p for s in held], dtype=float).reshape(-1, 2)
                cap = self._caps(held)
                far = self._nearest_gap(where)
                out = (far - cap > self._radius) & ~self._in_regions(where, cap)
                for n in np.flatnonzero(out).tolist():
                    gone.append(held[n].uav)
                    self.left += 1
                    self._release(held[n], t_now)
        for k in gone:
            del self._latest[k]
            self._silent.discard(k)
            self._asked.pop(k, None)
        return len(gone)

    def _nearest_gap(self, where: NDArray[np.float64]) -> NDArray[np.float64]:
        """Per point of ``where`` (K, 2), its distance to the nearest point this table listens
        around (inf if none)."""
        here = self._here
        if here is None or not len(here):
            return np.full(len(where), np.inf)
        if len(where) * len(here) <= 50_000:
            return np.hypot(where[:, None, 0] - here[None, :, 0],
                            where[:, None, 1] - here[None, :, 1]).min(axis=1)  # fmt: skip
        _, nearest = self._tree().query(where)  # a host's hundreds of UAVs: a tree
        return np.hypot(where[:, 0] - here[nearest, 0], where[:, 1] - here[nearest, 1])

    def _tree(self) -> cKDTree:
        """A KD-tree of the points this table listens around (one per :meth:`listen`)."""
        if self._here_tree is None:
            self._here_tree = cKDTree(self._here)
        return self._here_tree

    def asking(self, t_now: float, most: int = 128) -> list[str]:
        """The silent neighbours held now to ask the manager about by name (docs/protocol.md,
        "Last states"), each at most once per ``ask_every`` (longer after answers without
        news: :meth:`no_news`); at most ``most`` of them, the longest unasked first. Asking
        is the way out for one that left unheard. Counted in ``asked``."""
        if not math.isfinite(self.ask_every):
            return []
        for k in [k for k in self._asked if k not in self._silent]:
            del self._asked[k]
            self._ask_interval.pop(k, None)
        every, interval, asked = self.ask_every, self._ask_interval, self._asked
        due = [k for k in self._silent if t_now - asked.get(k, -math.inf) >= interval.get(k, every)]
        due.sort(key=lambda k: asked.get(k, -math.inf))
        for k in due[:most]:
            asked[k] = t_now
        self.asked += len(due[:most])
        return due[:most]

    def no_news(self, uavs: Iterable[str]) -> None:
        """The manager answered about ``uavs`` (asked by :meth:`asking`) with nothing newer
        than we hold: each still silent is asked about again only after twice as long as
        before (up to :data:`ASK_BACKOFF` times ``ask_every``); news resets it."""
        top = ASK_BACKOFF * self.ask_every
        for k in uavs:
            if k in self._silent:
                self._ask_interval[k] = min(2.0 * self._ask_interval.get(k, self.ask_every), top)

    def offer_news(self, state: State, t_now: float) -> bool:
        """The manager's last state of a silent neighbour we asked about (:meth:`asking`):
        kept if newer than what is held (it published after we last heard it), as a heard
        state would be, but the neighbour stays counted as silent; False otherwise."""
        held = self._latest.get(state.uav)
        if held is None or state.area == LANDED:
            return False  # not (or no longer) held; a landing is the manager's landed word
        if (state.t, state.seq) <= (held.t, held.seq):
            return False  # no news: still where we last heard it
        silent = state.uav in self._silent
        if not self._take(state, t_now):  # however old: it is newer than what we hold
            return False
        if silent:
            self._silent.add(state.uav)
        self._ask_interval.pop(state.uav, None)  # news: ask as often as ever
        self.news += 1
        return True

    def landed_news(self, uav: str) -> None:
        """The manager says ``uav``, which we asked about, has landed or finished."""
        if uav in self._latest:
            self._gone(uav, (math.inf, 0))

    def _release(self, s: State, t_now: float) -> None:
        """Remember a neighbour let go as out of earshot (at most ``max_size``, the oldest
        forgotten first): held again if its session ends soon after (token()), or once a
        disk we listen to comes near its last state again (:meth:`_recall`)."""
        self._unrelease(s.uav)
        self._released[s.uav] = s
        while len(self._released) > self.max_size:
            del self._released[next(iter(self._released))]
        self._dormant = None

    def _unrelease(self, uav: str) -> State | None:
        """Forget ``uav`` as let go (its state, if it was)."""
        s = self._released.pop(uav, None)
        if s is not None:
            self._dormant = None
        return s

    def _recall(self) -> None:
        """Hold again each neighbour let go as out of earshot that may now be within it: we
        moved towards where it was last heard, and a process starved of CPU publishes nothing
        (no state would bring it back). One that flew on is let go again on the manager's
        newer word (:meth:`asking`)."""
        if not self._released or self._here is None or not np.isfinite(self._radius):
            return
        if not self._here.size:
            return
        if self._dormant is None:  # the arrays change only when the released do
            states = list(self._released.values())
            where = np.array([s.p for s in states], dtype=float).reshape(-1, 2)
            self._dormant = states, where, self._caps(states)
        states, where, cap = self._dormant
        reach = self._radius + cap
        gaps = self._nearest_gap(where)
        for k in np.flatnonzero((gaps <= reach) | self._in_regions(where, cap)):
            s = states[int(k)]
            if len(self._latest) >= self.max_size:
                break
            self._unrelease(s.uav)
            self._latest[s.uav] = s
            self._silent.add(s.uav)  # silent all along: counted in expired once
            self.recalled += 1

    def _caps(self, states: list[State]) -> NDArray[np.float64]:
        """The largest reach each held state gets (:meth:`heard`'s at the age it turns silent,
        ``remedy.heard_reach``: ``v_max (timeout + lag - h)``)."""
        v_c = np.array([s.v_c for s in states], dtype=float).reshape(-1, 2)
        v_max = np.array([s.v_max for s in states], dtype=float)
        horizon = np.array([self._horizon(s.uav) for s in states], dtype=float)
        return heard_reach(v_c, v_max, horizon, self.period, horizon)

    @property
    def silent(self) -> int:
        """Neighbours held now whose states have stopped."""
        return len(self._silent)

    def forget(self, uav: str) -> None:
        """Drop one sender (e.g. it announced it left the airspace)."""
        self._latest.pop(uav, None)
        self._unrelease(uav)

    def states(self, t_now: float) -> list[State]:
        """The fresh neighbours at ``t_now`` (expired ones dropped first)."""
        self.expire(t_now)
        return list(self._latest.values())

    def heard(self, t_now: float) -> Heard:
        """The fresh neighbours at ``t_now`` (expired ones dropped first), as :class:`Heard`.

        A neighbour's filtered position moves at exactly its held command (d(xi)/dt = v_c,
        specification §5), so ``xi + v_c (t_now - t)`` is exact while the neighbour is still on
        the step it published (one period); after that (a lost or late message) it may have
        flown anywhere within ``v_max`` times the rest of the age, until it turns silent
        (nothing arrived from it for the time-out: its age passed the time-out plus its lag,
        :meth:`lag`), hung and braked: its reach stops growing there (:attr:`Heard.braked`).
        """
        states = self.states(t_now)
        xi = np.array([s.xi for s in states], dtype=float).reshape(-1, 2)
        v_c = np.array([s.v_c for s in states], dtype=float).reshape(-1, 2)
        age = np.array([t_now - s.t for s in states], dtype=float)
        v_max = np.array([s.v_max for s in states], dtype=float)
        # A sender from which nothing arrived for the time-out is hung and braked: its reach
        # stops growing. One whose states arrive late is not: its age is its lag.
        horizon = self.timeout + np.array([self.lag(s.uav) for s in states], dtype=float)
        braked = age > horizon
        p = np.array([s.p for s in states], dtype=float).reshape(-1, 2)
        dead = self._dead_in_earshot(states, braked, p, horizon)
        grows_to = np.where(dead, self.timeout, horizon)
        centre, reach = heard_now(xi, v_c, v_max, age, self.period, grows_to)
        tubes, uavs = [s.tube for s in states], [s.uav for s in states]
        return Heard(centre, reach, age, p, tubes, uavs, braked)

    def _dead_in_earshot(
        self,
        states: list[State],
        braked: NDArray[np.bool_],
        p: NDArray[np.float64],
        horizon: NDArray[np.float64],
    ) -> NDArray[np.bool_]:
        """Per state held, braked (silent), its ``alive`` token gone without a landing, and every
        state it may have published since within the disks we listen to.

        Such a sender published nothing more: a state stamped T or more after the one held
        would have come by now (within its lag; unless T's worth in a row were lost), so it
        published its last within T - h of it and braked a period later: its reach is
        ``v_max (T - h)``. Its lag says when its states come, not how far it flew; grown by
        it, a dead UAV beside a lane walls the lane for good (tests/test_faults.py, the
        killed agent: 0.30 m of reach where 0.27 m of room was left). One that may have flown
        out of earshot first published states we do not hear: it keeps the lag."""
        dead = braked & np.fromiter(
            (self._alive.get(s.uav) is False for s in states), bool, len(states)
        )
        if not dead.any():
            return dead
        rows = np.flatnonzero(dead)
        s_of = [states[k] for k in rows]
        fastest = np.array([max(s.v_max, math.hypot(*s.v_c), math.hypot(*s.v)) for s in s_of])
        flown = fastest * horizon[rows]  # how far its states may have gone before it braked
        dead[rows] = self._nearest_gap(p[rows]) + flown <= self._radius
        return dead

    def arrays(self, t_now: float) -> tuple[NDArray[np.float64], NDArray[np.float64], list[str]]:
        """``xi``, ``p`` and ``tubes`` of :meth:`heard`."""
        heard = self.heard(t_now)
        return heard.xi, heard.p, heard.tubes
