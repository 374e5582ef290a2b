"""``utm generate grid|city|demand``: every generated airspace validates and is strongly
connected, every generated scenario loads, and the same seed gives the same files."""

from __future__ import annotations

from pathlib import Path

import networkx as nx
import pytest
import yaml
from typer.testing import CliRunner

from utm.airspace import load_airspace
from utm.cli import app
from utm.errors import ParameterError
from utm.generate import city_airspace, grid_airspace
from utm.generate.demand import DemandParams, demand_document, vertiports
from utm.generate.output import write_generated_airspace
from utm.scenario import load_scenario
from utm.sim import simulate

runner = CliRunner()


@pytest.mark.parametrize(("rows", "cols"), [(2, 2), (3, 4), (5, 5), (6, 3)])
def test_grid_is_strongly_connected_and_valid(tmp_path: Path, rows: int, cols: int) -> None:
    a = grid_airspace(rows, cols, 100.0, 10.0, waypoints=1)
    assert nx.is_strongly_connected(a.graph)
    path = tmp_path / "g.yaml"
    write_generated_airspace(a, path)
    assert load_airspace(path) == a
    assert len(a.airways) == rows * (cols - 1) + cols * (rows - 1)
    assert len(a.tubes) == 2 * len(a.airways)


def test_grid_directions_alternate() -> None:
    a = grid_airspace(4, 4, 100.0, 10.0, vertiport_every=1)
    # Row 1 runs west, row 2 east (rows 0 and 3 are the perimeter loop).
    assert "vp-1-1_vp-1-0" in a.airways
    assert "vp-2-0_vp-2-1" in a.airways
    assert vertiports(a) == sorted(a.nodes)


def test_grid_refuses_overlapping_streets() -> None:
    with pytest.raises(ParameterError, match="twice the half-width"):
        grid_airspace(3, 3, 20.0, 10.0)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_city_is_valid_strongly_connected_and_seeded(tmp_path: Path, seed: int) -> None:
    a, report = city_airspace(seed, 900.0)
    path = tmp_path / "c.yaml"
    write_generated_airspace(a, path)
    loaded = load_airspace(path)
    assert nx.is_strongly_connected(loaded.graph)
    assert len(vertiports(loaded)) >= 2
    assert all(v.startswith("vp") for v in vertiports(loaded))
    assert report.lines(a)[-1].startswith("airspace:")
    again, _ = city_airspace(seed, 900.0)
    assert again == a


def test_demand_loads_and_is_seeded(tmp_path: Path) -> None:
    grid = tmp_path / "grid.yaml"
    write_generated_airspace(grid_airspace(3, 3, 200.0, 10.0, max_speed=10.0), grid)
    a = load_airspace(grid)
    params = DemandParams(uavs=12, seed=4, poisson_rate=0.2)
    doc = demand_document(a, grid, tmp_path / "s.yaml", params)
    assert doc == demand_document(a, grid, tmp_path / "s.yaml", params)
    times = [u["departure"] for u in doc["uavs"]]
    assert times == sorted(times) and times[0] > 0
    assert all(u["route"]["origin"] != u["route"]["destination"] for u in doc["uavs"])
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(doc))
    sc = load_scenario(tmp_path / "s.yaml")
    assert len(sc.uavs) == 12
    every = demand_document(a, grid, tmp_path / "s.yaml", DemandParams(uavs=3, schedule=7.5))
    assert [u["departure"] for u in every["uavs"]] == [0.0, 7.5, 15.0]


def test_cli_generate_grid_city_demand(tmp_path: Path) -> None:
    grid, city, scenario = tmp_path / "g.yaml", tmp_path / "c.yaml", tmp_path / "d.yaml"
    result = runner.invoke(
        app, ["generate", "grid", "--rows", "3", "--cols", "3", "--spacing", "150",
              "--half-width", "10", "--out", str(grid)],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "valid" in result.stdout
    result = runner.invoke(
        app, ["generate", "city", "--seed", "5", "--size", "800", "--out", str(city)]
    )
    assert result.exit_code == 0, result.output
    assert "strongly connected" in result.stdout
    result = runner.invoke(
        app, ["generate", "demand", str(city), "--uavs", "20", "--schedule", "2",
              "--out", str(scenario)],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert len(load_scenario(scenario).uavs) == 20
    result = runner.invoke(
        app, ["generate", "demand", str(city), "--poisson", "1", "--schedule", "2",
              "--out", str(scenario)],
    )  # fmt: skip
    assert result.exit_code == 1
    assert "not both" in result.output


def test_generated_demand_flies_on_a_generated_grid(tmp_path: Path) -> None:
    grid = tmp_path / "grid.yaml"
    write_generated_airspace(grid_airspace(3, 3, 150.0, 10.0, max_speed=10.0), grid)
    doc = demand_document(
        load_airspace(grid), grid, tmp_path / "s.yaml", DemandParams(uavs=8, seed=2, schedule=4)
    )
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(doc))
    metrics = simulate(load_scenario(tmp_path / "s.yaml")).metrics
    assert metrics["all_completed"], metrics["end_reason"]
    assert metrics["separation_violations"] == 0 and metrics["tube_violations"] == 0
