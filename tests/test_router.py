"""Routers apart from the manager (``utm router``, ``utm run --routers N``): real router
processes on 127.0.0.1 with the fleet's mutual TLS and access-control rules."""

from __future__ import annotations

import json
import sqlite3
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
import zenoh
from typer.testing import CliRunner

from tests.fleet_support import free_port, wait_no_descendants, write_scenario
from utm.cli import app
from utm.errors import FleetError
from utm.fleet.run import processes
from utm.fleet.run.processes import Child
from utm.fleet.run.runner import Fault, router_endpoints
from utm.fleet.wire import credentials
from utm.fleet.wire.zenoh_config import Security, acl_config, session_config

FLEET = "f"
UAVS = ("uav1", "uav2")
ROUTERS = ("router-0", "router-1")
runner = CliRunner()


def _run(args: list[str]) -> tuple[int, str]:
    result = runner.invoke(app, args, env={"COLUMNS": "250"})  # no wrapped usage errors
    return result.exit_code, " ".join(result.output.split())


@pytest.fixture
def fleet_dir(tmp_path: Path) -> Path:
    directory = tmp_path / "credentials"
    credentials.create_fleet(directory, FLEET, UAVS, routers={r: [] for r in ROUTERS})
    return directory


def _start_router(directory: Path, name: str, listen: str, *others: str) -> Child:
    args = ["--name", name, "--listen", listen, "--fleet", FLEET, "--credentials", str(directory)]
    for other in others:
        args += ["--connect", other]
    log = directory.parent / f"{name}.log"
    child = processes.spawn(name, "utm.fleet.run.router", args, log=log, ready=True)
    processes.wait_ready(child, 20.0)
    return child


@pytest.fixture
def mesh(fleet_dir: Path) -> Iterator[tuple[list[str], list[Child]]]:
    """Two routers linked both ways, as ``utm run --routers 2`` starts them."""
    endpoints = [f"tls/127.0.0.1:{free_port()}" for _ in ROUTERS]
    children: list[Child] = []
    try:
        for i, name in enumerate(ROUTERS):
            children.append(_start_router(fleet_dir, name, endpoints[i], endpoints[1 - i]))
        yield endpoints, children
    finally:
        processes.stop(children, grace=3.0)
    assert wait_no_descendants() == []


def _client(directory: Path, name: str, connect: list[str]) -> zenoh.Session:
    security = Security.load(directory, name, FLEET)
    return zenoh.open(session_config("client", connect=connect, security=security))


def _wait(predicate: object, timeout: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():  # type: ignore[operator]
            return True
        time.sleep(0.02)
    return False


def test_routers_are_trusted_forwarders_in_the_rules() -> None:
    acl = acl_config(FLEET, UAVS, ROUTERS)
    subjects = {s["id"]: s["cert_common_names"] for s in acl["subjects"]}
    assert subjects["manager"] == ["manager", *ROUTERS]  # they forward what they checked
    assert set(ROUTERS) <= set(subjects["members"])
    with pytest.raises(FleetError, match="may not be named 'uav1'"):
        acl_config(FLEET, UAVS, ["uav1"])
    with pytest.raises(FleetError, match="reserved"):
        credentials.create_fleet(
            Path("/nonexistent"), FLEET, ["router-0"], routers={"router-0": []}
        )


def test_fleet_json_lists_the_routers(fleet_dir: Path) -> None:
    assert credentials.routers(fleet_dir) == ROUTERS
    assert Security.load(fleet_dir, "uav1", FLEET).routers == ROUTERS
    assert credentials.common_name(fleet_dir / "router-1.pem") == "router-1"


def test_router_endpoints_and_faults() -> None:
    assert router_endpoints("tls/127.0.0.1:7447", 3) == [
        "tls/127.0.0.1:7447", "tls/127.0.0.1:7448", "tls/127.0.0.1:7449"
    ]  # fmt: skip
    assert router_endpoints("tls/[::1]:9000", 1) == ["tls/[::1]:9000"]
    with pytest.raises(FleetError, match="beyond 65535"):
        router_endpoints("tls/127.0.0.1:65535", 2)
    assert Fault.parse("kill-router:1@12.5") == Fault("kill-router", 12.5, down=None, router=1)
    assert Fault.parse("kill-router:0@3:4").down == 4.0
    with pytest.raises(FleetError, match="malformed fault"):
        Fault.parse("kill-router:x@3")


def test_states_cross_the_mesh_and_a_forged_one_is_refused(
    fleet_dir: Path, mesh: tuple[list[str], list[Child]]
) -> None:
    endpoints, _children = mesh
    a = _client(fleet_dir, "uav1", [endpoints[0]])
    b = _client(fleet_dir, "uav2", [endpoints[1]])
    got: list[tuple[str, bytes]] = []
    lock = threading.Lock()

    def on_state(sample: zenoh.Sample) -> None:
        with lock:
            got.append((str(sample.key_expr), sample.payload.to_bytes()))

    try:
        b.declare_subscriber(f"utm/{FLEET}/state/**", on_state)
        own, forged = f"utm/{FLEET}/state/0/0/uav1", f"utm/{FLEET}/state/0/0/uav2"
        # Until the subscription has crossed both routers, a put may find no route.
        assert _wait(lambda: (a.put(own, b"probe"), bool(got))[1])
        a.put(forged, b"forged")  # uav1 speaking as uav2: router-0 drops it on ingress
        a.put(own, b"last")
        assert _wait(lambda: (own, b"last") in got)
        time.sleep(0.2)
        assert all(key == own for key, _ in got)
        assert (forged, b"forged") not in got
    finally:
        a.close()
        b.close()


def test_a_client_fails_over_when_its_router_dies(
    fleet_dir: Path, mesh: tuple[list[str], list[Child]]
) -> None:
    endpoints, children = mesh
    a = _client(fleet_dir, "uav1", endpoints)  # on router-0, router-1 next
    b = _client(fleet_dir, "uav2", [endpoints[1]])
    count = [0]
    b.declare_subscriber(f"utm/{FLEET}/state/**", lambda _s: count.__setitem__(0, count[0] + 1))
    key = f"utm/{FLEET}/state/0/0/uav1"
    try:
        assert _wait(lambda: (a.put(key, b"x"), count[0] > 0)[1])
        processes.kill(children[0])
        before = count[0]
        # The client reconnects to router-1 on its own; its puts reach uav2 again.
        assert _wait(lambda: (a.put(key, b"y"), count[0] > before + 5)[1], timeout=5.0)
    finally:
        a.close()
        b.close()


def test_a_router_outside_the_fleet_list_is_refused(fleet_dir: Path, tmp_path: Path) -> None:
    code, text = _run(
        ["router", "--name", "uav1", "--listen", f"tls/127.0.0.1:{free_port()}",
         "--fleet", FLEET, "--credentials", str(fleet_dir)]
    )  # fmt: skip
    assert code == 1 and "'uav1' is not a router of fleet 'f'" in text
    code, text = _run(["router", "--listen", "tcp/127.0.0.1:7447"])
    assert code == 2 and "mutual TLS" in text
    code, text = _run(["router", "--listen", f"tls/127.0.0.1:{free_port()}"])
    assert code == 2 and "needs its certificate" in text


def test_utm_credentials_writes_router_certificates(tmp_path: Path) -> None:
    code, text = _run(
        ["credentials", str(tmp_path / "c"), "--uav", "u1", "--uav", "u2",
         "--router", "edge-a=10.231.0.1,edge-a.example", "--router", "edge-b=10.231.0.2"]
    )  # fmt: skip
    assert code == 0, text
    assert credentials.routers(tmp_path / "c") == ("edge-a", "edge-b")
    assert not (tmp_path / "c" / "ca.key").exists()
    code, text = _run(["credentials", str(tmp_path / "d"), "--router", "x=1.2.3.4"])
    assert code == 2 and "give the UAVs" in text


def test_run_with_routers_survives_a_dead_router_and_a_manager_restart(tmp_path: Path) -> None:
    """Two routers apart: router-1 killed and restarted 2 s later, then router-0 killed for
    good (its clients move to the restarted router-1), then the manager killed and restarted
    (all before the first UAV completes, at about 24 s: an agent finishing while the manager is
    down cannot log its completion); the agents fail over and keep hearing each other, the fleet
    ends as it would unharmed."""
    scenario = write_scenario(tmp_path)
    out = tmp_path / "out"
    port = free_port()
    code, text = _run(
        ["run", str(scenario), "--out", str(out), "--speedup", "5", "--no-figures",
         "--listen", f"tls/127.0.0.1:{port}", "--routers", "2",
         "--fault", "kill-router:1@5:2", "--fault", "kill-router:0@10",
         "--fault", "kill-manager@14:3"]
    )  # fmt: skip
    assert code == 0, text
    assert wait_no_descendants() == []
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["all_completed"], metrics["not_completed"]
    assert metrics["separation_violations"] == 0 and metrics["tube_violations"] == 0
    assert metrics["n_lost"] == 0  # out of reach for a moment, never lost for good
    run = json.loads((out / "run.json").read_text())
    assert run["routers"] == [f"tls/127.0.0.1:{port}", f"tls/127.0.0.1:{port + 1}"]
    assert run["router_exit_codes"] == {"router-0": -9, "router-1": 0}
    kinds = [f["kind"] for f in run["faults"]]
    assert kinds == [
        "kill-router", "router-restarted", "kill-router", "kill-manager", "manager-restarted"
    ]  # fmt: skip
    with sqlite3.connect(out / "fleet.sqlite") as db:
        rows = db.execute("select kind, uav from events where kind like 'agent_%'").fetchall()
    # The manager was a client of one router or the other: if of router-0, it saw every agent
    # vanish and come back; never a loss that lasted.
    lost = sorted(uav for kind, uav in rows if kind == "agent_lost")
    back = sorted(uav for kind, uav in rows if kind == "agent_appeared")
    assert all(back.count(uav) >= 2 for uav in lost)


def test_kill_router_needs_that_router(tmp_path: Path) -> None:
    scenario = write_scenario(tmp_path)
    code, text = _run(
        ["run", str(scenario), "--out", str(tmp_path / "o"), "--routers", "1",
         "--fault", "kill-router:1@3"]
    )  # fmt: skip
    assert code == 1 and "this run has 1 router(s)" in text
    code, _text = _run(["run", str(scenario), "--out", str(tmp_path / "o"), "--routers", "17"])
    assert code == 2
    assert processes.descendants() == []


def test_a_router_stops_when_its_parent_is_gone(tmp_path: Path) -> None:
    """--exit-with-parent PID: a router whose parent is not PID (its runner was SIGKILLed and
    it was re-parented) stops by itself, and says so by exiting 0."""
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    child = processes.spawn(
        "router", "utm.fleet.run.router",
        ["--listen", endpoint, "--insecure", "--exit-with-parent", "1"],  # we are not PID 1
        log=tmp_path / "router.log", ready=True,
    )  # fmt: skip
    try:
        processes.wait_ready(child, 20.0)
        assert child.popen.wait(timeout=10.0) == 0
    finally:
        processes.stop([child], grace=1.0)
