"""Read an airspace YAML file into an :class:`~utm.airspace.model.Airspace`, checking it whole.

The format is described in ``docs/airspace-format.md``. Every problem found (syntax, unknown
or missing keys, bad values, unknown node references, duplicate ids, zero-length tubes,
crossing bands, unused nodes) is collected and raised at once as one ``AirspaceError``, each
with its file, place (``tubes[3].half_width``) and line.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import yaml

from utm import yamlsource
from utm.airspace import plainfile
from utm.airspace.checks import crossing_pairs
from utm.airspace.geo import GeoOrigin
from utm.airspace.model import Airspace, Node, Tube
from utm.errors import AirspaceError
from utm.gcpause import gc_paused
from utm.yamlsource import Document, Fields, Item, did_you_mean

TOP_KEYS = ("name", "description", "origin", "defaults", "nodes", "tubes")
DEFAULT_KEYS = ("half_width", "max_speed")
NODE_KEYS = ("id", "x", "y", "lat", "lon")
TUBE_KEYS = ("id", "from", "to", "half_width", "max_speed", "waypoints")
POINT_KEYS = ("x", "y", "lat", "lon")

# '.' is kept out of ids so that the ids made for the parts of an airway with waypoints
# ("AB.1", "AB.2", ...) can never clash with an id the file gives.
_ID = re.compile(r"[\w-]+")

# Shorter than this, a tube has no usable direction.
MIN_LENGTH = 1e-6

MAX_COORDINATE = 1.0e7
"""Largest magnitude (m) of a metric coordinate and of a half-width (docs/airspace-format.md).

10,000 km is beyond any airspace; a bound keeps every length, area and squared distance the
law and the checks compute finite (1e308 would overflow them into inf and NaN).
"""


def load_airspace(path: str | Path) -> Airspace:
    """Read and check the airspace file at ``path``.

    Raises
    ------
    AirspaceError
        With every problem of the file, each naming file, place and line.
    """
    try:
        data = Path(path).read_bytes()
    except OSError:
        with gc_paused():
            return _build(yamlsource.read(path), Path(path).stem)  # words the error
    return parse_airspace(data, str(path))


def parse_airspace(text: str | bytes, file: str = "<airspace>") -> Airspace:
    """Check and build an airspace from YAML ``text``; problems are reported under ``file``.

    A valid file in the plain layout utm writes is read by ``plainfile`` (the same airspace,
    a fraction of the time); any other text, and any file with a problem, is composed as
    YAML and checked item by item, so that every problem is found and placed.
    """
    stem = Path(file).stem
    with gc_paused():  # a city: 10^7 objects, no garbage cycles to look for
        fast = _build_plain(text, file, stem)
        if fast is not None:
            return fast
        return _build(yamlsource.parse(text, file), stem)


@dataclass
class _Airway:
    """What one entry of ``tubes`` said, as far as it could be read."""

    item: Item
    id: str | None
    id_item: Item | None
    from_node: str | None
    to_node: str | None
    half_width: float | None
    max_speed: float | None
    waypoints: list[tuple[Item, tuple[float, float] | None]]


def _build(doc: Document, stem: str) -> Airspace:
    name, nodes, tubes, airways, origin, description, checkable, spots = _check(doc, stem)
    # The YAML graph goes before the crossing check and the network graph: at city scale they
    # would not fit in memory together (the document and its root item refer to each other).
    doc.root = None
    for earlier, later in crossing_pairs(checkable):
        place, line, column = spots[later.id]
        doc.add(
            place,
            f"band of tube {later.id!r} crosses the band of tube {earlier.id!r} "
            f"(line {spots[earlier.id][1]}) but they share no node; "
            "meet at a common node or move them apart",
            line,
            column,
        )
    doc.raise_if_problems(AirspaceError)
    return Airspace(name, nodes, tubes, airways=airways, origin=origin, description=description)


# Where each tube's airway entry is in the file: (place, line, column).
_Spot = tuple[str, int, int]


def _check(
    doc: Document, stem: str
) -> tuple[
    str,
    dict[str, Node],
    dict[str, Tube],
    dict[str, tuple[str, ...]],
    GeoOrigin | None,
    str,
    list[Tube],
    dict[str, _Spot],
]:
    """Everything the file says, checked (problems recorded, not raised), and the tubes the
    crossing check is to see with the spot of each one's airway entry."""
    top = doc.mapping(required=("nodes", "tubes"), optional=TOP_KEYS)
    if top is None:
        doc.raise_if_problems(AirspaceError)
        raise AssertionError("unreachable: a document without a mapping has a problem")
    name, description, origin, origin_given, half_width, max_speed = _header(top, stem)

    nodes: dict[str, Node] = {}
    node_items: dict[str, Item] = {}
    for item in _entries(top, "nodes", "node"):
        fields = item.as_mapping(required=("id",), optional=NODE_KEYS)
        if fields is None:
            continue
        node_id = _id(fields)
        point = _point(fields, origin, origin_given)
        if node_id is None:
            continue
        if node_id in node_items:
            fields["id"].problem(
                f"duplicate node id {node_id!r} (first given on line {node_items[node_id].line})"
            )
            continue
        node_items[node_id] = item
        if point is not None:
            nodes[node_id] = Node(node_id, *point)

    entries = _entries(top, "tubes", "tube")
    airways = [
        a
        for item in entries
        if (a := _airway(item, node_items, half_width, max_speed, origin, origin_given))
    ]
    # A tube that could not be read may well use a node; don't call that node unused then.
    every_end_known = (
        "tubes" in top
        and isinstance(top["tubes"].node, yaml.SequenceNode)
        and len(airways) == len(entries)
        and all(a.from_node is not None and a.to_node is not None for a in airways)
    )

    tubes: dict[str, Tube] = {}
    parts_of: dict[str, tuple[str, ...]] = {}
    tube_items: dict[str, Item] = {}
    referenced: set[str] = set()
    degenerate: set[str] = set()
    for airway in airways:
        referenced.update(n for n in (airway.from_node, airway.to_node) if n is not None)
        if airway.id is None:
            continue
        if airway.id in tube_items:
            first = tube_items[airway.id].line
            where = airway.id_item or airway.item
            where.problem(f"duplicate tube id {airway.id!r} (first given on line {first})")
            continue
        tube_items[airway.id] = airway.item
        parts = _parts(airway, nodes)
        if parts is None:
            continue
        parts_of[airway.id] = tuple(t.id for t, _, _ in parts)
        for tube, where, zero_length in parts:
            if not math.isfinite(tube.length):  # unreachable within MAX_COORDINATE; kept
                where.problem(f"tube {tube.id!r} has no finite length")
                degenerate.add(airway.id)
            elif tube.length < MIN_LENGTH:
                where.problem(zero_length)
                degenerate.add(airway.id)
            tubes[tube.id] = tube
            tube_items[tube.id] = airway.item

    # The parts of an airway with a zero-length part do not meet at one node: leave them out
    # rather than report them as crossing each other too.
    checkable = [tubes[t] for a, ids in parts_of.items() if a not in degenerate for t in ids]
    spots: dict[str, _Spot] = {}
    for airway_id, ids in parts_of.items():
        item = tube_items[airway_id]
        spot = (item.place, item.line, item.column)  # one tuple for all of an airway's parts
        spots.update(dict.fromkeys(ids, spot))
    for node_id, item in node_items.items():
        if every_end_known and node_id not in referenced:
            item.problem(f"node {node_id!r} is not used by any tube")

    return name or stem, nodes, tubes, parts_of, origin, description or "", checkable, spots


def _header(
    top: Fields, stem: str
) -> tuple[str | None, str | None, GeoOrigin | None, bool, float | None, float | None]:
    """name, description, origin (and whether one was given) and the defaults' half-width
    and max speed; problems recorded."""
    name = top["name"].as_str() if "name" in top else stem
    description = top["description"].as_str() if "description" in top else ""
    origin, origin_given = _origin(top)
    half_width, max_speed = _defaults(top)
    return name, description, origin, origin_given, half_width, max_speed


def _build_plain(text: str | bytes, file: str, stem: str) -> Airspace | None:
    """The airspace of a valid file in the plain layout (``plainfile``), else None.

    The same checks as :func:`_check` and :func:`_build`, as yes/no questions: the first
    failed one sends the file to the YAML path, which reports it (and any other) in full.
    """
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError:
            return None
    plain = plainfile.split(text)
    if plain is None or not plain.nodes or not plain.tubes:
        return None
    doc = yamlsource.parse(plain.header, file)
    header: tuple[str | None, str | None, GeoOrigin | None, bool, float | None, float | None]
    header = (stem, "", None, False, None, None)
    if doc.root is not None:
        top = doc.root.as_mapping(optional=TOP_KEYS[:4])
        if top is None:
            return None
        header = _header(top, stem)
    if doc.problems:
        return None
    name, description, origin, _, default_half_width, default_max_speed = header

    def fits(value: float) -> bool:
        return math.isfinite(value) and abs(value) <= MAX_COORDINATE

    nodes: dict[str, Node] = {}
    for node_id, x, y in plain.nodes:
        if node_id in nodes or not (fits(x) and fits(y)):
            return None
        nodes[node_id] = Node(node_id, x, y)
    explicit, unused = frozenset(nodes), set(nodes)
    tubes: dict[str, Tube] = {}
    airways: dict[str, tuple[str, ...]] = {}
    for entry in plain.tubes:
        a, b = entry.from_node, entry.to_node
        if entry.id in airways or a not in explicit or b not in explicit:
            return None
        half_width = default_half_width if entry.half_width is None else entry.half_width
        if half_width is None or not (fits(half_width) and half_width > 0.0):
            return None
        max_speed = default_max_speed if entry.max_speed is None else entry.max_speed
        speed = entry.max_speed
        if speed is not None and not (math.isfinite(speed) and speed > 0.0):
            return None
        if not all(fits(x) and fits(y) for x, y in entry.waypoints):
            return None
        unused.discard(a)
        unused.discard(b)
        points = [(nodes[a].x, nodes[a].y), *entry.waypoints, (nodes[b].x, nodes[b].y)]
        parts = _straight_tubes(entry.id, a, b, points, half_width, max_speed, nodes)
        for tube in parts:
            if not tube.length >= MIN_LENGTH:  # also NaN
                return None
            tubes[tube.id] = tube
        airways[entry.id] = tuple(t.id for t in parts)
    if unused or crossing_pairs(list(tubes.values())):
        return None
    return Airspace(
        name or stem, nodes, tubes, airways=airways, origin=origin, description=description or ""
    )


def _straight_tubes(
    airway_id: str,
    a: str,
    b: str,
    points: list[tuple[float, float]],
    half_width: float,
    max_speed: float | None,
    nodes: dict[str, Node],
) -> list[Tube]:
    """The straight tubes of airway ``airway_id`` through ``points`` (from ``a`` to ``b``).

    An airway with n waypoints becomes n + 1 tubes ``id.1`` ... ``id.(n+1)``; tube ``id.k``
    ends at the implicit node ``id.k`` (its k-th waypoint, added to ``nodes``), the last one
    at ``b``. Without waypoints, the airway is one tube ``id``.
    """
    n = len(points) - 1
    if n == 1:
        return [Tube(airway_id, a, b, points[0], points[1], half_width, max_speed)]
    ids = [a] + [f"{airway_id}.{k}" for k in range(1, n)] + [b]
    for k in range(1, n):
        nodes[ids[k]] = Node(ids[k], *points[k])
    return [
        Tube(
            f"{airway_id}.{k + 1}",
            ids[k],
            ids[k + 1],
            points[k],
            points[k + 1],
            half_width,
            max_speed,
        )
        for k in range(n)
    ]


def _entries(top: Fields, key: str, what: str) -> list[Item]:
    if key not in top:
        return []
    items = top[key].as_list()
    if items is not None and not items:
        top[key].problem(f"must list at least one {what}")
    return items or []


def _origin(top: Fields) -> tuple[GeoOrigin | None, bool]:
    if "origin" not in top:
        return None, False
    fields = top["origin"].as_mapping(required=("lat", "lon"))
    if fields is None or "lat" not in fields or "lon" not in fields:
        return None, True
    lat = _degrees(fields["lat"], 89.0)
    lon = _degrees(fields["lon"], 180.0)
    if lat is None or lon is None:
        return None, True
    return GeoOrigin(lat, lon), True


def _defaults(top: Fields) -> tuple[float | None, float | None]:
    if "defaults" not in top:
        return None, None
    fields = top["defaults"].as_mapping(optional=DEFAULT_KEYS)
    if fields is None:
        return None, None
    half_width = _metres(fields["half_width"], positive=True) if "half_width" in fields else None
    max_speed = fields["max_speed"].as_float(positive=True) if "max_speed" in fields else None
    return half_width, max_speed


def _id(fields: Fields) -> str | None:
    if "id" not in fields:
        return None
    return _name(fields["id"], "ids")


def _name(item: Item, what: str) -> str | None:
    text = item.as_str()
    if text is not None and not _ID.fullmatch(text):
        item.problem(f"{what} may hold only letters, digits, '_' and '-', got {text!r}")
        return None
    return text


def bounded_number(
    item: Item, *, positive: bool = False, minimum: float | None = None, unit: str = ""
) -> float | None:
    """A finite number within +-MAX_COORDINATE, or None (and a problem); the scenario
    loader's coordinates and spacings share the airspace's bound."""
    value = item.as_float(positive=positive, minimum=minimum)
    if value is not None and abs(value) > MAX_COORDINATE:
        item.problem(
            f"must be between -{MAX_COORDINATE:g} and {MAX_COORDINATE:g}{unit} "
            f"(a larger value would overflow lengths and areas), got {value:g}"
        )
        return None
    return value


def _metres(item: Item, *, positive: bool = False) -> float | None:
    """A finite length or coordinate within +-MAX_COORDINATE m, or None (and a problem)."""
    return bounded_number(item, positive=positive, unit=" m")


def _degrees(item: Item, limit: float) -> float | None:
    value = item.as_float()
    if value is not None and abs(value) > limit:
        item.problem(f"must be between -{limit:g} and {limit:g} degrees, got {value:g}")
        return None
    return value


def _point(
    fields: Fields, origin: GeoOrigin | None, origin_given: bool
) -> tuple[float, float] | None:
    """(x, y) in metres from either ``x``/``y`` or ``lat``/``lon``; problems recorded."""
    metric = [k for k in ("x", "y") if k in fields]
    geographic = [k for k in ("lat", "lon") if k in fields]
    if metric and geographic:
        fields.item.problem("give either x and y (m) or lat and lon (deg), not both")
        return None
    if not metric and not geographic:
        fields.item.problem("missing coordinates: give x and y (m) or lat and lon (deg)")
        return None
    pair, limits = (("x", "y"), None) if metric else (("lat", "lon"), (90.0, 180.0))
    for key in pair:
        if key not in fields:
            fields.item.problem(f"missing required key {key!r} (coordinates come in pairs)")
    if any(key not in fields for key in pair):
        return None
    if limits is None:
        x, y = _metres(fields["x"]), _metres(fields["y"])
        return None if x is None or y is None else (x, y)
    lat, lon = _degrees(fields["lat"], limits[0]), _degrees(fields["lon"], limits[1])
    if origin is None:
        if not origin_given:
            fields.item.problem("lat/lon coordinates need a top-level 'origin' (lat, lon)")
        return None
    return None if lat is None or lon is None else origin.to_local(lat, lon)


def _airway(
    item: Item,
    node_items: dict[str, Item],
    half_width: float | None,
    max_speed: float | None,
    origin: GeoOrigin | None,
    origin_given: bool,
) -> _Airway | None:
    fields = item.as_mapping(required=("id", "from", "to"), optional=TUBE_KEYS)
    if fields is None:
        return None
    ends = []
    for key in ("from", "to"):
        node_id = _name(fields[key], "node ids") if key in fields else None
        if node_id is not None and node_id not in node_items:
            fields[key].problem(f"unknown node {node_id!r}{did_you_mean(node_id, node_items)}")
            node_id = None
        ends.append(node_id)
    if "half_width" in fields:
        half_width = _metres(fields["half_width"], positive=True)
    elif half_width is None:
        item.problem("missing required key 'half_width' (and no defaults.half_width)")
    if "max_speed" in fields:
        max_speed = fields["max_speed"].as_float(positive=True)
    waypoints: list[tuple[Item, tuple[float, float] | None]] = []
    if "waypoints" in fields:
        for point_item in fields["waypoints"].as_list() or []:
            point_fields = point_item.as_mapping(optional=POINT_KEYS)
            point = None if point_fields is None else _point(point_fields, origin, origin_given)
            waypoints.append((point_item, point))
    id_item = fields.get("id")
    return _Airway(item, _id(fields), id_item, ends[0], ends[1], half_width, max_speed, waypoints)


def _parts(airway: _Airway, nodes: dict[str, Node]) -> list[tuple[Tube, Item, str]] | None:
    """The straight tubes of an airway, each with where and what to report if it has no length.

    An airway with n waypoints becomes n + 1 tubes ``id.1`` ... ``id.(n+1)``; tube ``id.k``
    ends at the implicit node ``id.k`` (its k-th waypoint), the last one at ``to``.
    """
    a, b = airway.from_node, airway.to_node
    if airway.id is None or a not in nodes or b not in nodes or airway.half_width is None:
        return None
    if any(point is None for _, point in airway.waypoints):
        return None
    points = [(nodes[a].x, nodes[a].y)]
    points += [p for _, p in airway.waypoints if p is not None]
    points.append((nodes[b].x, nodes[b].y))
    tubes = _straight_tubes(airway.id, a, b, points, airway.half_width, airway.max_speed, nodes)
    if len(tubes) == 1:
        return [
            (tubes[0], airway.item, f"tube {airway.id!r} has zero length: 'from' and 'to' coincide")
        ]
    wheres = [
        (w, "waypoint coincides with the point before it (zero-length tube)")
        for w, _ in airway.waypoints
    ]
    wheres.append((airway.item, "'to' coincides with the last waypoint (zero-length tube)"))
    return [(tube, *where) for tube, where in zip(tubes, wheres, strict=True)]
