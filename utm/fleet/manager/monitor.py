"""What the traffic manager watches, as pure bookkeeping (no Zenoh, no threads, no clock).

The manager feeds a :class:`Monitor` every state, every agent event and every liveliness change
it receives, and asks it a few times a second for conflicts; the monitor answers with the events
to log (:class:`~utm.fleet.manager.recorder.EventRow`) and keeps the live status summary.

Definitions (also in docs/fleet.md):

- *Status* of a UAV: ``waiting`` (alive, route held, not departed), ``flying`` (departed),
  ``completed``, ``stopped`` (landed on a signal), ``lost`` (its liveliness token vanished
  before it completed or stopped), or ``failed`` (it said it cannot fly).
- *Conformance*: on each leg, a flying UAV conforms while its filtered position xi lies in the
  band of that leg's tube with a lateral offset |y| <= r_t - r_s (the law's tube-keeping
  guarantee). A leg starts "entering" (the UAV comes from a standby area, or from the previous
  leg at a corner, crossing the edge zone by design); from the first state at which it conforms,
  every state outside is *nonconforming* (``conformance_lost``, then ``conformance_regained``).
- *Conflict*: two flying UAVs whose filtered positions are closer than 2 r_s. Their latest
  states are brought to a common time (the newest) first, because their messages were sent up
  to a control period apart: xi moves exactly with the command v_c a state carries
  (d(xi)/dt = v_c, specification §5).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from utm.airspace import Tube
from utm.control.vehicle import along_held_command
from utm.fleet.manager.recorder import EventRow, StateRow
from utm.fleet.wire.protocol import LANDED, Event

WAITING, FLYING, COMPLETED, STOPPED, LOST, FAILED = (
    "waiting",
    "flying",
    "completed",
    "stopped",
    "lost",
    "failed",
)
STATUSES = (WAITING, FLYING, COMPLETED, STOPPED, LOST, FAILED)
_FINAL = {COMPLETED, STOPPED, FAILED}


@dataclass
class _Track:
    """What the monitor knows of one UAV."""

    uav: str
    status: str = WAITING
    alive: bool = False
    seen: bool = False
    last: StateRow | None = None
    leg: int = -1
    entered_leg: bool = False
    conforming: bool | None = None


class Monitor:
    """Conformance, conflicts and status of every UAV of a fleet.

    Parameters
    ----------
    r_s : float
        Safety radius, m: a conflict is a filtered separation below 2 r_s, and conformance
        keeps the lateral offset within r_t - r_s.
    tubes : mapping of str to Tube
        The airspace's tubes by id (a state names its current tube).
    stale_after : float
        Scenario seconds after which a UAV's last state no longer counts for conflicts.
    """

    def __init__(self, r_s: float, tubes: Mapping[str, Tube], *, stale_after: float = 1.0) -> None:
        self.r_s = float(r_s)
        self.tubes = tubes
        self._axes: dict[str, tuple[float, float, float, float]] = {}
        self.stale_after = float(stale_after)
        self._tracks: dict[str, _Track] = {}
        self._conflicts: set[tuple[str, str]] = set()
        self.conflicts_total = 0

    def _track(self, uav: str) -> _Track:
        track = self._tracks.get(uav)
        if track is None:
            track = self._tracks[uav] = _Track(uav)
        return track

    # ------------------------------------------------------------------ liveliness
    def appeared(self, uav: str, wall: float) -> list[EventRow]:
        """``uav``'s liveliness token appeared (a new agent, or one back in reach)."""
        track = self._track(uav)
        if track.alive:
            return []
        track.alive = track.seen = True
        if track.status == LOST:  # it was only out of reach
            track.status = FLYING if track.last is not None else WAITING
        return [EventRow(wall=wall, kind="agent_appeared", t=_t(track), uav=uav)]

    def vanished(self, uav: str, wall: float) -> list[EventRow]:
        """``uav``'s liveliness token vanished: it exited, died or is out of reach."""
        track = self._track(uav)
        if not track.alive:
            return []
        track.alive = False
        events = [EventRow(wall=wall, kind="agent_vanished", t=_t(track), uav=uav)]
        if track.status not in _FINAL:
            detail = {"status": track.status, "leg": track.leg}
            track.status = LOST
            events.append(
                EventRow(wall=wall, kind="agent_lost", t=_t(track), uav=uav, detail=detail)
            )
            self._drop_conflicts(uav, wall, events)
        return events

    def mark_lost(self, uav: str) -> None:
        """Restore a loss logged by an earlier manager session (no event: it is logged)."""
        track = self._track(uav)
        track.seen = True
        if track.status not in _FINAL:
            track.status = LOST

    # ------------------------------------------------------------------ agents' events
    def agent_event(self, event: Event) -> list[EventRow]:
        """Take one of an agent's own events (it is logged as it came)."""
        track = self._track(event.uav)
        track.seen = True
        derived: list[EventRow] = []
        if event.kind == "departed" and track.status in (WAITING, LOST):
            track.status = FLYING
        elif event.kind == "leg":
            self._new_leg(track, event.leg)
        elif event.kind in ("completed", "stopped", "failed"):
            track.status = {"completed": COMPLETED, "stopped": STOPPED, "failed": FAILED}[
                event.kind
            ]
            track.conforming = None
            self._drop_conflicts(event.uav, event.wall, derived)
        return derived

    # ------------------------------------------------------------------ states
    def state(self, row: StateRow) -> list[EventRow]:
        """Take one state message; return the conformance events it causes."""
        track = self._track(row.uav)
        track.seen = True
        if track.last is not None and row.t < track.last.t:
            return []  # late (reordered): logged, but the monitor does not go back in time
        track.last = row
        if track.status in (WAITING, LOST) and track.alive:
            track.status = FLYING  # a state is only published in the air
        if row.leg != track.leg:
            self._new_leg(track, row.leg)
        if track.status != FLYING:
            return []
        conforming = self._conforms(row)
        events: list[EventRow] = []
        if conforming is None:
            return events
        if not track.entered_leg:
            if conforming:
                track.entered_leg = True
                track.conforming = True
            return events
        if track.conforming and not conforming:
            events.append(self._conformance("conformance_lost", row))
        elif track.conforming is False and conforming:
            events.append(self._conformance("conformance_regained", row))
        track.conforming = conforming
        return events

    @staticmethod
    def _new_leg(track: _Track, leg: int) -> None:
        if leg != track.leg:
            track.leg = leg
            track.entered_leg = False
            track.conforming = None

    def _conforms(self, row: StateRow) -> bool | None:
        tube = self.tubes.get(row.tube)
        if tube is None:
            return None
        return abs(self._lateral(tube, row.xi_x, row.xi_y)) <= tube.half_width - self.r_s

    def _lateral(self, tube: Tube, x: float, y: float) -> float:
        """``tube.frame((x, y))[1]``, the tube-frame y, from the tube's start and normal
        kept per tube (the manager runs this for every state it hears)."""
        axes = self._axes.get(tube.id)
        if axes is None:
            n = tube.normal
            axes = self._axes[tube.id] = (tube.start[0], tube.start[1], float(n[0]), float(n[1]))
        return (x - axes[0]) * axes[2] + (y - axes[1]) * axes[3]

    def _conformance(self, kind: str, row: StateRow) -> EventRow:
        tube = self.tubes[row.tube]
        y = self._lateral(tube, row.xi_x, row.xi_y)
        detail = {"leg": row.leg, "tube": row.tube, "lateral_offset_m": y}
        return EventRow(wall=row.recv_wall, kind=kind, t=row.t, uav=row.uav, detail=detail)

    # ------------------------------------------------------------------ conflicts
    def check_conflicts(self, wall: float) -> list[EventRow]:
        """Compare the latest states of flying UAVs; return conflict start and end events."""
        flying = [tr for tr in self._tracks.values() if tr.status == FLYING and tr.last is not None]
        rows = [tr.last for tr in flying if tr.last is not None]
        events: list[EventRow] = []
        if not rows:
            for pair in sorted(self._conflicts):
                events.append(_conflict("conflict_end", wall, None, pair, None))
            self._conflicts = set()
            return events
        t_now = max(r.t for r in rows)
        fresh = [r for r in rows if t_now - r.t <= self.stale_after]
        xi = along_held_command(
            np.array([(r.xi_x, r.xi_y) for r in fresh], dtype=float).reshape(-1, 2),
            np.array([(r.vc_x, r.vc_y) for r in fresh], dtype=float).reshape(-1, 2),
            np.array([t_now - r.t for r in fresh], dtype=float),
        )  # each flies on: its newer states are on their way
        now: dict[tuple[str, str], float] = {}
        if len(fresh) >= 2:
            for i, j in cKDTree(xi).query_pairs(2.0 * self.r_s):
                d = float(np.hypot(*(xi[i] - xi[j])))
                if d < 2.0 * self.r_s:  # query_pairs includes d == r; a conflict is closer
                    a, b = sorted((fresh[i].uav, fresh[j].uav))
                    now[(a, b)] = d
        started = sorted(set(now) - self._conflicts)
        self.conflicts_total += len(started)
        events += [_conflict("conflict_start", wall, t_now, pair, now[pair]) for pair in started]
        fresh_names = {r.uav for r in fresh}
        # A pair ends once both are fresh and apart; a stale member keeps it open until then.
        ended = sorted(
            pair
            for pair in self._conflicts - set(now)
            if pair[0] in fresh_names and pair[1] in fresh_names
        )
        events += [_conflict("conflict_end", wall, t_now, pair, None) for pair in ended]
        self._conflicts = (self._conflicts - set(ended)) | set(now)
        return events

    def _drop_conflicts(self, uav: str, wall: float, events: list[EventRow]) -> None:
        for pair in sorted(p for p in self._conflicts if uav in p):
            events.append(_conflict("conflict_end", wall, None, pair, None))
            self._conflicts.discard(pair)

    # ------------------------------------------------------------------ summary
    def status_of(self, uav: str) -> str | None:
        """One of :data:`STATUSES`, or None if the UAV was never heard of."""
        track = self._tracks.get(uav)
        return track.status if track is not None and track.seen else None

    def counts(self) -> dict[str, int]:
        """UAVs per status (every status present), plus ``conflicts``, ``conflicts_total``,
        ``nonconforming``."""
        counts = dict.fromkeys(STATUSES, 0)
        for track in self._tracks.values():
            if track.seen:
                counts[track.status] += 1
        counts["conflicts"] = len(self._conflicts)
        counts["conflicts_total"] = self.conflicts_total
        counts["nonconforming"] = sum(
            1 for tr in self._tracks.values() if tr.status == FLYING and tr.conforming is False
        )
        return counts

    def conflict_pairs(self) -> list[tuple[str, str]]:
        """The pairs now in conflict, each sorted, in order."""
        return sorted(self._conflicts)

    def latest_t(self) -> float | None:
        """The newest scenario time of any state received, s."""
        return max((tr.last.t for tr in self._tracks.values() if tr.last is not None), default=None)

    def latest_states(self, now: float) -> list[StateRow]:
        """The latest state of each UAV heard within ``stale_after`` before ``now`` (scenario
        s) that has not completed, stopped or failed (the traffic in the air now)."""
        return [
            tr.last
            for tr in self._tracks.values()
            if tr.last is not None
            and tr.status not in _FINAL
            and tr.last.t >= now - self.stale_after
        ]

    def in_air(self) -> list[StateRow]:
        """The last state of each UAV that may still be in the air: not completed, stopped or
        failed, and not landed, however old (a hung or lost agent's UAV is where it was
        last heard; docs/protocol.md, "Last states")."""
        return [
            tr.last
            for tr in self._tracks.values()
            if tr.last is not None and tr.status not in _FINAL and tr.last.area != LANDED
        ]

    def last_of(self, uavs: Iterable[str]) -> tuple[list[StateRow], list[str]]:
        """For a by-name last-state question (docs/protocol.md, "Last states"): the last
        state of each of ``uavs`` that may still be in the air (as :meth:`in_air`), and those
        known to be down: landed, completed or stopped (which lands where it is). A failed
        UAV is neither (its vehicle may be anywhere it was heard); unknown names are left out."""
        rows, down = [], []
        for uav in uavs:
            tr = self._tracks.get(uav)
            if tr is None or tr.last is None:
                continue
            if tr.last.area == LANDED or tr.status in (COMPLETED, STOPPED):
                down.append(uav)
            elif tr.status != FAILED:
                rows.append(tr.last)
        return rows, down

    def finished(self) -> set[str]:
        """UAVs that completed, stopped, failed or were lost."""
        return {tr.uav for tr in self._tracks.values() if tr.status in _FINAL or tr.status == LOST}

    def names(self, status: str) -> list[str]:
        """UAVs now in ``status``, sorted."""
        return sorted(tr.uav for tr in self._tracks.values() if tr.seen and tr.status == status)


def _t(track: _Track) -> float | None:
    return track.last.t if track.last is not None else None


def _conflict(
    kind: str, wall: float, t: float | None, pair: tuple[str, str], distance: float | None
) -> EventRow:
    detail: dict[str, Any] = {"uavs": list(pair)}
    if distance is not None:
        detail["filtered_separation_m"] = distance
    return EventRow(wall=wall, kind=kind, t=t, uav=pair[0], detail=detail)
