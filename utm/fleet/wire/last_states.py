"""Asking the manager for the last states of the UAVs in the air (docs/protocol.md, "Last
states"): the one request and the one check of its answer, for agents and hosts alike.

A UAV that starts listening to a cell cannot know who hung there before it listened (a hung
process sends nothing); the manager, which logs every state, can tell. Only the manager may
answer (the ACL), and its answer can only add obstacles (``NeighbourTable.offer_last``): no
manager, no answer, and the table holds what it heard itself.
"""

from __future__ import annotations

from collections.abc import Callable, Container

import zenoh

from utm.errors import FleetError
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.plausibility import Bounds, check_state

LAST_TIMEOUT = 2.0
"""How long a last-state query waits for the manager, s."""


def ask_last(
    session: zenoh.Session,
    fleet: str,
    asker: str,
    centre: tuple[float, float],
    radius: float | None,
    on_states: Callable[[list[proto.State] | None], None],
) -> None:
    """Ask, as UAV ``asker`` (its own key: the ACL), for the last states of the UAVs in the
    air within ``radius`` of ``centre`` (None: all). ``on_states`` gets them on a Zenoh
    thread, or None for a malformed answer; no call at all without an answer."""

    def on_reply(reply: zenoh.Reply) -> None:
        if reply.ok is None:
            return
        try:
            states = proto.LastReply.decode(reply.ok.payload.to_bytes()).states
        except FleetError:
            on_states(None)
            return
        on_states(list(states))

    request = proto.LastRequest((float(centre[0]), float(centre[1])), radius)
    try:
        session.get(
            proto.last_key(fleet, asker),
            on_reply,
            payload=proto.encode(request),
            encoding=proto.ENCODING,
            timeout=LAST_TIMEOUT,
            consolidation=zenoh.ConsolidationMode.NONE,
        )
    except zenoh.ZError:
        return  # the session is closing


def plausible_last(
    states: list[proto.State], own: Container[str], t_now: float, bounds: Bounds | None
) -> list[proto.State]:
    """The answer's states that are not ours and pass the checks of any state, but for their
    age (they are old on purpose); at most :data:`protocol.MAX_LAST_STATES`."""
    if bounds is None:
        return []
    fine = [
        s for s in states if s.uav not in own and check_state(s, min(s.t, t_now), bounds) is None
    ]
    return fine[: proto.MAX_LAST_STATES]
