"""Junction geometry for the junction rule (docs/junctions.md): clusters, arms, cores, walls.

A **junction** is a node where two or more tubes end (a merge or a crossing, head-on or at
any angle). Around each node of a junction lies its **core**: the disk beyond which the bands
of any two tubes at that node are at least ``gap`` apart (so UAVs in different bands beyond
it cannot interact). Each tube that ends at a junction from outside is an **arm**; on it, at
``wall = core + r_a`` before the node, a **stop line** is drawn. Junctions whose arms are too
short for their stop line and claim region are merged with the upstream node into one
**cluster** (two close junctions, a U-turn through two nodes...); the tubes between the
members of a cluster are interior.

Everything here is geometry of the airspace and of r_s, r_a: no UAV, no time. The rule that
uses it is ``utm.sim.junction_rule``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import shapely
import yaml
from numpy.typing import NDArray

from utm import yamlcompose
from utm.airspace.model import Airspace, Node, Tube
from utm.errors import Problem
from utm.gcpause import gc_paused
from utm.tube_frame import tube_axes
from utm.yamlsource import MAX_DEPTH

MAX_CLUSTER_NODES = 12
"""A cluster grows by merging upstream nodes up to this many nodes; beyond, a warning."""

BATCH_CAP = 4
"""Most committed UAVs of one arm in a cluster where some movement turns back (below)."""

UNHELD_TIGHT = True
"""Tight arms (shorter than their stop line needs, between two clusters the cap kept apart)
hold nobody: every UAV on one is committed at its cluster."""

CLEAR_STANDING = True
"""Stop lines and exit queues lie where a standing UAV is out of avoidance range of other tubes."""

MIN_ANGLE_DEG = 10.0
"""Two tubes at a node closer in direction than this run together: a warning."""

UNLIMITED = np.iinfo(np.int32).max
"""The room of an exit no queue can stand on, and the batch cap where none applies."""

_SAMPLES = 17  # points across a band's cross-section when measuring band separations
_STEP = 1.0  # m: spacing of the points along an arm where standing UAVs are checked
_FAR = 1.0e4  # m: separation distances are capped here (tubes that never part)


@dataclass(frozen=True)
class JunctionWarning:
    """Junction geometry the rule cannot handle well, at a node (and a tube, if one)."""

    node: str
    tube: str | None
    message: str


@dataclass(frozen=True)
class JunctionGeometry:
    """The compiled junctions of an airspace for given r_s, r_a.

    Arrays are indexed by arm (K), cluster (C) or core node (Q).

    Attributes
    ----------
    r_s, r_a, gap, claim : float
        Safety and avoidance radii, the band separation beyond a core (m), and the length
        of the claim region before each commit line (m).
    arm_tubes : tuple of str
        Tube id of each **arm tube** (K): the tubes of every arm, an arm being the tube
        into a cluster node and the waypoint tubes before it (see :func:`compile_junctions`),
        its last tube first.
    arm_cluster, arm_rank : (K,) int
        Cluster of each arm tube and its arm's rank among its cluster's arms (turn order).
    arm_end, arm_u : (K, 2) float
        End point and unit direction of each arm tube (its own, not the arm's).
    arm_wall : (K,) float
        Distance of the arm's stop line before the arm tube's end, m, measured along the
        chain (negative: the stop line lies on a later tube of the arm). So for a UAV on
        arm tube k with ``s = (arm_end[k] - xi) . arm_u[k]``, ``s - arm_wall[k]`` is its
        distance to the stop line whichever tube of the arm it is on.
    arm_half_width : (K,) float
    cluster_nodes : tuple of tuple of str
        Node ids of each cluster.
    cluster_n_arms : (C,) int
    cluster_turn : (C,) float
        Turn period of each cluster, s (the arm of highest priority rotates every period).
    cluster_cap : (C,) int
        Most committed UAVs of one arm at a time: :data:`BATCH_CAP` where a tube leaving a
        node of the cluster turns back by more than 90 degrees from a tube arriving there
        (a UAV turning back meets its own batch's followers), else no limit.
    core_xy : (Q, 2) float, core_radius : (Q,) float, core_cluster : (Q,) int
        The core disks of every cluster member node.
    arm_of_tube : dict
        Tube id to arm tube index.
    interior_of_tube : dict
        Tube id (both ends in one cluster) to cluster index.
    warnings : tuple of JunctionWarning
    arm_path : (K,) int
        The arm each arm tube belongs to (0 .. n_paths - 1): the rule counts an arm's
        committed UAVs over all its tubes. ``arange(K)`` where every arm is one tube.
    arm_start : (K, 2) float
        Start point of each arm tube.
    arm_last : (K,) bool
        The arm tube holding the far end of its arm's claim region (its first tube).
    exit_of_tube : dict
        Tube id to exit index (E) for every tube of every cluster's exit chains: a tube
        leaving a cluster node and the pass-through tubes after it (see ``_exits``).
    exit_capacity : (E,) int
        How many UAVs each exit has room for between its cluster's core and where a queue
        on it stands ("don't block the box", docs/junctions.md).
    exit_cluster : (E,) int
        The cluster each exit leaves.
    exit_feeds : (E,) int
        The arm (path index) of another cluster each exit is the whole chain of, where it
        ends at a node of another cluster; -1 elsewhere.
    exit_tight : (E,) bool
        Exits that feed an arm whose stop line, commit margin and claim region do not fit
        on the exit beyond its own cluster's core: the downstream cluster's queue, or its
        committed UAVs, would stand in this core. The junction rule lets a UAV into such an
        exit only when the exit it then takes out of the downstream cluster has room too
        ("Don't block the next box", docs/junctions.md).
    """

    r_s: float
    r_a: float
    gap: float
    claim: float
    arm_tubes: tuple[str, ...]
    arm_cluster: NDArray[np.int_]
    arm_rank: NDArray[np.int_]
    arm_end: NDArray[np.float64]
    arm_u: NDArray[np.float64]
    arm_wall: NDArray[np.float64]
    arm_half_width: NDArray[np.float64]
    cluster_nodes: tuple[tuple[str, ...], ...]
    cluster_n_arms: NDArray[np.int_]
    cluster_turn: NDArray[np.float64]
    cluster_cap: NDArray[np.int_]
    core_xy: NDArray[np.float64]
    core_radius: NDArray[np.float64]
    core_cluster: NDArray[np.int_]
    arm_of_tube: dict[str, int] = field(default_factory=dict)
    interior_of_tube: dict[str, int] = field(default_factory=dict)
    warnings: tuple[JunctionWarning, ...] = ()
    arm_path: NDArray[np.int_] = field(default_factory=lambda: np.zeros(0, dtype=np.int_))
    arm_start: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 2)))
    arm_last: NDArray[np.bool_] = field(default_factory=lambda: np.zeros(0, dtype=bool))
    exit_of_tube: dict[str, int] = field(default_factory=dict)
    exit_capacity: NDArray[np.int_] = field(default_factory=lambda: np.zeros(0, dtype=np.int_))
    exit_cluster: NDArray[np.int_] = field(default_factory=lambda: np.zeros(0, dtype=np.int_))
    exit_feeds: NDArray[np.int_] = field(default_factory=lambda: np.zeros(0, dtype=np.int_))
    exit_tight: NDArray[np.bool_] = field(default_factory=lambda: np.zeros(0, dtype=bool))

    def exit_after(self, tube: str, ahead: Sequence[str]) -> int:
        """The exit a UAV on arm tube ``tube`` takes out of the cluster it approaches, its
        route going on with ``ahead`` (the tubes after ``tube``); -1: none (not on an arm, or
        the route ends inside the cluster)."""
        return self.exits_after(tube, ahead)[0]

    def exits_after(self, tube: str, ahead: Sequence[str]) -> tuple[int, int]:
        """:meth:`exit_after`, and the exit the route then takes out of the cluster that
        exit feeds (``exit_feeds``; -1 if it feeds none or the route ends there)."""
        k = self.arm_of_tube.get(tube)
        if k is None:
            return -1, -1
        path, cluster = int(self.arm_path[k]), int(self.arm_cluster[k])
        for n, name in enumerate(ahead):
            j = self.arm_of_tube.get(name)
            if j is not None and int(self.arm_path[j]) == path:
                continue  # further along the same arm
            if self.interior_of_tube.get(name) == cluster:
                continue
            e = self.exit_of_tube.get(name, -1)
            if e < 0 or len(self.exit_feeds) == 0 or self.exit_feeds[e] < 0:
                return e, -1
            # The exit's chain is the fed arm: go on from its last tube on the route.
            last = n
            while last + 1 < len(ahead) and self.exit_of_tube.get(ahead[last + 1]) == e:
                last += 1
            return e, self.exit_after(ahead[last], ahead[last + 1 :])
        return -1, -1

    @property
    def n_paths(self) -> int:
        """Number of arms (paths into a cluster), each of one or more arm tubes."""
        return int(self.arm_path.max()) + 1 if len(self.arm_path) else 0

    @property
    def n_clusters(self) -> int:
        """Number of junction clusters."""
        return len(self.cluster_nodes)

    def region(self, cluster: int) -> tuple[NDArray[np.float64], float]:
        """Centre and radius of the disk holding everything the rule of ``cluster`` reads.

        A UAV approaching the cluster must hear the states of every UAV in it (its core,
        its arms' commit and claim regions): ``(centre (2,), radius m)``.
        """
        q = self.core_cluster == cluster
        arms = (self.arm_cluster == cluster) & self.arm_last
        far = self.arm_end[arms] - self.arm_u[arms] * (
            self.arm_wall[arms, None] + 2 * self.r_s + self.claim
        )
        # The bends of arms of several tubes (their other tubes' starts).
        bends = (self.arm_cluster == cluster) & ~self.arm_last
        corners = self.arm_start[bends]
        pts = np.concatenate([self.core_xy[q], far, corners])
        centre = pts.mean(axis=0)
        reach = np.concatenate(
            [
                np.linalg.norm(self.core_xy[q] - centre, axis=1) + self.core_radius[q],
                np.linalg.norm(far - centre, axis=1) + self.arm_half_width[arms] + self.gap,
                np.linalg.norm(corners - centre, axis=1) + self.arm_half_width[bends] + self.gap,
            ]
        )
        return centre, float(reach.max())


def separation_distance(
    d1: NDArray[np.float64],
    r1: NDArray[np.float64],
    d2: NDArray[np.float64],
    r2: NDArray[np.float64],
    gap: float,
) -> NDArray[np.float64]:
    """Least s >= 0 beyond which band 1 is at least ``gap`` from band 2, per pair (P,).

    Both bands start at the same node (the origin) and run along unit rays d1, d2 (P, 2) with
    half-widths r1, r2 (P,); band 2 is taken as a half-infinite strip (conservative). The
    distance from band 1's cross-section at s to band 2 is measured on ``_SAMPLES`` points of
    the cross-section, and s is found by bisection (the distance grows with s).
    """
    n1 = np.stack([-d1[:, 1], d1[:, 0]], axis=1)
    n2 = np.stack([-d2[:, 1], d2[:, 0]], axis=1)
    t = np.linspace(-1.0, 1.0, _SAMPLES)

    def dist(s: NDArray[np.float64]) -> NDArray[np.float64]:
        q = (
            s[:, None, None] * d1[:, None, :]
            + (t[None, :, None] * r1[:, None, None]) * n1[:, None, :]
        )
        a = np.einsum("pkj,pj->pk", q, d2)
        b = np.einsum("pkj,pj->pk", q, n2)
        da = np.maximum(-a, 0.0)
        db = np.maximum(np.abs(b) - r2[:, None], 0.0)
        return np.asarray(np.hypot(da, db).min(axis=1))

    lo = np.zeros(len(d1))
    hi = np.full(len(d1), _FAR)
    ok_far = dist(hi) >= gap
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        good = dist(mid) >= gap
        hi = np.where(good, mid, hi)
        lo = np.where(good, lo, mid)
    return np.where(ok_far, hi, _FAR)


def _grouped(tubes: list[Tube], by: list[str]) -> list[Tube]:
    """``tubes`` stably grouped by ``by``, groups in order of first appearance."""
    first: dict[str, int] = {}
    for k, key in enumerate(by):
        first.setdefault(key, k)
    order = sorted(range(len(tubes)), key=lambda k: first[by[k]])
    return [tubes[k] for k in order]


class _Network:
    """The airspace graph as plain lists and floats, read once (a city has 10^5 nodes).

    ``ins[n]`` / ``outs[n]``: the tubes into / out of node n, in networkx's edge order;
    ``direction[t]``: tube t's unit direction, the same floats as ``Tube.direction``.
    """

    def __init__(self, airspace: Airspace) -> None:
        tubes = airspace.tubes
        self.airspace = airspace
        self.ins: dict[str, list[Tube]] = {n: [] for n in airspace.nodes}
        self.outs: dict[str, list[Tube]] = {n: [] for n in airspace.nodes}
        for t in tubes.values():
            self.ins[t.to_node].append(t)
            self.outs[t.from_node].append(t)
        # networkx lists a node's edges grouped by neighbour (in order of its first edge),
        # then by insertion: the same order, unless one neighbour has edges apart.
        for at in self.ins.values():
            if len(at) > 2:
                at[:] = _grouped(at, [t.from_node for t in at])
        for at in self.outs.values():
            if len(at) > 2:
                at[:] = _grouped(at, [t.to_node for t in at])
        start = np.array([t.start for t in tubes.values()], dtype=float).reshape(-1, 2)
        end = np.array([t.end for t in tubes.values()], dtype=float).reshape(-1, 2)
        unit = tube_axes(start, end)[0]
        self.direction: dict[str, tuple[float, float]] = dict(
            zip(tubes, map(tuple, unit.tolist()), strict=True)
        )
        self.length: dict[str, float] = {k: t.length for k, t in tubes.items()}

    def dot(self, a: Tube, b: Tube) -> float:
        """Cosine of the angle between the directions of tubes a and b."""
        (ax, ay), (bx, by) = self.direction[a.id], self.direction[b.id]
        return ax * bx + ay * by

    def rays(self, node: str) -> list[tuple[Tube, tuple[float, float]]]:
        """Tubes at ``node``, incoming first: (tube, unit ray pointing away from the node)."""
        out: list[tuple[Tube, tuple[float, float]]] = []
        for t in self.ins[node]:
            x, y = self.direction[t.id]
            out.append((t, (-x, -y)))
        for t in self.outs[node]:
            out.append((t, self.direction[t.id]))
        return out


def core_radii(
    net: _Network, nodes: list[str], gap: float
) -> tuple[dict[str, float], list[JunctionWarning]]:
    """Core radius of each node (m): the largest pairwise separation distance at it, and the
    warnings of tubes leaving it less than :data:`MIN_ANGLE_DEG` apart."""
    pairs_d1: list[tuple[float, float]] = []
    pairs_d2: list[tuple[float, float]] = []
    r1: list[float] = []
    r2: list[float] = []
    owner: list[int] = []
    warnings: list[JunctionWarning] = []
    for k, node in enumerate(nodes):
        rays = net.rays(node)
        for i, (ti, di) in enumerate(rays):
            for j, (tj, dj) in enumerate(rays):
                if i == j:
                    continue
                if ti.from_node == tj.to_node and ti.to_node == tj.from_node:
                    # The two directions of one two-way street share a band all along:
                    # their opposing streams meet everywhere, not at the node (see
                    # docs/junctions.md); the core does not try to part them.
                    continue
                pairs_d1.append(di)
                pairs_d2.append(dj)
                r1.append(ti.half_width)
                r2.append(tj.half_width)
                owner.append(k)
                if i < j:
                    cosine = di[0] * dj[0] + di[1] * dj[1]
                    angle = math.degrees(math.acos(max(-1.0, min(1.0, cosine))))
                    if angle < MIN_ANGLE_DEG:
                        warnings.append(
                            JunctionWarning(
                                node,
                                tj.id,
                                f"tubes {ti.id!r} and {tj.id!r} leave node {node!r} only "
                                f"{angle:.1f} degrees apart (< {MIN_ANGLE_DEG:g}): their bands "
                                "run together and the junction rule cannot separate them; "
                                "open the angle or join them into one tube",
                            )
                        )
    radius = dict.fromkeys(nodes, 0.0)
    if owner:
        # Many junctions repeat one geometry (a grid): each distinct pair is solved once.
        index: dict[tuple[float, float, float, float, float, float], int] = {}
        which = [
            index.setdefault((a[0], a[1], ra, b[0], b[1], rb), len(index))
            for a, ra, b, rb in zip(pairs_d1, r1, pairs_d2, r2, strict=True)
        ]
        rows = np.array(list(index), dtype=float).reshape(-1, 6)
        solved = separation_distance(rows[:, 0:2], rows[:, 2], rows[:, 3:5], rows[:, 5], gap)
        s = solved.tolist()
        for k, q in zip(owner, which, strict=True):
            radius[nodes[k]] = max(radius[nodes[k]], s[q])
    return radius, warnings


@dataclass(frozen=True)
class _Chain:
    """The tubes before a node back to the nearest node that is not a pass-through.

    ``tubes[0]`` ends at the node, ``tubes[k + 1]`` ends where ``tubes[k]`` starts;
    ``offsets[k]`` is the along-chain distance from the end of ``tubes[k]`` to the node as
    the rule measures it (shortened at bends, see :func:`_chain`), ``length`` that measure
    at the far start, and ``far`` the first node upstream that is not a pass-through (or
    the node where the walk closed a ring of pass-through nodes).
    """

    tubes: tuple[Tube, ...]
    offsets: tuple[float, ...]
    length: float
    far: str


def _chain(net: _Network, tube: Tube, pass_through: set[str], r_a: float) -> _Chain:
    """The chain of ``tube`` and the waypoint tubes before it (one in, one out nodes).

    A UAV switches to the next tube of a chain where it crosses the finishing line, not at
    the bend itself: up to r_t to the side and, for its filtered position, ahead or behind
    (taken as at most r_a). Measured along the next tube, its distance to the node can then
    be shorter than along the one it left, by up to |u_k - u_(k+1)| (r_t + r_a). Each bend
    (at most 90 degrees at a pass-through node) shortens the offsets upstream of it by that
    much, so the distance the rule measures never drops at a switch (a held UAV cannot
    become committed by changing tubes); straight chains are exact.
    """
    tubes, offsets = [tube], [0.0]
    length = net.length[tube.id]
    seen = {tube.to_node}
    t = tube
    while t.from_node in pass_through and t.from_node not in seen:
        seen.add(t.from_node)
        (up,) = net.ins[t.from_node]
        (ux, uy), (tx, ty) = net.direction[up.id], net.direction[t.id]
        offset = length - math.hypot(ux - tx, uy - ty) * (up.half_width + r_a)
        tubes.append(up)
        offsets.append(offset)
        length = offset + net.length[up.id]
        t = up
    return _Chain(tuple(tubes), tuple(offsets), length, t.from_node)


def _pass_through(net: _Network) -> set[str]:
    """Nodes with one tube in and one out that turn by at most 90 degrees: waypoints and
    corners. A sharper turn is a turn-back (the dead end of a two-way street, a hairpin),
    where UAVs leaving fly back alongside those arriving: that node stays a node."""
    return {
        n
        for n, ins in net.ins.items()
        if len(ins) == 1 and len(outs := net.outs[n]) == 1 and net.dot(ins[0], outs[0]) >= 0.0
    }


def _exposed(
    net: _Network, chains: Sequence[_Chain], start: Sequence[float], r_s: float, r_a: float
) -> list[NDArray[np.float64]]:
    """Per chain, the along-chain distances (from its node, at least ``start``, every
    :data:`_STEP` m) where a UAV standing on it could be within avoidance range of a UAV in
    another tube: a tube sharing no node with the chain's tube there, not of the chain, and
    not at either end node of the chain (beyond those nodes' cores the core parts them by
    ``gap``; the stop line lies beyond the node's core, the claim region short of the far
    node's, see ``short``). A UAV keeps xi within r_t - r_s of its tube's
    centreline, and two UAVs interact below r_a + r_s, so a point at centreline distance
    ``d`` from a foreign tube is exposed when ``d < r_t + r_t' + r_a - r_s`` (plus half a
    step for the sampling). Sorted arrays, possibly empty.
    """
    tubes = list(net.airspace.tubes.values())
    if not chains or not tubes:
        return [np.zeros(0) for _ in chains]
    index = {t.id: k for k, t in enumerate(tubes)}
    seg_a = np.array([t.start for t in tubes], dtype=float).reshape(-1, 2)
    seg_b = np.array([t.end for t in tubes], dtype=float).reshape(-1, 2)
    hw = np.array([t.half_width for t in tubes], dtype=float)
    node_id: dict[str, int] = {}
    frm = np.array([node_id.setdefault(t.from_node, len(node_id)) for t in tubes])
    to = np.array([node_id.setdefault(t.to_node, len(node_id)) for t in tubes])
    tree = shapely.STRtree(shapely.linestrings(np.stack([seg_a, seg_b], axis=1)))
    pts: list[NDArray[np.float64]] = []
    on: list[NDArray[np.intp]] = []
    along: list[NDArray[np.float64]] = []
    owner: list[NDArray[np.intp]] = []
    for c, (ch, s0) in enumerate(zip(chains, start, strict=True)):
        s = np.arange(s0, ch.length + _STEP, _STEP)
        s = s[s <= ch.length]
        if not s.size:
            continue
        off = np.array(ch.offsets)
        k = np.clip(np.searchsorted(off, s, side="right") - 1, 0, len(off) - 1)
        ids = np.array([index[t.id] for t in ch.tubes])[k]
        u = (seg_b[ids] - seg_a[ids]) / np.maximum(
            np.linalg.norm(seg_b[ids] - seg_a[ids], axis=1), 1e-12
        )[:, None]
        back = np.minimum(s - off[k], np.linalg.norm(seg_b[ids] - seg_a[ids], axis=1))
        pts.append(seg_b[ids] - back[:, None] * u)
        on.append(ids)
        along.append(s)
        owner.append(np.full(len(s), c, dtype=np.intp))
    out = [np.zeros(0) for _ in chains]
    if not pts:
        return out
    p, ids, s, who = (np.concatenate(v) for v in (pts, on, along, owner))
    reach = 2.0 * float(hw.max()) + r_a - r_s + _STEP
    i, j = tree.query(shapely.points(p), predicate="dwithin", distance=reach)
    mine = ids[i]
    keep = (frm[j] != frm[mine]) & (frm[j] != to[mine]) & (to[j] != frm[mine]) & (to[j] != to[mine])
    # Nor a tube of the chain itself (a straight street's waypoint tubes), nor one at either
    # end node of the chain (the cores' business).
    ends = [(ch.tubes[0].to_node, ch.far) for ch in chains]
    own = np.concatenate(
        [
            c * len(tubes)
            + np.array(
                [index[t.id] for t in ch.tubes]
                + [index[t.id] for n in ends[c] for t in (*net.ins[n], *net.outs[n])]
            )
            for c, ch in enumerate(chains)
        ]
    )
    keep &= ~np.isin(who[i] * len(tubes) + j, own)
    i, j = i[keep], j[keep]
    ab = seg_b[j] - seg_a[j]
    w = np.clip(
        np.einsum("kj,kj->k", p[i] - seg_a[j], ab)
        / np.maximum(np.einsum("kj,kj->k", ab, ab), 1e-12),
        0.0,
        1.0,
    )
    d = np.linalg.norm(p[i] - (seg_a[j] + w[:, None] * ab), axis=1)
    hit = d < hw[ids[i]] + hw[j] + r_a - r_s + 0.5 * _STEP
    hit_s, hit_who = s[i[hit]], who[i[hit]]
    order = np.lexsort((hit_s, hit_who))
    hit_s, hit_who = hit_s[order], hit_who[order]
    bounds = np.searchsorted(hit_who, np.arange(len(chains) + 1))
    for c in range(len(chains)):
        out[c] = np.unique(hit_s[bounds[c] : bounds[c + 1]])
    return out


def _to_segment(node: Node, tube: Tube) -> float:
    """Distance from a node to a tube's centreline segment, m."""
    px, py = node.x, node.y
    (ax, ay), (bx, by) = tube.start, tube.end
    dx, dy = bx - ax, by - ay
    w = max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / max(dx * dx + dy * dy, 1e-12)))
    return math.hypot(px - ax - w * dx, py - ay - w * dy)


def _clear_hold(exposed: NDArray[np.float64], base: float, need: float) -> tuple[float, float]:
    """The first stop line at or beyond ``base`` whose next ``need`` m are unexposed, and
    where the next exposed point beyond that stretch lies (inf: none)."""
    wall = base
    for e in exposed.tolist():
        if e < wall:
            continue
        if e <= wall + need:
            wall = e + _STEP
            continue
        return wall, e
    return wall, math.inf


def compile_junctions(
    airspace: Airspace,
    r_s: float,
    r_a: float,
    *,
    v_ref: float = 10.0,
    period: float = 0.05,
    turn_factor: float = 0.5,
) -> JunctionGeometry:
    """Clusters, arms, cores and stop lines of every junction of ``airspace``.

    A node with one tube in and one out (a waypoint, a corner) is a **pass-through**: no
    junction, never a cluster member. An arm is the chain of tubes before a cluster node
    back through pass-through nodes; its stop line, commit line and claim region are
    measured along the chain, so they may lie on an earlier tube of it.

    Parameters
    ----------
    airspace : Airspace
    r_s, r_a : float
        Safety and avoidance radii of the fleet, m.
    v_ref : float
        A typical (the fleet's slowest) maximum speed, m/s: sets the turn period.
    period : float
        Control period h, s: the claim region keeps ``2 v_ref h`` beyond r_a + r_s.
    turn_factor : float
        Turn period = turn_factor x (time to fly from the claim region through the core).

    Returns
    -------
    JunctionGeometry
    """
    with gc_paused():  # a city: 10^6 small containers, no garbage cycles to look for
        return _compile(airspace, r_s, r_a, v_ref, period, turn_factor)


def _compile(
    airspace: Airspace, r_s: float, r_a: float, v_ref: float, period: float, turn_factor: float
) -> JunctionGeometry:
    gap = r_a + r_s
    claim = r_a + r_s + 2.0 * v_ref * period + r_s
    net = _Network(airspace)
    ins, outs = net.ins, net.outs
    pass_through = _pass_through(net)
    seeds = [n for n in airspace.nodes if len(ins[n]) >= 2]
    all_nodes = list(airspace.nodes)
    # A pass-through node has no core, and its two tubes are more than 90 degrees apart as
    # rays from it, so no angle warning either: only the other nodes are looked at.
    radius, warnings = core_radii(
        net,
        [n for n in all_nodes if len(ins[n]) + len(outs[n]) >= 2 and n not in pass_through],
        gap,
    )
    for n in all_nodes:
        radius.setdefault(n, gap)

    chains: dict[str, _Chain] = {}

    def chain(t: Tube) -> _Chain:
        """The chain ending with tube ``t`` (each walked once)."""
        found = chains.get(t.id)
        if found is None:
            found = chains[t.id] = _chain(net, t, pass_through, r_a)
        return found

    # Stop lines where a UAV standing behind them is out of avoidance range of every other
    # tube (docs/junctions.md, "Standing places are clear"): R_c + r_a before the node, or
    # further back where another tube passes close to the hold region.
    ends_at = [t for n in all_nodes if n not in pass_through for t in ins[n]]
    heads = [chain(t) for t in ends_at]
    base = [radius[t.to_node] + r_a for t in ends_at]
    hold = dict.fromkeys((t.id for t in ends_at), (0.0, math.inf))
    if CLEAR_STANDING:
        for t, b, exposed in zip(ends_at, base, _exposed(net, heads, base, r_s, r_a), strict=True):
            hold[t.id] = _clear_hold(exposed, b, 2 * r_s + claim)
    else:
        hold = {t.id: (b, math.inf) for t, b in zip(ends_at, base, strict=True)}

    def wall(t: Tube) -> float:
        """Distance of the stop line of the arm ending with ``t`` before its node."""
        found = hold.get(t.id)
        return found[0] if found is not None else radius[t.to_node] + r_a

    ends: dict[str, str] = {}

    def exit_end(t: Tube) -> str:
        """The first node after tube ``t`` that is not a pass-through."""
        end = ends.get(t.id)
        if end is None:
            seen = {t.from_node}
            u = t
            while u.to_node in pass_through and u.to_node not in seen:
                seen.add(u.to_node)
                (u,) = outs[u.to_node]
            end = ends[t.id] = u.to_node
        return end

    def short(ch: _Chain) -> bool:
        """Too short for stop line, commit margin, claim and the far node's core."""
        far_core = radius[ch.far] if ins[ch.far] else 0.0
        return ch.length < wall(ch.tubes[0]) + 2 * r_s + claim + far_core

    cluster_of: dict[str, int] = {}
    clusters: list[list[str]] = []
    for seed in seeds:
        if seed in cluster_of:
            continue
        members = [seed]
        cluster_of[seed] = len(clusters)
        stack = [seed]
        while stack:
            node = stack.pop()
            for t in ins[node]:
                ch = chain(t)
                u = ch.far
                if u in cluster_of or not short(ch) or not ins[u] or u in pass_through:
                    continue
                if len(members) >= MAX_CLUSTER_NODES:
                    continue
                members.append(u)
                cluster_of[u] = len(clusters)
                stack.append(u)
        clusters.append(members)
    # A cluster that reached another one's node through an arm: merge the two.
    merged = True
    while merged:
        merged = False
        for c, members in enumerate(clusters):
            for node in members:
                for t in ins[node]:
                    ch = chain(t)
                    other = cluster_of.get(ch.far)
                    if (
                        other is not None
                        and other != c
                        and short(ch)
                        and len(members) + len(clusters[other]) <= MAX_CLUSTER_NODES
                    ):
                        for m in clusters[other]:
                            cluster_of[m] = c
                        members = clusters[c] = clusters[c] + clusters[other]
                        clusters[other] = []
                        merged = True
    clusters = [m for m in clusters if m]
    cluster_of = {n: c for c, m in enumerate(clusters) for n in m}

    arm_tubes: list[str] = []
    arm_cluster: list[int] = []
    arm_rank: list[int] = []
    arm_path: list[int] = []
    arm_wall: list[float] = []
    arm_last: list[bool] = []
    interior: dict[str, int] = {}
    turn: list[float] = []
    cap: list[int] = []
    n_paths = 0
    for c, members in enumerate(clusters):
        rank = 0
        longest = 0.0
        back = False
        for node in members:
            for t_in in ins[node]:
                for t_out in outs[node]:
                    # Not the other direction of a two-way street (also as two parted
                    # lanes with waypoints): a U-turn back where the UAV came from.
                    if net.dot(t_in, t_out) < 0.0 and exit_end(t_out) != chain(t_in).far:
                        back = True
        cap.append(BATCH_CAP if back else UNLIMITED)
        for node in members:
            for t_arm in sorted(ins[node], key=lambda t: t.id):
                key = t_arm.id
                ch = chain(t_arm)
                t = ch.tubes[0]
                if cluster_of.get(ch.far) == c:
                    interior.update(dict.fromkeys((u.id for u in ch.tubes), c))
                    continue
                # A tight arm (too short, the cap stopped the merge with the cluster it comes
                # from) holds nobody: a UAV held on it would stand in that cluster's core.
                # Its stop line is its start, so every UAV on it is committed
                # (docs/junctions.md, "Tight arms hold nobody").
                unheld = UNHELD_TIGHT and ch.far in cluster_of and short(ch)
                stop = ch.length + r_s if unheld else wall(t)
                reach = stop + 2 * r_s + claim
                # The arm's tubes: the chain up to the one holding the claim region's far end.
                covers = [
                    off + net.length[u.id] >= reach
                    for off, u in zip(ch.offsets, ch.tubes, strict=True)
                ]
                n_tubes = covers.index(True) + 1 if True in covers else len(ch.tubes)
                # Further back, the tubes of the chain that pass through a core of this
                # cluster are the arm's too: a queue standing there waits for this cluster,
                # and counted as its occupant it would keep its own arm out for good.
                for k in range(n_tubes, len(ch.tubes)):
                    if any(
                        _to_segment(airspace.nodes[n], ch.tubes[k]) < radius[n] for n in members
                    ):
                        n_tubes = k + 1
                for k in range(n_tubes):
                    arm_tubes.append(ch.tubes[k].id)
                    arm_cluster.append(c)
                    arm_rank.append(rank)
                    arm_path.append(n_paths)
                    arm_wall.append(stop - ch.offsets[k])
                    arm_last.append(k == n_tubes - 1)
                rank += 1
                n_paths += 1
                if ch.length < wall(t) + 2 * r_s:
                    what = (
                        f"tube {key!r} is"
                        if len(ch.tubes) == 1
                        else f"tube {key!r} with the {len(ch.tubes) - 1} waypoint tubes before "
                        "it is"
                    )
                    warnings.append(
                        JunctionWarning(
                            node,
                            key,
                            f"{what} {ch.length:.1f} m long, shorter than the "
                            f"{wall(t) + 2 * r_s:.1f} m the junction rule needs before node "
                            f"{node!r} (its stop line {wall(t):.1f} m before the node, and "
                            f"2 r_s): lengthen it, narrow the tubes at {node!r} or open "
                            "their angles",
                        )
                    )
                longest = max(longest, wall(t) + 2 * r_s + claim + radius[node])
        if len(members) >= MAX_CLUSTER_NODES:
            warnings.append(
                JunctionWarning(
                    members[0],
                    None,
                    f"junction at node {members[0]!r} merged {len(members)} nodes into one "
                    "cluster (nodes closer than their stop lines need): one arm at a time "
                    "passes the whole cluster; space the nodes out or narrow the tubes",
                )
            )
        turn.append(turn_factor * 2.0 * longest / v_ref)

    exit_of_tube, exit_capacity, exit_cluster, exit_last, exit_room_length = _exits(
        net, clusters, cluster_of, interior, pass_through, radius, r_s, r_a, hold
    )
    # An exit that is the whole chain of another cluster's arm feeds that arm; it is tight
    # when that arm's stop line, commit margin and claim region reach back into this core.
    arm_index = {t: k for k, t in enumerate(arm_tubes)}
    exit_feeds: list[int] = []
    exit_tight: list[bool] = []
    for last, room_length in zip(exit_last, exit_room_length, strict=True):
        fed = arm_index.get(last)
        feeds = arm_path[fed] if fed is not None else -1
        exit_feeds.append(feeds)
        reach = wall(airspace.tube(last)) + 2 * r_s + claim
        exit_tight.append(feeds >= 0 and room_length < reach)
    arms = [airspace.tube(t) for t in arm_tubes]
    q_nodes = [n for m in clusters for n in m]
    paths = np.array(arm_path, dtype=np.int_)
    path_cluster = np.zeros(n_paths, dtype=np.int_)
    path_cluster[paths] = np.array(arm_cluster, dtype=np.int_)
    return JunctionGeometry(
        r_s=r_s,
        r_a=r_a,
        gap=gap,
        claim=claim,
        arm_tubes=tuple(arm_tubes),
        arm_cluster=np.array(arm_cluster, dtype=np.int_),
        arm_rank=np.array(arm_rank, dtype=np.int_),
        arm_end=np.array([t.end for t in arms], dtype=float).reshape(-1, 2),
        arm_u=np.array([net.direction[t.id] for t in arms], dtype=float).reshape(-1, 2),
        arm_wall=np.array(arm_wall, dtype=float),
        arm_half_width=np.array([t.half_width for t in arms], dtype=float),
        cluster_nodes=tuple(tuple(m) for m in clusters),
        cluster_n_arms=np.bincount(path_cluster, minlength=len(clusters)),
        cluster_turn=np.array(turn, dtype=float),
        cluster_cap=np.array(cap, dtype=np.int_),
        core_xy=np.array(
            [(airspace.nodes[n].x, airspace.nodes[n].y) for n in q_nodes], dtype=float
        ).reshape(-1, 2),
        core_radius=np.array([radius[n] for n in q_nodes], dtype=float),
        core_cluster=np.array([cluster_of[n] for n in q_nodes], dtype=np.int_),
        arm_of_tube={t: k for k, t in enumerate(arm_tubes)},
        interior_of_tube=interior,
        warnings=tuple(warnings),
        arm_path=paths,
        arm_start=np.array([t.start for t in arms], dtype=float).reshape(-1, 2),
        arm_last=np.array(arm_last, dtype=bool),
        exit_of_tube=exit_of_tube,
        exit_capacity=np.array(exit_capacity, dtype=np.int_),
        exit_cluster=np.array(exit_cluster, dtype=np.int_),
        exit_feeds=np.array(exit_feeds, dtype=np.int_),
        exit_tight=np.array(exit_tight, dtype=bool),
    )


def _exits(
    net: _Network,
    clusters: list[list[str]],
    cluster_of: dict[str, int],
    interior: dict[str, int],
    pass_through: set[str],
    radius: dict[str, float],
    r_s: float,
    r_a: float,
    hold: dict[str, tuple[float, float]] | None = None,
) -> tuple[dict[str, int], list[int], list[int], list[str], list[float]]:
    """The exit chains of every cluster and how many UAVs each has room for; and each
    exit's cluster, its chain's last tube and its length beyond its node's core.

    An **exit** is a tube leaving a cluster node (not interior) and the tubes after it
    through pass-through nodes, up to the next node that is not one. Only the cluster's own
    batches enter it, so the UAVs on it are the cluster's to count. Its room: the length
    from the cluster node's core to where a queue on it stands (the next cluster's stop line,
    or the chain's end), one UAV per ``gap`` = r_a + r_s along it, times the lanes its
    narrowest tube has side by side, ``floor(2 (r_t - r_s) / gap) + 1`` (as the routing's
    tube capacity, utm.routing.capacity), at least one; unlimited where the chain ends at a
    node no tube leaves (every UAV on it lands there).
    """
    gap = r_a + r_s
    exit_of_tube: dict[str, int] = {}
    capacity: list[int] = []
    cluster: list[int] = []
    last: list[str] = []
    beyond: list[float] = []
    for c, members in enumerate(clusters):
        for node in members:
            for first in net.outs[node]:
                if first.id in interior or first.id in exit_of_tube:
                    continue
                e = len(capacity)
                length, t, seen = 0.0, first, {node}
                narrowest = math.inf
                while True:
                    exit_of_tube[t.id] = e
                    length += net.length[t.id]
                    narrowest = min(narrowest, t.half_width)
                    nxt = t.to_node
                    if nxt not in pass_through or nxt in seen:
                        break
                    seen.add(nxt)
                    (t,) = net.outs[nxt]
                cluster.append(c)
                last.append(t.id)
                beyond.append(length - radius[node])
                if not net.outs[nxt]:
                    capacity.append(UNLIMITED)  # a dead end: every UAV on it lands there
                    continue
                head, tail = (
                    (hold or {}).get(t.id, (radius[nxt] + r_a, math.inf))
                    if nxt in cluster_of
                    else (0.0, math.inf)
                )
                # A queue stands from the stop line back to this core, or to where another
                # tube first passes within avoidance range of it (a standing UAV there would
                # stop that tube's traffic).
                lanes = math.floor(2 * max(narrowest - r_s, 0.0) / gap) + 1
                room = lanes * math.floor((min(length - radius[node], tail) - head) / gap)
                capacity.append(max(1, room))
    return exit_of_tube, capacity, cluster, last, beyond


def junction_problems(path: str | Path, geometry: JunctionGeometry) -> list[Problem]:
    """The geometry's warnings as Problems with the file, line and place of the tube or node.

    A tube made from an airway's waypoints (``ID.k``) is reported at its airway's entry.
    """
    if not geometry.warnings:
        return []  # nothing to place: a city's file is not read a second time
    text = Path(path).read_text(encoding="utf-8")
    places: dict[tuple[str, str], tuple[str, int, int]] = {}
    try:
        root = yamlcompose.compose(text, yaml.SafeLoader, MAX_DEPTH)  # libyaml when it can
    except yaml.YAMLError:
        root = None
    if isinstance(root, yaml.MappingNode):
        for key, value in root.value:
            if key.value not in ("nodes", "tubes") or not isinstance(value, yaml.SequenceNode):
                continue
            kind = "node" if key.value == "nodes" else "tube"
            for i, entry in enumerate(value.value):
                if not isinstance(entry, yaml.MappingNode):
                    continue
                for k, v in entry.value:
                    if k.value == "id" and isinstance(v, yaml.ScalarNode):
                        mark = entry.start_mark
                        places[(kind, str(v.value))] = (
                            f"{key.value}[{i}]",
                            mark.line + 1,
                            mark.column + 1,
                        )
    out: list[Problem] = []
    for w in geometry.warnings:
        where = None
        if w.tube is not None:
            where = places.get(("tube", w.tube)) or places.get(("tube", w.tube.split(".")[0]))
        if where is None:
            where = places.get(("node", w.node))
        place, line, column = where if where is not None else ("", None, None)
        out.append(Problem(str(path), place, f"warning: {w.message}", line, column))
    return out
