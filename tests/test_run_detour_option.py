"""``utm run --detour-after``: the fleet's hosts fly utm sim's detour option."""

from __future__ import annotations

import threading
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from agents.command_line import config_from_args as config_of_agent
from agents.config import AgentConfig
from agents.host import Host, build_parser, config_from_args
from agents.pilot_use import AgentPilot
from agents.statistics import LoopStats
from utm.cli import app
from utm.cli.agent_commands import agent_args
from utm.errors import FleetError
from utm.fleet.uav.neighbours import NeighbourTable
from utm.fleet.wire import protocol as proto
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


def test_utm_run_refuses_a_negative_detour_after(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        app, ["run", str(SCENARIO), "--out", str(tmp_path / "r"), "--detour-after", "-1"]
    )
    assert result.exit_code == 2
    assert not (tmp_path / "r").exists()


def _agent_config(scenario: Path, *extra: str) -> AgentConfig:
    return config_of_agent(
        agent_args(["uav1", "--scenario", str(scenario), "--index", "0", *extra])
    )


def test_an_agent_of_an_od_mission_detours_as_utm_sim(tmp_path: Path) -> None:
    from tests.test_junction_detour import _crowded

    scenario = _crowded(tmp_path)  # uav1: origin W, destination E; the crowd: tube lists
    cfg = _agent_config(scenario)
    assert cfg.detours is not None and cfg.destination == "E" and cfg.detour_after == 20.0
    assert _agent_config(scenario, "--detour-after", "0").detours is None
    assert _agent_config(scenario, "--no-junction-rule").detours is None
    crowd = config_of_agent(agent_args(["uav2", "--scenario", str(scenario), "--index", "1"]))
    assert crowd.detours is None  # a route given as tubes is never changed
    # The pilot's detour is given out once, as the agent's route (TubeSpecs).
    route = tuple(
        proto.TubeSpec.from_tube(cfg.detours.airspace.tube(x)) for x in ("WC", "CD", "DE")
    )
    agent = AgentPilot(cfg, route, NeighbourTable(1.0, 4), LoopStats())
    assert agent.detoured() is None
    agent.pilot.reroute(0, [cfg.detours.airspace.tube(x) for x in ("CN", "NE")])
    new = agent.detoured()
    assert new is not None and [t.id for t in new] == ["WC", "CN", "NE"]
    assert agent.detoured() is None
    agent.reroute(route)  # the manager's re-route is the agent's own: no detour to say
    assert agent.detoured() is None


def test_a_host_publishes_the_tubes_of_a_detoured_route() -> None:
    # A detour may lengthen a route past every route the host started with, and always
    # changes the tubes after the current leg: the published tube is the new route's.
    host = _host()
    airspace = host.scenario.airspace
    k = 0
    first = host.pilot.tube_ids[k][0]
    longer = [airspace.tube(x) for x in host.pilot.tube_ids[k][1:]] * 40  # any tube list
    width = host.pilot.encoded_tubes.shape[1]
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
