"""Where a UAV was between two of its logged states: replayed by its vehicle model, or not
known (the fleet report's frames, ``utm.fleet.run.logreport``; docs/fleet.md, "The report").

A fleet log holds the states the manager heard. Between two of them the report needs a UAV at
every frame, and where the hosts and agents skip control steps (a late loop) they publish
nothing, so a frame often falls between states. What the vehicles did then is known:

- a host (``agents/host.py`` ``Host._advance``) moves its vehicles over n periods by
  ``utm.control.vehicle.step``: the command it published for one period, then zero (the
  command time-out) for the n - 1 skipped ones; a one-UAV agent's ``SimulatedVehicle`` holds
  a command for ``hold`` = one period and then commands zero, the same motion;
- both number their states ``seq`` + 1 per state published, so skipped steps leave no hole in
  the numbers; a hole means states were published that the log lacks (refused or lost on the
  way, or sent while no manager listened): commands we never saw.

So each frame of a UAV is one of:

``LOGGED``
    at the stamp of a logged state;
``REPLAYED``
    between two logged states numbered one after the other, brought on from the first by
    the vehicle model (:func:`held_then_braked`), where the model brought to the second's
    stamp lands on the second state within :data:`REPLAY_TOLERANCE`; or within the one
    period after a state in which its own command is known to be held whatever followed;
``HELD``
    after a UAV's last state, not landed, while the log listened, and it never completed: a
    hung or lost agent, held where it braked (its neighbours hold it so, docs/agents.md); a
    landed one for :data:`MAX_STATE_AGE_PERIODS` periods;
``UNVERIFIABLE``
    everything else in flight the log cannot tell: after the held period of a state followed
    by a hole in the numbers, a gap whose replay misses its next state, before a first state
    that is not the UAV's first, a silence inside a manager outage, and one after which the
    UAV completed (it flew on: its states are lost). No position is made
    up for it; :class:`Reach` bound where its filtered position xi may have been. xi moves
    only while a command is held (d(xi)/dt = v_c), at most ``v_cap`` (the largest of v_max
    and every |v_c| it logged), and a host or agent holds each command one period at most
    (the time-out) and publishes one state per command. So over a hole of m states xi is
    within ``v_cap min(m h, t - t1)`` of where it was at t1, one period after the state
    before (its own command known to that time), and within ``v_cap min(m h, t2 - t)`` of
    the next state's, at t2: of the two discs the smaller, which holds the region in both.
    Each unseen command moves xi straight by at most v_cap h, so with k of them done xi is
    within k v_cap h of the first point and (m - k) v_cap h of the second: within m/2 v_cap h
    of the segment between them, and on it where m = 1 (most holes: one state lost; the one
    move is the difference of the two points). Of the disc and this the one that spreads
    less is kept. Where m is unknown (a replay that missed, numbers that restart, a silence
    in an outage) only the elapsed times bound it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from utm.control.vehicle import along_held_command, step
from utm.fleet.manager.recorder import StateRow
from utm.fleet.uav.neighbours import LANDED
from utm.tube_frame import norm

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

NONE, LOGGED, REPLAYED, HELD, UNVERIFIABLE = 0, 1, 2, 3, 4
"""Kinds of a UAV's frame (module docstring); NONE: not flying (waiting, landed, completed,
or silent in a manager outage before its first state)."""

KIND_NAMES = {LOGGED: "logged", REPLAYED: "replayed", HELD: "held", UNVERIFIABLE: "unverifiable"}

REPLAY_TOLERANCE = 1e-3
"""How close (m for p, m/s for v) the replay of a gap must land on the next logged state for
the gap's frames to be replayed. States are float64 from the vehicle to the log (the wire's
records and JSON, SQLite REAL) and the model is integrated exactly, so a faithful replay
lands within ~1e-9 m; a command the log lacks, held for one period, moves xi by |v_c| h
(5 cm at 1 m/s and 20 Hz); 1 mm is 2,000 times below r_s = 2 m and between the two."""

EXACT = 1e-9
"""A frame this close (s) to a state's stamp shows that state."""

MAX_STATE_AGE_PERIODS = 5
"""A landed UAV's last state is shown this many control periods (the neighbour time-out of
docs/protocol.md), then it is gone."""


def held_then_braked(
    p: FloatArray,
    v: FloatArray,
    v_c: FloatArray,
    l: FloatArray,  # noqa: E741
    age: FloatArray,
    h: float,
) -> tuple[FloatArray, FloatArray]:
    """The vehicles ``age`` s (M,) after states (M, 2) p, v with command v_c: v_c held for
    one period h, then zero (the hosts' and agents' motion over skipped steps), by
    ``utm.control.vehicle.step``, in the hosts' two calls (one period, then the rest)."""
    p, v = p.copy(), v.copy()
    first = np.minimum(age, h)
    on = first > EXACT
    if on.any():
        p[on], v[on] = step(p[on], v[on], v_c[on], l[on], first[on])
    rest = age - h
    on = rest > EXACT
    if on.any():
        p[on], v[on] = step(p[on], v[on], np.zeros_like(v[on]), l[on], rest[on])
    return p, v


@dataclass(frozen=True)
class StateArrays:
    """One UAV's logged states in time order, as arrays (names as in ``StateRow``)."""

    t: FloatArray
    seq: IntArray
    p: FloatArray
    v: FloatArray
    xi: FloatArray
    v_c: FloatArray
    l: FloatArray  # noqa: E741
    leg: IntArray
    landed: NDArray[np.bool_]
    v_cap: float  # the largest of v_max and every |v_c| logged, m/s

    @classmethod
    def of_rows(cls, rows: Sequence[StateRow]) -> StateArrays:
        """From the log's rows of one UAV, in time order (then number)."""
        v_c = np.array([(r.vc_x, r.vc_y) for r in rows], dtype=float)
        v_max = max(r.v_max for r in rows)
        return cls(
            t=np.array([r.t for r in rows], dtype=float),
            seq=np.array([r.seq for r in rows], dtype=np.int64),
            p=np.array([(r.px, r.py) for r in rows], dtype=float),
            v=np.array([(r.vx, r.vy) for r in rows], dtype=float),
            xi=np.array([(r.xi_x, r.xi_y) for r in rows], dtype=float),
            v_c=v_c,
            l=np.array([r.l for r in rows], dtype=float),
            leg=np.array([r.leg for r in rows], dtype=np.int64),
            landed=np.array([r.area == LANDED for r in rows]),
            v_cap=float(max(v_max, float(norm(v_c).max(initial=0.0)))),
        )


@dataclass(frozen=True)
class Residuals:
    """Each gap between two states numbered one after the other: its length in periods and
    how far the replay from the first lands from the second (m, m/s)."""

    periods: FloatArray
    p: FloatArray
    v: FloatArray
    holes: int  # gaps over a hole in the numbers (not replayed)

    @classmethod
    def concat(cls, parts: Sequence[Residuals]) -> Residuals:
        """All UAVs' gaps together."""
        return cls(
            np.concatenate([r.periods for r in parts]) if parts else np.empty(0),
            np.concatenate([r.p for r in parts]) if parts else np.empty(0),
            np.concatenate([r.v for r in parts]) if parts else np.empty(0),
            sum(r.holes for r in parts),
        )


@dataclass(frozen=True)
class Reach:
    """Where UAVs may have been in their unverifiable frames: frame index, UAV row, and the
    points within ``radius`` of the segment from ``start`` to ``end`` (K, 2) (a disc where
    the two coincide), for xi; and the legs it may be on (lo..hi)."""

    frame: IntArray
    uav: IntArray
    start: FloatArray
    end: FloatArray
    radius: FloatArray
    leg_lo: IntArray
    leg_hi: IntArray

    @classmethod
    def concat(cls, parts: Sequence[Reach]) -> Reach:
        """All UAVs' reaches, in frame order."""
        if not parts:
            z = np.empty(0, dtype=np.int64)
            return cls(z, z, np.empty((0, 2)), np.empty((0, 2)), np.empty(0), z, z)
        frame = np.concatenate([d.frame for d in parts])
        order = np.argsort(frame, kind="stable")

        def cat(name: str) -> Any:
            return np.concatenate([getattr(d, name) for d in parts])[order]

        return cls(
            frame[order], cat("uav"), cat("start"), cat("end"), cat("radius"), cat("leg_lo"),
            cat("leg_hi"),
        )  # fmt: skip


@dataclass(frozen=True)
class UAVFrames:
    """One UAV's frames: kind (T,), the state each shows (T,; -1 none), p, v, xi (T, 2) where
    shown (NaN elsewhere), its unverifiable reach and its gaps' residuals."""

    kind: NDArray[np.int8]
    state: IntArray
    p: FloatArray
    v: FloatArray
    xi: FloatArray
    reach: Reach
    residuals: Residuals


def uav_frames(
    s: StateArrays,
    t: FloatArray,
    h: float,
    *,
    row: int,
    completed_at: float,
    flew_from: float,
    blind: NDArray[np.bool_],
    n_legs: int,
) -> UAVFrames:
    """Classify and fill one UAV's frames at times ``t`` (module docstring).

    Parameters
    ----------
    s : StateArrays
        Its logged states.
    t : (T,) float
        Frame times, s.
    h : float
        Control period, s.
    row : int
        Its row in the frames (for its reach).
    completed_at : float
        Its ``completed`` event's time (inf: none); no frame flies from then on.
    flew_from : float
        From when it may have flown unseen before its first logged state (its ``departed``
        event, else its scheduled departure).
    blind : (T,) bool
        Frames inside a manager outage (nobody was logged).
    n_legs : int
        Legs of its route (the reach's leg range is clipped to it).
    """
    n = s.t.size
    k = np.searchsorted(s.t, t + EXACT, side="right") - 1
    has = k >= 0
    kk = np.maximum(k, 0)
    age = np.where(has, np.maximum(t - s.t[kk], 0.0), np.inf)
    alive = t < completed_at
    follows = has & (kk + 1 < n)
    # The gaps: a replay of each from its first state to the next's stamp.
    consecutive = s.seq[1:] == s.seq[:-1] + 1
    span = s.t[1:] - s.t[:-1]
    end_p, end_v = held_then_braked(s.p[:-1], s.v[:-1], s.v_c[:-1], s.l[:-1], span, h)
    miss_p, miss_v = norm(end_p - s.p[1:]), norm(end_v - s.v[1:])
    faithful = consecutive & (miss_p <= REPLAY_TOLERANCE) & (miss_v <= REPLAY_TOLERANCE)
    ok = np.append(faithful, False)[kk]
    hole = np.append(~consecutive, False)[kk]
    exact = has & (age <= EXACT)
    in_period = age <= h + EXACT
    last = has & ~follows
    landed = s.landed[kk]
    kind = np.zeros(t.size, dtype=np.int8)
    kind[follows & (ok | (hole & in_period))] = REPLAYED
    kind[follows & ~ok & ~(hole & in_period)] = UNVERIFIABLE
    kind[last & in_period] = REPLAYED
    silent = last & ~in_period
    kind[silent & landed & (age <= MAX_STATE_AGE_PERIODS * h + EXACT)] = HELD
    # Silent to the end of its flight but it completed later: it flew on, its states lost.
    lost = blind | np.isfinite(completed_at)
    kind[silent & ~landed & ~lost] = HELD
    kind[silent & ~landed & lost] = UNVERIFIABLE
    kind[exact] = LOGGED
    if n and s.seq[0] >= 1:  # its first states are not in the log: it flew unseen until then
        kind[~has & (t >= flew_from)] = UNVERIFIABLE
    kind[~alive] = NONE
    shown = (kind == LOGGED) | (kind == REPLAYED) | (kind == HELD)
    p = np.full((t.size, 2), np.nan)
    v = np.full((t.size, 2), np.nan)
    xi = np.full((t.size, 2), np.nan)
    j = kk[shown]
    p[shown], v[shown] = held_then_braked(s.p[j], s.v[j], s.v_c[j], s.l[j], age[shown], h)
    xi[shown] = along_held_command(s.xi[j], s.v_c[j], age[shown], h)
    # Commands the log lacks in each gap: one per state missing from the numbers (each held
    # one period at most, the time-out); unknown (inf) where the numbers restart or the
    # replay missed (the vehicle did not move as modelled).
    unseen = np.where(s.seq[1:] > s.seq[:-1], s.seq[1:] - s.seq[:-1] - 1, np.inf)
    unseen = np.where(consecutive & ~faithful, np.inf, unseen).astype(float)
    reach = _reach(s, t, h, kind == UNVERIFIABLE, k, np.append(unseen, np.inf), row, n_legs)
    residuals = Residuals(
        periods=(span / h)[consecutive],
        p=miss_p[consecutive],
        v=miss_v[consecutive],
        holes=int((~consecutive).sum()),
    )
    return UAVFrames(kind, np.where(shown, kk, -1), p, v, xi, reach, residuals)


def _reach(
    s: StateArrays,
    t: FloatArray,
    h: float,
    unknown: NDArray[np.bool_],
    k: IntArray,
    unseen: FloatArray,
    row: int,
    n_legs: int,
) -> Reach:
    """Where xi may have been in the unknown frames (module docstring): from the state before (its
    xi one period on, its own command being held that long, unless its replay missed the next
    state), and from the next. ``unseen`` (per state: commands the log lacks before the next
    one) caps both radii at ``v_cap h unseen``: xi moves only while a command is held, and a
    host or agent holds each for one period at most."""
    f = np.flatnonzero(unknown)
    tf = t[f]
    before = k[f]
    n = s.t.size
    cap_of = np.where(before >= 0, unseen[np.maximum(before, 0)], float(s.seq[0]) if n else np.inf)
    cap = s.v_cap * h * cap_of
    inf = np.full(f.size, np.inf)
    c1, r1 = np.full((f.size, 2), np.nan), inf.copy()
    a = before >= 0
    if a.any():
        j = before[a]
        known = np.where(np.isfinite(unseen[j]) | (j + 1 >= n), h, 0.0)
        c1[a] = along_held_command(s.xi[j], s.v_c[j], known, h)
        r1[a] = np.minimum(s.v_cap * np.maximum(tf[a] - s.t[j] - known, 0.0), cap[a])
    c2, r2 = np.full((f.size, 2), np.nan), inf.copy()
    b = before + 1 < n
    if b.any():
        j = before[b] + 1
        c2[b] = s.xi[j]
        r2[b] = np.minimum(s.v_cap * np.maximum(s.t[j] - tf[b], 0.0), cap[b])
    second = r2 < r1
    centre = np.where(second[:, None], c2, c1)
    end = centre.copy()
    radius = np.where(second, r2, r1)
    # m commands unseen, each moving xi straight by at most v_cap h: every point it passed
    # is within min(k, m - k) v_cap h of one end or the other (k moves done), so within
    # m/2 v_cap h of the segment between the two known points; for m = 1 on it (the one
    # move is the difference). Taken where it spreads less than the disc.
    m = np.where(a & b, cap_of, np.inf)
    width = np.where(m == 1, 0.0, 0.5 * m * s.v_cap * h)
    spread = 0.5 * norm(np.nan_to_num(c2 - c1)) + width
    line = np.isfinite(m) & (spread < radius)
    centre[line], end[line], radius[line] = c1[line], c2[line], width[line]
    last_leg = max(n_legs - 1, 0)
    lo = np.where(a, s.leg[np.maximum(before, 0)], 0)
    hi = np.where(b, s.leg[np.minimum(before + 1, n - 1)], last_leg)
    return Reach(
        frame=f.astype(np.int64),
        uav=np.full(f.size, row, dtype=np.int64),
        start=centre,
        end=end,
        radius=radius,
        leg_lo=np.clip(np.minimum(lo, hi), 0, last_leg),
        leg_hi=np.clip(np.maximum(lo, hi), 0, last_leg),
    )


@dataclass(frozen=True)
class FleetGaps:
    """Every UAV's frame kinds (T, N), its unverifiable reach and its gaps' residuals."""

    kind: NDArray[np.int8]
    reach: Reach
    residuals: Residuals
