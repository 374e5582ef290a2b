"""The one place where Zenoh session configurations are built (see docs/protocol.md, "Sessions").

Every session utm opens goes through :func:`session_config`, so that every process agrees on
scouting (multicast off, no 0.5 s scouting delay), on where it listens, and on the lease after
which a silent (hung) process is declared gone.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Literal

import zenoh

from utm.errors import FleetError

Mode = Literal["router", "peer", "client"]

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"
"""Where the traffic manager's router listens unless told otherwise."""

DEFAULT_LEASE = 1.0
"""Lease in seconds: a process that stops sending (hung, unplugged) is declared gone after it.

One second is what the manager needs to notice a lost agent "within one second"; a process that
dies outright is noticed at once (its TCP links close), whatever the lease.
"""

KEEP_ALIVE_PER_LEASE = 4
"""Keep-alive messages per lease (Zenoh's default ratio): one missed keep-alive is tolerated."""


def session_config(
    mode: Mode,
    *,
    listen: Sequence[str] = (),
    connect: Sequence[str] = (),
    lease: float = DEFAULT_LEASE,
    gossip: bool | None = None,
) -> zenoh.Config:
    """Build the configuration of a utm Zenoh session.

    Parameters
    ----------
    mode : {"router", "peer", "client"}
        Zenoh mode. The manager runs a ``router``; agents run as ``peer`` (docs/protocol.md says
        why); an outside observer can be a ``client``.
    listen : sequence of str
        Endpoints to listen on, e.g. ``["tcp/127.0.0.1:7447"]``; ``tcp/127.0.0.1:0`` takes a
        free port. Empty: listen nowhere (a client never listens; a peer that does not listen can
        only be reached through the router).
    connect : sequence of str
        Endpoints to connect to, e.g. the manager's ``tcp/127.0.0.1:7447``. A peer keeps retrying
        them in the background (so it reconnects after a router restart); a client fails to open
        if none is reachable.
    lease : float
        Link lease in seconds (``transport/link/tx/lease``), see :data:`DEFAULT_LEASE`.
    gossip : bool or None
        Gossip scouting, by which peers learn each other's listening endpoints through the router
        and link directly. ``None``: on for routers and peers (the router must gossip too: in
        Zenoh 1.10 a router does not forward between two peers, it expects them to link to each
        other), off for clients. Multicast scouting is always off.

    Returns
    -------
    zenoh.Config

    Raises
    ------
    FleetError
        If an endpoint is malformed or the lease is not positive.
    """
    if mode not in ("router", "peer", "client"):
        raise FleetError(f"unknown Zenoh mode {mode!r} (router, peer or client)")
    if not lease > 0:
        raise FleetError(f"the Zenoh lease must be positive, got {lease} s")
    for endpoint in (*listen, *connect):
        if not isinstance(endpoint, str) or "/" not in endpoint:
            raise FleetError(
                f"malformed Zenoh endpoint {endpoint!r} (expected e.g. {DEFAULT_ENDPOINT!r})"
            )
    lease_ms = max(1, round(lease * 1000))
    use_gossip = (mode != "client") if gossip is None else gossip
    document = {
        "mode": mode,
        "listen": {"endpoints": list(listen)},
        "connect": {
            "endpoints": list(connect),
            # Zenoh's default retry backs off 1, 2, 4 s: after a manager restart, agents would
            # stay cut off from it for seconds. Retry every 0.1 to 0.25 s instead.
            "retry": {"period_init_ms": 100, "period_max_ms": 250, "period_increase_factor": 1.5},
        },
        "scouting": {
            # Scouting delay 0: otherwise open() waits 0.5 s for scouting answers.
            "delay": 0,
            "multicast": {"enabled": False},
            "gossip": {"enabled": use_gossip},
        },
        "transport": {
            "link": {"tx": {"lease": lease_ms, "keep_alive": KEEP_ALIVE_PER_LEASE}},
        },
    }
    try:
        return zenoh.Config.from_json5(json.dumps(document))
    except zenoh.ZError as error:
        raise FleetError(f"invalid Zenoh configuration: {error}") from error
