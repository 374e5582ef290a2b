"""Write an :class:`~utm.airspace.model.Airspace` back to the YAML format it was read from.

``parse_airspace(dump_airspace(a)) == a`` for every airspace the loader accepts: an airway
that was given with waypoints is written back as one tube with waypoints (its implicit
nodes are not listed), coordinates are written as x/y metres (the ``origin`` is kept), and
floats are written in full precision. Values taken from ``defaults`` are written on each tube.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from utm.airspace.model import Airspace
from utm.errors import UTMError


def airspace_document(airspace: Airspace) -> dict[str, Any]:
    """The airspace as plain data in the layout of the YAML format."""
    implicit: set[str] = set()
    tubes = []
    for airway_id, part_ids in airspace.airways.items():
        parts = [airspace.tubes[p] for p in part_ids]
        first, last = parts[0], parts[-1]
        implicit.update(p.to_node for p in parts[:-1])
        entry: dict[str, Any] = {
            "id": airway_id,
            "from": first.from_node,
            "to": last.to_node,
            "half_width": first.half_width,
        }
        if first.max_speed is not None:
            entry["max_speed"] = first.max_speed
        if len(parts) > 1:
            entry["waypoints"] = [{"x": p.end[0], "y": p.end[1]} for p in parts[:-1]]
        tubes.append(entry)
    document: dict[str, Any] = {"name": airspace.name}
    if airspace.description:
        document["description"] = airspace.description
    if airspace.origin is not None:
        document["origin"] = {"lat": airspace.origin.lat, "lon": airspace.origin.lon}
    document["nodes"] = [
        {"id": n.id, "x": n.x, "y": n.y} for n in airspace.nodes.values() if n.id not in implicit
    ]
    document["tubes"] = tubes
    return document


def dump_airspace(airspace: Airspace) -> str:
    """The airspace as YAML text that :func:`~utm.airspace.loader.parse_airspace` reads back."""
    return yaml.safe_dump(
        airspace_document(airspace), sort_keys=False, allow_unicode=True, default_flow_style=None
    )


def write_airspace(airspace: Airspace, path: str | Path) -> None:
    """Write :func:`dump_airspace` to ``path``; raises UTMError if it cannot be written."""
    try:
        Path(path).write_text(dump_airspace(airspace), encoding="utf-8")
    except OSError as e:
        raise UTMError(f"cannot write {path}: {e.strerror or e}") from e
