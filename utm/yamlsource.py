"""Line-aware YAML reading: parse once, check by place, collect every problem, raise once.

Any input file of utm (airspaces, scenarios) is read the same way::

    doc = yamlsource.read(path)                      # never raises on bad content
    top = doc.mapping(required={"nodes"}, optional={"name"})
    if top is not None and "nodes" in top:           # a missing key is already a Problem
        for item in top["nodes"].as_list() or []:    # item.place == "nodes[0]", ...
            node = item.as_mapping(required={"id", "x", "y"})
            if node is not None and "x" in node:
                x = node["x"].as_float()             # None (and a Problem) if not a number
    doc.raise_if_problems(AirspaceError)             # every Problem at once, in file order

The pieces: :func:`read` / :func:`parse` give a :class:`Document`; :meth:`Document.mapping`
and :meth:`Item.as_mapping` check keys and give :class:`Fields` (a mapping of key to
:class:`Item`); ``Item.as_list``, ``as_str``, ``as_float``, ``as_int``, ``as_bool`` check one
value; :meth:`Item.problem` records a problem of the caller's own (a cross-reference, a
geometric check) at that item's place and line; :func:`did_you_mean` words the hint.

The text is composed with PyYAML into its node graph, not constructed into Python objects,
so every key and value keeps its line and column, and nothing but plain scalars (strings,
numbers, booleans, null) is ever turned into a value: tags such as ``!!python/object`` are
reported, never executed. Each ``as_*`` check records a :class:`~utm.errors.Problem` at the
item's place and line and returns ``None`` instead of raising, so a loader goes on and finds
every problem in one pass. Values are only visited when a loader asks for them, which also
keeps alias bombs and recursive anchors harmless.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Collection, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from yaml.constructor import SafeConstructor

from utm import yamlcompose
from utm.errors import InputError, Problem

_TAG = "tag:yaml.org,2002:"
_PLAIN_TAGS = {_TAG + t for t in ("str", "int", "float", "bool", "null")}
_KNOWN_TAGS = _PLAIN_TAGS | {_TAG + "seq", _TAG + "map"}

MAX_DEPTH = 100
"""Deepest nesting of lists and mappings a file may have (utm's formats need fewer than 10).

PyYAML composes nested values recursively: without a limit, a few hundred ``[`` exhaust
Python's stack and the problem could not say where it is.
"""


class _TooDeep(yaml.MarkedYAMLError):
    """Raised by :class:`_Loader` where the nesting passes :data:`MAX_DEPTH`."""


class _Loader(yaml.SafeLoader):
    """The safe loader, composing nodes only up to :data:`MAX_DEPTH` levels deep."""

    _depth = 0

    def compose_node(self, parent: yaml.Node | None, index: int) -> yaml.Node | None:
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                mark = self.peek_event().start_mark
                raise _TooDeep(
                    problem=f"nested more than {MAX_DEPTH} levels deep", problem_mark=mark
                )
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


@dataclass
class Document:
    """A parsed YAML file and the problems found in it so far.

    Attributes
    ----------
    file : str
        The name problems are reported under (the path as the user gave it).
    root : Item or None
        The top-level value; ``None`` if the text is empty or could not be parsed.
    problems : list of Problem
        Everything found wrong so far, by the parser and by every check.
    """

    file: str
    root: Item | None = None
    problems: list[Problem] = field(default_factory=list)

    def add(
        self, place: str, message: str, line: int | None = None, column: int | None = None
    ) -> None:
        """Record one problem (``line``, ``column`` 1-based)."""
        self.problems.append(Problem(self.file, place, message, line, column))

    def mapping(
        self, required: Collection[str] = (), optional: Collection[str] = ()
    ) -> Fields | None:
        """The top level as a checked mapping (see :meth:`Item.as_mapping`), or ``None``."""
        if self.root is None:
            if not self.problems:
                self.add("", "the file is empty; expected a mapping of keys", 1, 1)
            return None
        return self.root.as_mapping(required, optional)

    def raise_if_problems(self, error: type[InputError]) -> None:
        """Raise ``error`` with every problem, in file order, if there is any."""
        if self.problems:
            ordered = sorted(
                self.problems, key=lambda p: (p.line is None, p.line or 0, p.column or 0)
            )
            raise error(list(dict.fromkeys(ordered)))  # a value checked twice: said once


@dataclass(frozen=True)
class Item:
    """One YAML value, where it sits in the document (``place``) and in the text (``line``)."""

    doc: Document
    node: yaml.Node
    place: str

    @property
    def line(self) -> int:
        """1-based line where the value starts."""
        return int(self.node.start_mark.line) + 1

    @property
    def column(self) -> int:
        """1-based column where the value starts."""
        return int(self.node.start_mark.column) + 1

    def problem(self, message: str) -> None:
        """Record a problem at this item's place and line."""
        self.doc.add(self.place, message, self.line, self.column)

    def child(self, key: str | int, node: yaml.Node) -> Item:
        """The item for ``node`` found under ``key`` (a mapping key or a list index)."""
        if isinstance(key, int):
            place = f"{self.place}[{key}]"
        else:
            place = f"{self.place}.{key}" if self.place else key
        return Item(self.doc, node, place)

    @property
    def kind(self) -> str:
        """What the value is, in words a user knows: 'mapping', 'list', 'string', 'number'..."""
        if isinstance(self.node, yaml.MappingNode):
            return "mapping"
        if isinstance(self.node, yaml.SequenceNode):
            return "list"
        return {
            _TAG + "str": "string",
            _TAG + "int": "integer",
            _TAG + "float": "number",
            _TAG + "bool": "true/false",
            _TAG + "null": "empty value",
        }.get(self.node.tag, f"value tagged {self.node.tag}")

    def _unsupported_tag(self) -> bool:
        """Record a problem and say True if the value carries a tag such as !!python/object."""
        if self.node.tag in _KNOWN_TAGS:
            return False
        self.problem(f"unsupported YAML tag {self.node.tag}; use a plain value")
        return True

    def _expected(self, what: str) -> None:
        if self._unsupported_tag():
            return
        self.problem(f"must be {what}, got {_a(self.kind)}")

    def scalar(self) -> str | int | float | bool | None:
        """The plain scalar value; records a problem and returns None for anything else."""
        if not isinstance(self.node, yaml.ScalarNode):
            self._expected("a single value")
            return None
        if self.node.tag not in _PLAIN_TAGS:
            self.problem(f"unsupported YAML tag {self.node.tag}; use a plain value")
            return None
        try:
            value: Any = SafeConstructor().construct_object(self.node)
        except (yaml.YAMLError, ValueError, OverflowError):
            self.problem(f"cannot read the value {self.node.value!r}")
            return None
        return value

    def _is_text(self) -> bool:
        """Whether the value is a string as YAML 1.2 reads it.

        YAML 1.1 (PyYAML) reads plain yes/no/on/off/y/n as booleans, so that a node called
        ON (Ontario) or a key ``on`` would not be text; YAML 1.2 and users read them as text.
        """
        if not isinstance(self.node, yaml.ScalarNode):
            return False
        if self.node.tag == _TAG + "str":
            return True
        return (
            self.node.tag == _TAG + "bool"
            and self.node.style is None
            and str(self.node.value).lower() not in {"true", "false"}
        )

    def as_str(self) -> str | None:
        """The value as a non-empty string, or None (and a problem)."""
        if not self._is_text():
            hint = ""
            if isinstance(self.node, yaml.ScalarNode) and self.node.tag in _PLAIN_TAGS:
                hint = f" (quote it if you mean the text: '{self.node.value}')"
            self._expected("a string" + hint)
            return None
        text = str(self.node.value)
        if not text.strip():
            self.problem("must not be empty")
            return None
        return text

    def as_float(self, *, positive: bool = False, minimum: float | None = None) -> float | None:
        """The value as a finite float, or None (and a problem).

        Parameters
        ----------
        positive : bool
            Require the value to be > 0.
        minimum : float, optional
            Require the value to be >= ``minimum``.
        """
        value = self._number()
        if value is None:
            self._expected("a number")
            return None
        if not math.isfinite(value):
            self.problem(f"must be a finite number, got {_short(self.node.value)}")
            return None
        if positive and value <= 0:
            self.problem(f"must be greater than 0, got {_short(self.node.value)}")
            return None
        if minimum is not None and value < minimum:
            self.problem(f"must be at least {minimum:g}, got {_short(self.node.value)}")
            return None
        return value

    def _number(self) -> float | None:
        """The numeric value, or None if the value is not a number (no problem recorded)."""
        if not isinstance(self.node, yaml.ScalarNode):
            return None
        text = str(self.node.value)
        if self.node.tag == _TAG + "str" and self.node.style is None:
            # YAML 1.1 reads 1e3 (no dot, no exponent sign) as a string; YAML 1.2 and users
            # read it as a number, so an unquoted one is accepted as such.
            try:
                return float(text.replace("_", ""))
            except ValueError:
                return None
        if self.node.tag not in {_TAG + "int", _TAG + "float"}:
            return None
        raw = self.scalar()
        if raw is None:
            return None
        try:
            return float(raw)
        except OverflowError:
            return math.inf

    def as_int(self, *, minimum: int | None = None) -> int | None:
        """The value as an integer, or None (and a problem)."""
        if not (isinstance(self.node, yaml.ScalarNode) and self.node.tag == _TAG + "int"):
            self._expected("an integer")
            return None
        raw = self.scalar()
        if not isinstance(raw, int):
            return None
        if minimum is not None and raw < minimum:
            self.problem(f"must be at least {minimum}, got {raw}")
            return None
        return raw

    def as_bool(self) -> bool | None:
        """The value as true/false, or None (and a problem)."""
        if not (isinstance(self.node, yaml.ScalarNode) and self.node.tag == _TAG + "bool"):
            self._expected("true or false")
            return None
        if self._is_text():  # yes/no/on/off: text in YAML 1.2, see _is_text
            self.problem(f"must be true or false, got {self.node.value!r}")
            return None
        raw = self.scalar()
        return raw if isinstance(raw, bool) else None

    def as_list(self) -> list[Item] | None:
        """The items of a list, each with its place (``tubes[3]``), or None (and a problem)."""
        if not isinstance(self.node, yaml.SequenceNode) or self.node.tag != _TAG + "seq":
            self._expected("a list")
            return None
        return [self.child(i, n) for i, n in enumerate(self.node.value)]

    def as_mapping(
        self, required: Collection[str] = (), optional: Collection[str] = ()
    ) -> Fields | None:
        """The value as a mapping with string keys, checked against the allowed keys.

        Every missing required key, unknown key (with a "did you mean" for a likely typo),
        duplicate key and non-string key is recorded. Returns None only if the value is not
        a mapping at all; otherwise the known, well-formed keys are returned so that the
        caller can go on checking them.

        Parameters
        ----------
        required, optional : collection of str
            The keys that must be present, and those that may be. If both are empty, any
            string key is allowed.
        """
        if not isinstance(self.node, yaml.MappingNode) or self.node.tag != _TAG + "map":
            self._expected("a mapping of keys")
            return None
        allowed = set(required) | set(optional)
        items: dict[str, Item] = {}
        for key_node, value_node in self.node.value:
            key_item = Item(self.doc, key_node, self.place)
            if not key_item._is_text():
                key_item.problem(f"keys must be plain names, got {_a(key_item.kind)}")
                continue
            key = str(key_node.value)
            where = key_item.child(key, key_node)
            if key in items:
                where.problem(f"duplicate key {key!r} (first given on line {items[key].line})")
                continue
            if allowed and key not in allowed:
                where.problem(f"unknown key {key!r}{did_you_mean(key, allowed)}")
                continue
            items[key] = self.child(key, value_node)
        for key in sorted(set(required) - set(items)):
            self.problem(f"missing required key {key!r}")
        return Fields(self, items)


class Fields(Mapping[str, Item]):
    """The checked keys of one mapping; ``item`` is the mapping itself (for its place/line)."""

    def __init__(self, item: Item, items: dict[str, Item]) -> None:
        self.item = item
        self._items = items

    def __getitem__(self, key: str) -> Item:
        return self._items[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __contains__(self, key: object) -> bool:
        # Mapping's own tries a lookup and catches KeyError: 1 us a key, 10^6 keys in a city.
        return key in self._items


def did_you_mean(word: str, choices: Collection[str]) -> str:
    """``"; did you mean 'half_width'?"`` for the closest choice, else a short list or ``""``."""
    if not choices:
        return ""
    by_lower = {c.lower(): c for c in sorted(choices)}
    close = difflib.get_close_matches(word.lower(), list(by_lower), n=1, cutoff=0.6)
    if close:
        return f"; did you mean {by_lower[close[0]]!r}?"
    listed = sorted(choices)
    more = ", ..." if len(listed) > 10 else ""
    return f"; expected one of {', '.join(listed[:10])}{more}"


def parse(text: str | bytes, file: str) -> Document:
    """Parse YAML text into a :class:`Document`; syntax errors become problems, never raise.

    Parameters
    ----------
    text : str or bytes
        The file's content; bytes must be UTF-8.
    file : str
        The name to report problems under.
    """
    doc = Document(file)
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as e:
            doc.add("", f"not a UTF-8 text file (byte {e.start} cannot be decoded)")
            return doc
    try:
        node = yamlcompose.compose(text, _Loader, MAX_DEPTH)  # libyaml when it can
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        message = str(e.problem or e.context or "invalid YAML")
        if e.problem and e.context:
            # The context mark is often where the real mistake is (an unclosed bracket).
            started = ""
            if e.context_mark is not None and e.context_mark.line != getattr(mark, "line", None):
                started = f" started on line {e.context_mark.line + 1}"
            message += f" ({e.context}{started})"
        line = mark.line + 1 if mark is not None else None
        column = mark.column + 1 if mark is not None else None
        doc.add("", f"YAML syntax error: {message}", line, column)
        return doc
    except yaml.reader.ReaderError as e:  # control characters in the text
        before = text[: e.position]
        line, column = before.count("\n") + 1, len(before) - before.rfind("\n")
        code = e.character if isinstance(e.character, int) else ord(e.character)
        doc.add("", f"YAML syntax error: character U+{code:04X} is not allowed", line, column)
        return doc
    except yaml.YAMLError as e:
        doc.add("", f"YAML syntax error: {_one_line(str(e))}")
        return doc
    except RecursionError:  # kept as a last resort; _Loader stops well before the stack ends
        doc.add("", f"YAML syntax error: nested more than {MAX_DEPTH} levels deep")
        return doc
    if node is not None:
        doc.root = Item(doc, node, "")
    return doc


def read(path: str | Path) -> Document:
    """Read and parse the file at ``path``; an unreadable file becomes a problem too."""
    file = str(path)
    try:
        data = Path(path).read_bytes()
    except OSError as e:
        doc = Document(file)
        doc.add("", f"cannot read the file: {e.strerror or e}")
        return doc
    return parse(data, file)


def _a(kind: str) -> str:
    return ("an " if kind[0] in "aeiou" else "a ") + kind


def _short(text: object) -> str:
    text = str(text)
    return text if len(text) <= 40 else text[:37] + "..."


def _one_line(text: str) -> str:
    return " ".join(text.split())
