"""Hypothesis invariants of the loader: valid networks load and round-trip, any text gives
an AirspaceError (never another exception)."""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import Any

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from utm.airspace import dump_airspace, parse_airspace
from utm.errors import AirspaceError
from utm.yamlsource import parse

ROOT = Path(__file__).resolve().parent.parent
SHIPPED_TEXT = sorted(p.read_text(encoding="utf-8") for p in (ROOT / "airspaces").glob("*.yaml"))

finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)


@st.composite
def grid_networks(draw: st.DrawFn) -> dict[str, Any]:
    """A valid airspace document: tubes only between neighbours of a grid of spacing s with
    half-widths below s / 2, so bands overlap only where tubes share a node."""
    rows, cols = draw(st.integers(1, 4)), draw(st.integers(2, 4))
    spacing = draw(st.floats(1.0, 1000.0))
    x0, y0 = draw(finite), draw(finite)
    if draw(st.booleans()):
        rows, cols = cols, rows
    pairs = [((r, c), (r, c + 1)) for r in range(rows) for c in range(cols - 1)]
    pairs += [((r, c), (r + 1, c)) for r in range(rows - 1) for c in range(cols)]
    chosen = draw(st.lists(st.sampled_from(pairs), min_size=1, max_size=12))
    name = draw(st.sampled_from(["n", "node_", "N-", "Ω"]))
    tubes = []
    for k, (a, b) in enumerate(chosen):
        if draw(st.booleans()):
            a, b = b, a
        tube: dict[str, Any] = {"id": f"t{k}", "from": f"{name}{a[0]}_{a[1]}"}
        tube["to"] = f"{name}{b[0]}_{b[1]}"
        tube["half_width"] = draw(st.floats(0.01, 0.45)) * spacing
        if draw(st.booleans()):
            tube["max_speed"] = draw(st.floats(0.05, 50.0))
        tubes.append(tube)
    used = sorted({t[e] for t in tubes for e in ("from", "to")})
    nodes = []
    for node_id in used:
        r, c = (int(v) for v in node_id.removeprefix(name).split("_"))
        nodes.append({"id": node_id, "x": x0 + c * spacing, "y": y0 + r * spacing})
    return {"name": "random", "nodes": nodes, "tubes": tubes}


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(grid_networks())
def test_random_valid_networks_load_and_round_trip(document: dict[str, Any]) -> None:
    a = parse_airspace(yaml.safe_dump(document, allow_unicode=True), "random.yaml")
    assert set(a.nodes) == {n["id"] for n in document["nodes"]}
    for t in document["tubes"]:
        tube = a.tube(t["id"])
        assert (tube.from_node, tube.to_node) == (t["from"], t["to"])
        assert tube.half_width == t["half_width"]
        assert tube.max_speed == t.get("max_speed")
        assert a.graph.has_edge(t["from"], t["to"], key=t["id"])
    assert a.graph.number_of_edges() == len(document["tubes"])
    again = parse_airspace(dump_airspace(a), "random.yaml")
    assert again == a
    assert dump_airspace(again) == dump_airspace(a)


@settings(max_examples=200, deadline=None)
@given(st.one_of(st.text(max_size=300), st.binary(max_size=300)))
def test_arbitrary_text_gives_airspace_error(text: str | bytes) -> None:
    try:
        parse_airspace(text, "junk.yaml")
    except AirspaceError as e:
        assert e.problems and all(p.file == "junk.yaml" for p in e.problems)


scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**30), 10**30),
    st.floats(),
    st.text(max_size=8),
    st.sampled_from(["A", "B", "x", "1e3", ".nan", "yes"]),
)
KEYS = ("name", "nodes", "tubes", "defaults", "origin", "id", "x", "y", "lat", "lon")
keys = st.sampled_from([*KEYS, "from", "to", "half_width", "max_speed", "waypoints", "colour"])
documents = st.recursive(
    scalars,
    lambda inner: st.one_of(st.lists(inner, max_size=4), st.dictionaries(keys, inner, max_size=6)),
    max_leaves=30,
)


@settings(max_examples=200, deadline=None)
@given(documents)
def test_arbitrary_documents_give_airspace_error(document: Any) -> None:
    with contextlib.suppress(AirspaceError):
        parse_airspace(yaml.safe_dump(document), "doc.yaml")


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(SHIPPED_TEXT), st.data())
def test_mutated_shipped_files_give_airspace_error(text: str, data: st.DataObject) -> None:
    # Damage a real file: delete a slice or overwrite it with junk.
    i = data.draw(st.integers(0, len(text) - 1))
    j = data.draw(st.integers(i, min(len(text), i + 20)))
    junk = data.draw(st.text(max_size=5))
    try:
        parse_airspace(text[:i] + junk + text[j:], "mutated.yaml")
    except AirspaceError as e:
        assert e.problems


def test_alias_bomb_is_harmless() -> None:
    # A "billion laughs" document: never expanded, because only checked places are read.
    bomb = "a: &a [x, x, x, x, x, x, x, x, x]\n"
    for k in "bcdefghij":
        prev = chr(ord(k) - 1)
        bomb += f"{k}: &{k} [*{prev}, *{prev}, *{prev}, *{prev}, *{prev}, *{prev}, *{prev}]\n"
    bomb += "nodes: *j\ntubes: *j\n"
    try:
        parse_airspace(bomb, "bomb.yaml")
    except AirspaceError as e:
        # Every problem of the top-level keys, not millions of nested ones.
        assert len(e.problems) < 1000
    assert parse(bomb, "bomb.yaml").problems == []
