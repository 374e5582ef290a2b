"""Synthetic street files for the import tests: a city-sized street graph in lon/lat.

The streets are the edges of perturbed Voronoi cells (as ``utm generate city``), each bent
into a 4-point polyline, placed at a European latitude and written back to WGS84 with pyproj,
with one-way streets as a city has them (a strong orientation, 60 % two-way), and the
flaws real street data has: near-duplicate nodes (a second node 0.5 m from a
junction, joined by a tiny edge), a stray street outside the main network, and a street laid
1.5 m beside another (too narrow for both).

Run ``python -m tests.street_files DIR [--seed S --size M --block M]`` to write
``streets.geojson``, ``streets.graphml`` and ``streets.csv`` there (default: seed 0, 4 km, 80 m
blocks, the 7,403 streets of ``benchmarks/imported_city.py``).
"""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import networkx as nx
import numpy as np
from pyproj import Transformer

from utm.generate.city import _orient, _voronoi_streets

LON0, LAT0, CRS = 13.40, 52.52, "EPSG:32633"


def street_lines(
    seed: int = 0, size: float = 4000.0, block: float = 80.0
) -> list[tuple[str, str, np.ndarray, bool]]:
    """(u, v, lon/lat polyline, oneway) for every street (u, v: node names)."""
    rng = np.random.default_rng(seed)
    graph = _voronoi_streets(rng, size, block, 0.3)
    to_utm = Transformer.from_crs("EPSG:4326", CRS, always_xy=True)
    to_geo = Transformer.from_crs(CRS, "EPSG:4326", always_xy=True)
    x0, y0 = to_utm.transform(LON0, LAT0)
    xy = {n: np.array([d["x"], d["y"]]) - size / 2 for n, d in graph.nodes(data=True)}
    lines: list[tuple[str, str, np.ndarray, bool]] = []

    def add(u: str, v: str, pts: np.ndarray, oneway: bool) -> None:
        lon, lat = to_geo.transform(pts[:, 0] + x0, pts[:, 1] + y0)
        lines.append((u, v, np.column_stack([lon, lat]), oneway))

    # One-way streets as a city has them: a strong orientation, 60 % two-way.
    directed = _orient(graph, rng, 0.6)
    for a, b in graph.edges:
        if directed.has_edge(a, b) and directed.has_edge(b, a):
            oneway = False
        else:
            oneway = True
            a, b = (a, b) if directed.has_edge(a, b) else (b, a)
        p, q = xy[a], xy[b]
        d = q - p
        n = np.array([-d[1], d[0]]) / np.hypot(*d)
        bend = rng.uniform(-0.04, 0.04) * np.hypot(*d)
        pts = np.array([p, p + d / 3 + bend * n, p + 2 * d / 3 + bend * n, q])
        add(f"{a}", f"{b}", pts, oneway)
    # Flaws: a near-duplicate of the first node (0.5 m away, joined by a tiny edge).
    first = next(iter(graph.nodes))
    twin = xy[first] + np.array([0.5, 0.0])
    add(f"{first}", "twin", np.array([xy[first], twin]), False)
    # A stray street far outside the network, and a street 1.5 m beside an existing one.
    add("stray1", "stray2", np.array([[size, size], [size + 100.0, size]]), True)
    a, b = next(iter(graph.edges))
    offset = np.array([0.0, 1.5])
    add("side1", "side2", np.array([xy[a] + offset, xy[b] + offset]), False)
    return lines


def write_geojson(path: Path, lines: list[tuple[str, str, np.ndarray, bool]]) -> None:
    """LineString features with a ``oneway`` property (absent: two-way)."""
    features = []
    for k, (u, v, pts, oneway) in enumerate(lines):
        props: dict[str, object] = {"name": f"street {k}", "u": u, "v": v}
        if oneway:
            props["oneway"] = "yes"
        features.append(
            {
                "type": "Feature",
                "properties": props,
                "geometry": {"type": "LineString", "coordinates": pts.tolist()},
            }
        )
    path.write_text(json.dumps({"type": "FeatureCollection", "features": features}))


def _wkt(pts: np.ndarray) -> str:
    return "LINESTRING (" + ", ".join(f"{x:.8f} {y:.8f}" for x, y in pts) + ")"


def write_graphml(path: Path, lines: list[tuple[str, str, np.ndarray, bool]]) -> None:
    """As OSMnx saves a graph: a MultiDiGraph, every attribute a string, both directions of a
    two-way street as edges, ``geometry`` WKT, node ``x`` = lon and ``y`` = lat."""
    graph = nx.MultiDiGraph(crs="epsg:4326")
    for u, v, pts, oneway in lines:
        for node, p in ((u, pts[0]), (v, pts[-1])):
            graph.add_node(node, x=f"{p[0]:.8f}", y=f"{p[1]:.8f}", street_count="3")
        graph.add_edge(u, v, oneway=str(oneway), geometry=_wkt(pts), length="0")
        if not oneway:
            graph.add_edge(v, u, oneway="False", geometry=_wkt(pts[::-1]), length="0")
    nx.write_graphml(graph, path)


def write_csv(path: Path, lines: list[tuple[str, str, np.ndarray, bool]]) -> None:
    """Columns u, v, geometry (WKT, lon lat), oneway."""
    with path.open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["u", "v", "geometry", "oneway"])
        for u, v, pts, oneway in lines:
            writer.writerow([u, v, _wkt(pts), "yes" if oneway else "no"])


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description="Write the synthetic street files.")
    ap.add_argument("dir", type=Path)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--size", type=float, default=4000.0, help="side of the city, m")
    ap.add_argument("--block", type=float, default=80.0, help="mean Voronoi block, m")
    args = ap.parse_args(sys.argv[1:])
    out = args.dir
    out.mkdir(parents=True, exist_ok=True)
    lines = street_lines(args.seed, args.size, args.block)
    write_geojson(out / "streets.geojson", lines)
    write_graphml(out / "streets.graphml", lines)
    write_csv(out / "streets.csv", lines)
    print(f"{len(lines)} streets written to {out}")
