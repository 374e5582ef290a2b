"""Detours out of a full exit: the way a UAV held before a junction for room takes instead.

The junction rule lets a UAV into a cluster only when the exit its route takes has room
("don't block the box", docs/junctions.md). When the exits of a ring of clusters are all
full, each queue waiting for room in the next, no rule at one junction frees them (the
"cycle of full exits"). A UAV that has held for room longer than a set time therefore
changes its route at the junction: it leaves the cluster by another exit that has room now
and flies the shortest way from there to its destination. Each detour takes one UAV off the
head of a full queue, which gives the exit that queue stands on one place, the UAV at the
head of the queue feeding that exit can go, and so on back around the ring: the circular
wait unwinds one place a detour.

:class:`DetourPlanner` is the decision alone (airspace, junction geometry, the UAV's route
and which exits have room), so that the simulator (``utm.sim.detours``) and a fleet's pilot
can take the same one.
"""

from __future__ import annotations

import itertools
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass

import networkx as nx
import numpy as np
from numpy.typing import NDArray
from scipy.sparse import csr_array
from scipy.sparse.csgraph import dijkstra

from utm.airspace.junctions import JunctionGeometry
from utm.airspace.model import Airspace

DETOUR_AFTER_S = 20.0
"""How long a UAV holds for room in its exit before it takes another exit, s (a turn of a
12-node cluster is 8-14 s, so one full turn of waiting and more)."""

MAX_DETOURS = 10
"""Most detours of one mission (a mission can never circle for good)."""

CACHED_DESTINATIONS = 256
"""Distance tables kept (one per destination, a float per node)."""


@dataclass(frozen=True)
class Detour:
    """A detour: the route from the arm tube on, and the exit it leaves by."""

    rest: tuple[str, ...]
    exit: int
    length: float


class ExitRoom:
    """Which exits have room now: fewer UAVs on them than their ``exit_capacity``.

    ``on_exit`` is the exit index of every UAV in view (-1: on none); a detour taken into an
    exit counts against it at once (:meth:`take`), so two UAVs held at once do not both
    count on the last place.
    """

    def __init__(self, geometry: JunctionGeometry, on_exit: NDArray[np.intp]) -> None:
        self.capacity = geometry.exit_capacity
        self.queued = np.bincount(on_exit[on_exit >= 0], minlength=len(self.capacity))
        self.free = self.queued < self.capacity

    def take(self, e: int) -> None:
        self.queued[e] += 1
        self.free[e] = self.queued[e] < self.capacity[e]

    def free_for(self, before: int) -> NDArray[np.bool_]:
        """The exits with room for a UAV that has ``before`` UAVs counted ahead of it
        (``Walls.before``: the junction rule's own count, so that the exit a detour takes
        lets it in at once)."""
        return self.queued + before < self.capacity


def first_exits(geometry: JunctionGeometry, routes: Sequence[Sequence[str]]) -> NDArray[np.intp]:
    """The exit each route leaves its first cluster by, if it starts inside one (on an exit
    or interior tube of it: a departure from a cluster node); -1 for the others."""
    out = np.full(len(routes), -1, dtype=np.intp)
    for i, route in enumerate(routes):
        for tube in route:
            e = geometry.exit_of_tube.get(tube)
            if e is not None:
                out[i] = e
                break
            if tube not in geometry.interior_of_tube:
                break
    return out


def room_to_depart(first_exit: NDArray[np.intp], room: ExitRoom) -> NDArray[np.bool_]:
    """Which of K departures (in order) fit in the exit they leave their cluster by: a UAV
    departing from a cluster node appears in the core, on an exit, without passing a stop
    line, so it waits on the ground until that exit has room (taken at once, for the next
    in the list). -1 (not from a cluster node): always."""
    ok = np.ones(len(first_exit), dtype=bool)
    for j, e in enumerate(first_exit.tolist()):
        if e < 0:
            continue
        if room.free[e]:
            room.take(e)
        else:
            ok[j] = False
    return ok


def due_for_detour(
    since: NDArray[np.float64],
    count: NDArray[np.int64],
    rows: NDArray[np.intp],
    no_room: NDArray[np.bool_],
    t: float,
    after: float,
    ready: NDArray[np.bool_] | None = None,
) -> NDArray[np.intp]:
    """The rows that have now held for room ``after`` s on end (in place: ``since`` is when
    each row's wait for room began, NaN if it has room; a row due starts again at ``t``, so
    that it asks again only after another ``after`` s if no detour is found).

    With ``ready`` (``Walls.room_only``), a row is due only at a step where room alone
    holds it (it has the turn and its cluster is free for it): a detour taken then goes in
    at once. Taken while another arm had the turn, the exit it chose filled again before
    its own turn came, and it detoured back, up to the cap (measured on the imported city:
    132 of 584 detoured missions flipped between two exits 10 times).

    Parameters
    ----------
    since : (N,) float
    count : (N,) int
        Detours taken so far (a row with ``MAX_DETOURS`` is never due).
    rows : (M,) int
        The rows the junction rule decided on now.
    no_room : (M,) bool
        Of those, the ones whose exit has no room (``Walls.no_room``).
    t, after : float
    ready : (M,) bool, optional
        Of those, the ones room alone holds now (``Walls.room_only``).
    """
    since[rows[~no_room]] = np.nan
    held_at = no_room if ready is None else no_room & ready
    held = rows[no_room]
    since[held[np.isnan(since[held])]] = t
    held = rows[held_at]
    due = held[(t - since[held] >= after - 1e-9) & (count[held] < MAX_DETOURS)]
    since[due] = t
    return due


class DetourPlanner:
    """Detours at the junction clusters of one airspace (module doc)."""

    def __init__(self, airspace: Airspace, geometry: JunctionGeometry) -> None:
        self.airspace = airspace
        self.geometry = geometry
        self.graph = airspace.graph
        # The network reversed, as a sparse matrix (the shortest tube between two nodes):
        # one Dijkstra from a destination gives every node's distance to it.
        self._index = {n: i for i, n in enumerate(self.graph.nodes)}
        best: dict[tuple[int, int], float] = {}
        for u, v, length in self.graph.edges(data="length"):
            key = (self._index[v], self._index[u])
            if length < best.get(key, np.inf):
                best[key] = float(length)
        n = len(self._index)
        rows = np.fromiter((k[0] for k in best), dtype=np.intp, count=len(best))
        cols = np.fromiter((k[1] for k in best), dtype=np.intp, count=len(best))
        self._reverse = csr_array((np.fromiter(best.values(), float), (rows, cols)), shape=(n, n))
        self._dist: OrderedDict[str, NDArray[np.float64]] = OrderedDict()
        g = geometry
        inside: dict[int, nx.DiGraph] = {}
        for tube_id, c in g.interior_of_tube.items():
            t = airspace.tube(tube_id)
            sub = inside.setdefault(c, nx.DiGraph())
            old = sub.get_edge_data(t.from_node, t.to_node)
            if old is None or old["length"] > t.length:
                sub.add_edge(t.from_node, t.to_node, length=t.length, tube=tube_id)
        self._inside = inside
        self._cluster_of_node = {n: c for c, nodes in enumerate(g.cluster_nodes) for n in nodes}
        # The first tube of every exit chain, by cluster: tubes leaving a cluster node or an
        # interior waypoint that are no interior tube themselves.
        exits: dict[int, list[tuple[str, int]]] = {}
        for c in range(g.n_clusters):
            nodes = set(g.cluster_nodes[c])
            if c in inside:
                nodes |= set(inside[c].nodes)
            for node in nodes:
                for _, _, key in self.graph.out_edges(node, keys=True):
                    e = g.exit_of_tube.get(key)
                    if e is not None and g.interior_of_tube.get(key) != c:
                        exits.setdefault(c, []).append((key, e))
        self._exits = exits

    def plan(
        self,
        route: Sequence[str],
        k: int,
        destination: str,
        room: NDArray[np.bool_],
        avoid: int,
    ) -> Detour | None:
        """Another way out of the cluster that leg ``k`` (an arm tube) of ``route`` leads into.

        Parameters
        ----------
        route : sequence of str
            The UAV's route (tube ids).
        k : int
            Its current leg: a tube of an arm of a cluster.
        destination : str
            The node its mission ends at.
        room : (E,) bool
            Which exits have room now.
        avoid : int
            The full exit it waits for (never taken).

        Returns
        -------
        Detour or None
            The shortest route through an exit with room (from leg ``k`` on, leg ``k``
            first), or None if no exit of the cluster has room or leads to the destination.
        """
        g = self.geometry
        arm = g.arm_of_tube.get(route[k])
        if arm is None:
            return None
        path, c = int(g.arm_path[arm]), int(g.arm_cluster[arm])
        j = k
        while j + 1 < len(route):
            nxt = g.arm_of_tube.get(route[j + 1])
            if nxt is None or int(g.arm_path[nxt]) != path:
                break
            j += 1
        open_exits = [(x, e) for x, e in self._exits.get(c, ()) if e != avoid and room[e]]
        if not open_exits:
            return None
        node = self.airspace.tube(route[j]).to_node
        dist = self._distances(destination)
        sub = self._inside.get(c)
        if sub is not None and node in sub:
            inner_len, inner_path = nx.single_source_dijkstra(sub, node, weight="length")
        else:
            inner_len, inner_path = {node: 0.0}, {node: [node]}
        best: tuple[float, str, int] | None = None
        for tube_id, e in open_exits:
            t = self.airspace.tube(tube_id)
            if t.from_node not in inner_len:
                continue
            cost = inner_len[t.from_node] + t.length + self._to(t.to_node, dist)
            if not np.isfinite(cost):
                continue
            if best is None or cost < best[0]:
                best = (cost, tube_id, e)
        if best is None:
            return None
        cost, tube_id, e = best
        t = self.airspace.tube(tube_id)
        nodes = inner_path[t.from_node]
        inner = [sub[u][v]["tube"] for u, v in itertools.pairwise(nodes)] if sub else []
        rest = [*route[k : j + 1], *inner, tube_id, *self._down(t.to_node, destination, dist)]
        return Detour(tuple(rest), e, cost)

    def _distances(self, destination: str) -> NDArray[np.float64]:
        """Length of the shortest way from every node (by index) to ``destination`` (cached;
        inf where there is none)."""
        dist = self._dist.get(destination)
        if dist is None:
            dist = np.asarray(
                dijkstra(self._reverse, directed=True, indices=self._index[destination])
            )
            self._dist[destination] = dist
            if len(self._dist) > CACHED_DESTINATIONS:
                self._dist.popitem(last=False)
        else:
            self._dist.move_to_end(destination)
        return dist

    def _to(self, node: str, dist: NDArray[np.float64]) -> float:
        return float(dist[self._index[node]])

    def _down(self, node: str, destination: str, dist: NDArray[np.float64]) -> list[str]:
        """The shortest way from ``node`` to ``destination`` (tube ids), down the distances."""
        out: list[str] = []
        while node != destination:
            _, key, node = min(
                (d["length"] + self._to(v, dist), key, v)
                for _, v, key, d in self.graph.out_edges(node, keys=True, data=True)
            )
            out.append(key)
        return out


__all__ = [
    "DETOUR_AFTER_S",
    "MAX_DETOURS",
    "Detour",
    "DetourPlanner",
    "ExitRoom",
    "due_for_detour",
    "first_exits",
    "room_to_depart",
]
