"""The law's neighbours for M UAVs of one process, from the states it heard (vectorised).

A process of a fleet (a host flying M UAVs, ``agents/host.py``; M = 1 is an agent) knows
the others only from their state messages, its own UAVs' among them: it hears them back from
Zenoh like anyone else's. :func:`heard_pairs` picks, for each of its M UAVs, the neighbours
the law must see: xi within r_a + r_s once their reach is counted, position within r_d, never
its own state. ``utm.control.remedy.OwnHistory`` and ``aged_pairs`` give the remedy what it may
assume of each aged neighbour (as for ``utm sim``'s aged links). A one-UAV agent
(``agents/agent.py``) calls the same functions with M = 1. The commands are then
``utm.sim.step.commands(..., heard=...)``, the simulator's own step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from itertools import repeat
from typing import TYPE_CHECKING, Protocol

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from utm.airspace.junctions import JunctionGeometry, compile_junctions
from utm.control import ControlParams, arrived
from utm.control.remedy import OwnHistory, aged_pairs
from utm.control.vehicle import filtered_position
from utm.fleet.wire.protocol import MAX_NAME
from utm.routing.detour import (
    DETOUR_AFTER_S,
    DetourPlanner,
    ExitRoom,
    due_for_detour,
    first_exits,
    room_to_depart,
)
from utm.sim.departures import clear_to_enter
from utm.sim.junction_rule import TRUSTED_PERIODS, Walls, cluster_regions, junction_walls
from utm.sim.legs import Legs
from utm.sim.step import commands

if TYPE_CHECKING:
    from utm.fleet.uav.neighbours import Heard
    from utm.scenario import Scenario

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


def heard_pairs(
    xi: FloatArray,
    p: FloatArray,
    xi_heard: FloatArray,
    reach: FloatArray,
    p_heard: FloatArray,
    self_row: IntArray,
    r_avoid: float,
    r_d: float,
) -> tuple[IntArray, IntArray]:
    """One-way pairs ``(owner, j)``: heard state j is a neighbour of own UAV ``owner``.

    Parameters
    ----------
    xi, p : (M, 2) float
        Own UAVs' filtered positions and positions now.
    xi_heard, reach, p_heard : (P, 2), (P,), (P, 2) float
        The states heard (``utm.fleet.uav.neighbours.Heard``: xi moved on by the held command,
        how far the truth may be from it, the published position).
    self_row : (P,) int
        Own row each heard state is of (a UAV of this process heard back), -1 for others':
        no UAV is its own neighbour.
    r_avoid : float
        r_a + r_s, m.
    r_d : float
        Detection radius, m (inf: no limit).

    Returns
    -------
    owner, j : (E,) int
    """
    none = np.zeros(0, np.intp)
    if len(xi) == 0 or len(xi_heard) == 0:
        return none, none
    radius = r_avoid + float(np.max(reach))
    near = cKDTree(xi).sparse_distance_matrix(cKDTree(xi_heard), radius, output_type="ndarray")
    owner = near["i"].astype(np.intp)
    j = near["j"].astype(np.intp)
    r = r_avoid + reach[j]
    keep = (near["v"] <= r) & (self_row[j] != owner)
    if math.isfinite(r_d):
        keep &= np.sum((p_heard[j] - p[owner]) ** 2, axis=1) <= r_d * r_d
    return owner[keep], j[keep]


# -- the pilot: M UAVs' mission logic around the law -----------------------------------------

WAITING, FLYING, LANDING, DONE = 0, 1, 2, 3
"""Where each of a pilot's UAVs is: not departed, flying, landed (a host then says goodbye
in ``landed`` states), gone (its process is done with it). The pilot moves rows from
WAITING to FLYING (:meth:`Pilot.departures`) and from FLYING to LANDING
(:meth:`Pilot.arrivals`); the caller sets DONE."""

FAR = np.array([1e12, 1e12])
"""Where a row the junction rule must not count is put (no tube, no core disk near it)."""


class Leg(Protocol):
    """What the pilot reads of one leg: a ``utm.airspace.Tube`` or a route service's
    ``utm.fleet.wire.protocol.TubeSpec``."""

    @property
    def id(self) -> str: ...
    @property
    def start(self) -> tuple[float, float]: ...
    @property
    def end(self) -> tuple[float, float]: ...
    @property
    def half_width(self) -> float: ...
    @property
    def max_speed(self) -> float | None: ...


@dataclass(frozen=True)
class PilotUAV:
    """One UAV's mission as its pilot flies it.

    Attributes
    ----------
    name : str
        Its id (the ``uav`` of its states: how its own states are told when heard back).
    route : sequence of Leg
        Its legs in order (``Tube`` from the airspace or ``TubeSpec`` from the route service).
    start, velocity : (float, float)
        Where it departs from (m) and its velocity there (m/s).
    l, v_max : float
        Autopilot gain (1/s) and maximum speed (m/s).
    departure : float
        Scenario time it is due, s (<= 0: in the air at t = 0, no clear-start check).
    destination : str or None
        The node its origin/destination mission ends at; None for a route given as tubes
        (never detoured).
    """

    name: str
    route: Sequence[Leg]
    start: tuple[float, float]
    velocity: tuple[float, float]
    l: float  # noqa: E741 (the paper's l_i)
    v_max: float
    departure: float
    destination: str | None = None

    @classmethod
    def of_scenario(cls, scenario: Scenario, index: int) -> PilotUAV:
        """UAV ``index`` of ``scenario``, its route's tubes taken from the airspace."""
        u = scenario.uavs[index]
        tubes = tuple(scenario.airspace.tube(t) for t in u.route)
        start = (float(u.start[0]), float(u.start[1]))
        velocity = (float(u.velocity[0]), float(u.velocity[1]))
        destination = None if u.od is None else u.od[1]
        return cls(u.name, tubes, start, velocity, u.l, u.v_max, u.departure, destination)


@dataclass(frozen=True)
class Arrivals:
    """What :meth:`Pilot.arrivals` did this step (own rows).

    Attributes
    ----------
    arrived : (A,) int
        Rows that finished their current leg (each then either changed legs or completed).
    completed : (C,) int
        Of those, the rows that finished their last leg (now LANDING).
    left : (A,) int
        The leg each arrived row finished (its ``arrived`` event's).
    """

    arrived: IntArray
    completed: IntArray
    left: IntArray


@dataclass(frozen=True)
class Commands:
    """:meth:`Pilot.commands` of the flying rows.

    Attributes
    ----------
    rows : (F,) int
        The flying rows, in order.
    v_c : (F, 2) float
        Their velocity commands, m/s.
    area : (F,) int
        Their areas (``utm.control.Area``).
    xi : (F, 2) float
        Their filtered positions p + v / l (what their states publish).
    """

    rows: IntArray
    v_c: FloatArray
    area: NDArray[np.int_]
    xi: FloatArray


class Pilot:
    """The mission logic of M UAVs of one process around the law, vectorised: leg switching
    and arrival, departures, the neighbours heard (prediction of late ones included), the
    junction rule, per-leg speed caps and the law itself (``utm.sim.step.commands``, the
    simulator's step). A host flies M UAVs with one pilot; an agent is M = 1.

    The pilot knows its neighbours only from a ``Heard`` (``utm.fleet.uav.neighbours``: the
    states heard from Zenoh, its own UAVs' among them when heard back); it never reads
    another UAV's state from memory. It keeps the rows' ``phase`` and ``leg``; positions and
    velocities are the caller's (the vehicles).

    Parameters
    ----------
    uavs : sequence of PilotUAV
    params : ControlParams
    r_d : float
        Detection radius, m (inf: no limit).
    period : float
        Control period h, s.
    margin : float
        The entry margin a start needs beyond 2 r_s (``utm.sim.link_faults.entry_margin``).
    junctions : JunctionGeometry or None
        The airspace's compiled junctions (``junctions_of``); None: no junction rule.
    history_steps : int
        Steps of own filtered positions kept for aged neighbours' gap floors (at least the
        neighbour time-out in periods, plus 2).
    neighbour_timeout : float
        The neighbour table's time-out, s: a state older than it is a braked sender's, which
        the junction rule takes where it stands; one between ``TRUSTED_PERIODS`` periods and
        it is late, and keeps every cluster it may be near from admitting anyone (inf: every
        state older than ``TRUSTED_PERIODS`` periods is late). Where the states heard say
        which senders are braked (``Heard.braked``: nothing arrived from them for the
        time-out), that decides instead: a late state of a sender whose states still arrive
        is late, however old.
    detours : DetourPlanner or None
        Detours out of full exits (``utm.routing.detour``, as ``utm sim``): a row of an
        origin/destination mission held for room ``detour_after`` s takes another exit with
        room (its route changes as by :meth:`reroute`), and a row departing from a cluster
        node waits for room in its first exit; None: neither.
    detour_after : float
        s (``utm sim --detour-after``).
    """

    def __init__(
        self,
        uavs: Sequence[PilotUAV],
        params: ControlParams,
        r_d: float,
        period: float,
        margin: float,
        junctions: JunctionGeometry | None,
        history_steps: int,
        neighbour_timeout: float = math.inf,
        detours: DetourPlanner | None = None,
        detour_after: float = DETOUR_AFTER_S,
    ) -> None:
        if not uavs:
            raise ValueError("a pilot needs at least one UAV")
        m = len(uavs)
        self.uavs = tuple(uavs)
        self.names = [u.name for u in uavs]
        self.own = {name: k for k, name in enumerate(self.names)}
        self.params, self.r_d, self.h, self.margin = params, r_d, period, margin
        self.tube_ids = [[t.id for t in u.route] for u in uavs]
        # The same, encoded as a state record's ``tube`` (``protocol.RECORD``: a host's states)
        # and padded with each route's last; renewed by reroute. A row's state names
        # ``encoded_tubes[k, named_legs(k)]``.
        self.encoded_tubes = np.zeros((m, max(len(r) for r in self.tube_ids)), f"S{MAX_NAME}")
        for k in range(m):
            self._encode_route(k)
        self.legs = Legs.of_routes([list(u.route) for u in uavs])  # type: ignore[arg-type]
        self.n_legs = self.legs.n_legs
        self.starts = np.array([u.start for u in uavs], dtype=float).reshape(m, 2)
        self.v0 = np.array([u.velocity for u in uavs], dtype=float).reshape(m, 2)
        self.l = np.array([u.l for u in uavs], dtype=float)
        self.v_max = np.array([u.v_max for u in uavs], dtype=float)
        self.departure = np.array([u.departure for u in uavs], dtype=float)
        self.leg = np.zeros(m, dtype=np.int64)
        self.phase = np.full(m, WAITING, dtype=np.int8)
        self.geometry = junctions if junctions is not None and junctions.n_clusters else None
        self.core_tree: cKDTree | None = None
        self.regions: tuple[FloatArray, FloatArray] | None = None
        if self.geometry is not None:
            core = self.geometry.core_xy
            self.core_tree = cKDTree(core if len(core) else np.zeros((0, 2)))
            self.regions = cluster_regions(self.geometry)
        self.neighbour_timeout = float(neighbour_timeout)
        self.detours, self.detour_after = detours, float(detour_after)
        self.held_since = np.full(m, np.nan)  # since when each row has waited for room
        self._first_exit = np.full(m, -1, dtype=np.intp)
        if detours is not None:
            self._first_exit = first_exits(detours.geometry, self.tube_ids)
        self.detour_count = np.zeros(m, dtype=np.int64)
        self.route_changes = np.zeros(m, dtype=np.int64)  # reroutes of each row so far
        self.history = OwnHistory(m, history_steps)
        # The junction rule's codes on arrays: every tube the geometry knows and every own
        # route's tube gets an index; the codes' last entry (index -1) is an unknown tube's.
        self._tube_index: dict[str, int] = {}
        self._codes = np.full((1, 3), -1, dtype=np.intp)  # (arm, interior, exit) per index
        self._leg_tube = np.zeros((m, 1), dtype=np.intp)  # each row's legs' tube indices
        self._leg_exit = np.zeros((m, 1), dtype=np.intp)  # exit after each leg, -2: not yet
        self._leg_then = np.zeros((m, 1), dtype=np.intp)  # the exit after a tight one's
        if self.geometry is not None:
            g = self.geometry
            known = [*g.arm_of_tube, *g.interior_of_tube, *g.exit_of_tube]
            self._index_tubes([*known, *(t for route in self.tube_ids for t in route)])
            width = max(len(route) for route in self.tube_ids)
            self._leg_tube = np.zeros((m, width), dtype=np.intp)
            self._leg_exit = np.full((m, width), -2, dtype=np.intp)
            self._leg_then = np.full((m, width), -1, dtype=np.intp)
            for k in range(m):
                self._set_legs(k)

    def tube(self, k: int) -> str:
        """Row k's current tube id (the last one's once its mission is completed)."""
        return self.tubes(np.array([k], dtype=np.intp))[0]

    def tubes(self, rows: IntArray) -> list[str]:
        """The tube ids of :meth:`named_legs`."""
        named = self.named_legs(rows).tolist()
        return [self.tube_ids[k][n] for k, n in zip(rows.tolist(), named, strict=True)]

    def named_legs(self, rows: IntArray) -> NDArray[np.int64]:
        """The legs ``rows`` are on, as their states and events name them: the current one,
        the last once completed (``leg`` is then the number of legs, as ``utm sim``'s)."""
        return self.legs.named(rows, self.leg[rows])

    def reroute(self, k: int, rest: Sequence[Leg]) -> None:
        """Row k flies ``rest`` after its current leg (re-routing in flight): the legs up to
        the current one stay, the ones after it are replaced."""
        if not rest:
            raise ValueError("a re-route needs at least one leg after the current one")
        leg = int(self.leg[k])
        route = [*list(self.uavs[k].route)[: leg + 1], *rest]
        self.uavs = (*self.uavs[:k], replace(self.uavs[k], route=tuple(route)), *self.uavs[k + 1 :])
        self.tube_ids[k] = [t.id for t in route]
        self._encode_route(k)
        self.route_changes[k] += 1
        self.legs.set_route(k, route)  # type: ignore[arg-type]
        self.n_legs = self.legs.n_legs
        if self.geometry is not None:
            self._index_tubes(self.tube_ids[k])
            width = len(route)
            if width > self._leg_tube.shape[1]:  # a longer route than any so far
                grow = ((0, 0), (0, width - self._leg_tube.shape[1]))
                # Other rows' new columns repeat their last leg's tube, as _set_legs pads.
                self._leg_tube = np.pad(self._leg_tube, grow, mode="edge")
                self._leg_exit = np.pad(self._leg_exit, grow, constant_values=-2)
                self._leg_then = np.pad(self._leg_then, grow, constant_values=-1)
            self._set_legs(k)

    def _encode_route(self, k: int) -> None:
        """Row k's :attr:`encoded_tubes` from its route now, widening the table for a route
        longer than any before (other rows' new columns repeat their last tube)."""
        names = [t.encode() for t in self.tube_ids[k]]
        if len(names) > self.encoded_tubes.shape[1]:
            grow = ((0, 0), (0, len(names) - self.encoded_tubes.shape[1]))
            self.encoded_tubes = np.pad(self.encoded_tubes, grow, mode="edge")
        self.encoded_tubes[k, : len(names)] = names
        self.encoded_tubes[k, len(names) :] = names[-1]

    # -- leg switching and arrival --------------------------------------------------------

    def arrivals(self, p: FloatArray) -> Arrivals:
        """Leg switching on Assumption 4 (``utm.control.arrived`` on the current leg, one
        leg per step): ``utm sim``'s ``Legs.switch``; after its last leg a row is LANDING,
        its ``leg`` the number of its legs (:meth:`named_legs`: the last).

        Parameters
        ----------
        p : (M, 2) float
            Every row's position now (only the flying rows' are read).
        """
        rows = np.flatnonzero(self.phase == FLYING)
        if rows.size == 0:
            return Arrivals(rows, rows, rows)
        p1, p2, r_t, _ = self.legs.current(rows, self.leg[rows])
        done, last = self.legs.switch(
            self.leg, rows, arrived(p[rows], p1, p2, r_t, self.params.eps_0)
        )
        self.phase[last] = LANDING
        return Arrivals(done, last, self.leg[done] - 1)

    # -- departures -----------------------------------------------------------------------

    def departures(self, t: float, heard: Heard) -> IntArray:
        """The WAITING rows that depart now (they become FLYING; the caller puts their
        vehicles at ``starts`` with velocity ``v0``).

        Due rows depart when their start is clear of every neighbour heard: the simulator's
        rule (``utm.sim.departures.clear_to_enter``: 2 r_s clear, the first listed of a shared
        start goes) with the entry margin, each aged neighbour anywhere within its reach. Due
        at t <= 0: in the air at once, as ``utm sim``. A flying row of ours not heard back yet
        (a late step delays its first state) holds the starts near it, as two due at once
        would.
        """
        due = np.flatnonzero((self.phase == WAITING) & (self.departure <= t + 1e-9))
        if due.size == 0:
            return due
        now = due[self.departure[due] <= 0.0]
        later = due[self.departure[due] > 0.0]
        go = now
        if later.size:
            r_enter = self.params.r_s + 0.5 * self.margin
            ok = clear_to_enter(self.starts[later], heard.xi, r_enter)
            if heard.reach.size and float(heard.reach.max()) > 0.0:
                # Each aged neighbour anywhere within its own reach: a late one far off
                # must not hold every start (reaches grow with lag: docs/protocol.md).
                gap = np.linalg.norm(self.starts[later][:, None, :] - heard.xi[None, :, :], axis=2)
                ok &= ~np.any(gap - heard.reach[None, :] < 2.0 * r_enter, axis=1)
            flying = np.flatnonzero(self.phase == FLYING)
            unheard = flying[~np.isin(flying, self._own_rows(heard))]
            if unheard.size:
                gap = np.linalg.norm(
                    self.starts[later][:, None, :] - self.starts[unheard][None, :, :], axis=2
                )
                ok &= ~np.any(gap < 2.0 * r_enter, axis=1)
            clear = later[ok]
            if clear.size and self.detours is not None and self.geometry is not None:
                # As utm sim: a departure from a cluster node waits for room in its exit.
                clear = clear[room_to_depart(self._first_exit[clear], self._exit_room(heard))]
            go = np.concatenate([now, clear])
        self.phase[go] = FLYING
        self.leg[go] = 0
        return go

    def _exit_room(self, heard: Heard) -> ExitRoom:
        """The exits' room: the others' as their states heard show it, own flying rows' on
        their current tubes (known here, not a period late)."""
        assert self.geometry is not None
        others = self._own_rows(heard) < 0
        tube = np.fromiter(map(self._tube_index.get, heard.tubes, repeat(-1)), np.intp,
                           len(heard.tubes))[others]  # fmt: skip
        flying = np.flatnonzero(self.phase == FLYING)
        tube = np.concatenate([tube, self._leg_tube[flying, self.leg[flying]]])
        return ExitRoom(self.geometry, self._codes[tube][:, 2])

    # -- the law's step -------------------------------------------------------------------

    def commands(self, k: int, t: float, p: FloatArray, v: FloatArray, heard: Heard) -> Commands:
        """The flying rows' commands at step k (t = k h): the neighbours the law must see
        (:func:`heard_pairs`; never a row's own state heard back), what the remedy may assume
        of aged ones (:func:`aged_pairs`), the junction rule's walls decided on the states
        heard, the current leg's speed cap, then ``utm.sim.step.commands(..., heard=)``.

        Parameters
        ----------
        k : int
            Step number (t / h, rounded).
        t : float
        p, v : (M, 2) float
            Every row's position and velocity now (only the flying rows' are read).
        heard : Heard
        """
        rows = np.flatnonzero(self.phase == FLYING)
        if rows.size == 0:
            return Commands(rows, np.zeros((0, 2)), np.zeros(0, dtype=np.int_), np.zeros((0, 2)))
        p, v, l = p[rows], v[rows], self.l[rows]  # noqa: E741
        xi = filtered_position(p, v, l)
        self_row = self._own_rows(heard)
        # heard_pairs works on the flying rows: own indices mapped to positions in ``rows``.
        pos = np.full(len(self.names), -1, dtype=np.intp)
        pos[rows] = np.arange(rows.size)
        self_pos = np.where(self_row >= 0, pos[np.maximum(self_row, 0)], -1)
        r_avoid = self.params.r_a + self.params.r_s
        owner, j = heard_pairs(xi, p, heard.xi, heard.reach, heard.p, self_pos, r_avoid, self.r_d)
        aged = aged_pairs(
            k, self.h, xi[owner], rows[owner], heard.xi[j], heard.age[j], heard.reach[j],
            self.history, self.params,
        )  # fmt: skip
        walls = self._walls(t, rows, xi, heard, self_row)
        p1, p2, r_t, v_max = self.legs.flown(rows, self.leg[rows], self.v_max[rows])
        v_c, area = commands(
            p, v, l, v_max, p1, p2, r_t, self.params, self.r_d, self.h, walls,
            heard=(owner, heard.xi[j], aged),
        )  # fmt: skip
        self.history.keep(k, rows, xi)
        return Commands(rows, v_c, area, xi)

    def _own_rows(self, heard: Heard) -> IntArray:
        """The own row each state heard is of (a UAV of ours heard back), -1 for others'."""
        return np.fromiter(map(self.own.get, heard.uavs, repeat(-1)), np.intp, len(heard.uavs))

    def _walls(
        self,
        t: float,
        rows: IntArray,
        xi: FloatArray,
        heard: Heard,
        self_row: IntArray,
    ) -> tuple[IntArray, FloatArray] | None:
        """The junction rule's wall points of the flying ``rows``, decided on the states
        heard, as each agent decides on what it hears: one ``junction_walls`` on every state
        heard (own rows' as heard back), each own row reading its own; a row not heard back
        on its current tube yet (it departed or changed legs a step ago, or an agent, which
        never hears itself) is appended as it is now."""
        g = self.geometry
        if g is None:
            return None
        n_heard = len(heard.tubes)
        tube_index = self._tube_index.get
        heard_tube = np.fromiter(map(tube_index, heard.tubes, repeat(-1)), np.intp, n_heard)
        current = self._leg_tube[rows, self.leg[rows]]
        # Each own row's state heard back (-1: none): it stands for the row if it is on the
        # row's current tube; else the row is appended as it is now, and a stale state of it
        # stands for nobody (off every tube and core).
        heard_at = np.full(len(self.names), -1, dtype=np.intp)
        mine = np.flatnonzero(self_row >= 0)
        heard_at[self_row[mine]] = mine
        q = heard_at[rows]
        same = np.zeros(rows.size, dtype=bool)
        back = np.flatnonzero(q >= 0)
        same[back] = heard_tube[q[back]] == current[back]
        appended = np.flatnonzero(~same)
        blanked = q[(q >= 0) & ~same]
        where = np.where(same, q, 0)
        where[appended] = n_heard + np.arange(appended.size)
        tube = np.concatenate([heard_tube, current[appended]])
        tube[blanked] = -1
        if appended.size:
            xi_all = np.concatenate([heard.xi.reshape(-1, 2), xi[appended]])
        else:
            xi_all = heard.xi.reshape(-1, 2).copy()
        xi_all[blanked] = FAR
        # States older than the rule trusts, not yet a braked sender's (see junction_walls).
        trusted = (TRUSTED_PERIODS + 0.5) * self.h  # ages are whole periods (+ jitter)
        # Braked: nothing arrived from it for the time-out (Heard.braked; a late state of a
        # sender whose states still arrive is not), else by its age alone.
        braked = heard.age > self.neighbour_timeout if heard.braked is None else heard.braked
        late = (heard.age > trusted) & ~braked
        late_reach = np.full(tube.size, np.nan)
        late_reach[:n_heard] = np.where(late, heard.reach, np.nan)
        late_reach[blanked] = np.nan
        codes = self._codes[tube]
        arm, interior, on_exit = codes[:, 0], codes[:, 1], codes[:, 2]
        # Each own row knows the exit its own route takes (others' rows: unknown, -1), as an
        # agent does: don't block the box.
        next_exit = np.full(tube.size, -1, dtype=np.intp)
        next_exit[where] = self._exits_after(rows)
        then_exit = np.full(tube.size, -1, dtype=np.intp)
        then_exit[where] = self._leg_then[rows, self.leg[rows]]
        w = junction_walls(
            g, t, xi_all, arm, interior, self.core_tree, on_exit, next_exit,
            settle=TRUSTED_PERIODS * self.h, late_reach=late_reach, regions=self.regions,
            then_exit=then_exit,
        )  # fmt: skip
        hold = w.hold[where]
        n_hold = np.flatnonzero(hold).astype(np.intp)
        point = w.point[where[n_hold]]
        if self.detours is not None and w.no_room is not None:  # after: routes may change
            self._detour(t, rows, w, where, on_exit)
        return n_hold, point

    def _detour(
        self, t: float, rows: IntArray, w: Walls, where: IntArray, on_exit: IntArray
    ) -> None:
        """Rows held for room ``detour_after`` s take another exit (``utm.sim.detours``,
        the same decision on the states heard: ``on_exit`` of every state in view)."""
        assert self.detours is not None and self.geometry is not None
        assert w.no_room is not None and w.room_only is not None and w.before is not None
        due = due_for_detour(self.held_since, self.detour_count, rows, w.no_room[where], t,
                             self.detour_after, w.room_only[where])  # fmt: skip
        if not due.size:
            return
        room = ExitRoom(self.geometry, on_exit)
        avoid = self._exits_after(due)
        before = dict(zip(rows.tolist(), w.before[where].tolist(), strict=True))
        for k, e in zip(due.tolist(), avoid.tolist(), strict=True):
            destination = self.uavs[k].destination
            if destination is None:
                continue
            free = room.free_for(before[k])
            d = self.detours.plan(self.tube_ids[k], int(self.leg[k]), destination, free, e)
            if d is None:
                continue
            self.reroute(k, [self.detours.airspace.tube(x) for x in d.rest[1:]])
            room.take(d.exit)
            self.detour_count[k] += 1

    def _index_tubes(self, names: Sequence[str]) -> None:
        """Give each new tube id of ``names`` an index and its junction codes (arm, interior
        cluster, exit; -1 for none)."""
        assert self.geometry is not None
        g = self.geometry
        fresh = [n for n in dict.fromkeys(names) if n not in self._tube_index]
        if not fresh:
            return
        first = len(self._tube_index)
        self._tube_index.update((n, first + i) for i, n in enumerate(fresh))
        new = np.array(
            [(g.arm_of_tube.get(n, -1), g.interior_of_tube.get(n, -1), g.exit_of_tube.get(n, -1))
             for n in fresh],
            dtype=np.intp,
        ).reshape(-1, 3)  # fmt: skip
        self._codes = np.concatenate([self._codes[:-1], new, self._codes[-1:]])

    def _set_legs(self, k: int) -> None:
        """Row k's legs' tube indices, and their exits to be found again."""
        route = [self._tube_index[t] for t in self.tube_ids[k]]
        self._leg_tube[k, : len(route)] = route
        self._leg_tube[k, len(route) :] = route[-1]
        self._leg_exit[k] = -2

    def _exits_after(self, rows: IntArray) -> IntArray:
        """The exit each of ``rows``' routes takes out of the junction its current leg leads
        into (``JunctionGeometry.exits_after``, with the exit after it where it is tight in
        ``_leg_then``), -1 if none (found once per row and leg)."""
        assert self.geometry is not None
        legs = self.leg[rows]
        got = self._leg_exit[rows, legs]
        for n in np.flatnonzero(got == -2).tolist():
            k, leg = int(rows[n]), int(legs[n])
            route = self.tube_ids[k]
            e, then = self.geometry.exits_after(route[leg], route[leg + 1 :])
            got[n] = self._leg_exit[k, leg] = e
            self._leg_then[k, leg] = then
        return got


def junctions_of(scenario: Scenario) -> JunctionGeometry:
    """The scenario airspace's junctions compiled as ``utm sim`` compiles them
    (``utm.sim.junction_rule.JunctionRule.for_scenario``: its r_s, r_a, h, slowest v_max)."""
    return compile_junctions(
        scenario.airspace,
        scenario.params.r_s,
        scenario.params.r_a,
        v_ref=min(u.v_max for u in scenario.uavs),
        period=scenario.period,
    )
