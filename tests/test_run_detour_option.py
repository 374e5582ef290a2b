"""``utm run --detour-after``: the fleet's hosts fly utm sim's detour option."""

from __future__ import annotations

import threading
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from agents.host import Host, build_parser, config_from_args
from utm.cli import app
from utm.errors import FleetError
from utm.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios" / "junctions" / "plus.yaml"


def _host(*extra: str) -> Host:
    path = SCENARIO
    args = build_parser().parse_args(["h0", "--scenario", str(path), "--indices", "0,1", *extra])
    return Host(config_from_args(args), load_scenario(path), threading.Event())


def test_a_host_detours_by_default_and_not_with_zero() -> None:
    on = _host("--detour-after", "7.5")
    assert on.pilot.detours is not None and on.pilot.detour_after == 7.5
    assert _host().pilot.detours is not None  # utm sim's default
    assert _host("--detour-after", "0").pilot.detours is None


def test_a_bad_detour_after_is_refused() -> None:
    with pytest.raises(FleetError, match="--detour-after"):
        _host("--detour-after", "nan")


def test_utm_run_refuses_detours_for_one_agent_per_uav(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        app, ["run", str(SCENARIO), "--out", str(tmp_path / "r"), "--detour-after", "5"]
    )
    assert result.exit_code == 2
    assert "--uavs-per-process" in result.output
    assert not (tmp_path / "r").exists()


def test_a_host_publishes_the_tubes_of_a_detoured_route() -> None:
    # A detour may lengthen a route past every route the host started with, and always
    # changes the tubes after the current leg: the published tube is the new route's.
    host = _host()
    airspace = host.scenario.airspace
    k = 0
    first = host.pilot.tube_ids[k][0]
    longer = [airspace.tube(x) for x in host.pilot.tube_ids[k][1:]] * 40  # any tube list
    width = host._tube_bytes.shape[1]
    host.pilot.reroute(k, longer)
    assert len(host.pilot.tube_ids[k]) > width
    rows = np.array([k, 1], dtype=np.intp)
    last = len(host.pilot.tube_ids[k]) - 1
    host.pilot.leg[k] = last
    z = np.zeros((2, 2))
    host._publish_rows(rows, 0.0, z, z, z, z, np.zeros(2, dtype=np.intp))
    rec = host._outbox[-1]
    assert rec["tube"][0].decode() == host.pilot.tube_ids[k][last] != first
    assert rec["tube"][1].decode() == host.pilot.tube_ids[1][int(host.pilot.leg[1])]
