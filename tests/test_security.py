"""Attacks on a fleet's message bus, written with plain eclipse-zenoh calls (issue 12).

The fleet side (a manager's router and two agents' peers, all in this process) is built the
way the fleet builds it: :mod:`utm.fleet.wire.credentials` and
:func:`utm.fleet.wire.zenoh_config.session_config`. Every attacker below is a bare ``zenoh.Config``
written from docs/protocol.md, with nothing of utm in it: no credentials at all, its own CA,
a stolen agent's certificate, or the read-only observer's.
"""

from __future__ import annotations

import contextlib
import json
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
import zenoh

from tests.fleet_support import free_port
from utm.fleet.wire import credentials
from utm.fleet.wire.zenoh_config import Security, session_config

FLEET = "sec"
UAVS = ("uav1", "uav2")


class Inbox:
    """Keys (and payloads) a session received, thread-safe."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self.items: list[tuple[str, bytes]] = []

    def __call__(self, sample: zenoh.Sample) -> None:
        with self._lock:
            self.items.append((str(sample.key_expr), sample.payload.to_bytes()))

    def payloads(self) -> list[bytes]:
        with self._lock:
            return [p for _, p in self.items]


def wait_until(predicate: Callable[[], bool], timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.02)
    return True


def tls_json5(
    mode: str,
    *,
    connect: str | None = None,
    listen: str | None = None,
    ca: Path | None = None,
    cert: Path | None = None,
    key: Path | None = None,
) -> zenoh.Config:
    """A stock Zenoh configuration, as an outsider writes it (docs/protocol.md)."""
    tls: dict[str, object] = {}
    if ca is not None:
        tls["root_ca_certificate"] = str(ca)
    if cert is not None and key is not None:
        tls.update(
            connect_certificate=str(cert),
            connect_private_key=str(key),
            listen_certificate=str(cert),
            listen_private_key=str(key),
            enable_mtls=True,
        )
    doc = {
        "mode": mode,
        "connect": {"endpoints": [connect] if connect else []},
        "listen": {"endpoints": [listen] if listen else []},
        "scouting": {"multicast": {"enabled": False}, "delay": 0,
                     "gossip": {"enabled": mode == "peer"}},
        "transport": {"link": {"tls": tls}},
    }  # fmt: skip
    return zenoh.Config.from_json5(json.dumps(doc))


class Fleet:
    """A router as ``manager`` and two peers as ``uav1`` and ``uav2``, each subscribed to
    ``utm/sec/**`` (the router also to liveliness), with their own credentials."""

    def __init__(self, directory: Path, stack: contextlib.ExitStack) -> None:
        self.dir = directory
        credentials.create_fleet(directory, FLEET, UAVS)
        self.port = free_port()
        self.endpoint = f"tls/127.0.0.1:{self.port}"
        self.uav2_port = free_port()
        self.uav2_endpoint = f"tls/127.0.0.1:{self.uav2_port}"

        def security(name: str) -> Security:
            return Security.load(directory, name, FLEET)

        self.router = stack.enter_context(
            zenoh.open(
                session_config("router", listen=[self.endpoint], security=security("manager"))
            )
        )
        self.inbox = {"manager": Inbox(), "uav1": Inbox(), "uav2": Inbox()}
        self.alive: list[tuple[str, str]] = []
        self.router.declare_subscriber(f"utm/{FLEET}/**", self.inbox["manager"])
        self.router.liveliness().declare_subscriber(
            f"utm/{FLEET}/alive/*", lambda s: self.alive.append((str(s.key_expr), str(s.kind)))
        )
        for key in (f"utm/{FLEET}/route", f"utm/{FLEET}/route/*"):
            self.router.declare_queryable(key, lambda q: q.reply(q.key_expr, b'{"from":"manager"}'))
        self.peers = {}
        for name, listen in (("uav1", "tls/127.0.0.1:0"), ("uav2", self.uav2_endpoint)):
            conf = session_config(
                "peer", listen=[listen], connect=[self.endpoint], security=security(name)
            )
            peer = stack.enter_context(zenoh.open(conf))
            peer.declare_subscriber(f"utm/{FLEET}/**", self.inbox[name])
            self.peers[name] = peer
        # The peers learn of each other through the router's gossip and link directly.
        assert wait_until(lambda: len(list(self.peers["uav2"].info.peers_zid())) >= 1, 5.0)

    def identity(self, name: str) -> credentials.Identity:
        return credentials.identity(self.dir, name)


@pytest.fixture
def fleet(tmp_path: Path) -> Iterator[Fleet]:
    with contextlib.ExitStack() as stack:
        yield Fleet(tmp_path / "credentials", stack)


def open_rogue(config: zenoh.Config) -> zenoh.Session | None:
    """The attacker's session, or None if Zenoh refused to open it."""
    try:
        return zenoh.open(config)
    except zenoh.ZError:
        return None


def route_answers(session: zenoh.Session, uav: str | None = None) -> list[bytes]:
    """Every answer to a route query, on ``route/<uav>`` or the plain ``route`` key (no
    consolidation, which would keep one per key and could hide a rogue's)."""
    key = f"utm/{FLEET}/route" + ("" if uav is None else f"/{uav}")
    replies = session.get(key, timeout=2, consolidation=zenoh.ConsolidationMode.NONE)
    return [r.ok.payload.to_bytes() for r in replies if r.ok is not None]


def handshake(session: zenoh.Session, key: str, inbox: Inbox, tag: bytes) -> None:
    """Put ``tag`` on ``key`` until ``inbox`` has it: routes exist after that."""
    assert wait_until(lambda: session.put(key, tag) is None and tag in inbox.payloads(), 5.0), (
        f"{tag!r} never arrived"
    )


# -- without credentials -------------------------------------------------------------------


def test_a_plain_tcp_client_cannot_open_a_session(fleet: Fleet) -> None:
    conf = zenoh.Config.from_json5(
        json.dumps({"mode": "client", "connect": {"endpoints": [f"tcp/127.0.0.1:{fleet.port}"]},
                    "scouting": {"multicast": {"enabled": False}, "delay": 0}})
    )  # fmt: skip
    assert open_rogue(conf) is None


def test_a_tls_client_without_a_certificate_is_refused(fleet: Fleet) -> None:
    # It even trusts the fleet's CA (ca.pem is public): mutual TLS still wants its certificate.
    conf = tls_json5("client", connect=fleet.endpoint, ca=fleet.identity("manager").ca)
    assert open_rogue(conf) is None


def test_a_certificate_of_another_ca_is_refused(fleet: Fleet, tmp_path: Path) -> None:
    # A CA of the attacker's own, issuing "uav1" and "manager": names alone prove nothing.
    own = tmp_path / "rogue"
    credentials.create_fleet(own, FLEET, UAVS)
    for name in ("uav1", "manager"):
        ident = credentials.identity(own, name)
        for mode, endpoint in (("client", fleet.endpoint), ("peer", fleet.uav2_endpoint)):
            conf = tls_json5(
                mode,
                connect=endpoint,
                ca=fleet.identity("manager").ca,
                cert=ident.certificate,
                key=ident.key,
            )
            session = open_rogue(conf)
            if session is not None:  # a peer opens without any link; then it reaches no one
                with session:
                    session.put(f"utm/{FLEET}/state/0/0/{name}", b"rogue")
                    time.sleep(0.5)
                    assert list(session.info.routers_zid()) == []
                    assert list(session.info.peers_zid()) == []
    time.sleep(0.2)
    assert all(b"rogue" not in inbox.payloads() for inbox in fleet.inbox.values())


# -- with a stolen agent's certificate -----------------------------------------------------


def stolen(fleet: Fleet, name: str, endpoint: str, mode: str = "client") -> zenoh.Session:
    ident = fleet.identity(name)
    conf = tls_json5(mode, connect=endpoint, ca=ident.ca, cert=ident.certificate, key=ident.key)
    session = open_rogue(conf)
    assert session is not None, "a valid certificate must open a session"
    return session


@pytest.mark.parametrize("where", ["router", "peer"])
def test_a_stolen_agent_certificate_speaks_only_as_that_agent(fleet: Fleet, where: str) -> None:
    # "peer": the thief links straight to uav2's own listener, bypassing the router, so it is
    # uav2's session that must enforce the rules.
    endpoint = fleet.endpoint if where == "router" else fleet.uav2_endpoint
    mode = "client" if where == "router" else "peer"
    with stolen(fleet, "uav1", endpoint, mode) as rogue:
        victim = fleet.inbox["uav2"] if where == "peer" else fleet.inbox["manager"]
        forged = {
            f"utm/{FLEET}/state/0/0/uav2": b"forged state",
            f"utm/{FLEET}/event/uav2": b"forged event",
            f"utm/{FLEET}/status": b"forged status",
            f"utm/{FLEET}/state/0/0": b"forged cell",
            f"utm/{FLEET}/alive/uav2": b"forged alive",
        }
        for key, payload in forged.items():
            rogue.put(key, payload)
        # What it may do as uav1 arrives (so the forgeries had their routes too).
        handshake(rogue, f"utm/{FLEET}/state/0/0/uav1", victim, b"own state")
        for key, payload in forged.items():
            rogue.put(key, payload)
        rogue.put(f"utm/{FLEET}/event/uav1", b"own event")
        assert wait_until(lambda: b"own event" in victim.payloads(), 3.0)
        time.sleep(0.3)
        for inbox in fleet.inbox.values():
            assert not set(forged.values()) & set(inbox.payloads())


def test_a_stolen_certificate_cannot_fake_another_agents_liveliness(fleet: Fleet) -> None:
    with stolen(fleet, "uav1", fleet.endpoint) as rogue:
        rogue.liveliness().declare_token(f"utm/{FLEET}/alive/uav1")
        assert wait_until(lambda: any(k.endswith("/uav1") for k, _ in fleet.alive), 3.0)
        rogue.liveliness().declare_token(f"utm/{FLEET}/alive/uav2")
        time.sleep(0.5)
    assert not any(k.endswith("/uav2") for k, _ in fleet.alive)


def test_a_stolen_certificate_cannot_fake_another_agents_landing(fleet: Fleet) -> None:
    # done/<uav>: "landed for good", after which its neighbours stop holding it. A forged one
    # would make them forget a hung UAV that is still there.
    done: list[str] = []
    fleet.router.liveliness().declare_subscriber(
        f"utm/{FLEET}/done/*", lambda s: done.append(str(s.key_expr))
    )
    with stolen(fleet, "uav1", fleet.endpoint) as rogue:
        watched: list[str] = []  # an agent may watch everyone's tokens
        rogue.liveliness().declare_subscriber(
            f"utm/{FLEET}/done/*", lambda s: watched.append(str(s.key_expr))
        )
        rogue.liveliness().declare_token(f"utm/{FLEET}/done/uav1")
        assert wait_until(lambda: f"utm/{FLEET}/done/uav1" in done, 3.0)
        rogue.liveliness().declare_token(f"utm/{FLEET}/done/uav2")
        time.sleep(0.5)
        assert f"utm/{FLEET}/done/uav2" not in done
        fleet.peers["uav2"].liveliness().declare_token(f"utm/{FLEET}/done/uav2")
        assert wait_until(lambda: f"utm/{FLEET}/done/uav2" in watched, 3.0)


def last_answers(session: zenoh.Session, uav: str) -> list[bytes]:
    """Every answer to a last-state query on ``last/<uav>`` (no consolidation)."""
    replies = session.get(
        f"utm/{FLEET}/last/{uav}",
        payload=b'{"centre":[0,0],"radius":null}',
        timeout=2,
        consolidation=zenoh.ConsolidationMode.NONE,
        allowed_destination=zenoh.Locality.REMOTE,  # not the asker's own queryable
    )
    return [r.ok.payload.to_bytes() for r in replies if r.ok is not None]


def test_only_the_manager_answers_last_state_queries(fleet: Fleet) -> None:
    # A forged answer could add phantom obstacles (or, had it been believed, hide one): the
    # ACL lets only the manager answer, and each UAV ask only in its own name.
    fleet.router.declare_queryable(
        f"utm/{FLEET}/last/*", lambda q: q.reply(q.key_expr, b'{"states":[]}')
    )
    with stolen(fleet, "uav1", fleet.endpoint) as rogue:
        fake = b'{"states":[],"from":"rogue"}'
        rogue.declare_queryable(f"utm/{FLEET}/last/*", lambda q: q.reply(q.key_expr, fake))
        time.sleep(0.5)
        for _ in range(3):
            assert last_answers(fleet.peers["uav2"], "uav2") == [b'{"states":[]}']
        assert last_answers(rogue, "uav1") == [b'{"states":[]}']
        assert last_answers(rogue, "uav2") == []


def test_a_stolen_certificate_cannot_answer_route_queries(fleet: Fleet) -> None:
    with stolen(fleet, "uav1", fleet.endpoint) as rogue:
        for key in (f"utm/{FLEET}/route", f"utm/{FLEET}/route/*"):
            rogue.declare_queryable(key, lambda q: q.reply(q.key_expr, b'{"from":"rogue"}'))
        time.sleep(0.5)
        for _ in range(3):
            assert route_answers(fleet.peers["uav2"], "uav2") == [b'{"from":"manager"}']


def test_a_stolen_certificate_asks_for_routes_only_in_its_own_name(fleet: Fleet) -> None:
    # The route key carries the UAV id and the ACL lets uav1's certificate query only its
    # own: the manager reads who asks from the key, so a request cannot claim another UAV.
    with stolen(fleet, "uav1", fleet.endpoint) as rogue:
        assert route_answers(rogue, "uav1") == [b'{"from":"manager"}']
        assert route_answers(rogue, "uav2") == []
        assert route_answers(rogue) == []  # the plain key is for observers only
        assert route_answers(rogue, "*") == []


# -- the observer ----------------------------------------------------------------------------


def test_the_observer_watches_but_cannot_write(fleet: Fleet) -> None:
    with stolen(fleet, "observer", fleet.endpoint) as observer:
        seen = Inbox()
        observer.declare_subscriber(f"utm/{FLEET}/**", seen)
        uav1 = fleet.peers["uav1"]
        assert wait_until(
            lambda: (
                uav1.put(f"utm/{FLEET}/state/0/0/uav1", b"real") is None
                and b"real" in seen.payloads()
            ),
            5.0,
        )
        assert len(route_answers(observer)) == 1  # it may ask
        observer.declare_queryable(f"utm/{FLEET}/route", lambda q: q.reply(q.key_expr, b"obs"))
        for key in (f"utm/{FLEET}/state/0/0/uav1", f"utm/{FLEET}/status"):
            observer.put(key, b"observer put")
        observer.liveliness().declare_token(f"utm/{FLEET}/alive/uav1")
        time.sleep(0.5)
        for inbox in fleet.inbox.values():
            assert b"observer put" not in inbox.payloads()
        assert route_answers(uav1, "uav1") == [b'{"from":"manager"}']
        assert fleet.alive == []


def test_peers_keep_enforcing_after_the_router_is_gone(fleet: Fleet) -> None:
    with stolen(fleet, "uav1", fleet.uav2_endpoint, mode="peer") as rogue:
        handshake(rogue, f"utm/{FLEET}/state/0/0/uav1", fleet.inbox["uav2"], b"before")
        fleet.router.close()
        time.sleep(0.3)
        rogue.put(f"utm/{FLEET}/state/0/0/uav2", b"forged after")
        handshake(rogue, f"utm/{FLEET}/state/0/0/uav1", fleet.inbox["uav2"], b"after")
        time.sleep(0.3)
        assert b"forged after" not in fleet.inbox["uav2"].payloads()


# -- against a real run ----------------------------------------------------------------------


def test_attacks_with_a_stolen_certificate_leave_a_real_run_intact(tmp_path: Path) -> None:
    """Issue 12's attacks, as a thief of uav1's key would make them against `utm run`: the
    phantom wall (future-dated states across the tube), a flood, values that crashed the
    manager and the log, forged states, events, status and tokens of other UAVs, a rogue
    route service. The run still ends as it would have, and the log shows the refusals."""
    import subprocess
    import sys

    from tests.fleet_support import wait_no_descendants, write_scenario
    from utm.fleet.manager import recorder

    scenario = write_scenario(tmp_path)
    port = free_port()
    out = tmp_path / "out"
    utm = str(Path(sys.executable).with_name("utm"))
    run = subprocess.Popen(
        [utm, "run", str(scenario), "--out", str(out), "--speedup", "4",
         "--listen", f"tls/127.0.0.1:{port}", "--no-figures"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    seen = Inbox()
    try:
        creds = out / "credentials"
        assert wait_until(lambda: (creds / "fleet.json").exists() or run.poll() is not None, 30)
        ident = credentials.identity(creds, "uav1")
        conf = tls_json5("peer", connect=f"tls/127.0.0.1:{port}", listen="tls/127.0.0.1:0",
                         ca=ident.ca, cert=ident.certificate, key=ident.key)  # fmt: skip
        with zenoh.open(conf) as thief:
            thief.declare_subscriber("utm/utm/state/**", seen)
            assert wait_until(lambda: len(seen.payloads()) > 20 or run.poll() is not None, 60)
            assert run.poll() is None, run.stderr.read() if run.stderr else ""
            thief.declare_queryable("utm/utm/route", lambda q: q.reply(q.key_expr, b"{}"))
            thief.liveliness().declare_token("utm/utm/alive/uav3")

            def uav1_flies() -> bool:
                return any(json.loads(p)["uav"] == "uav1" for p in seen.payloads())

            assert wait_until(lambda: uav1_flies() or run.poll() is not None, 60)
            heard = [json.loads(p) for p in seen.payloads()]  # real states only, so far
            now = max(s["t"] for s in heard)
            own_latest = max((s for s in heard if s["uav"] == "uav1"), key=lambda s: s["t"])
            real = json.loads(seen.payloads()[-1])
            own = "utm/utm/state/0/0/uav1"
            wall = [  # five plausible-looking states across the tube, far in the future
                json.dumps(real | {"uav": "uav1", "t": now + 1e4, "p": [4.0, y],
                                   "xi": [4.0, y], "v": [0, 0], "v_c": [0, 0]})
                for y in (-1.0, -0.5, 0.0, 0.5, 1.0)
            ]  # fmt: skip
            crashers = [
                json.dumps(real | {"uav": "uav1", "xi": [1e308, 0.0]}),
                json.dumps(real | {"uav": "uav1", "seq": 2**63}),
                json.dumps(real | {"uav": "uav1", "t": 10**400}),
                "[" * 20_000 + "]" * 20_000,
            ]
            block = zenoh.CongestionControl.BLOCK
            for _ in range(300):  # a flood of 1,500 phantom states
                for payload in wall:
                    thief.put(own, payload)
            time.sleep(1.0)  # the flood spent uav1's budget: let it refill, so these are read
            for payload in crashers:
                thief.put(own, payload, congestion_control=block)
            thief.put("utm/utm/state/0/0/uav2", wall[0], congestion_control=block)
            fake_done = {"uav": "uav2", "kind": "completed", "t": now, "wall": time.time(),
                         "leg": 1, "tube": "bc", "p": [16.0, 0.0], "info": {}}  # fmt: skip
            thief.put("utm/utm/event/uav2", json.dumps(fake_done), congestion_control=block)
            thief.put("utm/utm/status", b'{"completed": 3}', congestion_control=block)
            # A flood of PLAUSIBLE states as its own UAV (uav1's latest, as it was): 10,000
            # in about 3 s; each receiver's per-sender budget cuts them to uav1's own rate.
            flood = json.dumps(own_latest)
            for k in range(10_000):
                thief.put(own, flood)
                if k % 1000 == 999:
                    time.sleep(0.3)
            # Route requests: another UAV's key is closed to uav1's certificate, and on its
            # own key a request in another's name is refused by the manager.
            other = thief.get("utm/utm/route/uav2", payload=b'{"tubes": ["ab"]}', timeout=2)
            assert [r for r in other] == []
            claim = b'{"tubes": ["ab"], "uav": "uav2"}'
            answers = list(thief.get("utm/utm/route/uav1", payload=claim, timeout=5))
            assert len(answers) == 1 and answers[0].err is not None
            assert b"names another UAV" in answers[0].err.payload.to_bytes()
            code = run.wait(timeout=120)
    finally:
        if run.poll() is None:
            run.kill()
            run.wait()
    assert code == 0, run.stderr.read() if run.stderr else ""
    assert wait_no_descendants() == []
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["completed"] == 3 and metrics["separation_violations"] == 0
    assert metrics["n_lost"] == 0 and metrics["tube_violations"] == 0
    db = recorder.connect(out / "fleet.sqlite", readonly=True)
    events = recorder.read_events(db)
    meta = recorder.read_meta(db)
    db.close()
    reasons = {e.detail["reason"] for e in events if e.kind == "message_rejected" and e.detail}
    assert "time stamp in the future" in reasons
    assert "rate limit" in reasons
    assert any(r.startswith("malformed") for r in reasons)
    assert meta["manager_received"]["callback_errors"] == 0
    # uav2's completion is its own, not the thief's (sent before uav2 could have finished).
    done = [e for e in events if e.kind == "completed" and e.uav == "uav2"]
    assert len(done) == 1 and done[0].t is not None and done[0].t > now + 1.0
    # The agents near the wall refused it and said so.
    rejected = [e.detail["info"] for e in events if e.kind == "rejected" and e.detail]
    assert {i["sender"] for i in rejected} == {"uav1"}
    assert {"time stamp in the future", "rate limit"} <= {i["reason"] for i in rejected}
    refused = [e for e in events if e.kind == "route_refused" and e.detail]
    assert any("names another UAV" in e.detail["message"] for e in refused)
