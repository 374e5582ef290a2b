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
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml
from numpy.typing import NDArray

from utm.airspace.model import Airspace, Tube
from utm.errors import Problem

MAX_CLUSTER_NODES = 12
"""A cluster grows by merging upstream nodes up to this many nodes; beyond, a warning."""

BATCH_CAP = 4
"""Most committed UAVs of one arm in a cluster where some movement turns back (below)."""

MIN_ANGLE_DEG = 10.0
"""Two tubes at a node closer in direction than this run together: a warning."""

_SAMPLES = 17  # points across a band's cross-section when measuring band separations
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
        Tube id of each arm.
    arm_cluster, arm_rank : (K,) int
        Cluster of each arm and its rank among its cluster's arms (turn order).
    arm_end, arm_u : (K, 2) float
        End point (the node) and unit direction of each arm.
    arm_wall : (K,) float
        Distance of the stop line before the arm's end, m.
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
        Tube id to arm index.
    interior_of_tube : dict
        Tube id (both ends in one cluster) to cluster index.
    warnings : tuple of JunctionWarning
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
        arms = self.arm_cluster == cluster
        far = self.arm_end[arms] - self.arm_u[arms] * (
            self.arm_wall[arms, None] + 2 * self.r_s + self.claim
        )
        pts = np.concatenate([self.core_xy[q], far])
        centre = pts.mean(axis=0)
        reach = np.concatenate(
            [
                np.linalg.norm(self.core_xy[q] - centre, axis=1) + self.core_radius[q],
                np.linalg.norm(far - centre, axis=1) + self.arm_half_width[arms] + self.gap,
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


def _rays(airspace: Airspace, node: str) -> list[tuple[Tube, NDArray[np.float64], bool]]:
    """Tubes at ``node``: (tube, unit ray pointing away from the node, True if incoming)."""
    out: list[tuple[Tube, NDArray[np.float64], bool]] = []
    g = airspace.graph
    for _, _, key in g.in_edges(node, keys=True):
        t = airspace.tube(key)
        out.append((t, -t.direction, True))
    for _, _, key in g.out_edges(node, keys=True):
        t = airspace.tube(key)
        out.append((t, t.direction, False))
    return out


def core_radii(
    airspace: Airspace, nodes: list[str], gap: float
) -> tuple[dict[str, float], list[JunctionWarning]]:
    """Core radius of each node (m): the largest pairwise separation distance at it."""
    pairs_d1: list[NDArray[np.float64]] = []
    pairs_d2: list[NDArray[np.float64]] = []
    r1: list[float] = []
    r2: list[float] = []
    owner: list[int] = []
    warnings: list[JunctionWarning] = []
    for k, node in enumerate(nodes):
        rays = _rays(airspace, node)
        for i in range(len(rays)):
            for j in range(len(rays)):
                if i == j:
                    continue
                ti, di, _ = rays[i]
                tj, dj, _ = rays[j]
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
                    angle = math.degrees(math.acos(max(-1.0, min(1.0, float(di @ dj)))))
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
        s = separation_distance(
            np.array(pairs_d1), np.array(r1), np.array(pairs_d2), np.array(r2), gap
        )
        for k, v in zip(owner, s, strict=True):
            radius[nodes[k]] = max(radius[nodes[k]], float(v))
    return radius, warnings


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
    gap = r_a + r_s
    claim = r_a + r_s + 2.0 * v_ref * period + r_s
    g = airspace.graph
    seeds = [n for n in airspace.nodes if g.in_degree(n) >= 2]
    all_nodes = list(airspace.nodes)
    radius, warnings = core_radii(airspace, [n for n in all_nodes if g.degree(n) >= 2], gap)
    for n in all_nodes:
        radius.setdefault(n, gap)

    def wall(t: Tube) -> float:
        return radius[t.to_node] + r_a

    def needed(t: Tube) -> float:
        """Arm length needed: stop line, commit margin, claim, clear of the start's core."""
        return (
            wall(t) + 2 * r_s + claim + (radius[t.from_node] if g.in_degree(t.from_node) else 0.0)
        )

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
            for u, _, key in g.in_edges(node, keys=True):
                t = airspace.tube(key)
                if u in cluster_of or t.length >= needed(t) or g.in_degree(u) == 0:
                    continue
                if len(members) >= MAX_CLUSTER_NODES:
                    continue
                if u in cluster_of:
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
                for u, _, key in g.in_edges(node, keys=True):
                    t = airspace.tube(key)
                    other = cluster_of.get(u)
                    if other is not None and other != c and t.length < needed(t):
                        for m in clusters[other]:
                            cluster_of[m] = c
                        clusters[c] = clusters[c] + clusters[other]
                        clusters[other] = []
                        merged = True
    clusters = [m for m in clusters if m]
    cluster_of = {n: c for c, m in enumerate(clusters) for n in m}

    arm_tubes: list[str] = []
    arm_cluster: list[int] = []
    arm_rank: list[int] = []
    interior: dict[str, int] = {}
    turn: list[float] = []
    cap: list[int] = []
    for c, members in enumerate(clusters):
        rank = 0
        longest = 0.0
        back = False
        for node in members:
            for _, _, k_in in g.in_edges(node, keys=True):
                t_in = airspace.tube(k_in)
                for _, _, k_out in g.out_edges(node, keys=True):
                    t_out = airspace.tube(k_out)
                    if t_out.to_node == t_in.from_node:
                        continue  # the other direction of a two-way street
                    back |= float(t_in.direction @ t_out.direction) < 0.0
        cap.append(BATCH_CAP if back else np.iinfo(np.int32).max)
        for node in members:
            for u, _, key in sorted(g.in_edges(node, keys=True), key=lambda e: e[2]):
                t = airspace.tube(key)
                if cluster_of.get(u) == c:
                    interior[key] = c
                    continue
                arm_tubes.append(key)
                arm_cluster.append(c)
                arm_rank.append(rank)
                rank += 1
                if t.length < wall(t) + 2 * r_s:
                    warnings.append(
                        JunctionWarning(
                            node,
                            key,
                            f"tube {key!r} is {t.length:.1f} m long, shorter than the "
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

    arms = [airspace.tube(t) for t in arm_tubes]
    q_nodes = [n for m in clusters for n in m]
    return JunctionGeometry(
        r_s=r_s,
        r_a=r_a,
        gap=gap,
        claim=claim,
        arm_tubes=tuple(arm_tubes),
        arm_cluster=np.array(arm_cluster, dtype=np.int_),
        arm_rank=np.array(arm_rank, dtype=np.int_),
        arm_end=np.array([t.end for t in arms], dtype=float).reshape(-1, 2),
        arm_u=np.array([t.direction for t in arms], dtype=float).reshape(-1, 2),
        arm_wall=np.array([wall(t) for t in arms], dtype=float),
        arm_half_width=np.array([t.half_width for t in arms], dtype=float),
        cluster_nodes=tuple(tuple(m) for m in clusters),
        cluster_n_arms=np.bincount(np.array(arm_cluster, dtype=np.int_), minlength=len(clusters)),
        cluster_turn=np.array(turn, dtype=float),
        cluster_cap=np.array(cap, dtype=np.int_),
        core_xy=np.array([airspace.node(n).position for n in q_nodes], dtype=float).reshape(-1, 2),
        core_radius=np.array([radius[n] for n in q_nodes], dtype=float),
        core_cluster=np.array([cluster_of[n] for n in q_nodes], dtype=np.int_),
        arm_of_tube={t: k for k, t in enumerate(arm_tubes)},
        interior_of_tube=interior,
        warnings=tuple(warnings),
    )


def junction_problems(path: str | Path, geometry: JunctionGeometry) -> list[Problem]:
    """The geometry's warnings as Problems with the file, line and place of the tube or node.

    A tube made from an airway's waypoints (``ID.k``) is reported at its airway's entry.
    """
    text = Path(path).read_text(encoding="utf-8")
    places: dict[tuple[str, str], tuple[str, int, int]] = {}
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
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
