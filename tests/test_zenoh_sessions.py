"""Session configurations, and the Zenoh 1.10 behaviour docs/protocol.md relies on.

Real sessions on 127.0.0.1, multicast scouting off, random free ports; every session closed.
"""

from __future__ import annotations

import json
import socket
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import ExitStack
from pathlib import Path

import pytest
import zenoh

from utm.errors import FleetError
from utm.fleet.wire import credentials
from utm.fleet.wire.zenoh_config import Security, session_config


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_until(predicate: Callable[[], bool], timeout: float) -> bool:
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return True
        time.sleep(0.02)
    return predicate()


@pytest.fixture
def sessions() -> Iterator[ExitStack]:
    with ExitStack() as stack:
        yield stack


def test_config_fields() -> None:
    conf = session_config("peer", listen=["tcp/127.0.0.1:0"], connect=["tcp/127.0.0.1:7447"])
    scouting = json.loads(conf.get_json("scouting"))
    assert scouting["multicast"]["enabled"] is False
    assert scouting["delay"] == 0
    assert scouting["gossip"]["enabled"] is True
    assert json.loads(conf.get_json("transport/link/tx/lease")) == 1000
    assert json.loads(conf.get_json("listen/endpoints")) == ["tcp/127.0.0.1:0"]
    client = session_config("client", connect=["tcp/127.0.0.1:7447"], lease=2.5)
    assert json.loads(client.get_json("scouting/gossip/enabled")) is False
    assert json.loads(client.get_json("transport/link/tx/lease")) == 2500
    router = session_config("router", listen=["tcp/127.0.0.1:7447"])
    assert json.loads(router.get_json("scouting/gossip/enabled")) is True


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mode": "broker"}, "unknown Zenoh mode"),
        ({"mode": "peer", "lease": 0.0}, "lease must be positive"),
        ({"mode": "peer", "connect": ["127.0.0.1:7447"]}, "malformed Zenoh endpoint"),
        ({"mode": "router", "listen": ["tcp/127.0.0.1:99999"]}, "outside 0..65535"),
        ({"mode": "router", "listen": ["tcp/0.0.0.0:7447"]}, "refusing to listen .* without TLS"),
        ({"mode": "router", "listen": ["tcp/10.1.2.3:7447"]}, "refusing to listen .* without TLS"),
        ({"mode": "client", "connect": ["tls/127.0.0.1:7447"]}, "plain: use tcp/"),
    ],
)
def test_bad_config_is_a_fleet_error(kwargs: dict, message: str) -> None:
    with pytest.raises(FleetError, match=message):
        session_config(**kwargs)


def test_secure_config_has_mutual_tls_and_deny_by_default_acl(tmp_path: Path) -> None:
    credentials.create_fleet(tmp_path, "f", ["uav1", "uav2"])
    assert not (tmp_path / "ca.key").exists()  # nobody can mint more identities
    assert (tmp_path / "uav1.key").stat().st_mode & 0o077 == 0
    assert credentials.common_name(tmp_path / "uav2.pem") == "uav2"
    security = Security.load(tmp_path, "uav1", "f")
    assert security.uavs == ("uav1", "uav2")
    conf = session_config(
        "peer", listen=["tls/127.0.0.1:0"], connect=["tls/127.0.0.1:7447"], security=security
    )
    tls = json.loads(conf.get_json("transport/link/tls"))
    assert tls["enable_mtls"] is True and tls["connect_certificate"].endswith("uav1.pem")
    acl = json.loads(conf.get_json("access_control"))
    assert acl["enabled"] is True and acl["default_permission"] == "deny"
    puts = {r["id"]: r["key_exprs"] for r in acl["rules"] if r["messages"] == ["put"]}
    assert puts["uav:uav2:put"] == ["utm/f/state/*/*/uav2", "utm/f/event/uav2"]
    with pytest.raises(FleetError, match="mutual TLS: use tls/"):
        session_config("client", connect=["tcp/127.0.0.1:7447"], security=security)
    with pytest.raises(FleetError, match="fleet 'f'"):
        Security.load(tmp_path, "uav1", "other")
    with pytest.raises(FleetError, match="reserved"):
        credentials.create_fleet(tmp_path / "x", "f", ["manager"])


def test_opening_does_not_wait_for_scouting(sessions: ExitStack) -> None:
    """Scouting delay 0 and multicast off: ``zenoh.open`` does not wait the default 0.5 s for
    peers to answer a scout, and no session goes looking beyond its configured endpoints."""
    for mode in ("peer", "client", "router"):
        listen = [] if mode == "client" else ["tcp/127.0.0.1:0"]
        conf = session_config(mode, listen=listen, connect=["tcp/127.0.0.1:7447"])
        scouting = json.loads(conf.get_json("scouting"))
        assert scouting["delay"] == 0, mode
        assert scouting["multicast"]["enabled"] is False, mode
    sessions.enter_context(zenoh.open(session_config("peer", listen=["tcp/127.0.0.1:0"])))


def test_peers_keep_hearing_each_other_while_the_router_is_down(sessions: ExitStack) -> None:
    """Why agents are peers (docs/protocol.md, "Sessions"): a manager outage does not cut
    neighbours off, and peers find the restarted router by themselves."""
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    router = zenoh.open(session_config("router", listen=[endpoint]))
    peer = session_config("peer", listen=["tcp/127.0.0.1:0"], connect=[endpoint])
    a = sessions.enter_context(zenoh.open(peer))
    b = sessions.enter_context(zenoh.open(peer))
    token = a.liveliness().declare_token("test/alive/a")
    got: list[str] = []
    lock = threading.Lock()

    def on_sample(sample: zenoh.Sample) -> None:
        with lock:
            got.append(sample.payload.to_string())

    b.declare_subscriber("test/data", on_sample)
    pub = a.declare_publisher("test/data", congestion_control=zenoh.CongestionControl.BLOCK)
    try:
        assert wait_until(lambda: len(list(a.info.peers_zid())) == 1, 3.0), "no direct link"
        assert wait_until(lambda: bool(getattr(pub.matching_status, "matching", False)), 3.0)

        def burst(tag: str) -> int:
            for i in range(20):
                pub.put(f"{tag}{i}")
            wait_until(lambda: sum(g.startswith(tag) for g in got) == 20, 1.0)
            with lock:
                return sum(g.startswith(tag) for g in got)

        assert burst("up") == 20
        router.close()
        assert burst("down") == 20  # the direct peer link carries on without the router
        router = zenoh.open(session_config("router", listen=[endpoint]))
        seen: list[str] = []
        watcher = router.liveliness().declare_subscriber(
            "test/alive/*", lambda s: seen.append(str(s.key_expr)), history=True
        )
        assert wait_until(lambda: "test/alive/a" in seen, 5.0), "peer did not reconnect"
        watcher.undeclare()
    finally:
        token.undeclare()
        router.close()


def test_router_forwards_peer_publications_to_a_client(sessions: ExitStack) -> None:
    """An outside observer (a client of the manager's router) hears what agents publish."""
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    sessions.enter_context(zenoh.open(session_config("router", listen=[endpoint])))
    peer = sessions.enter_context(
        zenoh.open(session_config("peer", listen=["tcp/127.0.0.1:0"], connect=[endpoint]))
    )
    observer = sessions.enter_context(zenoh.open(session_config("client", connect=[endpoint])))
    got: list[str] = []
    observer.declare_subscriber("utm/x/state/**", lambda s: got.append(str(s.key_expr)))
    pub = peer.declare_publisher(
        "utm/x/state/1/2", congestion_control=zenoh.CongestionControl.BLOCK
    )
    assert wait_until(lambda: bool(getattr(pub.matching_status, "matching", False)), 3.0)
    pub.put(b"{}")
    assert wait_until(lambda: got == ["utm/x/state/1/2"], 2.0)
