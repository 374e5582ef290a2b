"""``agents.link.one_answer`` and ``route_of_reply``: how an agent and a host read the replies of
the route service."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from agents.link import one_answer, route_of_reply
from tests.test_agent_guard import Sample
from tests.test_plausibility import TUBE
from utm.errors import FleetError
from utm.fleet.wire import protocol as proto


@dataclass
class _Reply:
    ok: Sample | None = None
    err: Sample | None = None


def test_a_route_a_refusal_and_an_error_that_is_not_one() -> None:
    ok = _Reply(ok=Sample("k", proto.encode(proto.RouteReply((TUBE,)))))
    assert route_of_reply(ok, "uav1's mission") == (TUBE,)  # type: ignore[arg-type]
    refusal = _Reply(
        err=Sample("k", proto.encode(proto.ErrorReply("NoRouteError", "no route from a to z")))
    )
    with pytest.raises(FleetError, match="refused uav1's mission: no route from a to z"):
        route_of_reply(refusal, "uav1's mission")  # type: ignore[arg-type]
    timeout = _Reply(err=Sample("k", b"Timeout"))  # Zenoh's own: ask again
    assert route_of_reply(timeout, "uav1's mission") is None  # type: ignore[arg-type]


def test_the_same_answer_twice_is_one_and_different_answers_are_none() -> None:
    # The one rule of an agent and a host (agents.link.one_answer): a router mesh may bring
    # the manager's answer twice; answers that differ mean someone else answered.
    a = _Reply(ok=Sample("k", proto.encode(proto.RouteReply((TUBE,)))))
    same = _Reply(ok=Sample("k", proto.encode(proto.RouteReply((TUBE,)))))
    other = _Reply(ok=Sample("k", proto.encode(proto.RouteReply(()))))
    error = _Reply(err=Sample("k", b"Timeout"))
    assert one_answer([], "uav1") is None
    assert one_answer([a, same], "uav1") is a  # type: ignore[list-item]
    assert one_answer([error, error], "uav1") is error  # type: ignore[list-item]
    for replies in ([a, other], [a, error]):
        with pytest.raises(FleetError, match=r"2 different answers .* of uav1: refusing them"):
            one_answer(replies, "uav1")  # type: ignore[arg-type]
