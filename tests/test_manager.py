"""The traffic manager as its own process, driven by a hand-made agent written in the test."""

from __future__ import annotations

import json
import os
import select
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
import zenoh

from tests.fleet_support import free_port, wait_no_descendants, write_scenario
from utm.errors import FleetError
from utm.fleet.manager import recorder
from utm.fleet.wire import protocol
from utm.fleet.wire.protocol import Event, FleetStatus, RouteReply, RouteRequest, State
from utm.fleet.wire.zenoh_config import Security, session_config

FLEET = "t"
EPOCH = time.time()
"""Scenario t = 0 of the managers started here: the messages below carry real time stamps,
since the manager refuses states and events from the future (utm.fleet.wire.plausibility)."""


def _now() -> float:
    return time.time() - EPOCH


def _start_manager(scenario: Path, log: Path, port: int) -> subprocess.Popen[str]:
    """A manager process, once it says ``ready`` on its ready pipe (as the runner waits)."""
    ready, theirs = os.pipe()
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "utm.fleet.manager",
            str(scenario),
            "--log",
            str(log),
            "--listen",
            f"tcp/127.0.0.1:{port}",
            "--fleet",
            FLEET,
            "--speedup",
            "1",
            "--epoch",
            repr(EPOCH),
            "--insecure",
            "--ready-fd",
            str(theirs),
        ],
        stderr=subprocess.PIPE,
        text=True,
        pass_fds=(theirs,),
    )
    os.close(theirs)
    try:
        said = b""
        deadline = time.monotonic() + 15
        while said != b"ready\n":
            assert time.monotonic() < deadline, "manager did not become ready"
            readable, _, _ = select.select([ready], [], [], 0.05)
            if readable:
                chunk = os.read(ready, 16)
                assert chunk, proc.stderr.read() if proc.stderr else "the manager exited"
                said += chunk
    finally:
        os.close(ready)
    return proc


def _stop(proc: subprocess.Popen[str]) -> int:
    proc.send_signal(signal.SIGTERM)
    try:
        return proc.wait(timeout=5)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


@pytest.fixture
def manager(tmp_path: Path) -> Iterator[tuple[subprocess.Popen[str], int, Path]]:
    scenario = write_scenario(tmp_path)
    port = free_port()
    log = tmp_path / "fleet.sqlite"
    proc = _start_manager(scenario, log, port)
    try:
        yield proc, port, log
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert wait_no_descendants() == []


def _state(uav: str, seq: int, x: float, y: float, leg: int = 0) -> bytes:
    tube = ("ab", "bc")[leg]
    state = State(
        uav=uav,
        seq=seq,
        t=_now(),
        wall=time.time(),
        p=(x, y),
        v=(1.0, 0.0),
        xi=(x + 0.2, y),
        v_c=(1.0, 0.0),
        l=5.0,
        v_max=1.0,
        leg=leg,
        tube=tube,
        area="tube",
    )
    return protocol.encode(state)


def _event(uav: str, kind: str, leg: int, info: dict | None = None) -> bytes:
    tube = None if leg < 0 else ("ab", "bc")[leg]
    event = Event(uav, kind, _now(), time.time(), leg, tube, (0.0, 0.0), info or {})
    return protocol.encode(event)


def _ask(session: zenoh.Session, request: RouteRequest) -> zenoh.Reply:
    """Query the route service, retrying while its declaration has not reached us yet."""
    deadline = time.monotonic() + 5
    while True:
        replies = list(
            session.get(protocol.route_key(FLEET), payload=protocol.encode(request), timeout=2)
        )
        if replies or time.monotonic() > deadline:
            assert replies, "the route service did not answer"
            return replies[0]
        time.sleep(0.05)


def test_manager_serves_routes_monitors_and_logs(
    manager: tuple[subprocess.Popen[str], int, Path],
) -> None:
    proc, port, log = manager
    endpoint = f"tcp/127.0.0.1:{port}"
    statuses: list[FleetStatus] = []
    with zenoh.open(session_config("peer", connect=[endpoint], listen=["tcp/127.0.0.1:0"])) as s:
        s.declare_subscriber(
            protocol.status_key(FLEET),
            lambda smp: statuses.append(FleetStatus.decode(smp.payload.to_bytes())),
        )
        # Route service: by nodes, by explicit tubes, and two refusals.
        reply = _ask(s, RouteRequest(origin="a", destination="c"))
        assert reply.ok is not None
        route = RouteReply.decode(reply.ok.payload.to_bytes())
        assert [t.id for t in route.tubes] == ["ab", "bc"]
        assert route.length == pytest.approx(16.0)
        reply = _ask(s, RouteRequest(tubes=("ab", "zz")))
        assert reply.err is not None
        error = json.loads(reply.err.payload.to_bytes())
        assert error["error"] == "UnknownNameError" and "zz" in error["message"]
        reply = _ask(s, RouteRequest(tubes=("bc", "ab")))
        assert reply.err is not None
        assert "does not start" in json.loads(reply.err.payload.to_bytes())["message"]

        # Two agents, uav1 and uav2; uav2 will be "killed" (its session closed abruptly).
        other = zenoh.open(session_config("peer", connect=[endpoint], listen=["tcp/127.0.0.1:0"]))
        tok1 = s.liveliness().declare_token(protocol.alive_key(FLEET, "uav1"))
        tok2 = other.liveliness().declare_token(protocol.alive_key(FLEET, "uav2"))
        block = zenoh.CongestionControl.BLOCK
        time.sleep(0.3)
        s.put(
            protocol.event_key(FLEET, "uav1"),
            _event("uav1", "ready", -1, {"route": ["ab", "bc"]}),
            congestion_control=block,
        )
        s.put(
            protocol.event_key(FLEET, "uav1"),
            _event("uav1", "departed", 0),
            congestion_control=block,
        )
        # uav1 enters the band (conforming), leaves it (nonconforming), and meets uav2.
        for i, (x, y) in enumerate([(1.0, 0.0), (2.0, 0.0), (3.0, 1.45), (4.0, 0.0)]):
            s.put(
                protocol.state_key(FLEET, (0, 0), "uav1"),
                _state("uav1", i, x, y),
                congestion_control=block,
            )
            other.put(
                protocol.state_key(FLEET, (0, 0), "uav2"),
                _state("uav2", i, x + 0.3, 0.0),
                congestion_control=block,
            )
            time.sleep(0.15)
        time.sleep(0.3)
        killed_at = time.time()
        other.close()  # like a killed process: its links close, its token vanishes
        del tok2
        time.sleep(0.5)
        s.put(
            protocol.event_key(FLEET, "uav1"),
            _event("uav1", "completed", 1),
            congestion_control=block,
        )
        time.sleep(0.2)
        tok1.undeclare()
        time.sleep(1.5)
    assert _stop(proc) == 0

    db = recorder.connect(log, readonly=True)
    events = recorder.read_events(db)
    states = list(recorder.iter_states(db))
    meta = recorder.read_meta(db)
    db.close()
    kinds = [e.kind for e in events]
    assert kinds[0] == "manager_start" and kinds[-1] == "manager_stop"
    assert kinds.count("route_served") == 1 and kinds.count("route_refused") == 2
    assert len(states) == 8
    assert {s.uav for s in states} == {"uav1", "uav2"}
    lost = [e for e in events if e.kind == "agent_lost"]
    assert [e.uav for e in lost] == ["uav2"]
    # Noticed within one second of the session's death.
    assert lost[0].wall - killed_at < 1.0
    # uav1 completed, so its vanishing is not a loss.
    assert any(e.kind == "completed" and e.uav == "uav1" for e in events)
    assert any(e.kind == "conformance_lost" and e.uav == "uav1" for e in events)
    assert any(e.kind == "conformance_regained" and e.uav == "uav1" for e in events)
    conflict = next(e for e in events if e.kind == "conflict_start")
    assert conflict.detail is not None and conflict.detail["uavs"] == ["uav1", "uav2"]
    assert meta["n_uav"] == 3 and meta["fleet"] == FLEET
    assert statuses, "no status message was received"
    last = statuses[-1]
    assert (last.completed, last.lost, last.n_uav) == (1, 1, 3)
    assert max(s.conflicts_total for s in statuses) >= 1


def test_port_in_use_is_a_clear_error(tmp_path: Path) -> None:
    import socket

    scenario = write_scenario(tmp_path)
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        result = subprocess.run(
            [
                sys.executable,
                "-m",
                "utm.fleet.manager",
                str(scenario),
                "--log",
                str(tmp_path / "log.sqlite"),
                "--listen",
                f"tcp/127.0.0.1:{port}",
                "--insecure",
            ],
            capture_output=True,
            text=True,
            timeout=30,
        )
    assert result.returncode == 1
    assert f"cannot listen on tcp/127.0.0.1:{port}: port in use" in result.stderr
    assert "Traceback" not in result.stderr


def test_utm_serve_stops_cleanly_on_sigterm(tmp_path: Path) -> None:
    scenario = write_scenario(tmp_path)
    port = free_port()
    log = tmp_path / "serve.sqlite"
    utm = str(Path(sys.executable).with_name("utm"))
    args = [utm, "serve", str(scenario), "--log", str(log), "--listen", f"tls/127.0.0.1:{port}"]
    for _ in range(2):  # twice on the same log: a clean stop leaves no outage behind
        proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            deadline = time.monotonic() + 20
            while True:
                try:
                    # serve created the fleet's credentials beside the log; watch as observer
                    observer = Security.load(tmp_path / "credentials", "observer")
                    conf = session_config(
                        "client", connect=[f"tls/127.0.0.1:{port}"], security=observer
                    )
                    with zenoh.open(conf):
                        break
                except (zenoh.ZError, FleetError):  # not listening, or no credentials yet
                    assert proc.poll() is None, proc.stderr.read() if proc.stderr else ""
                    assert time.monotonic() < deadline
                    time.sleep(0.1)
        finally:
            code = _stop(proc)
        assert code == 0
    db = recorder.connect(log, readonly=True)
    kinds = [e.kind for e in recorder.read_events(db)]
    db.close()
    assert kinds == ["manager_start", "manager_stop"] * 2
    assert wait_no_descendants() == []


def test_hostile_messages_are_rejected_logged_and_survived(
    manager: tuple[subprocess.Popen[str], int, Path],
) -> None:
    """Issue 12's crashes: none of these may end the manager or its log writer."""
    proc, port, log = manager
    endpoint = f"tcp/127.0.0.1:{port}"
    good = json.loads(_state("uav1", 0, 1.0, 0.0))
    key = protocol.state_key(FLEET, (0, 0), "uav1")
    hostile = {
        "future": json.dumps(good | {"t": _now() + 1e6}),
        "huge xi": json.dumps(good | {"xi": [1e308, 0.0], "p": [1e308, 0.0]}),
        "seq 2**63": json.dumps(good | {"seq": 2**63}),
        "10**400": json.dumps(good | {"t": 10**400}),
        "nested": "[" * 20_000 + "]" * 20_000,
        "1 MB name": json.dumps(good | {"uav": "u" * 1_000_000}),
        "forged sender": json.dumps(good | {"uav": "uav2"}),
        "too fast": json.dumps(good | {"v": [50.0, 0.0], "xi": [11.0, 0.0]}),
    }
    block = zenoh.CongestionControl.BLOCK
    with zenoh.open(session_config("peer", connect=[endpoint], listen=["tcp/127.0.0.1:0"])) as s:
        time.sleep(0.5)  # routes to the manager's subscribers
        for payload in hostile.values():
            s.put(key, payload, congestion_control=block)
        s.put(protocol.event_key(FLEET, "uav1"), "[" * 20_000, congestion_control=block)
        s.put(
            protocol.event_key(FLEET, "uav1"),
            json.dumps(json.loads(_event("uav1", "completed", 1)) | {"t": _now() + 1e6}),
            congestion_control=block,
        )
        time.sleep(0.5)
        assert proc.poll() is None, "the manager died"
        s.put(key, _state("uav1", 1, 1.5, 0.0), congestion_control=block)
        time.sleep(0.8)
    assert _stop(proc) == 0
    db = recorder.connect(log, readonly=True)
    states = list(recorder.iter_states(db))
    events = recorder.read_events(db)
    meta = recorder.read_meta(db)
    db.close()
    assert [(s.uav, s.seq) for s in states] == [("uav1", 1)]  # the writer lived on
    rejected = [e.detail["reason"] for e in events if e.kind == "message_rejected" and e.detail]
    assert len(rejected) == len(hostile) + 2
    assert "time stamp in the future" in rejected
    assert "position outside the airspace" in rejected
    assert "speed above the fleet's v_max" in rejected
    assert any("nested too deeply" in r for r in rejected)
    assert not any(e.kind == "completed" for e in events)
    assert meta["manager_received"]["callback_errors"] == 0
    assert sum(meta["manager_rejected"].values()) == len(hostile) + 2


def test_a_uav_flying_a_tube_it_was_not_served_is_flagged(
    manager: tuple[subprocess.Popen[str], int, Path],
) -> None:
    proc, port, log = manager
    endpoint = f"tcp/127.0.0.1:{port}"
    block = zenoh.CongestionControl.BLOCK
    with zenoh.open(session_config("peer", connect=[endpoint], listen=["tcp/127.0.0.1:0"])) as s:
        reply = _ask(s, RouteRequest(tubes=("ab",), uav="uav1"))
        assert reply.ok is not None
        time.sleep(0.3)
        key = protocol.state_key(FLEET, (0, 0), "uav1")
        s.put(key, _state("uav1", 0, 1.0, 0.0, leg=0), congestion_control=block)  # on "ab"
        for seq in (1, 2):  # on "bc", never served to uav1: flagged once
            s.put(key, _state("uav1", seq, 9.0, 0.0, leg=1), congestion_control=block)
        time.sleep(0.6)
    assert _stop(proc) == 0
    db = recorder.connect(log, readonly=True)
    mismatches = [e for e in recorder.read_events(db) if e.kind == "route_mismatch"]
    db.close()
    assert len(mismatches) == 1
    (m,) = mismatches
    assert m.uav == "uav1" and m.detail == {"tube": "bc", "served": ["ab"], "leg": 1}
