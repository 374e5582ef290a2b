"""Origin-destination routes are searched once per pair and weight in a scenario file (each
UAV's route is read twice, and a city's UAVs share pairs): the same routes, and the same
problem for every UAV of a pair that has none."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

import utm.scenario.loader as loader
from utm.errors import ScenarioError
from utm.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]


def _file(tmp_path: Path, uavs: list[str]) -> Path:
    f = tmp_path / "s.yaml"
    f.write_text(
        f"airspace: {ROOT / 'airspaces' / 'city_grid.yaml'}\n"
        "time_limit: 100\ncontrol: {r_s: 5, r_a: 10}\nvehicle: {l: 4, v_max: 12}\nuavs:\n"
        + "".join(f"  - {u}\n" for u in uavs)
    )
    return f


def test_each_pair_is_searched_once_and_every_uav_gets_its_route(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    searched: list[tuple[Any, ...]] = []
    real = loader.find_route

    def counting(airspace: Any, origin: str, destination: str, weight: Any = "length") -> Any:
        searched.append((origin, destination, weight))
        return real(airspace, origin, destination, weight)

    monkeypatch.setattr(loader, "find_route", counting)
    f = _file(tmp_path, [
        "{start: [0, -50], route: {origin: a1, destination: d1}}",
        "{start: [0, -80], route: {origin: a1, destination: d1}, departure: 5}",
        "{start: [0, -110], route: {origin: a1, destination: d1, weight: time}, departure: 9}",
    ])  # fmt: skip
    scenario = load_scenario(f)
    assert sorted(searched) == [("a1", "d1", "length"), ("a1", "d1", "time")]
    assert [u.route for u in scenario.uavs][:2] == [("a1-b1", "b1-c1", "c1-d1")] * 2
    assert scenario.uavs[2].route[0].startswith("a1-")


def test_a_pair_without_a_route_is_a_problem_of_each_of_its_uavs(tmp_path: Path) -> None:
    f = _file(tmp_path, [
        "{start: [0, -50], route: {origin: a1, destination: nowhere}}",
        "{start: [0, -80], route: {origin: a1, destination: nowhere}, departure: 5}",
    ])  # fmt: skip
    with pytest.raises(ScenarioError) as error:
        load_scenario(f)
    said = str(error.value)
    assert "uavs[0].route: unknown node 'nowhere'" in said
    assert "uavs[1].route: unknown node 'nowhere'" in said
