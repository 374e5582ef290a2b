"""Routing: agrees with networkx shortest paths, picks the best parallel tube, weights like
NetworkX (attribute name or callable), and specific errors."""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import Any

import networkx as nx
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.test_airspace_properties import grid_networks
from utm.airspace import load_airspace, parse_airspace
from utm.errors import NoRouteError, ParameterError, UnknownNameError
from utm.routing import min_flight_time, route, route_length, route_summary

ROOT = Path(__file__).resolve().parent.parent

PARALLEL = """\
defaults: {half_width: 5}
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 100, y: 0}
  - {id: C, x: 100, y: 100}
  - {id: D, x: 300, y: 0}
tubes:
  - {id: slow, from: A, to: B, max_speed: 2}
  - {id: fast, from: A, to: B, max_speed: 10}
  - {id: bend, from: A, to: B, max_speed: 50, waypoints: [{x: 50, y: -60}]}
  - {id: BC, from: B, to: C, max_speed: 5}
  - {id: CA, from: C, to: A, max_speed: 5}
  - {id: DB, from: D, to: B, max_speed: 5}
"""


@pytest.fixture
def parallel() -> Any:
    return parse_airspace(PARALLEL, "parallel.yaml")


def test_best_parallel_tube_by_length_and_by_time(parallel: Any) -> None:
    # slow and fast are both 100 m: the tie goes to the smallest id.
    assert [t.id for t in route(parallel, "A", "B")] == ["fast"]
    # bend: 2 x 78.1 m at 50 m/s = 3.1 s beats fast's 100 m at 10 m/s = 10 s.
    assert [t.id for t in route(parallel, "A", "B", weight="time")] == ["bend.1", "bend.2"]
    assert [t.id for t in route(parallel, "A", "C")] == ["fast", "BC"]


def test_callable_weight_networkx_style(parallel: Any) -> None:
    def avoid_fast(u: str, v: str, attrs: dict[str, Any]) -> float | None:
        return None if attrs["tube"].id == "fast" else attrs["length"]

    assert [t.id for t in route(parallel, "A", "B", weight=avoid_fast)] == ["slow"]


def test_loop_when_origin_is_destination(parallel: Any) -> None:
    assert [t.id for t in route(parallel, "A", "A")] == ["fast", "BC", "CA"]
    with pytest.raises(NoRouteError, match="no route from node 'D' to node 'D'"):
        route(parallel, "D", "D")


def test_errors(parallel: Any) -> None:
    with pytest.raises(NoRouteError) as info:
        route(parallel, "A", "D")
    assert (info.value.origin, info.value.destination) == ("A", "D")
    assert str(info.value) == "no route from node 'A' to node 'D': no tube arrives at 'D'"
    with pytest.raises(UnknownNameError, match="unknown node 'Q'"):
        route(parallel, "A", "Q")
    single = load_airspace(ROOT / "airspaces" / "single_tube.yaml")
    with pytest.raises(ParameterError, match="tube 'tube' has no 'time'"):
        route(single, "start", "end", weight="time")
    with pytest.raises(ParameterError, match="must be finite and >= 0"):
        route(parallel, "A", "B", weight=lambda u, v, d: -1.0)


def test_summary_of_a_lap_of_the_three_tubes() -> None:
    a = load_airspace(ROOT / "airspaces" / "three_tubes.yaml")
    lap = route(a, "A", "A")
    summary = route_summary("A", "A", lap)
    assert [t["id"] for t in summary["tubes"]] == ["AB", "BC", "CA"]
    side = math.hypot(2.0, 3.2)  # A (-2, -1.5) to B (0, 1.7)
    assert summary["length_m"] == pytest.approx(2 * side + 4.0)
    assert summary["min_time_s"] == pytest.approx((2 * side + 4.0) / 0.2)
    assert (
        min_flight_time(load_airspace(ROOT / "airspaces" / "single_tube.yaml").tubes.values())
        is None
    )


@settings(max_examples=60, deadline=None)
@given(grid_networks(), st.data())
def test_route_agrees_with_networkx(document: dict[str, Any], data: st.DataObject) -> None:
    a = parse_airspace(yaml.safe_dump(document, allow_unicode=True), "random.yaml")
    # An independent graph: one edge per node pair, the shortest of its parallel tubes.
    g = nx.DiGraph()
    for t in a.tubes.values():
        if not g.has_edge(t.from_node, t.to_node) or g[t.from_node][t.to_node]["w"] > t.length:
            g.add_edge(t.from_node, t.to_node, w=t.length)
    nodes = sorted(a.nodes)
    origin = data.draw(st.sampled_from(nodes))
    destination = data.draw(st.sampled_from([n for n in nodes if n != origin]))
    if not nx.has_path(g, origin, destination):
        with pytest.raises(NoRouteError):
            route(a, origin, destination)
        return
    tubes = route(a, origin, destination)
    assert tubes[0].from_node == origin and tubes[-1].to_node == destination
    for before, after in itertools.pairwise(tubes):
        assert before.to_node == after.from_node
    expected = nx.shortest_path_length(g, origin, destination, weight="w")
    assert route_length(tubes) == pytest.approx(expected, rel=1e-12)
    if all(t.max_speed is not None for t in a.tubes.values()):
        timed = route(a, origin, destination, weight="time")
        fastest = nx.shortest_path_length(a.graph, origin, destination, weight="time")
        assert min_flight_time(timed) == pytest.approx(fastest, rel=1e-12)
