"""An agent refuses what cannot be true: implausible states, and routes that disagree with
its airspace or come twice (issue 12). In-process: no agent subprocess is started."""

from __future__ import annotations

import contextlib
import dataclasses
import json
import threading
import time
from pathlib import Path

import pytest
import zenoh

from agents.agent import Agent
from agents.command_line import config_from_args
from agents.link import check_route_against
from tests.fleet_support import free_port, write_scenario
from utm.cli.agent_commands import agent_args
from utm.errors import FleetError
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.zenoh_config import session_config


@dataclasses.dataclass
class Sample:
    """What a Zenoh callback needs of a sample."""

    key_expr: str
    data: bytes

    @property
    def payload(self) -> Sample:
        return self

    def to_bytes(self) -> bytes:
        return self.data


def agent_from_scenario(tmp_path: Path, *extra: str) -> Agent:
    scenario = write_scenario(tmp_path)
    args = agent_args(
        ["uav1", "--scenario", str(scenario), "--index", "0", "--epoch", str(time.time()),
         *extra]
    )  # fmt: skip
    agent = Agent(config_from_args(args), threading.Event())
    agent.route = agent.cfg.airspace[:1] if agent.cfg.airspace else ()
    agent.link.bounds = agent._bounds()
    return agent


def state(agent: Agent, **change: object) -> bytes:
    t = agent.now()
    good = proto.State("uav2", 1, t, time.time(), (1.0, 0.0), (0.5, 0.0), (1.1, 0.0),
                       (0.5, 0.0), 5.0, 0.5, 0, "ab", "tube")  # fmt: skip
    return proto.encode(dataclasses.replace(good, **change))  # type: ignore[arg-type]


KEY = "utm/utm/state/0/0/uav2"


def test_a_plausible_state_reaches_the_inbox(tmp_path: Path) -> None:
    agent = agent_from_scenario(tmp_path)
    agent.link.gate.on_state(Sample(KEY, state(agent)))  # type: ignore[arg-type]
    assert agent.link.inbox.counts.received == 1 and agent.link.rejections.total == 0


def test_the_phantom_wall_and_other_lies_are_rejected_and_published(tmp_path: Path) -> None:
    agent = agent_from_scenario(tmp_path)
    t = agent.now()
    lies = [
        state(agent, t=t + 1e5),  # far-future: would never expire
        state(agent, p=(1.0, 40.0), xi=(1.1, 40.0)),  # out of the airspace
        state(agent, xi=(1e308, 0.0), p=(1e308, 0.0)),
        state(agent, v=(9.0, 0.0), xi=(2.8, 0.0)),  # faster than the fleet
        state(agent, uav="uav3"),  # key says uav2
        b"[" * 30_000 + b"]" * 30_000,
        json.dumps(json.loads(state(agent)) | {"seq": 2**63}).encode(),
        json.dumps(json.loads(state(agent)) | {"t": 10**400}).encode(),
    ]
    for payload in lies:
        agent.link.gate.on_state(Sample(KEY, payload))  # type: ignore[arg-type]
    assert agent.link.inbox.counts.received == 0
    assert agent.link.rejections.total == len(lies)
    reasons = agent.link.rejections.summary()
    assert reasons["time stamp in the future"] == 1
    assert reasons["position outside the airspace"] == 2
    assert reasons["speed above the fleet's v_max"] == 1
    assert reasons["malformed"] == 4
    agent._ingest(agent.now())  # the loop turns them into `rejected` events
    rejected = [e for e in agent.link.pending if e.kind == "rejected"]
    assert len(rejected) == len(lies)
    assert {e.info["sender"] for e in rejected} == {"uav2"}
    stats = agent.summary()
    assert sum(stats["states_rejected"].values()) == len(lies)


def test_a_flood_of_rejections_publishes_few_events(tmp_path: Path) -> None:
    agent = agent_from_scenario(tmp_path)
    payload = state(agent, t=agent.now() + 1e5)
    for _ in range(10_000):
        agent.link.gate.on_state(Sample(KEY, payload))  # type: ignore[arg-type]
    agent._ingest(agent.now())
    assert agent.link.rejections.total == 10_000
    assert len([e for e in agent.link.pending if e.kind == "rejected"]) <= 20


def test_served_routes_are_checked_against_the_airspace(tmp_path: Path) -> None:
    agent = agent_from_scenario(tmp_path)
    airspace = agent.cfg.airspace
    assert airspace is not None
    ab, bc = sorted(airspace, key=lambda t: t.id)
    check_route_against((ab, bc), airspace)
    ghost = dataclasses.replace(ab, id="zz")
    reversed_ab = dataclasses.replace(ab, start=ab.end, end=ab.start)
    moved = dataclasses.replace(bc, end=(bc.end[0], bc.end[1] + 10.0))
    for route, message in [
        ((ghost,), "not in the airspace"),
        ((reversed_ab,), "differs from the airspace"),
        ((ab, moved), "differs from the airspace"),
        ((bc, ab), "does not start where"),
    ]:
        with pytest.raises(FleetError, match=message):
            check_route_against(route, airspace)


def test_two_different_answers_to_a_route_request_are_both_refused(tmp_path: Path) -> None:
    # agents.link.one_answer, as a host reads its answers: the same answer twice is one (a
    # router mesh), two different ones mean someone else answered too.
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    agent = agent_from_scenario(tmp_path, "--connect", endpoint)
    tubes = sorted(agent.cfg.airspace or (), key=lambda t: t.id)
    replies = [proto.encode(proto.RouteReply((tube,))) for tube in tubes[:2]]
    with contextlib.ExitStack() as stack:
        router = stack.enter_context(zenoh.open(session_config("router", listen=[endpoint])))
        other = stack.enter_context(
            zenoh.open(session_config("peer", connect=[endpoint], listen=["tcp/127.0.0.1:0"]))
        )
        for session, reply in zip((router, other), replies, strict=True):
            session.declare_queryable("utm/utm/route/*", lambda q, r=reply: q.reply(q.key_expr, r))
        agent.link.session = stack.enter_context(
            zenoh.open(session_config("peer", connect=[endpoint], listen=["tcp/127.0.0.1:0"]))
        )
        time.sleep(0.5)
        with pytest.raises(FleetError, match="2 different answers to one route request"):
            agent.link.ask_route()


def test_an_error_that_is_not_a_refusal_is_asked_again(tmp_path: Path) -> None:
    # A Zenoh error reply that is not the route service's ErrorReply (a time-out of a busy
    # manager) is no refusal: the agent asks again, as a host does, and flies the answer.
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    agent = agent_from_scenario(tmp_path, "--connect", endpoint)
    route = tuple(agent.cfg.airspace or ())[:1]
    asked: list[int] = []

    def answer(query: zenoh.Query) -> None:
        asked.append(1)
        if len(asked) == 1:
            query.reply_err(b"timeout")
        else:
            query.reply(query.key_expr, proto.encode(proto.RouteReply(route)))

    with contextlib.ExitStack() as stack:
        router = stack.enter_context(zenoh.open(session_config("router", listen=[endpoint])))
        router.declare_queryable("utm/utm/route/*", answer)
        agent.link.session = stack.enter_context(
            zenoh.open(session_config("peer", connect=[endpoint], listen=["tcp/127.0.0.1:0"]))
        )
        time.sleep(0.5)
        assert agent.link.ask_route() == route
    assert len(asked) == 2
