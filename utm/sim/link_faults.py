"""Lossy, late links in fast time: each UAV sees the others' states as an agent would.

``utm run --drop-rate P --delay-ms D`` loses and delays the states each agent receives
(``utm.fleet.uav.neighbours.Inbox``); :class:`AgedLinks` is the same model for ``utm sim`` (the
1,000-UAV city cannot run as 1,000 processes), with the same law:

- every flying UAV publishes its state (xi, command, position, v_max) at each control step k;
- receiver i gets sender j's state of step m at its step ``m + 1 + floor(D / h)`` (agents step
  on one clock, and a state published at step m arrives just after it), unless that message
  is lost (probability P, drawn per receiver, sender and message from a counter-based hash of
  the seed: reproducible, and the same message stays lost);
- a UAV enters only once its start is clear by 2 r_s plus :func:`entry_margin` (the others
  have not heard it yet);
- i holds the newest state it got while j flies (a silent neighbour stays an obstacle, as in
  the agents; here for up to ``HOLD_TIMEOUTS`` time-outs, beyond which a loss of every state
  is rarer than 0.3 ** 25), and forgets j once it has completed (it landed);
- the law sees j at ``xi_m + v_c,m h`` with reach ``v_max,j (min(age, T) - h)`` (T the
  neighbour time-out, 5 periods plus D as the agents' default: a sender silent for longer is
  taken to be hung and braked by its command time-out) and the gap floor of
  ``utm.control.remedy.aged_pairs`` from i's own xi at step m + 1 (``NeighbourTable.heard``
  and the fleet's pilot alike; none if i was not flying then).

Metrics are measured on the true states, as for every run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from utm.control import ControlParams
from utm.control.remedy import AgedPairs, OwnHistory, aged_pairs, heard_now
from utm.control.vehicle import filtered_position
from utm.control.vehicle import step as vehicle_step
from utm.errors import ParameterError
from utm.fleet.uav.neighbours import DEFAULT_TIMEOUT_PERIODS
from utm.sim.step import commands

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)

HOLD_TIMEOUTS = 5
"""A silent sender is held for this many neighbour time-outs (then the ring is overwritten)."""

UNHEARD_ODDS = 1e-6
"""A newcomer's first states may all be lost to one receiver; the entry margin covers runs of
losses up to this probability (:func:`entry_margin`)."""


def entry_margin(faults: LinkFaults, period: float, v_max: float) -> float:
    """Extra clearance (m) a UAV's start needs before it enters, beyond 2 r_s.

    Until a flying UAV has heard the newcomer's first state it does not avoid it and may close
    at up to v_max per period: for ``1 + floor(D / h)`` periods at least, and for as many more
    as losses in a row hide it (up to a run of probability :data:`UNHEARD_ODDS`). The
    newcomer itself hears the others (aged) and keeps its share.
    """
    lag = 1 + math.floor(faults.delay / period + 1e-9)
    losses = 0
    if faults.drop_rate >= 1.0:
        return math.inf  # nobody would ever hear it: only UAVs in the air at t = 0 fly
    if faults.drop_rate > 0.0:
        losses = math.ceil(math.log(UNHEARD_ODDS) / math.log(faults.drop_rate))
    return v_max * (lag + losses) * period


@dataclass(frozen=True)
class LinkFaults:
    """Injected loss and delay of neighbour states.

    Attributes
    ----------
    drop_rate : float
        Probability in [0, 1] that a state is lost on its way to one receiver.
    delay : float
        Extra delay of every state, s of scenario time (>= 0).
    seed : int
        Seed of the loss draws.
    """

    drop_rate: float = 0.0
    delay: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        if not 0.0 <= self.drop_rate <= 1.0:
            raise ParameterError(f"the drop rate must be in [0, 1], got {self.drop_rate!r}")
        if not (math.isfinite(self.delay) and self.delay >= 0.0):
            raise ParameterError(f"the delay must be a finite number >= 0 s, got {self.delay!r}")
        if self.seed < 0:
            raise ParameterError(f"the seed must be >= 0, got {self.seed!r}")

    @property
    def active(self) -> bool:
        """True unless the links are perfect (then ``utm sim`` runs as without this model)."""
        return self.drop_rate > 0.0 or self.delay > 0.0

    def summary(self) -> dict[str, float]:
        """``metrics.json``'s ``link_faults``."""
        return {"drop_rate": self.drop_rate, "delay_ms": self.delay * 1e3}


def _mix(x: NDArray[np.uint64]) -> NDArray[np.uint64]:
    """SplitMix64's finaliser (wrapping uint64 arithmetic)."""
    x = x ^ (x >> np.uint64(30))
    x = x * np.uint64(0xBF58476D1CE4E5B9)
    x = x ^ (x >> np.uint64(27))
    x = x * np.uint64(0x94D049BB133111EB)
    return x ^ (x >> np.uint64(31))


def uniform(seed: int, *keys: NDArray[np.integer]) -> FloatArray:
    """A uniform draw in [0, 1) for every combination of non-negative integer ``keys``
    (broadcast), the same for the same keys and seed."""
    with np.errstate(over="ignore"):
        x = np.full(np.broadcast_shapes(*(np.shape(k) for k in keys)), seed, dtype=np.uint64)
        for key in keys:
            x = _mix(x + _GOLDEN + np.asarray(key).astype(np.uint64))
    return (x >> np.uint64(11)).astype(np.float64) * 2.0**-53


class AgedLinks:
    """The states each UAV has heard, under :class:`LinkFaults`, and the law on them.

    Parameters
    ----------
    faults : LinkFaults
    n_uav : int
        Rows of the fleet (``FleetState``).
    period : float
        Control period h, s.
    v_max : (n_uav,) float
        Each UAV's maximum speed (what its states claim).
    timeout : float, optional
        Neighbour time-out, s (default 5 periods plus the delay, as the agents').
    """

    def __init__(
        self,
        faults: LinkFaults,
        n_uav: int,
        period: float,
        v_max: FloatArray,
        timeout: float | None = None,
    ) -> None:
        self.faults = faults
        self.h = float(period)
        self.timeout = (
            DEFAULT_TIMEOUT_PERIODS * self.h + faults.delay if timeout is None else float(timeout)
        )
        # A state of step m is taken at step m + lag; ages (k - m) h up to the time-out.
        self.lag = 1 + math.floor(faults.delay / self.h + 1e-9)
        self.oldest = math.floor(self.timeout / self.h + 1e-9)
        if self.oldest < self.lag:
            raise ParameterError(
                f"the neighbour time-out {self.timeout:g} s is shorter than the delay "
                f"{faults.delay:g} s plus one period: no state would ever be heard"
            )
        slots = HOLD_TIMEOUTS * self.oldest + 1
        self.v_max = np.asarray(v_max, dtype=float)
        self._xi = np.zeros((slots, n_uav, 2))
        self._v_c = np.zeros((slots, n_uav, 2))
        self._p = np.zeros((slots, n_uav, 2))
        self._sent = np.zeros((slots, n_uav), dtype=bool)
        self._step = np.full(slots, -1, dtype=np.int64)
        self.history = OwnHistory(n_uav, slots)  # every UAV's own xi, for the gap floors
        self.lost = 0
        self.delivered = 0

    def publish(
        self, k: int, rows: IntArray, xi: FloatArray, v_c: FloatArray, p: FloatArray
    ) -> None:
        """The states the flying ``rows`` published at step k."""
        slot = k % self._step.size
        self._step[slot] = k
        self._sent[slot] = False
        self._sent[slot, rows] = True
        self._xi[slot, rows] = xi
        self.history.keep(k, rows, xi)
        self._v_c[slot, rows] = v_c
        self._p[slot, rows] = p

    def heard(
        self,
        k: int,
        rows: IntArray,
        xi: FloatArray,
        p: FloatArray,
        radius: float,
        r_d: float,
        params: ControlParams,
    ) -> tuple[IntArray, FloatArray, AgedPairs]:
        """One-way pairs ``(owner, xi_j, aged)`` of the flying ``rows`` at step k: the
        neighbours each has heard whose reach disk comes within ``radius`` (r_a + r_s) of its
        xi and whose published position lies within ``r_d`` of its own."""
        empty = (np.zeros(0, np.intp), np.zeros((0, 2)), AgedPairs.exact(0))
        if rows.size < 2:
            return empty
        # Candidates: true xi within radius plus the farthest a stale estimate can be off.
        ages = np.arange(self.lag, self._step.size)
        slack = 2.0 * float(np.max(self.v_max[rows])) * (self.oldest + 1) * self.h
        half = cKDTree(xi).query_pairs(radius + slack, output_type="ndarray").astype(np.intp)
        if half.size == 0:
            return empty
        owner = np.concatenate([half[:, 0], half[:, 1]])
        other = np.concatenate([half[:, 1], half[:, 0]])
        sender = rows[other]
        m = k - ages[None, :]  # (1, L) candidate messages, newest first
        slots = m % self._step.size
        fresh = (m >= 0) & (self._step[slots] == m)
        sent = self._sent[slots, sender[:, None]] & fresh
        if self.faults.drop_rate > 0.0:
            draw = uniform(self.faults.seed, rows[owner][:, None], sender[:, None], m.clip(0))
            got = sent & (draw >= self.faults.drop_rate)
        else:
            got = sent
        self.lost += int(np.count_nonzero(sent & ~got))
        has = got.any(axis=1)
        first = np.argmax(got, axis=1)[has]
        owner, sender = owner[has], sender[has]
        slot = slots[0, first]
        age = ages[first] * self.h
        # Every age is at least one period: the held command moved xi on by exactly v_c h.
        centre, reach = heard_now(
            self._xi[slot, sender], self._v_c[slot, sender], self.v_max[sender], age, self.h,
            self.timeout,
        )  # fmt: skip
        gap = centre - xi[owner]
        keep = np.sum(gap**2, axis=1) <= (radius + reach) ** 2
        if math.isfinite(r_d):
            seen = self._p[slot, sender] - p[owner]
            keep &= np.sum(seen**2, axis=1) <= r_d * r_d
        self.delivered += int(np.count_nonzero(keep))
        owner, centre = owner[keep], centre[keep]
        # The gap floor from our own xi when j's state was last exact (step m + 1), as the
        # fleet's pilot has it (none where we did not fly then).
        aged = aged_pairs(k, self.h, xi[owner], rows[owner], centre, age[keep], reach[keep],
                          self.history, params)  # fmt: skip
        return owner, centre, aged

    def control_step(
        self,
        k: int,
        rows: IntArray,
        p: FloatArray,
        v: FloatArray,
        l: FloatArray,  # noqa: E741 (the paper's l_i)
        v_max: FloatArray,
        p_t1: FloatArray,
        p_t2: FloatArray,
        r_t: FloatArray,
        params: ControlParams,
        r_d: float,
        period: float | None,
        walls: tuple[IntArray, FloatArray] | None = None,
    ) -> tuple[FloatArray, FloatArray, NDArray[np.int_]]:
        """``utm.sim.step.control_step`` on the states heard: ``utm.sim.step.commands(...,
        heard=)`` (the law with the remedy for ``period`` unless None, on the aged neighbours
        and the walls, as the fleet's pilot), the exact vehicle step over h, and the rows'
        states published for the next steps."""
        xi = filtered_position(p, v, l)
        heard = self.heard(k, rows, xi, p, params.r_a + params.r_s, r_d, params)
        v_c, area = commands(
            p, v, l, v_max, p_t1, p_t2, r_t, params, r_d, period, walls, heard=heard
        )  # the fleet's pilot's step on the states heard
        self.publish(k, rows, xi, v_c, p)
        p_new, v_new = vehicle_step(p, v, v_c, l, self.h)
        return p_new, v_new, area
