"""The shipped city: a generated irregular city (``airspaces/cities/city_voronoi.yaml``) and
the CI variant of its demand (50 Poisson missions between vertiports) fly to completion with
no violation. ``scenarios/cities/city_1000.yaml`` is the full one (docs/city.md)."""

from __future__ import annotations

from pathlib import Path

import networkx as nx
import pytest

from utm.airspace import load_airspace
from utm.generate import city_airspace
from utm.scenario import load_scenario
from utm.sim import simulate

ROOT = Path(__file__).resolve().parent.parent


def test_shipped_city_is_the_generator_output() -> None:
    shipped = load_airspace(ROOT / "airspaces" / "cities" / "city_voronoi.yaml")
    a, _ = city_airspace(7, 2000.0, two_way=0.0, max_speed=10.0, name="city_voronoi")
    assert set(shipped.tubes) == set(a.tubes)
    assert nx.is_strongly_connected(shipped.graph)


@pytest.mark.slow
def test_city_50_completes_without_violations() -> None:
    metrics = simulate(load_scenario(ROOT / "scenarios" / "cities" / "city_50.yaml")).metrics
    assert metrics["all_completed"], metrics["end_reason"]
    assert metrics["separation_violations"] == 0
    assert metrics["tube_violations"] == 0
    assert metrics["physical_separation_violations"] == 0
