"""The airspace model: tube values, frames and queries, waypoint chains, geographic input,
and every shipped airspace loading, routing and drawing."""

from __future__ import annotations

import math
from pathlib import Path

import networkx as nx
import numpy as np
import pytest

from utm.airspace import GeoOrigin, Tube, dump_airspace, load_airspace, parse_airspace
from utm.errors import AirspaceError, UnknownNameError
from utm.report.airspace_figure import nice_length, save_airspace_figure
from utm.routing import route

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = sorted((ROOT / "airspaces").glob("*.yaml"))


def test_tube_geometry() -> None:
    t = Tube("t", "a", "b", (1.0, 1.0), (4.0, 5.0), 0.5, None)
    assert t.length == 5.0
    np.testing.assert_allclose(t.direction, [0.6, 0.8])
    np.testing.assert_allclose(t.normal, [-0.8, 0.6])  # to the left of the direction
    assert t.polygon.area == pytest.approx(5.0 * 1.0)
    # Frame: origin at start, x along the centreline, y to the left (specification §4).
    np.testing.assert_allclose(t.frame([1.0, 1.0]), [0.0, 0.0])
    np.testing.assert_allclose(t.frame([4.0, 5.0]), [5.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(t.frame([[1.0 - 0.8, 1.0 + 0.6]]), [[0.0, 1.0]], atol=1e-12)
    inside = t.contains(np.array([[2.5, 3.0], [2.5 - 0.8, 3.0 + 0.6], [0.0, 0.0]]))
    assert inside.tolist() == [True, False, False]


def test_tube_is_immutable_and_hashable() -> None:
    t = Tube("t", "a", "b", (0.0, 0.0), (1.0, 0.0), 0.5)
    with pytest.raises(AttributeError):
        t.half_width = 2.0  # type: ignore[misc]
    assert {t: 1}[Tube("t", "a", "b", (0.0, 0.0), (1.0, 0.0), 0.5)] == 1


def test_experiment1_frame_matches_the_paper_tube() -> None:
    # Flight experiment 1 (specification §7): tube (1.4, 0) -> (-1.4, 0), r_t = 0.85 m.
    a = load_airspace(ROOT / "airspaces" / "experiment1.yaml")
    t = a.tube("tube")
    assert (t.start, t.end, t.half_width) == ((1.4, 0.0), (-1.4, 0.0), 0.85)
    np.testing.assert_allclose(t.direction, [-1.0, 0.0])
    # Flying towards -x, "left" is -y.
    np.testing.assert_allclose(a.frame("tube", [0.0, -0.5]), [1.4, 0.5], atol=1e-12)


def test_single_tube_is_the_40_uav_tube() -> None:
    # Section VI-A (specification §7): p_t1 = (0, 0), p_t2 = (500, 0), r_t = 150 m.
    t = load_airspace(ROOT / "airspaces" / "single_tube.yaml").tube("tube")
    assert (t.start, t.end, t.half_width, t.max_speed) == ((0.0, 0.0), (500.0, 0.0), 150.0, None)


def test_tubes_containing_near_an_intersection() -> None:
    a = load_airspace(ROOT / "airspaces" / "city_grid.yaml")
    b2 = a.node("b2").position
    # Bands end flat at their nodes: north-east of b2 are the tubes leaving it north and
    # the one arriving from the east; south-west the one arriving from the south and the
    # one leaving west.
    assert [t.id for t in a.tubes_containing(b2 + np.array([5.0, 5.0]))] == ["b2-b3", "c2-b2"]
    assert [t.id for t in a.tubes_containing(b2 - np.array([5.0, 5.0]))] == ["b1-b2", "b2-a2"]
    assert a.tubes_containing([150.0, 150.0]) == []
    assert [t.id for t in a.tubes_containing([150.0, 0.0])] == ["a1-b1"]


def test_unknown_names() -> None:
    a = load_airspace(ROOT / "airspaces" / "three_tubes.yaml")
    with pytest.raises(UnknownNameError, match="unknown tube 'AC'"):
        a.tube("AC")
    with pytest.raises(UnknownNameError, match="unknown node 'D'"):
        a.node("D")


WAYPOINTS = """\
name: bend
defaults: {half_width: 5, max_speed: 10}
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 200, y: 0}
tubes:
  - id: AB
    from: A
    to: B
    waypoints: [{x: 0, y: 100}, {x: 200, y: 100}]
  - {id: BA, from: B, to: A, max_speed: 20}
"""


def test_waypoints_make_a_chain_of_straight_tubes() -> None:
    a = parse_airspace(WAYPOINTS, "bend.yaml")
    assert a.airways["AB"] == ("AB.1", "AB.2", "AB.3")
    assert [(t.from_node, t.to_node) for t in (a.tube(i) for i in a.airways["AB"])] == [
        ("A", "AB.1"),
        ("AB.1", "AB.2"),
        ("AB.2", "B"),
    ]
    assert a.node("AB.2").position.tolist() == [200.0, 100.0]
    assert [a.tube(i).length for i in a.airways["AB"]] == [100.0, 200.0, 100.0]
    assert a.tube("AB.2").max_speed == 10.0 and a.tube("BA").max_speed == 20.0
    assert [t.id for t in route(a, "A", "B")] == ["AB.1", "AB.2", "AB.3"]
    # Round trip keeps the airway as one entry with its waypoints.
    text = dump_airspace(a)
    assert "AB.1" not in text
    assert parse_airspace(text, "bend.yaml") == a


def test_waypoint_chain_that_crosses_itself_is_reported() -> None:
    zigzag = "[{x: 150, y: 100}, {x: 50, y: 100}, {x: 100, y: -100}]"
    text = WAYPOINTS.replace("[{x: 0, y: 100}, {x: 200, y: 100}]", zigzag)
    with pytest.raises(AirspaceError) as info:
        parse_airspace(text, "bend.yaml")
    assert [(p.place, p.line, p.message[:48]) for p in info.value.problems] == [
        ("tubes[0]", 7, "band of tube 'AB.3' crosses the band of tube 'AB"),
        ("tubes[1]", 11, "band of tube 'BA' crosses the band of tube 'AB.3"),
    ]


def test_geographic_nodes_become_local_metres() -> None:
    text = """\
origin: {lat: 45.0, lon: 7.0}
defaults: {half_width: 10}
nodes:
  - {id: O, lat: 45.0, lon: 7.0}
  - {id: N, lat: 45.01, lon: 7.0}
  - {id: E, x: 500, y: 0}
tubes:
  - {id: ON, from: O, to: N}
  - {id: EO, from: E, to: O}
"""
    a = parse_airspace(text, "geo.yaml")
    assert a.node("O").position.tolist() == [0.0, 0.0]
    # 0.01 deg of latitude at 45 deg is 1111.5 m on WGS84 (meridian arc).
    assert a.node("N").y == pytest.approx(1111.5, abs=0.5)
    assert a.node("N").x == 0.0
    assert a.origin == GeoOrigin(45.0, 7.0)
    assert parse_airspace(dump_airspace(a), "geo.yaml") == a


def test_geo_origin_round_trip_and_scale() -> None:
    o = GeoOrigin(52.0, 5.0)
    x, y = o.to_local(52.001, 5.002)
    # Equator circumference / 360 deg times cos(lat): about 68.7 km per deg east at 52 deg.
    assert x == pytest.approx(0.002 * 68_677, rel=2e-3)
    assert o.to_geo(x, y) == pytest.approx((52.001, 5.002), abs=1e-12)
    # Across the antimeridian the short way round.
    assert GeoOrigin(0.0, 179.999).to_local(0.0, -179.999)[0] == pytest.approx(222.6, abs=0.1)


def test_nice_length() -> None:
    assert [nice_length(s) for s in (5.4, 980.0, 11.0, 0.03)] == [1.0, 100.0, 2.0, 0.005]


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_airspace_loads_routes_and_draws(path: Path, tmp_path: Path) -> None:
    a = load_airspace(path)
    assert a.name == path.stem
    assert nx.is_weakly_connected(a.graph)
    # Some route between two nodes of it, consistent with the graph.
    origin, destination = max(
        ((u, v) for u in a.graph for v in a.graph if u != v and nx.has_path(a.graph, u, v)),
        key=lambda uv: nx.shortest_path_length(a.graph, *uv),
    )
    tubes = route(a, origin, destination)
    assert tubes[0].from_node == origin and tubes[-1].to_node == destination
    expected = nx.shortest_path_length(a.graph, origin, destination, weight="length")
    assert math.fsum(t.length for t in tubes) == pytest.approx(expected)
    assert parse_airspace(dump_airspace(a), str(path)) == a
    out = save_airspace_figure(a, tmp_path / f"{path.stem}.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_city_grid_reaches_everywhere() -> None:
    a = load_airspace(ROOT / "airspaces" / "city_grid.yaml")
    assert len(a.nodes) == 16 and len(a.tubes) == 24
    assert nx.is_strongly_connected(a.graph)
    assert {t.length for t in a.tubes.values()} == {300.0}


def test_three_tubes_is_a_clockwise_loop_in_the_lab() -> None:
    a = load_airspace(ROOT / "airspaces" / "three_tubes.yaml")
    lap = route(a, "A", "A")
    assert [t.id for t in lap] == ["AB", "BC", "CA"]
    xs, ys = zip(*(t.start for t in lap), strict=True)
    signed_area = 0.5 * sum(xs[i] * ys[(i + 1) % 3] - xs[(i + 1) % 3] * ys[i] for i in range(3))
    assert signed_area < 0  # clockwise
    x0, y0, x1, y1 = a.bounds()
    assert x1 - x0 <= 6.0 and y1 - y0 <= 5.0  # a 6 m x 5 m motion-capture room
    # r_t > 2 r_a for two lanes with r_a = 0.4 m (specification §1).
    assert all(t.half_width > 2 * 0.4 for t in lap)


def test_documented_example_is_valid() -> None:
    doc = (ROOT / "docs" / "airspace-format.md").read_text(encoding="utf-8")
    example = doc.split("```yaml\n", 1)[1].split("```", 1)[0]
    a = parse_airspace(example, "harbour.yaml")
    assert a.name == "harbour"
    assert a.airways["out2"] == ("out2.1", "out2.2", "out2.3")
    assert a.tube("back").half_width == 15.0 and a.tube("out1").half_width == 20.0
    assert a.tube("out2.2").max_speed == 6.0
    assert [t.id for t in route(a, "gate", "pier2")] == ["out1", "out2.1", "out2.2", "out2.3"]
    assert [t.id for t in route(a, "gate", "gate")][-1] == "back"
