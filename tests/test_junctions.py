"""The junction rule (docs/junctions.md): geometry, who holds, the wall, the gallery."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from utm.airspace import load_airspace
from utm.airspace.junctions import JunctionGeometry, compile_junctions, separation_distance
from utm.cli import app
from utm.control import ControlParams, fleet_commands
from utm.control.vehicle import step as vehicle_step
from utm.scenario import load_scenario
from utm.sim import simulate
from utm.sim.junction_rule import JunctionRule, junction_walls, listen_region

ROOT = Path(__file__).resolve().parent.parent
GALLERY = sorted((ROOT / "scenarios" / "junctions").glob("*.yaml"))
runner = CliRunner()


def test_separation_distance_closed_forms() -> None:
    # Perpendicular rays: band 1 clears band 2 once s - r2 >= gap; opposite rays: s >= gap.
    d1 = np.array([[1.0, 0.0], [1.0, 0.0]])
    d2 = np.array([[0.0, 1.0], [-1.0, 0.0]])
    r = np.array([20.0, 20.0])
    s = separation_distance(d1, r, d2, r, 15.0)
    assert s == pytest.approx([35.0, 15.0], abs=1e-6)


def test_plus_geometry_and_close_junctions_merge() -> None:
    g = compile_junctions(load_airspace(ROOT / "airspaces/junctions/plus.yaml"), 5.0, 10.0)
    assert g.cluster_nodes == (("C",),)
    assert sorted(g.arm_tubes) == ["SC", "WC"]
    assert g.core_radius == pytest.approx([35.0])
    assert g.arm_wall == pytest.approx([45.0, 45.0])
    assert g.warnings == ()
    close = compile_junctions(load_airspace(ROOT / "airspaces/junctions/two_close.yaml"), 5, 10)
    assert [sorted(c) for c in close.cluster_nodes] == [["A", "B"]]
    assert close.interior_of_tube == {"AB": 0}
    assert sorted(close.arm_tubes) == ["N2B", "S1A", "WA"]


def _geometry() -> tuple[JunctionGeometry, int, int]:
    sc = load_scenario(ROOT / "scenarios/junctions/plus.yaml")
    rule = JunctionRule.for_scenario(sc)
    g = rule.geometry
    wc, sc_arm = g.arm_of_tube["WC"], g.arm_of_tube["SC"]
    return g, wc, sc_arm


def _at(g: JunctionGeometry, arm: int, s: float) -> np.ndarray:
    """A filtered position s m before the end of ``arm``, on its centreline."""
    return g.arm_end[arm] - s * g.arm_u[arm]


def test_priority_rotates_with_the_clock_and_one_arm_goes() -> None:
    g, wc, sc_arm = _geometry()
    lim = g.arm_wall[wc] + 2 * g.r_s
    xi = np.array([_at(g, wc, lim + 3.0), _at(g, sc_arm, lim + 3.0)])
    arm = np.array([wc, sc_arm])
    none = np.array([-1, -1])
    turn = float(g.cluster_turn[0])
    first = junction_walls(g, 0.1, xi, arm, none)
    second = junction_walls(g, turn + 0.1, xi, arm, none)
    assert first.candidate.all() and second.candidate.all()
    assert first.hold.sum() == 1 == second.hold.sum()
    assert first.hold[0] != second.hold[0]
    # The wall point is the holder's projection on its stop line, more than 2 r_s ahead.
    k = int(np.flatnonzero(first.hold)[0])
    gap = np.linalg.norm(first.point[k] - xi[k])
    assert gap == pytest.approx(lim + 3.0 - g.arm_wall[arm[k]])


def test_occupants_hold_other_arms_but_not_their_own() -> None:
    g, wc, sc_arm = _geometry()
    lim = g.arm_wall[wc] + 2 * g.r_s
    cand_w, cand_s = _at(g, wc, lim + 3.0), _at(g, sc_arm, lim + 3.0)
    committed_w = _at(g, wc, lim - 5.0)
    xi = np.array([committed_w, cand_w, cand_s])
    arm = np.array([wc, wc, sc_arm])
    holds = []
    for t in (0.1, float(g.cluster_turn[0]) + 0.1):  # each arm has priority once
        w = junction_walls(g, t, xi, arm, np.full(3, -1))
        assert w.committed.tolist() == [True, False, False]
        holds.append(w.hold.tolist())
    # W's candidate joins its arm's batch while W has priority; while S has priority, S's
    # candidate waits for the cluster to clear and W's waits behind S's priority.
    assert sorted(holds) == [[False, False, True], [False, True, True]]
    # A UAV in the core on an outgoing tube (unattributed) holds every arm.
    core = np.array([g.core_xy[0] + [10.0, 0.0], cand_w, cand_s])
    w = junction_walls(g, 0.1, core, np.array([-1, wc, sc_arm]), np.full(3, -1))
    assert w.hold.tolist() == [False, True, True]


def test_the_listen_region_covers_the_claim_region() -> None:
    rule = JunctionRule.for_scenario(load_scenario(ROOT / "scenarios/junctions/t_head_on.yaml"))
    region = listen_region(rule.geometry, "WJ")
    assert region is not None
    radius = region[1]
    assert radius > rule.geometry.arm_wall.max() + rule.geometry.claim
    assert listen_region(rule.geometry, "JN") is None


def test_a_pushing_queue_never_passes_the_stop_line() -> None:
    # Eight UAVs in one lane, all held by the wall (the remedy's proof): the queue presses
    # forward at full speed, yet every xi stays more than 2 r_s before the stop line.
    params = ControlParams.for_scale(5.0, 10.0, 10.0)
    h, l_i = 0.05, 5.0
    stop = 100.0
    p = np.array([[stop - 15.0 - 11.0 * k, 0.5 * (-1) ** k] for k in range(8)])
    v = np.tile([10.0, 0.0], (8, 1))
    p1, p2 = np.array([-200.0, 0.0]), np.array([300.0, 0.0])
    closest = np.inf
    for _ in range(1500):
        xi = p + v / l_i
        pi, pj = np.nonzero(np.linalg.norm(xi[:, None] - xi[None], axis=-1) <= 15.0)
        keep = pi != pj
        pi, pj = pi[keep], pj[keep]
        wall = np.column_stack([np.full(8, stop), xi[:, 1]])
        pair_i = np.concatenate([pi, np.arange(8)])
        xi_j = np.concatenate([xi[pj], wall])
        v_c, _ = fleet_commands(xi, 10.0, p1, p2, 20.0, pair_i, xi_j, params, period=h)
        p, v = vehicle_step(p, v, v_c, np.full(8, l_i), h)
        closest = min(closest, float(np.min(stop - (p + v / l_i)[:, 0])))
    assert closest > 2 * params.r_s
    assert closest < 2 * params.r_s + 1.0  # it did press against the wall


def test_validate_warns_of_junction_geometry_with_file_line_and_place(tmp_path: Path) -> None:
    f = tmp_path / "short.yaml"
    f.write_text(
        "name: short\ndefaults: {half_width: 20}\nnodes:\n"
        "  - {id: W, x: -40, y: 0}\n  - {id: E, x: 300, y: 0}\n"
        "  - {id: S, x: 0, y: -300}\n  - {id: C, x: 0, y: 0}\n"
        "tubes:\n  - {id: WC, from: W, to: C}\n  - {id: SC, from: S, to: C}\n"
        "  - {id: CE, from: C, to: E}\n"
    )
    result = runner.invoke(app, ["validate", str(f)])
    assert result.exit_code == 0, result.output
    assert f"{f}:9:5: tubes[0]: warning: tube 'WC' is 40.0 m long" in result.stderr
    assert "ok: " in result.stdout
    strict = runner.invoke(app, ["validate", str(f), "--strict"])
    assert strict.exit_code == 1
    gallery = runner.invoke(app, ["validate", *map(str, (ROOT / "airspaces/junctions").glob("*"))])
    assert gallery.exit_code == 0 and "warning" not in gallery.stderr
    bad = runner.invoke(app, ["validate", str(f), "--r-s", "10", "--r-a", "5"])
    assert bad.exit_code == 2


@pytest.mark.slow
@pytest.mark.parametrize("path", GALLERY, ids=[p.stem for p in GALLERY])
def test_every_gallery_junction_completes_without_violations(path: Path) -> None:
    # CI's few-seed variant of benchmarks/junction_sweep.py (20 seeds, README).
    for seed in (1, 2):
        m = simulate(load_scenario(path, seed=seed)).metrics
        assert m["end_reason"] == "all_completed", (path.stem, seed, m["not_completed"])
        assert m["separation_violations"] == 0
        assert m["tube_violations"] == 0
        assert m["physical_separation_violations"] == 0
        assert m["unrecovered_uavs"] == []


@pytest.mark.slow
def test_without_the_rule_the_head_on_t_gridlocks() -> None:
    sc = load_scenario(ROOT / "scenarios/junctions/t_head_on.yaml")
    m = simulate(sc, junctions=False).metrics
    assert m["end_reason"] == "gridlock"
    assert m["completed"] < m["n_uav"] // 2
