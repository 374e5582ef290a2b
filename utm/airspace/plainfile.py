"""A fast reader for airspace files in the plain layout utm itself writes (a city: 10^6 lines).

``utm generate`` and ``utm import streets`` write one node or waypoint per line,
``- {id: A, x: 1.0, y: 2.0}``, and each tube as a short block. Composing such a file with a
YAML parser costs seconds per 100,000 tubes; matching those few line shapes costs a tenth of
that. :func:`split` accepts a text only if every line of its ``nodes`` and ``tubes`` lists
has one of those shapes, with ids and numbers that YAML reads exactly as ``float(text)`` and
``str`` do; for anything else it returns None and the loader composes the file as YAML, which
also words every problem. The part before ``nodes:`` (name, description, origin, defaults)
is left to the YAML parser (it is a few lines).
"""

from __future__ import annotations

import io
import math
import re
from dataclasses import dataclass, field

# An id YAML reads as the same text: a name that no implicit resolver (numbers, dates,
# null, ~, <<, =) claims; true/false read as booleans, so they are left out too (yes/no/on/
# off are read as text by the loader, see yamlsource.Item._is_text).
_ID = r"(?!(?:true|True|TRUE|false|False|FALSE|null|Null|NULL)(?![\w-]))[A-Za-z_][A-Za-z0-9_-]*"
# A decimal number YAML and float() read alike: no leading zeros (YAML 1.1: octal), no
# '+', '_', ':' (sexagesimal), .inf or .nan.
_NUM = r"-?(?:0|[1-9][0-9]*)(?:\.[0-9]*)?(?:[eE][-+]?[0-9]+)?"


class _DeclinedError(Exception):
    """A line the fast reader does not take: the file goes to the YAML parser."""


_INT = re.compile(r"-?[0-9]+")


def _number(text: str) -> float:
    """The value YAML gives a matched number: an integer is read as int first (-0 is 0;
    too large for a float is inf, as the loader reads it)."""
    if not _INT.fullmatch(text):
        return float(text)
    try:
        return float(int(text))
    except OverflowError:
        return math.inf
    except ValueError:  # more digits than Python converts: the loader words it
        raise _DeclinedError from None


_NODE = re.compile(rf"( *)- \{{id: ({_ID}), x: ({_NUM}), y: ({_NUM})\}}")
_POINT = re.compile(rf"( *)- \{{x: ({_NUM}), y: ({_NUM})\}}")
_TUBE_FLOW = re.compile(
    rf"( *)- \{{id: ({_ID}), from: ({_ID}), to: ({_ID})"
    rf"(?:, half_width: ({_NUM}))?(?:, max_speed: ({_NUM}))?\}}"
)
_TUBE_START = re.compile(rf"( *)- id: ({_ID})")
_KEY = re.compile(rf"( *)(from|to|half_width|max_speed|waypoints):(?: ({_ID}|{_NUM}))?")
_SKIP = re.compile(r" *(?:#.*)?")  # blank and comment lines


@dataclass
class PlainTube:
    """One entry of ``tubes`` as written (an airway, with its waypoints)."""

    id: str
    from_node: str
    to_node: str
    half_width: float | None = None
    max_speed: float | None = None
    waypoints: list[tuple[float, float]] = field(default_factory=list)


@dataclass
class Plain:
    """What :func:`split` read: the header's text, the nodes and the tubes, in file order."""

    header: str
    nodes: list[tuple[str, float, float]]
    tubes: list[PlainTube]


def split(text: str) -> Plain | None:
    """The header, nodes and tubes of ``text`` if it is in the plain layout, else None."""
    try:
        return _split(text)
    except _DeclinedError:
        return None


def _split(text: str) -> Plain:
    lines = io.StringIO(text)
    header: list[str] = []
    for line in lines:
        if line.rstrip("\n") == "nodes:":
            break
        if line.startswith("tubes:"):
            raise _DeclinedError
        header.append(line)
    else:
        raise _DeclinedError
    nodes: list[tuple[str, float, float]] = []
    indent: str | None = None
    line = ""
    for line in lines:
        row = line.rstrip("\n")
        m = _NODE.fullmatch(row)
        if m is None:
            if _SKIP.fullmatch(row):
                continue
            break
        if indent is None:
            indent = m[1]
        elif m[1] != indent:
            raise _DeclinedError
        nodes.append((m[2], _number(m[3]), _number(m[4])))
    else:
        raise _DeclinedError
    if line.rstrip("\n") != "tubes:":
        raise _DeclinedError
    return Plain("".join(header), nodes, _tubes(lines))


def _tubes(lines: io.StringIO) -> list[PlainTube]:
    tubes: list[PlainTube] = []
    indent: str | None = None
    block: PlainTube | None = None  # the block entry being read
    keys: list[str] = []  # its keys so far
    points: str | None = None  # the indentation of its waypoints
    for line in lines:
        row = line.rstrip("\n")
        if block is not None and indent is not None and keys and keys[-1] == "waypoints":
            m = _POINT.fullmatch(row)
            if m is not None and m[1] == (points or m[1]) in (indent + "  ", indent + "    "):
                points = m[1]
                block.waypoints.append((_number(m[2]), _number(m[3])))
                continue
        if block is not None and indent is not None:
            m = _KEY.fullmatch(row)
            if m is not None and m[1] == indent + "  ":
                keys.append(_key(block, m[2], m[3], keys))
                continue
        if _SKIP.fullmatch(row):
            continue
        _close(block, keys)
        block = None
        m = _TUBE_FLOW.fullmatch(row)
        if m is not None:
            indent = _same(indent, m[1])
            hw, speed = m[5], m[6]
            tubes.append(
                PlainTube(
                    m[2],
                    m[3],
                    m[4],
                    None if hw is None else _number(hw),
                    None if speed is None else _number(speed),
                )
            )
            continue
        m = _TUBE_START.fullmatch(row)
        if m is None:
            raise _DeclinedError
        indent = _same(indent, m[1])
        block = PlainTube(m[2], "", "")
        keys = []
        points = None
        tubes.append(block)
    _close(block, keys)
    return tubes


_ORDER = ("from", "to", "half_width", "max_speed", "waypoints")


def _key(tube: PlainTube, key: str, value: str | None, keys: list[str]) -> str:
    """Set one key of a block entry; keys come in the writer's order, each once."""
    if keys and _ORDER.index(key) <= _ORDER.index(keys[-1]):
        raise _DeclinedError
    if key in ("from", "to"):
        if value is None or not re.fullmatch(_ID, value):
            raise _DeclinedError
        if key == "from":
            tube.from_node = value
        else:
            tube.to_node = value
    elif key == "waypoints":
        if value is not None:
            raise _DeclinedError
    else:
        if value is None or not re.fullmatch(_NUM, value):
            raise _DeclinedError
        if key == "half_width":
            tube.half_width = _number(value)
        else:
            tube.max_speed = _number(value)
    return key


def _close(tube: PlainTube | None, keys: list[str]) -> None:
    """A block entry is complete: it named both ends, and its waypoints list is not empty."""
    if tube is None:
        return
    if keys[:2] != ["from", "to"] or (keys[-1] == "waypoints" and not tube.waypoints):
        raise _DeclinedError


def _same(indent: str | None, this: str) -> str:
    if indent is not None and this != indent:
        raise _DeclinedError
    return this
