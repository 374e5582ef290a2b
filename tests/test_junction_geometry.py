"""Junction geometry over waypoint chains: pass-through nodes are not junctions."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from utm.airspace import load_airspace, parse_airspace
from utm.airspace.junctions import JunctionGeometry, _Network, compile_junctions
from utm.airspace.model import Airspace, Node, Tube
from utm.cli import app
from utm.generate.grid import grid_airspace
from utm.sim.junction_rule import junction_walls

ROOT = Path(__file__).resolve().parent.parent
runner = CliRunner()

# What compile_junctions(gallery airspace, r_s 5, r_a 10) gave before arms became chains
# (commit 62abb03): clusters, each arm's stop line distance, interior tubes, core radii.
GALLERY_BEFORE = {
    "acute_merge": ((("J",),), {"AJ": 167.282899, "BJ": 167.282899}, {}, [157.282899]),
    "five_arm": (
        (("J",),),
        {"AJ": 53.299583, "BJ": 53.299583, "CJ": 53.299583},
        {},
        [43.299583],
    ),
    "plus": ((("C",),), {"SC": 45.0, "WC": 45.0}, {}, [35.0]),
    "t_head_on": ((("J",),), {"EJ": 45.0, "WJ": 45.0}, {}, [35.0]),
    "two_close": (
        (("B", "A"),),
        {"N2B": 45.0, "S1A": 45.0, "WA": 45.0},
        {"AB": 0},
        [35.0, 35.0],
    ),
    "u_turn": ((("X2", "X1"),), {"E2X2": 37.0, "W1X1": 37.0}, {"X1X2": 0}, [27.0, 27.0]),
    "y_merge": ((("J",),), {"AJ": 61.961504, "BJ": 61.961504}, {}, [51.961504]),
}


@pytest.mark.parametrize("name", sorted(GALLERY_BEFORE))
def test_gallery_compiles_to_the_same_clusters_as_before(name: str) -> None:
    g = compile_junctions(load_airspace(ROOT / f"airspaces/junctions/{name}.yaml"), 5.0, 10.0)
    clusters, walls, interior, cores = GALLERY_BEFORE[name]
    assert g.cluster_nodes == clusters
    assert dict(zip(g.arm_tubes, g.arm_wall.tolist(), strict=True)) == pytest.approx(walls)
    assert g.interior_of_tube == interior
    assert g.core_radius.tolist() == pytest.approx(cores)
    assert g.arm_path.tolist() == list(range(len(g.arm_tubes)))  # one tube an arm
    assert g.warnings == ()


def _plus(waypoints: int, bend: float = 0.0) -> str:
    """A + junction at C (r_t 20) whose four streets have ``waypoints`` each (every 300 /
    (waypoints + 1) m); with ``bend`` (m), the westbound arm's waypoints zig-zag sideways."""

    def street(name: str, a: str, b: str, pa: tuple[float, float], pb: tuple[float, float]) -> str:
        if not waypoints:
            return f"  - {{id: {name}, from: {a}, to: {b}}}\n"
        pts = []
        for k in range(1, waypoints + 1):
            f = k / (waypoints + 1)
            x, y = pa[0] + f * (pb[0] - pa[0]), pa[1] + f * (pb[1] - pa[1])
            if name == "WC":
                y += bend * (-1) ** k
            pts.append(f"{{x: {x:g}, y: {y:g}}}")
        return f"  - {{id: {name}, from: {a}, to: {b}, waypoints: [{', '.join(pts)}]}}\n"

    ends = {"W": (-300.0, 0.0), "E": (300.0, 0.0), "S": (0.0, -300.0), "N": (0.0, 300.0)}
    text = "name: plus\ndefaults: {half_width: 20}\nnodes:\n  - {id: C, x: 0, y: 0}\n"
    text += "".join(f"  - {{id: {n}, x: {x:g}, y: {y:g}}}\n" for n, (x, y) in ends.items())
    text += "tubes:\n"
    c = (0.0, 0.0)
    text += street("WC", "W", "C", ends["W"], c) + street("CE", "C", "E", c, ends["E"])
    text += street("SC", "S", "C", ends["S"], c) + street("CN", "C", "N", c, ends["N"])
    return text


def _to_stop_line(g: JunctionGeometry, tube: str, xi: np.ndarray) -> float:
    k = g.arm_of_tube[tube]
    return float((g.arm_end[k] - xi) @ g.arm_u[k] - g.arm_wall[k])


def test_pass_through_nodes_are_not_junctions() -> None:
    # The + junction with 9 waypoints on every street (30 m tubes, shorter than the 45 m stop
    # line): still one junction, C, with two arms; the waypoints are no cluster members.
    plain = compile_junctions(parse_airspace(_plus(0)), 5.0, 10.0)
    chained_airspace = parse_airspace(_plus(9))
    chained = compile_junctions(chained_airspace, 5.0, 10.0)
    assert chained.cluster_nodes == (("C",),)
    assert chained.interior_of_tube == {}
    assert chained.warnings == ()
    assert chained.n_paths == 2 and chained.cluster_n_arms.tolist() == [2]
    assert chained.core_radius.tolist() == pytest.approx(plain.core_radius.tolist())
    assert chained.cluster_turn.tolist() == pytest.approx(plain.cluster_turn.tolist())
    # The arm is the chain back past its claim region: 45 + 10 + 26 = 81 m, three tubes.
    assert sorted(chained.arm_tubes) == ["SC.10", "SC.8", "SC.9", "WC.10", "WC.8", "WC.9"]
    assert chained.arm_last.sum() == 2
    # Measured on any tube of the chain, the distance to the stop line is the straight one.
    for d in (50.0, 62.0, 80.0):
        xi = np.array([-d, 1.5])
        tube = f"WC.{10 - int(d // 30)}"
        assert _to_stop_line(chained, tube, xi) == pytest.approx(_to_stop_line(plain, "WC", xi))
    # Its region holds what the rule reads: the core and both arms back to the claim
    # region's far end (81 m), band and gap wide.
    centre, radius = chained.region(0)
    assert radius <= plain.region(0)[1] + 1.0
    far = 45.0 + 10.0 + chained.claim
    for along in np.linspace(0.0, far, 50):
        for side in (-35.0, 35.0):
            for point in ([-along, side], [side, -along]):
                assert np.linalg.norm(np.array(point) - centre) <= radius


def test_a_holder_on_an_earlier_tube_of_the_arm_is_held_at_the_stop_line() -> None:
    g = compile_junctions(parse_airspace(_plus(9)), 5.0, 10.0)
    w8, s9 = g.arm_of_tube["WC.8"], g.arm_of_tube["SC.9"]
    # Two candidates, one per arm, 70 m before C (tube 8 of WC, tube 9 of SC... both in
    # the claim region); exactly one arm goes, the other holds with its wall point on its
    # stop line (45 m before C), straight ahead of it.
    xi = np.array([[-70.0, 0.0], [0.0, -56.0]])
    w = junction_walls(g, 0.1, xi, np.array([w8, s9]), np.full(2, -1))
    assert w.candidate.all() and w.hold.sum() == 1
    k = int(np.flatnonzero(w.hold)[0])
    stop = np.array([[-45.0, 0.0], [0.0, -45.0]])[k]
    assert w.point[k] == pytest.approx(stop)


def test_bends_in_a_chain_never_bring_the_stop_line_closer_at_a_switch() -> None:
    # The westbound arm zig-zags 6 m at every waypoint (30 m tubes): every bend node is a
    # pass-through (no cluster member), and the distance the rule measures never drops
    # when a UAV's filtered position crosses a finishing line (up to r_t aside, r_a along).
    airspace = parse_airspace(_plus(9, bend=6.0))
    g = compile_junctions(airspace, 5.0, 10.0)
    assert g.cluster_nodes == (("C",),)
    chain = [t for t in g.arm_tubes if t.startswith("WC.")]
    assert len(chain) >= 3
    rng = np.random.default_rng(1)
    for up, down in zip(chain[1:], chain[:-1], strict=False):
        t_up = airspace.tube(up)
        n = t_up.normal
        for _ in range(200):
            a, b = rng.uniform(-10.0, 10.0), rng.uniform(-20.0, 20.0)
            xi = np.asarray(t_up.end) + a * t_up.direction + b * n
            assert _to_stop_line(g, down, xi) >= _to_stop_line(g, up, xi) - 1e-9


def test_two_junctions_close_along_a_chain_still_merge() -> None:
    # two_close with its connector A -> B (80 m) as an airway with a waypoint: A and B are
    # still one cluster (B's arm from A is short of its stop line, commit and claim), the
    # connector's tubes interior; the waypoint is not a member.
    text = (ROOT / "airspaces/junctions/two_close.yaml").read_text()
    text = text.replace(
        "{id: AB, from: A, to: B}",
        "{id: AB, from: A, to: B, waypoints: [{x: 40, y: 0}]}",
    )
    g = compile_junctions(parse_airspace(text), 5.0, 10.0)
    assert [sorted(c) for c in g.cluster_nodes] == [["A", "B"]]
    assert g.interior_of_tube == {"AB.1": 0, "AB.2": 0}
    assert sorted(g.arm_tubes) == ["N2B", "S1A", "WA"]


def test_benchmark_grid_has_one_cluster_per_intersection() -> None:
    # The validation benchmark's layout (100 m blocks, 4 waypoints a block): every
    # intersection its own junction, no waypoint in any cluster, no warning.
    airspace = grid_airspace(6, 6, 100.0, 8.0, max_speed=12.0, waypoints=4)
    g = compile_junctions(airspace, 5.0, 10.0)
    graph = airspace.graph
    junctions = {n for n in graph if graph.in_degree(n) >= 2}
    assert sorted(n for c in g.cluster_nodes for n in c) == sorted(junctions)
    assert all(len(c) == 1 for c in g.cluster_nodes)
    assert g.warnings == ()


def test_network_lists_edges_in_networkx_order() -> None:
    # The compiled order (members, rays, warnings) follows networkx's edge order, which
    # groups a node's edges by neighbour: parallel tubes given apart come out together.
    nodes = {n: Node(n, x, y) for n, x, y in (("A", 0, 0), ("B", 0, 50), ("C", 100, 0))}
    ends = [("A", "C"), ("B", "C"), ("A", "C"), ("B", "C"), ("C", "A"), ("C", "B"), ("C", "A")]
    tubes = {
        f"t{k}": Tube(f"t{k}", a, b, (nodes[a].x, nodes[a].y), (nodes[b].x, nodes[b].y), 5.0)
        for k, (a, b) in enumerate(ends)
    }
    airspace = Airspace("multi", nodes, tubes)
    net = _Network(airspace)
    g = airspace.graph
    for n in nodes:
        assert [t.id for t in net.ins[n]] == [k for _, _, k in g.in_edges(n, keys=True)]
        assert [t.id for t in net.outs[n]] == [k for _, _, k in g.out_edges(n, keys=True)]
        for t in net.ins[n]:
            assert net.direction[t.id] == tuple(t.direction.tolist())


def test_a_batch_is_one_arm_whichever_of_its_tubes_its_uavs_are_on() -> None:
    # W's committed UAV is on the arm's last tube, W's candidate two tubes back: the candidate
    # joins its own arm's batch (while W has priority) and S's candidate waits; once S has
    # priority, both candidates hold (the cluster holds W's batch).
    g = compile_junctions(parse_airspace(_plus(9)), 5.0, 10.0)
    w10, w8, s8 = g.arm_of_tube["WC.10"], g.arm_of_tube["WC.8"], g.arm_of_tube["SC.8"]
    assert g.arm_path[w10] == g.arm_path[w8] != g.arm_path[s8]
    xi = np.array([[-20.0, 0.0], [-70.0, 0.0], [0.0, -70.0]])
    arm = np.array([w10, w8, s8])
    holds = []
    for t in (0.1, float(g.cluster_turn[0]) + 0.1):
        w = junction_walls(g, t, xi, arm, np.full(3, -1))
        assert w.committed.tolist() == [True, False, False]
        holds.append(w.hold.tolist())
    assert sorted(holds) == [[False, False, True], [False, True, True]]


def test_a_two_way_street_of_parted_lanes_puts_no_batch_cap() -> None:
    # The west street is two-way, as two lanes 25 m apart joined to W and C by 30-degree
    # diagonals: at C the arriving lane and the leaving one turn back on each other (a U-turn
    # back to W that no shortest route flies), which is no reason for the batch cap.
    text = (
        "name: lanes\ndefaults: {half_width: 5}\nnodes:\n"
        "  - {id: W, x: -300, y: 0}\n  - {id: C, x: 0, y: 0}\n  - {id: E, x: 300, y: 0}\n"
        "  - {id: S, x: 0, y: -300}\n  - {id: N, x: 0, y: 300}\n"
        "tubes:\n"
        "  - {id: WC, from: W, to: C, waypoints: [{x: -278.35, y: -12.5}, {x: -21.65, y: -12.5}]}\n"
        "  - {id: CW, from: C, to: W, waypoints: [{x: -21.65, y: 12.5}, {x: -278.35, y: 12.5}]}\n"
        "  - {id: SC, from: S, to: C}\n  - {id: CN, from: C, to: N}\n  - {id: CE, from: C, to: E}\n"
    )
    g = compile_junctions(parse_airspace(text), 5.0, 10.0)
    assert g.cluster_nodes == (("C",),)
    assert g.cluster_cap.tolist() == [np.iinfo(np.int32).max]


def test_utm_sim_warns_of_junctions_for_its_own_radii(tmp_path: Path) -> None:
    # The + junction's 300 m arms are long enough for r_s 5, r_a 10 (utm validate's defaults:
    # no warning) but not for this fleet's r_s 10, r_a 150 (stop line 330 m before C).
    plus = ROOT / "airspaces/junctions/plus.yaml"
    scenario = tmp_path / "wide.yaml"
    scenario.write_text(
        f"name: wide\nairspace: {plus}\nseed: 1\ntime_limit: 1\n"
        "control: {r_s: 10, r_a: 150}\nvehicle: {l: 5, v_max: 10}\n"
        "uavs:\n  - count: 1\n    start: {x: [-260, -240], y: [-2, 2], min_spacing: 5}\n"
        "    route: [WC, CE]\n"
    )
    checked = runner.invoke(app, ["validate", str(plus)])
    assert checked.exit_code == 0 and "warning" not in checked.stderr
    result = runner.invoke(
        app, ["sim", str(scenario), "--out", str(tmp_path / "o"), "--no-figures"]
    )
    assert result.exit_code == 0, result.output
    for place in ("11:5: tubes[0]: warning: tube 'WC'", "13:5: tubes[2]: warning: tube 'SC'"):
        assert f"{plus}:{place} is 300.0 m long, shorter than the 350.0 m" in result.stderr
    quiet = runner.invoke(
        app,
        ["sim", str(scenario), "--out", str(tmp_path / "q"), "--no-figures", "--no-junction-rule"],
    )
    assert quiet.exit_code == 0 and "warning" not in quiet.stderr
