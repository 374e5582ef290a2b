"""Hosts: several UAVs per process (``utm run --uavs-per-process K``, ``agents/host.py``).

Real processes and Zenoh sessions on 127.0.0.1 with the fleet's mutual TLS and rules: a fleet
of hosts ends as ``utm sim`` does, a host hears its own UAVs back through Zenoh, and a host's
certificate speaks only for its own UAVs.
"""

from __future__ import annotations

import json
import math
import sqlite3
import struct
import threading
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import zenoh
from typer.testing import CliRunner

from agents.flight_log import read_flight_log
from agents.host import _cell_codes, _cell_of_code
from tests.fleet_support import free_port, wait_no_descendants, write_scenario
from tests.test_agent_junction import ROOT, SMALL_T
from utm.cli import app
from utm.errors import FleetError
from utm.fleet.run import processes
from utm.fleet.run.runner import partition
from utm.fleet.uav.neighbours import NeighbourTable
from utm.fleet.wire import credentials
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.zenoh_config import Security, acl_config, session_config
from utm.scenario import load_scenario
from utm.sim import simulate

pytestmark = pytest.mark.fleet

FLEET = "f"
runner = CliRunner()


def _run(args: list[str]) -> tuple[int, str]:
    result = runner.invoke(app, args, env={"COLUMNS": "250"})
    return result.exit_code, " ".join(result.output.split())


def _stats(log: Path) -> dict[str, object]:
    """The statistics line a host prints at exit (``--print-stats``)."""
    lines = [line for line in log.read_text().splitlines() if line.startswith('{"host"')]
    assert lines, log.read_text()
    stats: dict[str, object] = json.loads(lines[-1])
    return stats


def test_a_fleet_of_hosts_ends_as_the_simulator_does(tmp_path: Path) -> None:
    scenario = write_scenario(tmp_path, uavs=(0, 1, 2, 3))
    out = tmp_path / "out"
    code, text = _run(
        ["run", str(scenario), "--out", str(out), "--speedup", "5", "--uavs-per-process", "3",
         "--no-figures", "--listen", f"tls/127.0.0.1:{free_port()}"]
    )  # fmt: skip
    assert code == 0, text
    assert wait_no_descendants() == []
    sim = simulate(load_scenario(scenario)).metrics
    metrics = json.loads((out / "metrics.json").read_text())
    assert sim["all_completed"] and metrics["all_completed"], text
    assert metrics["completed"] == sim["completed"] == 4
    assert metrics["separation_violations"] == 0 and metrics["tube_violations"] == 0
    assert metrics["n_lost"] == 0 and metrics["failed_uavs"] == []
    run = json.loads((out / "run.json").read_text())
    # Index partition: uav1..uav3 (the overtaking three) in one process, uav4 in another.
    assert run["hosts"] == {"host-0": ["uav1", "uav2", "uav3"], "host-1": ["uav4"]}
    assert run["host_exit_codes"] == {"host-0": 0, "host-1": 0}
    assert sorted(p.name for p in (out / "logs").iterdir()) == [
        "host-0.log", "host-0.states", "host-1.log", "host-1.states", "manager.log",
    ]  # fmt: skip
    # Each host's flight log holds every state its UAVs published: all the manager logged.
    flown = {
        (uav.decode(), int(seq))
        for host in ("host-0", "host-1")
        for uav, seq in read_flight_log(out / "logs" / f"{host}.states")[["uav", "seq"]].tolist()
    }
    # uav3 overtakes the slow uav2 of its own host: it can only have avoided it by hearing
    # uav2's states back from Zenoh. host-0 received far more states than uav4 published.
    db = sqlite3.connect(out / "fleet.sqlite")
    try:
        (uav4_states,) = db.execute("select count(*) from states where uav = 'uav4'").fetchone()
        logged = set(db.execute("select uav, seq from states").fetchall())
        served = {
            json.loads(d)["request"]["uav"]
            for (d,) in db.execute("select detail from events where kind = 'route_served'")
        }
    finally:
        db.close()
    assert logged and logged <= flown, sorted(logged - flown)[:5]
    assert {u for u, _ in flown} == {"uav1", "uav2", "uav3", "uav4"}
    flight_log = _stats(out / "logs" / "host-0.log")["flight_log"]
    assert isinstance(flight_log, dict) and flight_log["dropped"] == 0, flight_log
    assert flight_log["failed"] is None and flight_log["written"] > 0
    received = _stats(out / "logs" / "host-0.log")["states_received"]
    assert isinstance(received, int) and received > 2 * uav4_states
    # ...and each host heard the other's UAVs (uav4 starts 1.6 m behind uav3, r_d = 3 m).
    for log in ("host-0.log", "host-1.log"):
        stats = _stats(out / "logs" / log)
        assert stats["latency_p50_ms"] is not None, stats  # states from another process
        assert isinstance(stats["max_neighbours"], int) and stats["max_neighbours"] >= 2
    times = metrics["completion_times_s"]
    assert times[2] < times[1]  # uav3 passed uav2
    # Each UAV asked the route service on its own key.
    assert served == {"uav1", "uav2", "uav3", "uav4"}


def test_partitions(tmp_path: Path) -> None:
    scenario = load_scenario(write_scenario(tmp_path, uavs=(0, 1, 2, 3)))
    assert partition(scenario, 3) == [[0, 1, 2], [3]]
    assert partition(scenario, 1) == [[0], [1], [2], [3]]
    groups = partition(scenario, 2, "region")
    assert sorted(i for g in groups for i in g) == [0, 1, 2, 3]
    assert all(len(g) <= 2 for g in groups)
    with pytest.raises(FleetError, match="partition"):
        partition(scenario, 2, "random")
    with pytest.raises(FleetError, match=">= 1"):
        partition(scenario, 0)


def test_region_partition_keeps_a_shared_start_in_one_host(tmp_path: Path) -> None:
    directory = tmp_path
    (directory / "line.yaml").write_text(
        "name: line\nnodes:\n  - {id: a, x: 0, y: 0}\n  - {id: b, x: 40, y: 0}\n"
        "tubes:\n  - {id: ab, from: a, to: b, half_width: 1.5}\n"
    )
    uavs = "\n".join(
        f"  - {{start: [{x}, 0], v_max: 1.0, route: [ab], departure: {i}}}"
        for i, x in enumerate([0, 0, 0, 10, 20, 30])
    )
    (directory / "s.yaml").write_text(
        "name: s\nairspace: line.yaml\nperiod: 0.05\ntime_limit: 100\n"
        "control: {r_s: 0.3, r_a: 0.6}\n"
        f"vehicle: {{l: 5}}\nuavs:\n{uavs}\n"
    )
    groups = partition(load_scenario(directory / "s.yaml"), 2, "region")
    # The three UAVs at x = 0 stay together (the boundary after two moves on).
    assert any({0, 1, 2} <= set(g) for g in groups), groups


def test_cell_codes_round_trip() -> None:
    cells = np.array([[-3, 5], [7, -2], [-1, -1], [0, 0], [12345, -67890], [-5, 1 - 2**31]])
    codes = _cell_codes(cells)
    assert [_cell_of_code(c) for c in codes.tolist()] == [tuple(c) for c in cells.tolist()]
    assert len(set(codes.tolist())) == len(cells)


def _state(uav: str) -> proto.State:
    return proto.State(uav=uav, seq=1, t=1.0, wall=2.0, p=(1.0, 2.0), v=(0.0, 0.0),
                       xi=(1.0, 2.0), v_c=(0.0, 0.0), l=5.0, v_max=1.0, leg=0, tube="t",
                       area="tube")  # fmt: skip


def test_a_batch_holds_only_its_hosts_uavs() -> None:
    batch = proto.StateBatch("host-0", (_state("uav1"), _state("uav2")))
    assert proto.StateBatch.decode(batch.encode()) == batch
    key = proto.batch_key(FLEET, (0, 0), "host-0")
    members = {"host-0": ("uav1", "uav2"), "host-1": ("uav3",)}
    proto.check_batch_sender(batch, key, members)
    with pytest.raises(FleetError, match="uav3"):
        proto.check_batch_sender(proto.StateBatch("host-0", (_state("uav3"),)), key, members)
    with pytest.raises(FleetError, match="claims"):
        proto.check_batch_sender(batch, proto.batch_key(FLEET, (0, 0), "host-1"), members)
    with pytest.raises(FleetError, match="malformed batch"):
        proto.StateBatch.decode(b'{"host": "host-0", "states": [{"uav": 1}]}')
    records = proto.StateRecords.decode(batch.encode())
    assert records.uavs == ["uav1", "uav2"] and records.states([1]) == [_state("uav2")]
    proto.check_batch_sender(records, key, members)  # the receivers' fast path: same rule


def _corrupt(data: bytes, record: int, field: str, value: bytes) -> bytes:
    """``data`` with ``field`` of record ``record`` overwritten by ``value``."""
    fields = proto.RECORD.fields
    assert fields is not None
    at = len(data) - (2 - record) * proto.RECORD.itemsize + fields[field][1]
    return data[:at] + value + data[at + len(value) :]


@pytest.mark.parametrize(
    "damage",
    [
        lambda d: d[:-1],  # not a whole number of records
        lambda d: b"UTMB\x02" + d[5:],  # another version
        lambda d: b'{"host": "host-0", "states": []}',  # JSON: batches are binary
        lambda d: _corrupt(d, 1, "t", struct.pack("<d", math.inf)),
        lambda d: _corrupt(d, 0, "p", struct.pack("<d", math.nan)),
        lambda d: _corrupt(d, 1, "uav", b"uav/2"),  # not a key chunk
        lambda d: _corrupt(d, 0, "tube", b"\xff"),  # not ASCII
        lambda d: _corrupt(d, 0, "seq", struct.pack("<q", 2**60)),
        lambda d: d + d[-proto.RECORD.itemsize :] * proto.MAX_BATCH,  # too many states
    ],
)
def test_a_damaged_batch_is_refused_whole(damage: Callable[[bytes], bytes]) -> None:
    data = proto.StateBatch("host-0", (_state("uav1"), _state("uav2"))).encode()
    with pytest.raises(FleetError, match="malformed batch"):
        proto.StateRecords.decode(damage(data))


def test_host_rules_and_credentials(tmp_path: Path) -> None:
    acl = acl_config(FLEET, ["uav1", "uav2", "uav3"], (), [("host-0", ["uav1", "uav2"])])
    rule = next(r for r in acl["rules"] if r["id"] == "uav:host-0:put")
    assert sorted(rule["key_exprs"]) == sorted(
        [f"utm/{FLEET}/state/*/*/uav1", f"utm/{FLEET}/event/uav1",
         f"utm/{FLEET}/state/*/*/uav2", f"utm/{FLEET}/event/uav2",
         f"utm/{FLEET}/batch/*/*/host-0"]
    )  # fmt: skip
    with pytest.raises(FleetError, match="two hosts"):
        credentials.create_fleet(
            tmp_path / "a", FLEET, ["uav1"], uav_hosts={"h1": ["uav1"], "h2": ["uav1"]}
        )
    with pytest.raises(FleetError, match="taken"):
        credentials.create_fleet(tmp_path / "b", FLEET, ["uav1"], uav_hosts={"uav1": ["uav1"]})
    with pytest.raises(FleetError, match="no UAV"):
        credentials.create_fleet(tmp_path / "c", FLEET, ["uav1"], uav_hosts={"h": ["uav9"]})


def test_a_host_cannot_put_another_hosts_uav_state(tmp_path: Path) -> None:
    directory = tmp_path / "credentials"
    credentials.create_fleet(
        directory, FLEET, ["uav1", "uav2", "uav3"], routers={"router-0": []},
        uav_hosts={"host-0": ["uav1", "uav2"], "host-1": ["uav3"]},
    )  # fmt: skip
    assert credentials.hosts(directory) == {"host-0": ("uav1", "uav2"), "host-1": ("uav3",)}
    endpoint = f"tls/127.0.0.1:{free_port()}"
    args = ["--name", "router-0", "--listen", endpoint, "--fleet", FLEET,
            "--credentials", str(directory)]  # fmt: skip
    router = processes.spawn(
        "router-0", "utm.fleet.run.router", args, log=tmp_path / "router.log", ready=True
    )
    sessions: list[zenoh.Session] = []
    try:
        processes.wait_ready(router, 20.0)

        def client(name: str) -> zenoh.Session:
            security = Security.load(directory, name, FLEET)
            session = zenoh.open(session_config("client", connect=[endpoint], security=security))
            sessions.append(session)
            return session

        host0, watcher = client("host-0"), client("observer")
        got: list[str] = []
        lock = threading.Lock()

        def on_sample(sample: zenoh.Sample) -> None:
            with lock:
                got.append(str(sample.key_expr))

        watcher.declare_subscriber(f"utm/{FLEET}/**", on_sample)
        own = [
            f"utm/{FLEET}/state/0/0/uav1",
            f"utm/{FLEET}/state/0/0/uav2",
            f"utm/{FLEET}/batch/0/0/host-0",
        ]
        forged = [f"utm/{FLEET}/state/0/0/uav3", f"utm/{FLEET}/event/uav3",
                  f"utm/{FLEET}/status", f"utm/{FLEET}/state/0/0/host-0",
                  f"utm/{FLEET}/batch/0/0/host-1"]  # fmt: skip
        deadline = time.monotonic() + 10.0
        while own[0] not in got and time.monotonic() < deadline:
            host0.put(own[0], b"probe")  # until the subscription has reached the router
            time.sleep(0.05)
        for key in forged:
            host0.put(key, b"forged")
        host0.put(own[1], b"own")
        host0.put(own[2], b"last")
        deadline = time.monotonic() + 5.0
        while own[2] not in got and time.monotonic() < deadline:
            time.sleep(0.02)
        time.sleep(0.3)
        with lock:
            seen = set(got)
        assert seen == set(own), seen  # both of its own UAVs, nothing else
    finally:
        for session in sessions:
            session.close()
        processes.stop([router], grace=3.0)
    assert wait_no_descendants() == []


def test_a_shared_table_lets_a_silent_neighbour_go_only_out_of_earshot_of_every_uav() -> None:
    table = NeighbourTable(0.25, 16, period=0.05, hold_silent=True)
    table.offer(replace(_state("uav9"), p=(95.0, 0.0), xi=(95.0, 0.0)), 0.0)
    table.listen(np.array([[0.0, 0.0], [100.0, 0.0]]), 11.0)  # the host's two UAVs
    assert table.heard(2.0).uavs == ["uav9"]  # silent, but within r_d of the second
    table.listen(np.array([[0.0, 0.0]]), 11.0)  # that UAV is gone: nobody hears it now
    assert table.heard(2.0).uavs == []
    assert table.left == 1


@pytest.mark.slow
def test_hosts_at_a_head_on_t_complete_with_the_junction_rule(tmp_path: Path) -> None:
    # 3 + 3 UAVs head-on at a T (the law alone gridlocks: 3 of 6), one host per side: the
    # rule's decision is taken on the states heard, each host's own UAVs among them.
    scenario = tmp_path / "t_small.yaml"
    scenario.write_text(SMALL_T.format(airspace=ROOT / "airspaces/junctions/t_head_on.yaml"))
    assert simulate(load_scenario(scenario), junctions=False).metrics["completed"] < 6
    out = tmp_path / "out"
    code, text = _run(
        ["run", str(scenario), "--out", str(out), "--speedup", "2", "--uavs-per-process", "3",
         "--no-figures", "--listen", f"tls/127.0.0.1:{free_port()}"]
    )  # fmt: skip
    assert code == 0, text
    assert wait_no_descendants() == []
    m = json.loads((out / "metrics.json").read_text())
    assert m["junction_rule"] is True and m["completed"] == 6 and m["all_completed"], text
    assert m["separation_violations"] == 0 and m["tube_violations"] == 0
