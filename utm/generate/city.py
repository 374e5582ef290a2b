"""An irregular city: streets along the edges of perturbed Voronoi cells, one- and two-way.

Seed points on a square lattice of pitch ``block`` are jittered, and the edges of their
Voronoi cells (``scipy.spatial.Voronoi``) inside the square are the streets, so blocks are
irregular polygons and intersections mostly three-way, as in an old town. Streets are made
one-way by a strong orientation (Robbins: depth-first search, tree edges away from the root,
the others back towards it), which keeps every intersection reachable from every other; the
bridges of the street graph and a random share ``two_way`` of the others are two-way (two
parted one-way lanes, keep-right: :func:`~utm.generate.streets.lane_polyline`). The graph
then goes through :func:`~utm.generate.streets.streets_to_airspace` (merging, half-width
fit), so the airspace is valid and strongly connected by construction.
"""

from __future__ import annotations

import networkx as nx
import numpy as np
from scipy.spatial import Voronoi

from utm.airspace.model import Airspace
from utm.errors import ParameterError
from utm.generate.streets import StreetReport, streets_to_airspace


def city_airspace(
    seed: int,
    size: float,
    *,
    block: float = 120.0,
    jitter: float = 0.35,
    half_width: float = 8.0,
    min_half_width: float = 3.0,
    two_way: float = 0.2,
    lane_gap: float = 7.0,
    vertiports: float = 0.15,
    max_speed: float | None = None,
    name: str | None = None,
) -> tuple[Airspace, StreetReport]:
    """A seeded irregular street network of about (size / block)^2 blocks.

    Parameters
    ----------
    seed : int
        Everything random is drawn from ``numpy.random.default_rng(seed)``.
    size : float
        Side of the square city, m.
    block : float
        Mean block size (lattice pitch of the Voronoi seeds), m.
    jitter : float
        Seed displacement as a fraction of ``block`` (0: a hexagon-free square grid).
    half_width, min_half_width : float
        Widest r_t, and the least an airway may have before it is dropped, m.
    two_way : float
        Share of the (non-bridge) streets that are two-way.
    lane_gap : float
        Least distance between the bands of a two-way street's lanes (r_s + r_a), m.
    vertiports : float
        Share of the intersections that are vertiports (ids ``vp-*``), at least 2.
    max_speed : float, optional
        Speed limit of every tube, m/s.
    name : str, optional
        Default ``city-<seed>``.
    """
    if size < 3 * block or block <= 4 * half_width:
        raise ParameterError(
            f"a city needs size >= 3 blocks and blocks > 4 half-widths (size {size:g} m, "
            f"block {block:g} m, half-width {half_width:g} m)"
        )
    rng = np.random.default_rng(seed)
    streets = _voronoi_streets(rng, size, block, jitter)
    directed = _orient(streets, rng, two_way)
    nodes = list(directed.nodes)
    count = max(2, round(vertiports * len(nodes)))
    chosen = {nodes[k] for k in rng.choice(len(nodes), size=min(count, len(nodes)), replace=False)}
    description = (
        f"Irregular city (perturbed Voronoi streets), seed {seed}, {size:g} m square, "
        f"{block:g} m blocks; vertiports are the nodes vp-*"
    )
    return streets_to_airspace(
        directed,
        name=name or f"city-{seed}",
        half_width=half_width,
        min_half_width=min_half_width,
        merge_distance=block / 4,
        lane_gap=lane_gap,
        max_speed=max_speed,
        description=description,
        vertiport=chosen,
    )


def _voronoi_streets(
    rng: np.random.Generator, size: float, block: float, jitter: float
) -> nx.Graph:
    """The undirected street graph: Voronoi edges with both ends inside the square."""
    # Seeds one block beyond the square all round, so that the cells inside are bounded.
    ticks = np.arange(-block, size + 2 * block, block)
    gx, gy = np.meshgrid(ticks, ticks)
    seeds = np.column_stack([gx.ravel(), gy.ravel()])
    seeds = seeds + rng.uniform(-jitter, jitter, seeds.shape) * block
    vor = Voronoi(seeds)
    inside = np.all((vor.vertices >= 0.0) & (vor.vertices <= size), axis=1)
    graph = nx.Graph()
    for a, b in vor.ridge_vertices:
        if a >= 0 and b >= 0 and inside[a] and inside[b]:
            graph.add_edge(int(a), int(b))
    for v in graph.nodes:
        graph.nodes[v]["x"], graph.nodes[v]["y"] = map(float, vor.vertices[v])
    graph.remove_nodes_from([v for v, d in list(graph.degree) if d < 2])
    return graph.subgraph(max(nx.connected_components(graph), key=len)).copy()


def _orient(graph: nx.Graph, rng: np.random.Generator, two_way: float) -> nx.MultiDiGraph:
    """A strongly connected orientation; bridges and a random share two-way."""
    bridges = {frozenset(e) for e in nx.bridges(graph)}
    root = min(graph.nodes)
    tree = {frozenset(e) for e in nx.dfs_edges(graph, source=root)}
    order = {v: k for k, v in enumerate(nx.dfs_preorder_nodes(graph, source=root))}
    directed = nx.MultiDiGraph()
    directed.add_nodes_from(graph.nodes(data=True))
    for u, v in sorted(graph.edges):
        earlier, later = (u, v) if order[u] < order[v] else (v, u)
        # Tree edges away from the root, every other edge back up to its ancestor.
        a, b = (earlier, later) if frozenset((u, v)) in tree else (later, earlier)
        directed.add_edge(a, b)
        if frozenset((u, v)) in bridges or rng.random() < two_way:
            directed.add_edge(b, a)
    return directed
