"""A Zenoh router of the fleet in its own process, apart from the manager (``utm router``).

With routers of their own, agents and the manager are all Zenoh *clients* of one or more
routers (docs/deployment.md): neighbour states go agent -> router (-> router) -> agent, so a
manager that dies or restarts cuts no neighbour traffic, and a client whose router dies
connects to the next router of its ``connect`` list within a fraction of a second.

Several routers link as a mesh: each connects to the others' endpoints (Zenoh keeps one link
per pair of routers, whoever connected first) and routes between its clients and the other
routers. Gossip and multicast scouting are off: a router links only to the endpoints it is
given.

Security is that of every fleet session (docs/protocol.md, "Security"): mutual TLS with the
router's own certificate (CN = its name, listed in the fleet's ``fleet.json``) and the fleet's
access-control rules enforced on what the router receives. The agents connect to a router, so
it is the router that refuses a UAV's state put under another UAV's key; the clients enforce
the same rules on what they receive, and trust a router as they trust the manager (it forwards
what it has checked).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import zenoh

from utm.errors import FleetError
from utm.fleet.run import processes
from utm.fleet.wire import protocol
from utm.fleet.wire.zenoh_config import DEFAULT_LEASE, Security, session_config

DEFAULT_ROUTER = "router-0"
"""Name (certificate CN) of a router when none is given."""


@dataclass(frozen=True, slots=True)
class RouterConfig:
    """Everything a router process is told.

    Attributes
    ----------
    name : str
        Its identity: the CN of its certificate in ``credentials``.
    listen : tuple of str
        Endpoints it listens on (clients and other routers connect there).
    connect : tuple of str
        Other routers' endpoints it links to (retried in the background until they answer).
    fleet : str
        Fleet name (the ACL covers ``utm/<fleet>/**``).
    credentials : Path or None
        The fleet's credentials directory; None: plain TCP, loopback only.
    lease : float
        Link lease, s (a silent link is dropped after it).
    """

    name: str
    listen: tuple[str, ...]
    connect: tuple[str, ...] = ()
    fleet: str = "utm"
    credentials: Path | None = None
    lease: float = DEFAULT_LEASE


def open_router(config: RouterConfig) -> zenoh.Session:
    """Open the router's session (listening once this returns).

    Raises
    ------
    FleetError
        No endpoint to listen on, credentials missing or not this fleet's, an endpoint
        malformed or in use.
    """
    protocol.check_name(config.name, "router name")
    protocol.check_name(config.fleet, "fleet name")
    if not config.listen:
        raise FleetError("a router needs at least one endpoint to listen on")
    security = None
    if config.credentials is not None:
        security = Security.load(config.credentials, config.name, config.fleet)
        if config.name not in security.routers:
            raise FleetError(
                f"{config.name!r} is not a router of fleet {security.fleet!r} (its routers: "
                f"{', '.join(security.routers) or 'none'}); the clients would not trust it"
            )
    conf = session_config(
        "router",
        listen=config.listen,
        connect=config.connect,
        lease=config.lease,
        gossip=False,
        security=security,
    )
    try:
        return zenoh.open(conf)
    except zenoh.ZError as error:
        text = str(error)
        reason = "port in use" if "in use" in text else text.split(" at /")[0]
        raise FleetError(f"cannot listen on {', '.join(config.listen)}: {reason}") from error


def serve(
    config: RouterConfig, stopped: Callable[[float], bool], ready_fd: int | None = None
) -> None:
    """Run a router until ``stopped(timeout)`` returns True.

    ``stopped`` waits up to ``timeout`` s for a stop request and says whether one came
    (:meth:`utm.stop_signals.StopSignals.wait`); ``ready_fd`` is told once the router
    listens (:func:`utm.fleet.run.processes.signal_ready`).
    """
    session = open_router(config)
    try:
        processes.signal_ready(ready_fd)
        while not stopped(1.0):
            pass
    finally:
        session.close()


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m utm.fleet.run.router``: ``utm router`` alone (``utm.cli.router_commands``),
    the way ``utm run`` starts its routers (with the hidden runner options --ready-fd and
    --exit-with-parent); the exit code. It runs until SIGTERM, SIGINT or its parent's death."""
    from utm.cli.router_commands import run_router

    return run_router(argv)


__all__ = ["DEFAULT_ROUTER", "RouterConfig", "main", "open_router", "serve"]

if __name__ == "__main__":
    sys.exit(main())
