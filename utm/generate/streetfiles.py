"""Street graph files (GeoJSON, OSMnx GraphML, CSV) read into a directed graph in local metres.

All three give streets as polylines in WGS84 longitude/latitude. They are projected with
pyproj to the UTM zone of the network's centre and shifted so that the centre is x = y = 0
(the airspace's ``origin``). What comes out is the input of
:func:`utm.generate.streets.streets_to_airspace`: a ``networkx.MultiDiGraph`` whose nodes have
``x``, ``y`` (m) and whose edges have ``points`` (the polyline, (k, 2) m), one edge per
direction of travel.

Direction, by format:

- **GeoJSON** (LineString / MultiLineString features): the property ``oneway`` (``true``,
  ``"yes"``, ``"1"``: along the line; ``"-1"``, ``"reverse"``: against it; absent, ``false``,
  ``"no"``: two-way, as in OpenStreetMap). Nodes are the lines' end points and every vertex
  that two lines share (so streets that meet mid-line meet at a node).
- **GraphML** as OSMnx writes it (``networkx.read_graphml``): node ``x`` = lon, ``y`` = lat,
  edge ``geometry`` (WKT, optional) and ``oneway``. A directed graph already holds both
  directions of a two-way street; an edge with ``oneway`` false whose reverse is missing gets
  one. An undirected graph: every edge two-way unless ``oneway``.
- **CSV** with columns ``u``, ``v``, ``geometry`` (WKT LINESTRING, lon lat) and optional
  ``oneway`` (absent: one-way, each row one direction, as an OSMnx edge table).
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Hashable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import networkx as nx
import numpy as np
import shapely
import shapely.wkt
from numpy.typing import NDArray
from pyproj import Transformer

from utm.airspace.geo import GeoOrigin
from utm.errors import InputError, Problem

# Coordinates equal to this many decimals of a degree (1 cm) are one point.
_DECIMALS = 7


@dataclass
class StreetFile:
    """A street graph read from a file, projected; ``graph`` as in the module doc."""

    graph: nx.MultiDiGraph
    origin: GeoOrigin
    crs: str
    two_way: int
    one_way: int


# A street as read: (start key, end key, lon/lat polyline (k, 2), direction), where
# direction is 1 (along), -1 (against) or 0 (both ways).
_Street = tuple[Hashable, Hashable, NDArray[np.float64], int]


def read_street_file(path: str | Path, fmt: str = "auto") -> StreetFile:
    """Read a GeoJSON, GraphML or CSV street file (``fmt``: auto from the suffix).

    Raises
    ------
    InputError
        The file cannot be read or holds no street.
    """
    p = Path(path)
    kind = fmt if fmt != "auto" else _kind(p)
    try:
        if kind == "geojson":
            streets = _geojson(p)
        elif kind == "graphml":
            streets = _graphml(p)
        elif kind == "csv":
            streets = _csv(p)
        else:
            raise _problem(p, f"unknown street file format {kind!r} (geojson, graphml, csv)")
    except OSError as e:
        raise _problem(p, f"cannot read the file: {e.strerror or e}") from e
    except (ValueError, KeyError, TypeError, shapely.errors.GEOSException) as e:
        raise _problem(p, f"cannot read the {kind} street file: {e}") from e
    if not streets:
        raise _problem(p, "no street (LineString) found")
    return _project(streets)


def _problem(path: Path, message: str) -> InputError:
    return InputError([Problem(str(path), "", message)])


def _kind(path: Path) -> str:
    suffix = path.suffix.lower()
    return {".geojson": "geojson", ".json": "geojson", ".graphml": "graphml", ".csv": "csv"}.get(
        suffix, suffix.lstrip(".")
    )


def _direction(value: Any) -> int:
    """1 one-way along, -1 one-way against, 0 two-way."""
    if value is None:
        return 0
    if isinstance(value, bool):
        return 1 if value else 0
    if isinstance(value, int | float):
        return -1 if value == -1 else (1 if value else 0)
    text = str(value).strip().lower()
    if text.startswith("["):  # OSMnx merged edges: a list of values
        return 1 if "true" in text or "yes" in text else 0
    if text in {"-1", "reverse"}:
        return -1
    return 1 if text in {"1", "yes", "true", "t", "y"} else 0


def _key(point: Iterable[float]) -> tuple[float, float]:
    x, y = point
    return (round(float(x), _DECIMALS), round(float(y), _DECIMALS))


def _geojson(path: Path) -> list[_Street]:
    data = json.loads(path.read_text(encoding="utf-8"))
    features = data.get("features", []) if data.get("type") == "FeatureCollection" else [data]
    lines: list[tuple[NDArray[np.float64], int]] = []
    for feature in features:
        geometry = feature.get("geometry") or {}
        props = feature.get("properties") or {}
        direction = _direction(props.get("oneway"))
        kind = geometry.get("type")
        parts = [geometry.get("coordinates")] if kind == "LineString" else []
        if kind == "MultiLineString":
            parts = list(geometry.get("coordinates") or [])
        for coords in parts:
            pts: NDArray[np.float64] = np.array([c[:2] for c in coords or []], dtype=np.float64)
            if len(pts) >= 2:
                lines.append((pts, direction))
    # A vertex shared by two lines, or any end point, is a node: split the lines there.
    uses: dict[tuple[float, float], int] = {}
    for pts, _ in lines:
        for k, p in enumerate(pts):
            key = _key(p)
            uses[key] = uses.get(key, 0) + (2 if k in (0, len(pts) - 1) else 1)
    streets: list[_Street] = []
    for pts, direction in lines:
        cut = 0
        for k in range(1, len(pts)):
            if k == len(pts) - 1 or uses[_key(pts[k])] >= 2:
                piece = pts[cut : k + 1]
                streets.append((_key(piece[0]), _key(piece[-1]), piece, direction))
                cut = k
    return streets


def _graphml(path: Path) -> list[_Street]:
    graph = nx.read_graphml(path)
    position = {n: (float(d["x"]), float(d["y"])) for n, d in graph.nodes(data=True)}
    directed = graph.is_directed()
    edges = list(graph.edges(data=True))
    present = {(u, v) for u, v, _ in edges}
    streets: list[_Street] = []
    for u, v, data in edges:
        pts = _polyline(data.get("geometry"), position[u], position[v])
        direction = _direction(data.get("oneway"))
        if directed:
            # OSMnx: a two-way street is already two edges; add the reverse only if missing.
            direction = 1 if direction != 0 or (v, u) in present else 0
        streets.append((u, v, pts, direction))
    return streets


def _csv(path: Path) -> list[_Street]:
    streets: list[_Street] = []
    with path.open(newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        missing = {"u", "v", "geometry"} - set(reader.fieldnames or [])
        if missing:
            raise ValueError(f"missing column(s) {', '.join(sorted(missing))}")
        for row in reader:
            pts = _polyline(row["geometry"], None, None)
            oneway = row.get("oneway")
            direction = 1 if oneway is None or oneway == "" else _direction(oneway)
            streets.append((row["u"], row["v"], pts, direction))
    return streets


def _polyline(
    wkt: Any, start: tuple[float, float] | None, end: tuple[float, float] | None
) -> NDArray[np.float64]:
    """The (k, 2) lon/lat polyline of a WKT LINESTRING, or the straight start-end line."""
    if wkt:
        geometry = shapely.wkt.loads(str(wkt))
        if geometry.geom_type == "MultiLineString":
            geometry = shapely.line_merge(geometry)
        if geometry.geom_type != "LineString":
            raise ValueError(f"geometry must be a LINESTRING, got {geometry.geom_type}")
        pts = np.asarray(geometry.coords, dtype=float)[:, :2]
        if start is not None and end is not None:
            pts[0], pts[-1] = start, end  # the nodes' own coordinates, exactly
        return pts
    if start is None or end is None:
        raise ValueError("an edge without geometry")
    return np.array([start, end], dtype=float)


def utm_crs(lon: float, lat: float) -> str:
    """The EPSG code of the UTM zone of (lon, lat), e.g. ``EPSG:32633``."""
    zone = min(60, math.floor((lon + 180.0) / 6.0) + 1)
    return f"EPSG:{32600 + zone if lat >= 0 else 32700 + zone}"


def _project(streets: list[_Street]) -> StreetFile:
    every = np.concatenate([pts for _, _, pts, _ in streets])
    lon0 = float((every[:, 0].min() + every[:, 0].max()) / 2)
    lat0 = float((every[:, 1].min() + every[:, 1].max()) / 2)
    if not (-180 <= lon0 <= 180 and -80 <= lat0 <= 84):
        raise ValueError(
            f"coordinates must be lon/lat degrees (UTM: 80S to 84N), centre {lon0}, {lat0}"
        )
    crs = utm_crs(lon0, lat0)
    to_utm = Transformer.from_crs("EPSG:4326", crs, always_xy=True)
    x0, y0 = to_utm.transform(lon0, lat0)
    graph = nx.MultiDiGraph()
    two_way = one_way = 0
    for u, v, pts, direction in streets:
        x, y = to_utm.transform(pts[:, 0], pts[:, 1])
        local = np.column_stack([np.asarray(x) - x0, np.asarray(y) - y0])
        for node, p in ((u, local[0]), (v, local[-1])):
            if node not in graph:
                graph.add_node(node, x=float(p[0]), y=float(p[1]))
        if direction >= 0:
            graph.add_edge(u, v, points=local)
        if direction <= 0:
            graph.add_edge(v, u, points=local[::-1].copy())
        two_way += direction == 0
        one_way += direction != 0
    return StreetFile(graph, GeoOrigin(lat0, lon0), crs, two_way, one_way)
