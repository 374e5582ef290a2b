"""The one place where Zenoh session configurations are built (see docs/protocol.md, "Sessions").

Every session utm opens goes through :func:`session_config`, so that every process agrees on
scouting (multicast off, no 0.5 s scouting delay), on where it listens, on the lease after
which a silent (hung) process is declared gone, and on security: with a :class:`Security`
(the default of ``utm run``, ``utm demo`` and ``utm serve``) the session speaks mutual TLS
with the fleet's certificates and enforces the fleet's access-control rules
(:func:`acl_config`) on everything it receives, whether from the router or from a peer linked
to it directly (docs/protocol.md, "Security").
"""

from __future__ import annotations

import ipaddress
import json
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import zenoh

from utm.errors import FleetError
from utm.fleet.wire import credentials, protocol

Mode = Literal["router", "peer", "client"]

DEFAULT_ENDPOINT = "tls/127.0.0.1:7447"
"""Where the traffic manager's router listens unless told otherwise."""

_ENDPOINT = re.compile(r"^(tcp|tls)/(\[[0-9a-fA-F:.]+\]|[^:/\[\]]+):(\d+)$")

_ALL_MESSAGES = (
    "put",
    "delete",
    "declare_subscriber",
    "query",
    "reply",
    "declare_queryable",
    "liveliness_token",
    "liveliness_query",
    "declare_liveliness_subscriber",
)
_READ_MESSAGES = (
    "declare_subscriber",
    "query",
    "liveliness_query",
    "declare_liveliness_subscriber",
)


@dataclass(frozen=True, slots=True)
class Security:
    """Who a session is, and who the fleet's members are.

    Attributes
    ----------
    identity : credentials.Identity
        This session's certificate, key and the fleet's CA.
    fleet : str
        Fleet name (the ACL rules cover ``utm/<fleet>/**``).
    uavs : tuple of str
        Every UAV id of the fleet: each gets its own rules.
    routers : tuple of str
        The names of the fleet's routers run apart from the manager (``utm router``).
    hosts : tuple of (str, tuple of str)
        The fleet's hosts (processes flying several UAVs) and the UAV ids of each.
    """

    identity: credentials.Identity
    fleet: str
    uavs: tuple[str, ...]
    routers: tuple[str, ...] = ()
    hosts: tuple[tuple[str, tuple[str, ...]], ...] = ()

    @classmethod
    def load(cls, directory: Path, name: str, fleet: str | None = None) -> Security:
        """The security of identity ``name`` from a credentials directory.

        Raises
        ------
        FleetError
            A file is missing, or the directory is another fleet's.
        """
        members_fleet, uavs = credentials.members(directory)
        if fleet is not None and fleet != members_fleet:
            raise FleetError(
                f"the credentials in {directory} are fleet {members_fleet!r}'s, not {fleet!r}'s"
            )
        return cls(
            credentials.load_identity(directory, name),
            members_fleet,
            uavs,
            credentials.routers(directory),
            tuple(credentials.hosts(directory).items()),
        )


def split_endpoint(endpoint: str) -> tuple[str, str, int]:
    """``(protocol, host, port)`` of ``tcp/HOST:PORT`` or ``tls/HOST:PORT``.

    Raises
    ------
    FleetError
        Another form, or a port outside 0..65535.
    """
    m = _ENDPOINT.match(endpoint) if isinstance(endpoint, str) else None
    if m is None:
        raise FleetError(
            f"malformed Zenoh endpoint {endpoint!r} (expected e.g. {DEFAULT_ENDPOINT!r})"
        )
    port = int(m.group(3))
    if not 0 <= port <= 65535:
        raise FleetError(f"endpoint {endpoint!r}: port {port} is outside 0..65535")
    return m.group(1), m.group(2).strip("[]"), port


def is_loopback(host: str) -> bool:
    """Whether ``host`` is a loopback address or ``localhost``."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def acl_config(
    fleet: str,
    uavs: Sequence[str],
    routers: Sequence[str] = (),
    hosts: Sequence[tuple[str, Sequence[str]]] = (),
) -> dict[str, Any]:
    """The fleet's access-control rules (Zenoh ``access_control``), by certificate name.

    Everything is denied unless a rule allows it. On what a session *receives* (ingress):

    - a UAV (CN = its id) may put its own state (``state/*/*/<uav>``) and events
      (``event/<uav>``), hold its own liveliness tokens (``alive/<uav>``, ``done/<uav>``),
      subscribe to states and to everyone's tokens, and ask for its route and the last
      states near it (``route/<uav>``, ``last/<uav>``), which only the manager may answer;
    - the manager may send anything of the fleet: it answers routes, puts the status, and its
      router forwards what it received, which it has checked on its own ingress;
    - so may the routers run apart from the manager (``routers``): they forward what their
      clients sent, which they checked on their own ingress;
    - the observer may only subscribe and query;
    - a host (a process flying several UAVs, ``hosts``: name and UAV ids) may do what each of
      its UAVs may, for its UAVs only, and put batches of their states under its own name
      (``batch/*/*/<host>``; receivers check that each state is of one of its UAVs).

    What a session sends (egress) within the fleet's keys is allowed to every member.
    """
    prefix = protocol.fleet_prefix(fleet)
    everything = [f"{prefix}/**"]
    rules: list[dict[str, Any]] = [
        {"id": "egress", "permission": "allow", "flows": ["egress"],
         "messages": list(_ALL_MESSAGES), "key_exprs": everything},
        {"id": "manager", "permission": "allow", "flows": ["ingress"],
         "messages": list(_ALL_MESSAGES), "key_exprs": everything},
        {"id": "observer", "permission": "allow", "flows": ["ingress"],
         "messages": list(_READ_MESSAGES), "key_exprs": everything},
    ]  # fmt: skip
    for router in routers:
        protocol.check_name(router, "router name")
        if router in credentials.RESERVED or router in uavs:
            raise FleetError(f"a router may not be named {router!r}: that identity is taken")
    members = [credentials.MANAGER, credentials.OBSERVER, *routers, *uavs, *(h for h, _ in hosts)]
    subjects: list[dict[str, Any]] = [
        {"id": "members", "cert_common_names": members},
        {"id": "manager", "cert_common_names": [credentials.MANAGER, *routers]},
        {"id": "observer", "cert_common_names": [credentials.OBSERVER]},
    ]
    policies: list[dict[str, Any]] = [
        {"id": "egress", "rules": ["egress"], "subjects": ["members"]},
        {"id": "manager", "rules": ["manager"], "subjects": ["manager"]},
        {"id": "observer", "rules": ["observer"], "subjects": ["observer"]},
    ]
    speakers = [(uav, [uav]) for uav in uavs]
    for host, group in hosts:
        protocol.check_name(host, "host name")
        if host in credentials.RESERVED or host in uavs or host in routers:
            raise FleetError(f"a host may not be named {host!r}: that identity is taken")
        speakers.append((host, list(group)))
    for name, group in speakers:
        protocol.check_name(name, "UAV id")
        if name in credentials.RESERVED:
            raise FleetError(f"a UAV may not be named {name!r}: that identity is reserved")
        own = f"uav:{name}"
        rules += [
            {"id": f"{own}:put", "permission": "allow", "flows": ["ingress"],
             "messages": ["put"],
             "key_exprs": [k for u in group
                           for k in (f"{prefix}/state/*/*/{u}", f"{prefix}/event/{u}")]
                          # a host's batches of its UAVs' states, under its own name
                          + ([f"{prefix}/batch/*/*/{name}"] if name not in uavs else [])},
            {"id": f"{own}:token", "permission": "allow", "flows": ["ingress"],
             "messages": ["liveliness_token"],
             "key_exprs": [k for u in group
                           for k in (protocol.alive_key(fleet, u), protocol.done_key(fleet, u))]},
            # Its route and last-state requests only under its own id (the manager reads the
            # id from the key); only the manager may answer them (no "reply" here).
            {"id": f"{own}:route", "permission": "allow", "flows": ["ingress"],
             "messages": ["query"],
             "key_exprs": [k for u in group
                           for k in (protocol.route_key(fleet, u), protocol.last_key(fleet, u))]},
        ]  # fmt: skip
        subjects.append({"id": own, "cert_common_names": [name]})
        policies.append(
            {
                "id": own,
                "rules": [f"{own}:put", f"{own}:token", f"{own}:route", "uav-read", "uav-tokens"],
                "subjects": [own],
            }
        )
    rules.append(
        {"id": "uav-read", "permission": "allow", "flows": ["ingress"],
         "messages": ["declare_subscriber", "query"],
         "key_exprs": [f"{prefix}/state/**", f"{prefix}/batch/**"]}
    )  # fmt: skip
    # Who is alive and who has landed for good (a silent neighbour is held by these).
    rules.append(
        {"id": "uav-tokens", "permission": "allow", "flows": ["ingress"],
         "messages": ["declare_liveliness_subscriber", "liveliness_query"],
         "key_exprs": [protocol.alive_wildcard(fleet), protocol.done_wildcard(fleet)]}
    )  # fmt: skip
    return {
        "enabled": True,
        "default_permission": "deny",
        "rules": rules,
        "subjects": subjects,
        "policies": policies,
    }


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
    security: Security | None = None,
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
    security : Security or None
        Mutual TLS with this identity and the fleet's ACL (every endpoint must then be
        ``tls/``). None: plain TCP without authentication, only on loopback addresses.

    Returns
    -------
    zenoh.Config

    Raises
    ------
    FleetError
        If an endpoint is malformed, the lease is not positive, a ``tcp/`` endpoint is used
        with security, a ``tls/`` one without, or a session without security would listen on
        an address other than loopback.
    """
    if mode not in ("router", "peer", "client"):
        raise FleetError(f"unknown Zenoh mode {mode!r} (router, peer or client)")
    if not lease > 0:
        raise FleetError(f"the Zenoh lease must be positive, got {lease} s")
    wanted = "tls" if security is not None else "tcp"
    for endpoint in (*listen, *connect):
        kind, host, _port = split_endpoint(endpoint)
        if kind != wanted:
            raise FleetError(
                f"endpoint {endpoint!r}: the fleet's sessions are "
                + ("mutual TLS: use tls/HOST:PORT" if security else "plain: use tcp/HOST:PORT")
            )
        if security is None and endpoint in listen and not is_loopback(host):
            raise FleetError(
                f"refusing to listen on {endpoint} without TLS: anyone who reaches that "
                "address could join the fleet (use tls/ with the fleet's credentials)"
            )
    lease_ms = max(1, round(lease * 1000))
    use_gossip = (mode != "client") if gossip is None else gossip
    document: dict[str, Any] = {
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
    if security is not None:
        ident = security.identity
        document["transport"]["link"]["tls"] = {
            "root_ca_certificate": str(ident.ca),
            "listen_certificate": str(ident.certificate),
            "listen_private_key": str(ident.key),
            "connect_certificate": str(ident.certificate),
            "connect_private_key": str(ident.key),
            "enable_mtls": True,  # both ends present a certificate of the fleet's CA
        }
        # Every session enforces the rules on what it receives: peers link to each other
        # directly, so checking at the router alone would not do.
        document["access_control"] = acl_config(
            security.fleet, security.uavs, security.routers, security.hosts
        )
    try:
        return zenoh.Config.from_json5(json.dumps(document))
    except zenoh.ZError as error:
        raise FleetError(f"invalid Zenoh configuration: {error}") from error
