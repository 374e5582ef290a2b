"""The junction rule (docs/junctions.md): who may pass a junction's stop line, and the wall.

One function, :func:`junction_walls`, decides for any set of UAVs (the M flying UAVs of
``utm sim``, or an agent and the neighbours it hears) which of them must hold before the
stop line of the junction they approach, and returns, for each holder, a **wall point**: the
projection of its filtered position on the stop line. Fed to ``utm.control.fleet_commands``
as one more neighbour (a virtual UAV standing on the stop line), it holds the UAV by the law's
own avoidance barrier and, with the discrete-time remedy, provably keeps its xi more than
2 r_s before the line. Nothing else of the law changes.

The decision reads, for every UAV, its filtered position and the tube of its current leg
(both in every state an agent publishes), the junction geometry (``utm.airspace.junctions``,
from the airspace and r_s, r_a) and the time. No identities, no messages, no central grant.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from utm.airspace.junctions import UNHELD_TIGHT, JunctionGeometry, compile_junctions
from utm.scenario import Scenario

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

TRUSTED_PERIODS = 2
"""How old (in control periods) a state may be for the rule to decide on it: a fresh state is
one step old (heard the step after it was published), one more step is lag the rule absorbs.
An arm also waits this long after it gains the turn, so that two processes whose views differ
by that lag never both see their own arm on top (docs/junctions.md, "Decided on late states")."""


@dataclass(frozen=True)
class Walls:
    """What :func:`junction_walls` decided for M UAVs.

    Attributes
    ----------
    hold : (M,) bool
        Must hold before its stop line this step.
    point : (M, 2) float
        The wall point of each holder (NaN where not holding).
    committed, candidate : (M,) bool
        Past its commit line (goes on whatever happens); in the claim region, uncommitted.
    no_room : (M,) bool, optional
        Candidates whose exit has no room for them (whatever else holds them); None when
        no exit was checked. ``utm.sim.detours`` times how long each waits for room.
    room_only : (M,) bool, optional
        Of those, the ones room alone holds: they have the turn and their cluster is free
        for them, so with room in another exit they would go now (a detour is taken then).
    before : (M,) int, optional
        Per candidate, the UAVs counted before it against any exit's room (its arm's
        committed UAVs and its arm's candidates nearer the line): an exit with ``queued``
        UAVs has room for it if ``queued + before < exit_capacity``.
    """

    hold: NDArray[np.bool_]
    point: FloatArray
    committed: NDArray[np.bool_]
    candidate: NDArray[np.bool_]
    no_room: NDArray[np.bool_] | None = None
    room_only: NDArray[np.bool_] | None = None
    before: IntArray | None = None

    def pairs(self) -> tuple[IntArray, FloatArray]:
        """``(pair_i, xi_j)`` rows to append to the law's neighbour pairs."""
        rows = np.flatnonzero(self.hold).astype(np.intp)
        return rows, self.point[rows]


def junction_walls(
    geometry: JunctionGeometry,
    t: float,
    xi: FloatArray,
    arm: IntArray,
    interior: IntArray,
    core_tree: cKDTree | None = None,
    on_exit: IntArray | None = None,
    next_exit: IntArray | None = None,
    settle: float = 0.0,
    late_reach: FloatArray | None = None,
    regions: tuple[FloatArray, FloatArray] | None = None,
    then_exit: IntArray | None = None,
) -> Walls:
    """Which of M UAVs hold before their stop line at time ``t``, and their wall points.

    A candidate goes when every occupant of its cluster is a committed UAV of its own arm
    (fewer than the cluster's batch cap), no arm with a candidate ranks above its arm, and
    its exit has room for it ("don't block the box": the UAVs on the exit, its arm's
    committed UAVs and its arm's candidates ahead of it, plus itself, fit in the exit's
    ``exit_capacity``).

    Parameters
    ----------
    geometry : JunctionGeometry
    t : float
        Time, s (the same clock for every UAV: it rotates the arms' priority).
    xi : (M, 2) float
        Filtered positions.
    arm : (M,) int
        Arm index of each UAV's current tube (``geometry.arm_of_tube``), -1 if none.
    interior : (M,) int
        Cluster of each UAV's current tube if interior to one
        (``geometry.interior_of_tube``), -1 if none.
    core_tree : cKDTree, optional
        A tree on ``geometry.core_xy`` (built if not given).
    on_exit : (M,) int, optional
        Exit index of each UAV's current tube (``geometry.exit_of_tube``), -1 if none.
    next_exit : (M,) int, optional
        The exit each UAV's route takes out of the cluster its arm leads into
        (``geometry.exit_after``), -1 if none or unknown (no room check for that UAV).
        Without ``on_exit`` and ``next_exit`` nobody's room is checked.
    settle : float
        An arm goes only if it has ranked top among its cluster's candidate arms both at
        ``t`` and at ``t - settle`` (s; ``TRUSTED_PERIODS`` periods in ``utm sim`` and every
        process of a fleet).
    late_reach : (M,) float, optional
        For a UAV known only from a late state (older than the rule trusts, younger than
        the neighbour time-out after which a sender is braked): how far it may be from its
        ``xi`` (its reach); NaN for the others. Whether it has committed since is unknown, so
        it counts as an occupant of every cluster whose ``regions`` disk its reach touches:
        no candidate there goes. Needs ``regions``.
    regions : ((C, 2), (C,)) float, optional
        Each cluster's :meth:`JunctionGeometry.region` disk (:func:`cluster_regions`).
    then_exit : (M,) int, optional
        Where ``next_exit`` is a tight exit (``JunctionGeometry.exit_tight``: it feeds an
        arm of another cluster that cannot hold the UAV beyond this core), the exit the
        route then takes out of that cluster (``geometry.exits_after``); -1 if unknown (not
        checked). A candidate goes into a tight exit only when that exit too has room for
        it ("Don't block the next box", docs/junctions.md); without room it holds for room
        (``Walls.no_room``) and may detour.

    Returns
    -------
    Walls
    """
    g = geometry
    m = xi.shape[0]
    hold = np.zeros(m, dtype=bool)
    point = np.full((m, 2), np.nan)
    committed = np.zeros(m, dtype=bool)
    candidate = np.zeros(m, dtype=bool)
    c_n = g.n_clusters
    if m == 0 or c_n == 0:
        return Walls(hold, point, committed, candidate)
    occ = _occupancy(g, xi, arm, interior, core_tree)
    on_arm, a, s, com, cand = occ.on_arm, occ.arm, occ.s, occ.com, occ.cand
    committed[on_arm[com]] = True
    candidate[on_arm[cand]] = True
    occ_arm, occ_cluster, unattributed = occ.occ_arm, occ.occ_cluster, occ.unattributed
    if late_reach is not None and regions is not None:
        unattributed = unattributed + _late_occupants(xi, late_reach, regions)

    # Candidates: the arms' priority rotates with the clock; an arm goes only if no arm with
    # a candidate ranks above it, and every occupant of the cluster is its own.
    ca = a[cand]
    if ca.size:
        cc = g.arm_cluster[ca]
        own = occ_arm[g.arm_path[ca]]
        free = (unattributed[cc] == 0) & (occ_cluster[cc] == own) & (own < g.cluster_cap[cc])
        go = free & _on_top(g, ca, cc, t)
        if settle > 0.0:
            go &= _on_top(g, ca, cc, t - settle)
        no_room = room_only = before = None
        if on_exit is not None and next_exit is not None:
            nxt = next_exit[on_arm[cand]]
            room, ahead = _room(g, on_exit, nxt, ca, own, s[cand] - g.arm_wall[ca])
            beyond, next_free = _room_beyond(
                g, nxt, then_exit, on_arm[cand], on_exit, ca, occ_arm, occ_cluster, unattributed
            )
            room &= beyond
            go &= next_free
            no_room = np.zeros(m, dtype=bool)
            no_room[on_arm[cand][~room]] = True
            room_only = np.zeros(m, dtype=bool)
            room_only[on_arm[cand][go & ~room]] = True
            before = np.zeros(m, dtype=np.intp)
            before[on_arm[cand]] = own + ahead
            go &= room
        rows = on_arm[cand][~go]
        hold[rows] = True
        stop = s[cand][~go] - g.arm_wall[ca[~go]]
        point[rows] = xi[rows] + stop[:, None] * g.arm_u[ca[~go]]
        return Walls(hold, point, committed, candidate, no_room, room_only, before)
    return Walls(hold, point, committed, candidate)


def _on_top(g: JunctionGeometry, ca: IntArray, cc: IntArray, t: float) -> NDArray[np.bool_]:
    """Per candidate (arm ``ca`` of cluster ``cc``): does its arm rank top among the arms
    with a candidate at time ``t``? (The priority rotates with the clock.)"""
    turn = np.floor(t / g.cluster_turn[cc]).astype(np.int64)
    prio = (g.arm_rank[ca] - turn) % g.cluster_n_arms[cc]
    best = np.full(g.n_clusters, np.iinfo(np.int64).max)
    np.minimum.at(best, cc, prio)
    return prio == best[cc]


def _room_beyond(
    g: JunctionGeometry,
    nxt: IntArray,
    then_exit: IntArray | None,
    rows: IntArray,
    on_exit: IntArray,
    ca: IntArray,
    occ_arm: IntArray,
    occ_cluster: IntArray,
    unattributed: IntArray,
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Per candidate (rows ``rows``, next exits ``nxt``) whose exit is tight (it feeds an
    arm p of another cluster B that cannot hold it beyond this core): has the exit its route
    then takes out of B room for it, p's committed UAVs and p's candidates (don't block the
    next box either)? And is B free for p now (every occupant of B a committed UAV of p:
    a tight arm holds nobody, so the UAV goes on through B)? Both True elsewhere; the room
    also where that exit is unknown."""
    n = len(nxt)
    room = np.ones(n, dtype=bool)
    free = np.ones(n, dtype=bool)
    if not len(g.exit_tight):
        return room, free
    known = nxt >= 0
    tight = np.zeros(n, dtype=bool)
    tight[known] = g.exit_tight[nxt[known]]
    if UNHELD_TIGHT:
        j = np.flatnonzero(tight)
        p = g.exit_feeds[nxt[j]]
        b = np.zeros(g.n_paths, dtype=np.intp)
        b[g.arm_path] = g.arm_cluster
        free[j] = (unattributed[b[p]] == 0) & (occ_cluster[b[p]] == occ_arm[p])
    if then_exit is None:
        return room, free
    after = then_exit[rows]
    j = np.flatnonzero(tight & (after >= 0))
    if not j.size:
        return room, free
    p = g.exit_feeds[nxt[j]]
    queued = np.bincount(on_exit[on_exit >= 0], minlength=len(g.exit_capacity))
    cand_p = np.bincount(g.arm_path[ca], minlength=g.n_paths)
    e = after[j]
    room[j] = queued[e] + occ_arm[p] + cand_p[p] + 1 <= g.exit_capacity[e]
    return room, free


def _late_occupants(
    xi: FloatArray, late_reach: FloatArray, regions: tuple[FloatArray, FloatArray]
) -> IntArray:
    """Per cluster, the UAVs known from late states whose reach touches its region disk."""
    centre, radius = regions
    late = np.flatnonzero(np.isfinite(late_reach))
    if not late.size or not len(radius):
        return np.zeros(len(radius), dtype=np.intp)
    gap = np.linalg.norm(xi[late, None, :] - centre[None, :, :], axis=2)
    return np.count_nonzero(gap <= radius[None, :] + late_reach[late, None], axis=0)


def cluster_regions(g: JunctionGeometry) -> tuple[FloatArray, FloatArray]:
    """Every cluster's :meth:`JunctionGeometry.region` disk: centres (C, 2), radii (C,)."""
    disks = [g.region(c) for c in range(g.n_clusters)]
    centre = np.array([d[0] for d in disks], dtype=float).reshape(-1, 2)
    return centre, np.array([d[1] for d in disks], dtype=float)


@dataclass(frozen=True)
class _Occupancy:
    on_arm: IntArray  # rows on an arm tube
    arm: IntArray  # their arms
    s: FloatArray  # their distance before the arm's node
    com: NDArray[np.bool_]  # committed (of on_arm)
    cand: NDArray[np.bool_]  # candidate (of on_arm)
    occ_arm: IntArray  # committed UAVs per arm path
    occ_cluster: IntArray  # committed UAVs per cluster
    unattributed: IntArray  # other occupants per cluster


def _occupancy(
    g: JunctionGeometry,
    xi: FloatArray,
    arm: IntArray,
    interior: IntArray,
    core_tree: cKDTree | None,
) -> _Occupancy:
    """Who is committed, a candidate, an occupant of which cluster (docs/junctions.md)."""
    m = xi.shape[0]
    c_n = g.n_clusters
    on_arm = np.flatnonzero(arm >= 0)
    a = arm[on_arm]
    s = np.einsum("kj,kj->k", g.arm_end[a] - xi[on_arm], g.arm_u[a])
    lim = g.arm_wall[a] + 2.0 * g.r_s
    com = s <= lim
    cand = ~com & (s <= lim + g.claim)
    candidate = np.zeros(m, dtype=bool)
    candidate[on_arm[cand]] = True

    # Occupants: committed UAVs (attributed to their arm), and, unattributed, UAVs on an
    # interior tube or in a core disk (other than those on one of the cluster's own arms).
    cl_of = np.full(m, -1, dtype=np.intp)
    cl_of[on_arm] = g.arm_cluster[a]
    # An arm's committed UAVs, over all its tubes (an arm is a chain through waypoints).
    occ_arm = np.bincount(g.arm_path[a[com]], minlength=g.n_paths)
    occ_cluster = np.bincount(g.arm_cluster[a[com]], minlength=c_n)
    unattributed = np.bincount(interior[interior >= 0], minlength=c_n)
    tree = core_tree if core_tree is not None else cKDTree(g.core_xy)
    # Every (core, UAV) pair within the largest core radius, in C (no Python list per UAV);
    # the exact test below decides, and the keys are deduplicated (order does not matter).
    near = tree.sparse_distance_matrix(
        cKDTree(xi, balanced_tree=False, compact_nodes=False),
        float(g.core_radius.max()),
        output_type="ndarray",
    )
    if near.size:
        who = near["j"].astype(np.intp)
        q = near["i"].astype(np.intp)
        inside = np.linalg.norm(xi[who] - g.core_xy[q], axis=1) <= g.core_radius[q]
        who, cq = who[inside], g.core_cluster[q[inside]]
        # Once per (UAV, cluster); a UAV on one of the cluster's arms is attributed instead.
        key = np.unique(who * c_n + cq)
        who, cq = key // c_n, key % c_n
        # Nor a candidate of another cluster (held or about to be at that cluster's stop
        # line, inside this core where two clusters' nodes are close): it waits for the
        # other cluster, not for this one, and counts against this cluster's exit room.
        keep = (cl_of[who] != cq) & (interior[who] != cq) & ~candidate[who]
        unattributed += np.bincount(cq[keep], minlength=c_n)

    return _Occupancy(on_arm, a, s, com, cand, occ_arm, occ_cluster, unattributed)


def _room(
    g: JunctionGeometry,
    on_exit: IntArray,
    exit_c: IntArray,
    arm_c: IntArray,
    own: IntArray,
    to_line: FloatArray,
) -> tuple[NDArray[np.bool_], IntArray]:
    """Per candidate: does its exit have room for it? (True where its exit is unknown.)
    And how many of its arm's candidates are nearer the stop line.

    Counted on the exit: every UAV on it (also those committed at the next junction: on an
    exit shorter than that junction's stop line needs, every UAV is committed there at
    once, and the room of 1 must still mean one at a time); ahead of the candidate: its
    arm's committed UAVs (whatever their exits: a UAV does not say where it goes next) and
    its arm's candidates nearer the stop line.
    """
    n_e = len(g.exit_capacity)
    queued = np.bincount(on_exit[on_exit >= 0], minlength=n_e)
    path = g.arm_path[arm_c]
    order = np.lexsort((to_line, path))
    ahead = np.empty(len(order), dtype=np.intp)
    sorted_path = path[order]
    first = np.searchsorted(sorted_path, sorted_path, side="left")
    ahead[order] = np.arange(len(order)) - first
    known = exit_c >= 0
    e = np.where(known, exit_c, 0)
    need = queued[e] + own + ahead + 1 if n_e else np.zeros(len(e), dtype=np.intp)
    cap = g.exit_capacity[e] if n_e else np.zeros(len(e), dtype=np.intp)
    return ~known | (need <= cap), ahead


@dataclass(frozen=True)
class JunctionRule:
    """The junction rule bound to a scenario's routes (what ``utm sim`` calls every step).

    Attributes
    ----------
    geometry : JunctionGeometry
    leg_arm, leg_interior : (N, L) int
        Arm index / interior cluster of every UAV's every leg (-1: none).
    leg_on_exit, leg_next_exit : (N, L) int
        Exit the leg's tube is on, and the exit the route takes out of the cluster the
        leg's arm leads into (-1: none).
    leg_then_exit : (N, L) int
        Where that exit feeds another cluster, the exit the route then takes out of it.
    settle : float
        How long an arm waits after it gains the turn (``junction_walls``), s.
    """

    geometry: JunctionGeometry
    leg_arm: NDArray[np.intp]
    leg_interior: NDArray[np.intp]
    core_tree: cKDTree
    leg_on_exit: NDArray[np.intp]
    leg_next_exit: NDArray[np.intp]
    settle: float = 0.0
    leg_then_exit: NDArray[np.intp] | None = None

    @classmethod
    def for_scenario(cls, scenario: Scenario) -> JunctionRule:
        """Compile the airspace's junctions with the scenario's r_s, r_a, h, slowest v_max."""
        v_ref = min(u.v_max for u in scenario.uavs)
        geometry = compile_junctions(
            scenario.airspace,
            scenario.params.r_s,
            scenario.params.r_a,
            v_ref=v_ref,
            period=scenario.period,
        )
        settle = TRUSTED_PERIODS * scenario.period
        return cls.of(geometry, [u.route for u in scenario.uavs], settle)

    @classmethod
    def of(
        cls,
        geometry: JunctionGeometry,
        routes: list[tuple[str, ...]],
        settle: float = 0.0,
        width: int = 0,
    ) -> JunctionRule:
        """Bind ``geometry`` to routes (tube ids per UAV), in arrays of at least ``width``
        legs (room for routes that grow in flight)."""
        width = max([width, *(len(r) for r in routes)])
        leg_arm = np.full((len(routes), width), -1, dtype=np.intp)
        leg_interior = np.full((len(routes), width), -1, dtype=np.intp)
        leg_on_exit = np.full((len(routes), width), -1, dtype=np.intp)
        leg_next_exit = np.full((len(routes), width), -1, dtype=np.intp)
        leg_then_exit = np.full((len(routes), width), -1, dtype=np.intp)
        for i, route in enumerate(routes):
            for k, tube in enumerate(route):
                leg_arm[i, k] = geometry.arm_of_tube.get(tube, -1)
                leg_interior[i, k] = geometry.interior_of_tube.get(tube, -1)
                leg_on_exit[i, k] = geometry.exit_of_tube.get(tube, -1)
                if leg_arm[i, k] >= 0:
                    leg_next_exit[i, k], leg_then_exit[i, k] = geometry.exits_after(
                        tube, route[k + 1 :]
                    )
        tree = cKDTree(geometry.core_xy if len(geometry.core_xy) else np.zeros((0, 2)))
        return cls(
            geometry, leg_arm, leg_interior, tree, leg_on_exit, leg_next_exit, settle,
            leg_then_exit,
        )  # fmt: skip

    @property
    def active(self) -> bool:
        """Has the airspace any junction at all?"""
        return self.geometry.n_clusters > 0

    def walls(self, t: float, rows: IntArray, leg: NDArray[np.int64], xi: FloatArray) -> Walls:
        """:func:`junction_walls` for flying UAVs ``rows`` on legs ``leg`` (clipped)."""
        k = np.minimum(leg, self.leg_arm.shape[1] - 1)
        return junction_walls(
            self.geometry,
            t,
            xi,
            self.leg_arm[rows, k],
            self.leg_interior[rows, k],
            self.core_tree,
            on_exit=self.leg_on_exit[rows, k],
            next_exit=self.leg_next_exit[rows, k],
            settle=self.settle,
            then_exit=None if self.leg_then_exit is None else self.leg_then_exit[rows, k],
        )


def listen_region(geometry: JunctionGeometry, tube: str) -> tuple[FloatArray, float] | None:
    """Disk (centre, radius m) an agent on ``tube`` must hear for the rule; None if none.

    The region of the cluster that ``tube`` is an arm or an interior tube of.
    """
    arm = geometry.arm_of_tube.get(tube)
    cluster = geometry.interior_of_tube.get(tube) if arm is None else int(geometry.arm_cluster[arm])
    if cluster is None:
        return None
    return geometry.region(cluster)
