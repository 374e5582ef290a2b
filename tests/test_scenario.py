"""Scenario files: every shipped one loads and flies; broken ones say what and where."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from utm.errors import ScenarioError
from utm.scenario import load_scenario
from utm.scenario.placement import arrives_at_start
from utm.sim import simulate

ROOT = Path(__file__).resolve().parent.parent
# calc_speed.yaml is the calculation-speed sweep of utm.planning, tested with it.
SHIPPED = sorted(p for p in (ROOT / "scenarios").glob("*.yaml") if p.name != "calc_speed.yaml")
CASES = sorted((ROOT / "tests" / "scenario_cases").glob("*.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_scenario_loads_and_runs_a_few_steps(path: Path) -> None:
    # Mesa's habit: every shipped example is a test.
    sc = load_scenario(path)
    assert sc.n_uav > 0
    result = simulate(sc, max_steps=20)
    assert result.metrics["steps"] == 20
    assert result.metrics["n_uav"] == sc.n_uav
    assert np.all(np.isfinite(result.state.p))


def _expected(path: Path) -> list[str]:
    return [
        line.split("# expect:", 1)[1].strip()
        for line in path.read_text().splitlines()
        if line.startswith("# expect:")
    ]


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.name)
def test_broken_scenario_reports_file_place_and_line(path: Path) -> None:
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    text = str(info.value)
    for expected in _expected(path):
        assert expected in text, f"{expected!r} not in:\n{text}"
    assert all(p.file == str(path) for p in info.value.problems)


def test_every_case_states_its_expectation() -> None:
    assert CASES and all(_expected(p) for p in CASES)


def test_paper_scenario_is_the_papers() -> None:
    # Section VI-A, specification §7.
    sc = load_scenario(ROOT / "scenarios" / "paper_40_uavs.yaml")
    assert sc.n_uav == 40
    starts = sc.starts()
    np.testing.assert_allclose(starts[:3], [[0, 149.9], [-500, -0.1], [-500, 0.1]])
    np.testing.assert_allclose([u.v_max for u in sc.uavs], [5 + i / 4 for i in range(1, 41)])
    assert all(u.l == 5 and u.velocity == (0.0, 0.0) for u in sc.uavs)
    p = sc.params
    assert (p.r_s, p.r_a, p.k1, p.k2, p.k3, p.r_b, p.r_sr, p.r_rt) == (
        20,
        30,
        1,
        1,
        1,
        30,
        1e4,
        1e4,
    )
    assert p.eps_m == p.eps_t == p.eps_s == 1e-6
    assert sc.r_d == 80 and sc.period == 0.05
    # The only initial conflicts are the paper's: the 37 drawn starts are 50 m apart.
    gaps = np.linalg.norm(starts[3:, None] - starts[None, :], axis=-1)
    gaps[np.arange(37), np.arange(3, 40)] = np.inf
    assert gaps.min() >= 50


def test_seed_draws_every_random_start() -> None:
    path = ROOT / "scenarios" / "three_tubes.yaml"
    a, b, c = load_scenario(path), load_scenario(path), load_scenario(path, seed=7)
    np.testing.assert_array_equal(a.starts(), b.starts())
    assert not np.allclose(a.starts(), c.starts())
    assert c.seed == 7


def test_loop_route_is_two_laps_from_the_nearest_tube() -> None:
    sc = load_scenario(ROOT / "scenarios" / "three_tubes.yaml")
    for u in sc.uavs:
        assert len(u.route) == 6
        assert u.route[:3] == u.route[3:]
        assert sorted(u.route[:3]) == ["AB", "BC", "CA"]
        first = sc.airspace.tube(u.route[0])
        # The nearest band among the tubes the start has not already arrived at (uav3 starts
        # in CA's band past A: it joins AB, not CA with a leg done at 0 s).
        open_ = [
            t
            for t in ("AB", "BC", "CA")
            if not arrives_at_start(np.array([u.start]), sc.airspace.tube(t), sc.params.eps_0)[0]
        ]
        dist = [sc.airspace.tube(t).polygon.distance(_point(u.start)) for t in open_]
        assert first.polygon.distance(_point(u.start)) == pytest.approx(min(dist))
        assert not arrives_at_start(np.array([u.start]), first, sc.params.eps_0)[0]
        # clockwise order A -> B -> C -> A
        assert "".join(u.route[:3]) in ("ABBCCA", "BCCAAB", "CAABBC")


def _point(xy: tuple[float, float]):  # type: ignore[no-untyped-def]
    import shapely

    return shapely.Point(*xy)


def test_origin_destination_route_and_defaults(tmp_path: Path) -> None:
    f = tmp_path / "s.yaml"
    f.write_text(
        f"airspace: {ROOT / 'airspaces' / 'city_grid.yaml'}\n"
        "time_limit: 100\n"
        "control: {r_s: 5, r_a: 10}\n"
        "vehicle: {l: 4, v_max: 12}\n"
        "uavs:\n"
        "  - {name: courier, start: [0, -50], route: {origin: a1, destination: d1}, departure: 3}\n"
    )
    sc = load_scenario(f)
    u = sc.uavs[0]
    assert u.route == ("a1-b1", "b1-c1", "c1-d1")
    assert (u.name, u.l, u.v_max, u.departure) == ("courier", 4.0, 12.0, 3.0)
    # omitted gains come from ControlParams.for_scale at the fleet's scale and period
    from utm.control import ControlParams

    assert sc.params == ControlParams.for_scale(5.0, 10.0, 12.0, period=0.05)
    assert sc.r_d == pytest.approx(5 + 10 + 2 * 12 / 4)  # r_s + r_a + 2 r_v
    assert sc.record_period == pytest.approx(0.1)


def test_too_long_period_is_refused(tmp_path: Path) -> None:
    f = tmp_path / "s.yaml"
    f.write_text(
        f"airspace: {ROOT / 'airspaces' / 'single_tube.yaml'}\n"
        "time_limit: 10\nperiod: 2\n"
        "control: {r_s: 20, r_a: 30}\nvehicle: {l: 5, v_max: 10}\n"
        "uavs: [{start: [0, 0], route: [tube]}]\n"
    )
    with pytest.raises(ScenarioError, match=r"s.yaml:3:9: period: control period 2 s is too long"):
        load_scenario(f)


def test_airspace_problems_are_passed_on(tmp_path: Path) -> None:
    (tmp_path / "a.yaml").write_text("name: x\nnodes: []\ntubes: []\nbogus: 1\n")
    f = tmp_path / "s.yaml"
    f.write_text(
        "airspace: a.yaml\ntime_limit: 10\ncontrol: {r_s: 20, r_a: 30}\n"
        "vehicle: {l: 5, v_max: 10}\nuavs: [{start: [0, 0], route: [tube]}]\n"
    )
    with pytest.raises(ScenarioError) as info:
        load_scenario(f)
    text = str(info.value)
    assert "a.yaml:4:1: bogus: unknown key 'bogus'" in text
    assert "s.yaml:1:11: airspace: the airspace 'a.yaml' has" in text


def test_the_documented_example_loads(tmp_path: Path) -> None:
    doc = (ROOT / "docs" / "scenario-format.md").read_text()
    example = doc.split("```yaml\n", 1)[1].split("```", 1)[0]
    example = example.replace("../airspaces/", f"{ROOT / 'airspaces'}/")
    f = tmp_path / "example.yaml"
    f.write_text(example)
    sc = load_scenario(f)
    assert sc.n_uav == 22 and sc.seed == 42 and sc.r_d == 30
    od = [sc.airspace.tube(t) for t in sc.uavs[1].route]
    assert od[0].from_node == "b1" and od[-1].to_node == "d4"
    assert all(len(u.route) == 8 for u in sc.uavs[2:])
    assert simulate(sc, max_steps=5).metrics["steps"] == 5


def test_a_period_override_derives_the_default_gain_again_and_keeps_given_ones(
    tmp_path: Path,
) -> None:
    from utm.control import ControlParams

    def scenario(control: str) -> Path:
        f = tmp_path / "s.yaml"
        f.write_text(
            f"airspace: {ROOT / 'airspaces' / 'city_grid.yaml'}\n"
            "time_limit: 100\n"
            f"control: {control}\n"
            "vehicle: {l: 4, v_max: 12}\n"
            "uavs:\n"
            "  - {start: [0, -50], route: {origin: a1, destination: d1}}\n"
        )
        return f

    sc = load_scenario(scenario("{r_s: 5, r_a: 10, margin_share: 0.25}"))
    assert "k2" in sc.derived_params and "margin_share" not in sc.derived_params
    fine = sc.with_overrides(period=0.01)
    want = ControlParams.for_scale(5.0, 10.0, 12.0, period=0.01, margin_share=0.25)
    assert fine.params == want and fine.params.k2 < sc.params.k2
    given = load_scenario(scenario("{r_s: 5, r_a: 10, k2: 2.5}"))
    assert given.with_overrides(period=0.01).params.k2 == 2.5
