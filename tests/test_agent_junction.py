"""The agent's control step gives the simulator's commands, junction rule included (in-process).

The step of :class:`agents.agent.Agent` (the one pilot, ``utm.fleet.uav.pilot.Pilot``, with M = 1)
is called directly with its Zenoh I/O stubbed out; its neighbour table holds the states of the
UAVs that ``utm sim`` flies at that instant.
"""

from __future__ import annotations

import json
import threading
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from agents.agent import Agent
from agents.command_line import config_from_args
from agents.pilot_use import AgentPilot
from agents.vehicle import Vec
from tests.fleet_support import free_port, wait_no_descendants
from utm.cli import app
from utm.cli.agent_commands import agent_args
from utm.control import Area
from utm.fleet.uav.pilot import FLYING
from utm.fleet.wire.protocol import State
from utm.scenario import load_scenario
from utm.sim import simulate
from utm.sim.junction_rule import JunctionRule
from utm.sim.legs import Legs
from utm.sim.step import commands

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios/junctions/t_head_on.yaml"
STEPS = 600


class FixedVehicle:
    def __init__(self, p: Vec, v: Vec, l: float) -> None:  # noqa: E741 (the paper's l_i)
        self.p, self.v, self.l = p, v, l
        self.commands: list[Vec] = []

    def state(self, t: float) -> tuple[Vec, Vec]:
        return self.p, self.v

    def command(self, t: float, v_c: Vec) -> None:
        self.commands.append(v_c)

    def land(self, t: float) -> None:
        pass


class Calls(list[tuple[Any, ...]]):
    def append_args(self, *args: Any) -> None:
        self.append(args)


def _agent_at(index: int, extra: list[str], monkeypatch: pytest.MonkeyPatch) -> Agent:
    args = agent_args(
        ["u", "--scenario", str(SCENARIO), "--index", str(index), "--local-route", *extra]
    )
    agent = Agent(config_from_args(args), threading.Event())
    for name in ("_ingest", "_flush", "_subscribe_around", "_publish_state", "_event"):
        monkeypatch.setattr(agent, name, lambda *a, **k: None)
    assert agent.cfg.route is not None
    agent.route = agent.cfg.route
    agent.pilot = AgentPilot(agent.cfg, agent.route, agent.table, agent.stats)
    return agent


@pytest.mark.parametrize("rule_on", [True, False])
def test_the_agents_pilot_gives_the_simulators_commands(
    rule_on: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    # utm sim flies the T head-on to step 600; then every flying UAV in turn is an agent
    # (the one pilot, M = 1) whose neighbour table holds the others' states at that instant,
    # exact. Its command must be the simulator's for that UAV: the same neighbours, the same
    # junction walls (decided on the states heard), the same speed cap and law.
    sc = load_scenario(SCENARIO)
    st = simulate(sc, max_steps=STEPS, junctions=rule_on).state
    rows = np.flatnonzero(st.flying)
    t = STEPS * sc.period
    p, v, l = st.p[rows], st.v[rows], st.l[rows]  # noqa: E741
    xi = p + v / l[:, None]
    legs = Legs.of(sc)
    p1, p2, r_t, v_max = legs.flown(rows, st.leg[rows], st.v_max[rows])
    walls = None
    if rule_on:
        rule = JunctionRule.for_scenario(sc)
        held = rule.walls(t, rows, st.leg[rows], xi)
        assert 0 < held.hold.sum() < len(rows)  # the instant tests walls both ways
        walls = held.pairs()
    sim_v_c, sim_area = commands(p, v, l, v_max, p1, p2, r_t, sc.params, sc.r_d, sc.period, walls)
    tubes = [sc.uavs[i].route[min(st.leg[i], len(sc.uavs[i].route) - 1)] for i in rows]
    extra = [] if rule_on else ["--no-junction-rule"]
    for k, i in enumerate(rows):
        agent = _agent_at(int(i), extra, monkeypatch)
        assert (agent.cfg.junctions is not None) == rule_on
        assert agent.pilot is not None
        agent.pilot.pilot.phase[0] = FLYING
        agent.pilot.pilot.leg[0] = st.leg[i]
        vehicle = FixedVehicle(st.p[i].copy(), st.v[i].copy(), float(st.l[i]))
        agent.vehicle = vehicle
        for j, o in enumerate(rows):
            if o == i:
                continue
            state = State(
                uav=sc.uavs[o].name, seq=1, t=t, wall=0.0,
                p=tuple(st.p[o]), v=tuple(st.v[o]), xi=tuple(xi[j]), v_c=(0.0, 0.0),
                l=float(st.l[o]), v_max=sc.uavs[o].v_max, leg=int(st.leg[o]),
                tube=tubes[j], area="tube",
            )  # fmt: skip
            assert agent.table.offer(state, t)
        published = Calls()
        monkeypatch.setattr(agent, "_publish_state", published.append_args)
        assert agent._step(t) is False
        assert agent.leg == st.leg[i]
        (v_c,) = vehicle.commands
        np.testing.assert_allclose(v_c, sim_v_c[k], rtol=0, atol=1e-9)
        ((_, _, _, xi_k, _, tube, area),) = published
        np.testing.assert_allclose(xi_k, xi[k], rtol=0, atol=1e-12)
        assert tube == tubes[k] and area == Area(int(sim_area[k])).label


SMALL_T = """\
name: t_small
airspace: {airspace}
seed: 1
time_limit: 120
control: {{r_s: 5, r_a: 10, k1: 1, k2: 1, k3: 1}}
vehicle: {{l: 5, v_max: 10}}
uavs:
  - count: 3
    start: {{x: [-120, -40], y: [-14, 14], min_spacing: 11, edge_clearance: 6}}
    route: [WJ, JN]
  - count: 3
    start: {{x: [40, 120], y: [-14, 14], min_spacing: 11, edge_clearance: 6}}
    route: [EJ, JN]
"""


@pytest.mark.slow
def test_utm_run_of_a_head_on_t_completes_with_the_rule(tmp_path: Path) -> None:
    # 3 + 3 UAVs head-on at a T: the law alone gridlocks (utm sim --no-junction-rule: 3 of 6),
    # six agent processes with the rule all complete, without a violation. Speedup 1.5 keeps
    # the agents on time on two cores (at 4, about 18 % of their steps miss the deadline).
    scenario = tmp_path / "t_small.yaml"
    airspace = ROOT / "airspaces/junctions/t_head_on.yaml"
    scenario.write_text(SMALL_T.format(airspace=airspace))
    assert simulate(load_scenario(scenario), junctions=False).metrics["completed"] < 6
    out = tmp_path / "out"
    result = CliRunner().invoke(
        app,
        ["run", str(scenario), "--out", str(out), "--speedup", "1.5", "--insecure",
         "--listen", f"tcp/127.0.0.1:{free_port()}", "--no-figures"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert wait_no_descendants() == []
    m = json.loads((out / "metrics.json").read_text())
    assert m["junction_rule"] is True
    assert m["completed"] == 6 and m["all_completed"]
    assert m["separation_violations"] == 0 and m["tube_violations"] == 0
    assert json.loads((out / "run.json").read_text())["junction_rule"] is True
