"""Composing YAML on libyaml's parser where PyYAML has it: the same node graph, much faster.

PyYAML's pure-Python scanner and parser take most of the time of reading a city-sized file
(a 250,000-tube airspace: minutes), and its node graph most of the memory. Here libyaml
(``yaml.CSafeLoader``) parses, and a small iterative composer builds the same graph with the
same resolver (same tags, values, styles and start lines/columns), keeping of each mark only
the line and column utm reads. Whenever the text is not one plain document that composes
cleanly within the caller's nesting limit, the pure-Python loader composes it instead, so that
every problem is worded exactly as before.
"""

from __future__ import annotations

from typing import Any

import yaml
from yaml.events import (
    AliasEvent,
    MappingEndEvent,
    MappingStartEvent,
    ScalarEvent,
    SequenceEndEvent,
    SequenceStartEvent,
    StreamEndEvent,
)

_CLoader: Any = getattr(yaml, "CSafeLoader", None)


class Mark:
    """Where a value starts (0-based, as PyYAML's marks); the rest of PyYAML's mark unused."""

    __slots__ = ("column", "line")

    def __init__(self, line: int, column: int) -> None:
        self.line = line
        self.column = column


class _Placed:
    """Nodes that keep their start as two ints and make the mark when asked (rarely: only
    for a problem's line), instead of holding a mark object each: a tenth of the graph."""

    end_mark = None
    _line: int
    _column: int

    @property
    def start_mark(self) -> Mark:
        return Mark(self._line, self._column)

    @start_mark.setter
    def start_mark(self, mark: Any) -> None:
        self._line, self._column = mark.line, mark.column


class ScalarNode(_Placed, yaml.ScalarNode):  # type: ignore[misc]  # a property for the mark
    """A ``yaml.ScalarNode`` placed by line and column."""

    def __init__(self, tag: str, value: str, line: int, column: int, style: str | None) -> None:
        self.tag, self.value, self.style = tag, value, style
        self._line, self._column = line, column


class SequenceNode(_Placed, yaml.SequenceNode):  # type: ignore[misc]  # a property for the mark
    """A ``yaml.SequenceNode`` placed by line and column."""

    def __init__(self, tag: str, line: int, column: int, flow_style: bool | None) -> None:
        self.tag, self.value, self.flow_style = tag, [], flow_style
        self._line, self._column = line, column


class MappingNode(_Placed, yaml.MappingNode):  # type: ignore[misc]  # a property for the mark
    """A ``yaml.MappingNode`` placed by line and column."""

    def __init__(self, tag: str, line: int, column: int, flow_style: bool | None) -> None:
        self.tag, self.value, self.flow_style = tag, [], flow_style
        self._line, self._column = line, column


class _RefusedError(Exception):
    """The fast path does not take this text; the pure-Python loader will say why."""


def compose(text: str, loader: type[yaml.SafeLoader], max_depth: int) -> yaml.Node | None:
    """The node graph of ``text``, as ``yaml.compose(text, Loader=loader)`` gives it.

    Parameters
    ----------
    text : str
    loader : type
        The pure-Python loader that words every problem (it raises as ``yaml.compose`` does).
    max_depth : int
        Levels of nesting (the root is level 1) beyond which ``loader`` must say so.
    """
    if _CLoader is not None:
        try:
            return _compose_fast(text, max_depth)
        except (_RefusedError, yaml.YAMLError):
            pass
    return yaml.compose(text, Loader=loader)


def _compose_fast(text: str, max_depth: int) -> yaml.Node | None:
    parser = _CLoader(text)
    try:
        parser.get_event()  # stream start
        if parser.check_event(StreamEndEvent):
            return None
        parser.get_event()  # document start
        root = _compose_document(parser, max_depth)
        parser.get_event()  # document end
        if not parser.check_event(StreamEndEvent):
            raise _RefusedError("more than one document")
        return root
    finally:
        parser.dispose()


def _compose_document(parser: Any, max_depth: int) -> yaml.Node:
    """Iteratively, as PyYAML's Composer does recursively (anchors registered on entry)."""
    anchors: dict[str, yaml.Node] = {}
    # (value, implicit) -> (value, tag): keys and repeated values are resolved once and kept
    # as one string object (a city repeats "x", "y", "id"... millions of times).
    scalars: dict[tuple[str, Any], tuple[str, str]] = {}
    lines: dict[int, int] = {}
    # The open collections: their nodes, and for mappings the key waiting for its value.
    open_nodes: list[Any] = []
    keys: list[Any] = []
    root: yaml.Node | None = None
    get_event, resolve = parser.get_event, parser.resolve
    while True:
        event = get_event()
        kind = type(event)
        node: Any
        if kind is ScalarEvent and event.anchor is None and event.tag is None:
            # The plain, untagged, unanchored scalar: nearly every value of a city.
            key = (event.value, event.implicit)
            known = scalars.get(key)
            if known is None:
                known = scalars[key] = (key[0], resolve(yaml.ScalarNode, *key))
            start = event.start_mark
            line = lines.setdefault(start.line, start.line)
            # libyaml says '' where PyYAML says None for a plain scalar.
            node = ScalarNode(known[1], known[0], line, start.column, event.style or None)
        elif kind is SequenceEndEvent or kind is MappingEndEvent:
            open_nodes.pop()
            keys.pop()
            if not open_nodes:
                break
            continue
        elif kind is AliasEvent:
            if event.anchor not in anchors:
                raise _RefusedError("undefined alias")
            node = anchors[event.anchor]
        else:
            if event.anchor is not None and event.anchor in anchors:
                raise _RefusedError("duplicate anchor")
            start = event.start_mark
            line = lines.setdefault(start.line, start.line)
            node = _new_node(parser, event, line, start.column, scalars)
            if event.anchor is not None:
                anchors[event.anchor] = node
        if len(open_nodes) >= max_depth:
            raise _RefusedError("too deep")
        if open_nodes:
            parent = open_nodes[-1]
            if type(parent) is SequenceNode:
                parent.value.append(node)
            elif keys[-1] is None:
                keys[-1] = node
            else:
                parent.value.append((keys[-1], node))
                keys[-1] = None
        else:
            root = node
        if kind is SequenceStartEvent or kind is MappingStartEvent:
            open_nodes.append(node)
            keys.append(None)
        elif not open_nodes:
            break  # the document is one scalar (or alias)
    assert root is not None
    return root


def _new_node(
    parser: Any,
    event: Any,
    line: int,
    column: int,
    scalars: dict[tuple[str, Any], tuple[str, str]],
) -> yaml.Node:
    tag = event.tag
    if isinstance(event, ScalarEvent):
        value = event.value
        if tag is None or tag == "!":
            key = (value, event.implicit)
            known = scalars.get(key)
            if known is None:
                known = scalars[key] = (value, parser.resolve(yaml.ScalarNode, *key))
            value, tag = known
        # libyaml says '' where PyYAML says None for a plain scalar.
        return ScalarNode(tag, value, line, column, event.style or None)
    if isinstance(event, SequenceStartEvent):
        if tag is None or tag == "!":
            tag = parser.resolve(yaml.SequenceNode, None, event.implicit)
        return SequenceNode(tag, line, column, event.flow_style)
    if tag is None or tag == "!":
        tag = parser.resolve(yaml.MappingNode, None, event.implicit)
    return MappingNode(tag, line, column, event.flow_style)
