"""Two-way streets as two parted one-way lanes (keep right): the lanes' bands stay the lane gap
apart, the airspace validates, and traffic in both directions completes where the same street
as two opposite tubes on one centreline gridlocks (docs/junctions.md, "Two-way streets")."""

from __future__ import annotations

from pathlib import Path

import networkx as nx
import numpy as np
import pytest
import shapely
import yaml

from utm.airspace import load_airspace
from utm.airspace.checks import crossing_pairs
from utm.airspace.model import Airspace, Node, Tube
from utm.generate import city_airspace
from utm.generate.demand import DemandParams, demand_document
from utm.generate.output import write_generated_airspace
from utm.generate.streets import LANE_ANGLE_DEG, lane_polyline, streets_to_airspace
from utm.scenario import load_scenario
from utm.sim import simulate

HALF_WIDTH, GAP = 8.0, 7.0


def _two_way(points: list[tuple[float, float]]) -> nx.MultiDiGraph:
    g = nx.MultiDiGraph()
    g.add_node("u", x=points[0][0], y=points[0][1])
    g.add_node("v", x=points[-1][0], y=points[-1][1])
    pts = np.array(points, dtype=float)
    g.add_edge("u", "v", points=pts)
    g.add_edge("v", "u", points=pts[::-1].copy())
    return g


STREETS = {
    "straight": [(0.0, 0.0), (300.0, 0.0)],
    "bent": [(0.0, 0.0), (100.0, 30.0), (200.0, 0.0), (320.0, 40.0)],
    "short (a V)": [(0.0, 0.0), (30.0, 10.0)],
}


@pytest.mark.parametrize("name", sorted(STREETS))
def test_two_way_street_is_two_parted_lanes(tmp_path: Path, name: str) -> None:
    a, report = streets_to_airspace(
        _two_way(STREETS[name]),
        name="t",
        half_width=HALF_WIDTH,
        min_half_width=3.0,
        merge_distance=4.0,
        lane_gap=GAP,
    )
    assert any("parted 1 two-way streets" in note for note in report.notes)
    assert len(a.airways) == 2 and report.too_narrow == 0
    path = tmp_path / "lanes.yaml"
    write_generated_airspace(a, path)
    assert load_airspace(path) == a
    assert not crossing_pairs(list(a.tubes.values()))
    (uv,) = (ids for ids in a.airways.values() if a.tube(ids[0]).from_node == "n-u")
    (vu,) = (ids for ids in a.airways.values() if a.tube(ids[0]).from_node == "n-v")
    # Keep right: the u -> v lane's waypoints lie on the right of the street, the other's
    # on its left (Shapely's offset curves: negative to the right).
    street = shapely.LineString(STREETS[name])
    right, left = street.offset_curve(-HALF_WIDTH), street.offset_curve(HALF_WIDTH)
    for tube_id in uv[:-1]:
        p = shapely.Point(a.tube(tube_id).end)
        assert p.distance(right) < p.distance(left)
    for tube_id in vu[:-1]:
        p = shapely.Point(a.tube(tube_id).end)
        assert p.distance(left) < p.distance(right)
    # Beyond their diagonals (the node's core, where the junction rule parts streams) the
    # opposite lanes' bands are at least the lane gap apart.
    ends = {"n-u", "n-v"}
    for i in uv:
        for j in vu:
            ti, tj = a.tube(i), a.tube(j)
            if {ti.from_node, ti.to_node, tj.from_node, tj.to_node} & ends:
                continue
            assert ti.polygon.distance(tj.polygon) >= GAP - 1e-6, (i, j)


def test_lane_leaves_its_node_at_the_lane_angle() -> None:
    offset = HALF_WIDTH + GAP / 2
    lane = lane_polyline(np.array([[0.0, 0.0], [300.0, 0.0]]), offset, 4.0)
    assert lane[0].tolist() == [0.0, 0.0] and lane[-1].tolist() == [300.0, 0.0]
    np.testing.assert_allclose(lane[1:-1, 1], -offset)
    angle = np.degrees(np.arctan2(-lane[1, 1], lane[1, 0]))
    assert angle == pytest.approx(LANE_ANGLE_DEG)


# A T of three two-way streets; three streams, two of which meet head-on on the N street
# (W -> N leaves J along it while N -> E comes down it).
T_NODES = {"W": (-250.0, 0.0), "J": (0.0, 0.0), "E": (250.0, 0.0), "N": (0.0, 250.0)}
T_STREETS = [("W", "J"), ("E", "J"), ("N", "J")]
T_STREAMS = [("W", "N"), ("N", "E"), ("E", "W")]


def _t_lanes() -> Airspace:
    g = nx.MultiDiGraph()
    for n, (x, y) in T_NODES.items():
        g.add_node(n, x=x, y=y)
    for a, b in T_STREETS:
        g.add_edge(a, b)
        g.add_edge(b, a)
    airspace, _ = streets_to_airspace(
        g, name="t", half_width=HALF_WIDTH, min_half_width=3.0, merge_distance=10.0,
        lane_gap=GAP, vertiport={"W", "E", "N"},
    )  # fmt: skip
    return airspace


def _t_centreline() -> Airspace:
    """The same streets as before parted lanes: two opposite tubes on each centreline."""
    names = {n: (f"vp-{n}" if n != "J" else "n-J") for n in T_NODES}
    nodes = {names[n]: Node(names[n], *p) for n, p in T_NODES.items()}
    tubes = {}
    for a, b in T_STREETS:
        for u, v in ((a, b), (b, a)):
            key = f"{names[u]}_{names[v]}"
            tubes[key] = Tube(key, names[u], names[v], T_NODES[u], T_NODES[v], HALF_WIDTH, None)
    return Airspace("t", nodes, tubes)


def _fly_t(tmp_path: Path, airspace: Airspace, per_stream: int = 20) -> dict:
    path = tmp_path / "t.yaml"
    write_generated_airspace(airspace, path)
    uavs = []
    for origin, destination in T_STREAMS:
        start = airspace.node(f"vp-{origin}")
        for k in range(per_stream):
            uavs.append(
                {
                    "name": f"{origin}{destination}{k}",
                    "start": [start.x, start.y],
                    "route": {"origin": f"vp-{origin}", "destination": f"vp-{destination}"},
                    "departure": float(k),
                }
            )
    doc = {
        "name": "t",
        "airspace": "t.yaml",
        "time_limit": 900,
        "control": {"r_s": 2, "r_a": 5},
        "vehicle": {"l": 5, "v_max": 10},
        "uavs": uavs,
    }
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(doc))
    return simulate(load_scenario(tmp_path / "s.yaml")).metrics


def _clean(metrics: dict) -> bool:
    return (
        metrics["separation_violations"] == 0
        and metrics["tube_violations"] == 0
        and metrics["physical_separation_violations"] == 0
    )


def test_parted_lanes_flow_where_one_centreline_gridlocks(tmp_path: Path) -> None:
    (tmp_path / "lanes").mkdir()
    lanes = _fly_t(tmp_path / "lanes", _t_lanes())
    assert lanes["completed"] == 60, lanes["end_reason"]
    assert not lanes["stalled_uavs"] and _clean(lanes)
    (tmp_path / "centre").mkdir()
    centre = _fly_t(tmp_path / "centre", _t_centreline())
    assert centre["completed"] < 60 and centre["end_reason"] == "gridlock"
    assert _clean(centre)


def test_generated_two_way_city_missions_complete(tmp_path: Path) -> None:
    a, report = city_airspace(1, 700.0, two_way=0.8, max_speed=10.0)
    assert any("parted" in note for note in report.notes)
    path = tmp_path / "city.yaml"
    write_generated_airspace(a, path)
    params = DemandParams(uavs=60, seed=1, poisson_rate=2.0)
    doc = demand_document(load_airspace(path), path, tmp_path / "s.yaml", params)
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(doc))
    metrics = simulate(load_scenario(tmp_path / "s.yaml")).metrics
    assert metrics["completed"] == 60, metrics["end_reason"]
    assert not metrics["stalled_uavs"] and not metrics["unrecovered_uavs"] and _clean(metrics)
