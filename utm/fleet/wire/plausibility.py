"""What a receiver believes: every state and event is checked before anyone acts on it.

Authentication (docs/protocol.md, "Security") says *who* sent a message; this module says
whether its content can be true. A state is refused, with a reason, when

- its time stamp ``t`` lies outside ``[now - oldest, now + period]`` (scenario time;
  :attr:`Bounds.oldest`, at least :data:`LATE_PERIODS` periods): a future-dated state would
  otherwise never expire and hide every later real one, and one from the far past says
  nothing of now. A state older than the neighbour time-out but younger than that is *late*,
  not wrong (a sender whose step took longer than the time-out, a receiver whose callbacks
  waited): the neighbour table takes it if it is newer than what it holds
  (``utm.fleet.uav.neighbours.NeighbourTable``), and counts its reach from its stamp;
- its position ``p`` or filtered position ``xi`` is outside the airspace's bounding box plus a
  margin (at least the detection radius, so that no neighbour that matters is refused);
- its speed ``|v|``, its command ``|v_c|`` or its claimed ``v_max`` exceed the fleet's fastest
  vehicle (with 10 % slack), its gain ``l`` is outside (0, 1000] 1/s, or ``xi`` disagrees with
  ``p + v / l`` (eq. FilteredPosition) by more than 1 mm;
- a field is out of range: ``seq`` outside [0, 2**53), ``leg`` outside [0, 10**4), names
  longer than :data:`~utm.fleet.wire.protocol.MAX_NAME` or not key chunks, an unknown ``area``.

Events are refused when future-dated, or when their position is outside the bounds. Malformed
messages (not JSON, too deep, too large, numbers beyond float range) never get this far: the
decoders in :mod:`utm.fleet.wire.protocol` raise ``FleetError`` for them.

:class:`Rejections` counts refusals by reason and says which ones to log: the first few of
each (sender, reason), then one in :data:`LOG_EVERY`, so a flood cannot flood the log too.

:class:`SenderBudget` limits how many messages per wall second each sender (the UAV id its key
ends with, which the access rules bind to its certificate) gets decoded: a stolen key that
floods plausible states as its own UAV is cut to that UAV's own rate, before any decoding,
and cannot starve a receiver of the others' states.
"""

from __future__ import annotations

import math
import threading
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from utm.control.vehicle import filtered_position
from utm.fleet.wire import protocol
from utm.fleet.wire.protocol import Event, State, TubeSpec

SPEED_SLACK = 1.1
"""A state may report up to 10 % more than the fleet's largest v_max (autopilot overshoot)."""

MAX_GAIN = 1000.0
"""Largest plausible autopilot gain l, 1/s."""

XI_TOLERANCE = 1e-3
"""Largest disagreement, m, between a state's xi and its p + v / l."""

MAX_SEQ = 2**53
"""Sequence numbers beyond JSON's exact integers are refused."""

MAX_LEG = 10_000

AREAS = frozenset(
    ("tube", "extension", "left_standby", "right_standby", "left_ready", "right_ready",
     protocol.LANDED)
)  # fmt: skip

TOO_OLD = "time stamp too old"
"""The one reason that is no sign of an attack: a state delayed past :attr:`Bounds.oldest`."""

LATE_PERIODS = 40
"""The oldest state any receiver takes is at least this many control periods old (2 s at
20 Hz): a late state still says where its sender was (its reach grows from its stamp), and a
host whose step takes longer than the neighbour time-out publishes nothing younger. Replays
gain nothing from it: a receiver keeps a sender's newest state by (t, seq), and only the
sender's certificate may publish under its key."""

LOG_FIRST = 5
"""Rejections of one (sender, reason) logged in full before thinning out."""

LOG_EVERY = 1000
"""After the first :data:`LOG_FIRST`, one rejection in this many is logged (with the count)."""


@dataclass(frozen=True, slots=True)
class Bounds:
    """What a receiver knows of the fleet's world.

    Attributes
    ----------
    x_min, x_max, y_min, y_max : float
        Box, m, in which every position and filtered position must lie (margin included).
    v_max : float
        The fleet's largest maximum speed, m/s.
    timeout : float
        The neighbour time-out, s of scenario time; the oldest acceptable state age is
        :attr:`oldest`, at least this.
    period : float
        Control period, s: the newest acceptable state is one period ahead of now.
    """

    x_min: float
    x_max: float
    y_min: float
    y_max: float
    v_max: float
    timeout: float
    period: float

    @classmethod
    def around(
        cls,
        points: Iterable[Sequence[float]],
        margin: float,
        v_max: float,
        timeout: float,
        period: float,
    ) -> Bounds:
        """The bounding box of ``points`` grown by ``margin`` on every side."""
        xs, ys = zip(*((float(p[0]), float(p[1])) for p in points), strict=True)
        return cls(min(xs) - margin, max(xs) + margin, min(ys) - margin, max(ys) + margin,
                   v_max, timeout, period)  # fmt: skip

    @classmethod
    def of_tubes(
        cls,
        tubes: Iterable[TubeSpec],
        starts: Iterable[Sequence[float]],
        *,
        margin: float,
        v_max: float,
        timeout: float,
        period: float,
    ) -> Bounds:
        """Bounds of tubes (centrelines widened by their half-widths) and start positions."""
        points: list[Sequence[float]] = list(starts)
        for tube in tubes:
            w = tube.half_width
            for x, y in (tube.start, tube.end):
                points += [(x - w, y - w), (x + w, y + w)]
        return cls.around(points, margin, v_max, timeout, period)

    @classmethod
    def of_fleet(
        cls,
        tubes: Iterable[TubeSpec],
        starts: Iterable[Sequence[float]],
        *,
        r_a: float,
        r_s: float,
        r_d: float,
        v_max: float,
        timeout: float,
        period: float,
    ) -> Bounds:
        """:meth:`of_tubes` with the margin every fleet process uses: the detection radius
        ``r_d`` (if finite), at least 2 (r_a + r_s), so that no neighbour that matters to a UAV
        flying inside the tubes is ever refused."""
        margin = max(2.0 * (r_a + r_s), r_d if math.isfinite(r_d) else 0.0)
        return cls.of_tubes(
            tubes, starts, margin=margin, v_max=v_max, timeout=timeout, period=period
        )

    @property
    def oldest(self) -> float:
        """Oldest acceptable state age, s of scenario time: the time-out, and at least
        :data:`LATE_PERIODS` periods (a late state is not a wrong one)."""
        return oldest_age(self.timeout, self.period)

    def inside(self, p: Sequence[float]) -> bool:
        """Whether ``p`` lies in the box."""
        return self.x_min <= p[0] <= self.x_max and self.y_min <= p[1] <= self.y_max


def oldest_age(timeout: float, period: float) -> float:
    """The oldest state age a receiver with neighbour time-out ``timeout`` and control period
    ``period`` takes (s): ``max(timeout, LATE_PERIODS * period)``; the time-out alone if the
    period is not finite."""
    if not math.isfinite(period):
        return float(timeout)
    return max(float(timeout), LATE_PERIODS * float(period))


def _name_problem(value: str, what: str) -> str | None:
    if len(value) > protocol.MAX_NAME:
        return f"{what} longer than {protocol.MAX_NAME} characters"
    if not protocol.is_name(value):
        return f"{what} is not a key chunk"
    return None


def check_state(state: State, t_now: float, bounds: Bounds) -> str | None:
    """Why ``state``, received at scenario time ``t_now``, cannot be true; None if it can."""
    for value, what in ((state.uav, "uav"), (state.tube, "tube")):
        problem = _name_problem(value, what)
        if problem:
            return problem
    if state.area not in AREAS:
        return "unknown area"
    if not 0 <= state.seq < MAX_SEQ:
        return "seq out of range"
    if not 0 <= state.leg < MAX_LEG:
        return "leg out of range"
    if state.t > t_now + bounds.period:
        return "time stamp in the future"
    if state.t < t_now - bounds.oldest:
        return TOO_OLD
    if not (bounds.inside(state.p) and bounds.inside(state.xi)):
        return "position outside the airspace"
    limit = bounds.v_max * SPEED_SLACK + 1e-9
    if state.v_max > limit:
        return "v_max above the fleet's"
    if math.hypot(*state.v) > limit or math.hypot(*state.v_c) > limit:
        return "speed above the fleet's v_max"
    if not 0 < state.l <= MAX_GAIN:
        return "gain l out of range"
    expected = (state.p[0] + state.v[0] / state.l, state.p[1] + state.v[1] / state.l)
    if math.hypot(state.xi[0] - expected[0], state.xi[1] - expected[1]) > XI_TOLERANCE:
        return "xi disagrees with p + v / l"
    return None


RECORD_REASONS = (
    "unknown area",
    "seq out of range",
    "leg out of range",
    "time stamp in the future",
    TOO_OLD,
    "position outside the airspace",
    "v_max above the fleet's",
    "speed above the fleet's v_max",
    "gain l out of range",
    "xi disagrees with p + v / l",
)
"""The reasons :func:`check_records` gives, in :func:`check_state`'s order (after the names)."""

_AREA_BYTES = np.array(sorted(a.encode() for a in AREAS), dtype="S16")


def check_records(rec: NDArray[Any], t_now: float, bounds: Bounds) -> NDArray[np.intp]:
    """:func:`check_state` on a batch's records (``protocol.RECORD``) at once, on the arrays.

    Per record: -1 if it can be true, else the index in :data:`RECORD_REASONS` of the reason
    :func:`check_state` gives for it (the first check it fails, in the same order). Names are
    not checked here: ``StateRecords.decode`` refuses a batch with any name that is not a key
    chunk (and a record cannot hold more than ``MAX_NAME`` characters).
    """
    n = len(rec)
    reason = np.full(n, -1, dtype=np.intp)
    if n == 0:
        return reason
    p, v, xi, v_c = rec["p"], rec["v"], rec["xi"], rec["v_c"]
    t, gain, seq, leg = rec["t"], rec["l"], rec["seq"], rec["leg"]
    limit = bounds.v_max * SPEED_SLACK + 1e-9

    def inside(q: NDArray[np.float64]) -> NDArray[np.bool_]:
        x, y = q[:, 0], q[:, 1]
        return (bounds.x_min <= x) & (x <= bounds.x_max) & (bounds.y_min <= y) & (y <= bounds.y_max)

    with np.errstate(divide="ignore", invalid="ignore"):  # l = 0 is refused before its use
        expected = filtered_position(p, v, gain)
    failed = (
        ~np.isin(rec["area"], _AREA_BYTES),
        ~((seq >= 0) & (seq < MAX_SEQ)),
        ~((leg >= 0) & (leg < MAX_LEG)),
        t > t_now + bounds.period,
        t < t_now - bounds.oldest,
        ~(inside(p) & inside(xi)),
        rec["v_max"] > limit,
        (np.hypot(v[:, 0], v[:, 1]) > limit) | (np.hypot(v_c[:, 0], v_c[:, 1]) > limit),
        ~((gain > 0) & (gain <= MAX_GAIN)),
        np.hypot(xi[:, 0] - expected[:, 0], xi[:, 1] - expected[:, 1]) > XI_TOLERANCE,
    )
    for code in range(len(failed) - 1, -1, -1):  # the first check failed wins
        reason[failed[code]] = code
    return reason


def check_event(event: Event, t_now: float, bounds: Bounds) -> str | None:
    """Why ``event``, received at scenario time ``t_now``, cannot be true; None if it can.

    Events may arrive late (an agent queues them while no manager listens), so only the
    future is refused in time.
    """
    problem = _name_problem(event.uav, "uav")
    if problem:
        return problem
    if event.tube is not None and len(event.tube) > protocol.MAX_NAME:
        return f"tube longer than {protocol.MAX_NAME} characters"
    if event.t > t_now + bounds.period:
        return "time stamp in the future"
    if not -1 <= event.leg < MAX_LEG:
        return "leg out of range"
    if not bounds.inside(event.p):
        return "position outside the airspace"
    return None


class Rejections:
    """Thread-safe counts of refused messages by reason, and which refusals to log."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self.by_reason: Counter[str] = Counter()
        self._by_sender: Counter[tuple[str, str]] = Counter()

    def add(self, sender: str, reason: str) -> int | None:
        """Count one refusal; the running count for (sender, reason) if it should be logged."""
        key = (sender[: protocol.MAX_NAME], reason)
        with self._lock:
            self.by_reason[reason] += 1
            if len(self._by_sender) < 10_000 or key in self._by_sender:  # bounded memory
                self._by_sender[key] += 1
            n = self._by_sender.get(key, 0)
        return n if n <= LOG_FIRST or n % LOG_EVERY == 0 else None

    @property
    def total(self) -> int:
        """Every refusal so far."""
        with self._lock:
            return sum(self.by_reason.values())

    def summary(self) -> dict[str, int]:
        """Counts by reason (JSON-ready)."""
        with self._lock:
            return dict(self.by_reason)


RATE_LIMITED = "rate limit"
"""Rejection reason of a message beyond its sender's budget (:class:`SenderBudget`)."""

BACKLOG_WALL = 2.0
"""Wall seconds of one sender's states a receiver takes at once (:meth:`SenderBudget.for_states`):
as much as a stall of its own callbacks may have queued before the states turn too old (40
periods at 1x, the manager's 2 wall s). In the first 1,000-UAV flights the manager took host-0's
first 2 s of states at once and refused half of each UAV's, over a burst of one second's worth
(1,836 'rate limit'), and the report carried those UAVs forward, braked."""


class SenderBudget:
    """Token buckets, one per sender, in wall time: ``rate`` messages per second on average,
    bursts of up to ``burst``.

    Parameters
    ----------
    rate : float
        Messages per wall second a sender may send on average (> 0).
    burst : float
        Bucket size (>= 1): how many may come at once after a quiet spell.
    max_senders : int
        Most senders tracked (a bounded table; the least recently seen is forgotten).
    """

    def __init__(self, rate: float, burst: float, max_senders: int = 4096) -> None:
        if not (math.isfinite(rate) and rate > 0 and math.isfinite(burst) and burst >= 1):
            raise ValueError(f"a sender budget needs rate > 0 and burst >= 1, got {rate}, {burst}")
        self.rate = float(rate)
        self.burst = float(burst)
        self.max_senders = int(max_senders)
        self._lock = threading.Lock()
        self._buckets: dict[str, tuple[float, float]] = {}  # sender -> (tokens, wall)

    @classmethod
    def for_states(cls, rate_hz: float, speedup: float) -> SenderBudget:
        """The budget of one UAV's states: it publishes ``rate_hz * speedup`` a wall second;
        twice that on average, and :data:`BACKLOG_WALL` seconds' worth at once, are allowed:
        a receiver whose callbacks stalled takes the backlog it missed at once (a late
        state is not a wrong one), up to where its states turn too old anyway."""
        per_second = rate_hz * speedup
        return cls(2.0 * per_second, max(20.0, BACKLOG_WALL * per_second))

    def take_each(self, senders: Sequence[str], wall: float) -> list[bool]:
        """:meth:`take` for each of ``senders`` in turn (a batch's, under one lock; the
        bucket arithmetic of :meth:`_take` written out in one loop: a host and the manager
        run it for every record they receive)."""
        burst, rate, most = self.burst, self.rate, self.max_senders
        got: list[bool] = []
        with self._lock:
            buckets = self._buckets
            pop, oldest = buckets.pop, iter
            for sender in senders:
                held = pop(sender, None)
                if held is None:
                    tokens = burst
                else:
                    tokens, last = held
                    if wall > last:
                        tokens = min(burst, tokens + (wall - last) * rate)
                ok = tokens >= 1.0
                buckets[sender] = (tokens - 1.0 if ok else tokens, wall)  # most recent last
                if len(buckets) > most:
                    del buckets[next(oldest(buckets))]
                got.append(ok)
        return got

    def take(self, sender: str, wall: float) -> bool:
        """Spend one message of ``sender`` at wall time ``wall``; False if over budget."""
        with self._lock:
            return self._take(sender, wall)

    def _take(self, sender: str, wall: float) -> bool:
        tokens, last = self._buckets.pop(sender, (self.burst, wall))
        tokens = min(self.burst, tokens + max(wall - last, 0.0) * self.rate)
        ok = tokens >= 1.0
        self._buckets[sender] = (tokens - 1.0 if ok else tokens, wall)  # most recent last
        if len(self._buckets) > self.max_senders:
            del self._buckets[next(iter(self._buckets))]
        return ok


__all__ = [
    "BACKLOG_WALL",
    "LATE_PERIODS",
    "RATE_LIMITED",
    "RECORD_REASONS",
    "Bounds",
    "Rejections",
    "SenderBudget",
    "check_event",
    "check_records",
    "check_state",
    "oldest_age",
]
