"""A fleet over several "machines": Linux network namespaces on this host.

Three namespaces stand for three machines linked in a triangle by veth pairs (/30 networks
of 10.231.0.0/28, which exist only inside these namespaces):

    A (router-a, agents uav1, uav3) 10.231.0.1 ---- 10.231.0.2  B (router-b, agents uav2, uav4)
                     10.231.0.5                                   10.231.0.9
                          |                                            |
                     10.231.0.6  ----------  M (manager)  ---------- 10.231.0.10

router-a and router-b link to each other as a Zenoh router mesh; each agent is a client of the
router of its own machine (and of the other one, to fail over); the manager is a client of
either. Every address is off loopback, so every session is mutual TLS with certificates made by
``utm credentials`` for those addresses, and the fleet's ACL, as docs/deployment.md sets it up
on real machines. The fleet must end as ``utm sim`` ends on the same file: all completed, no
violation. The namespaces (and so their links and addresses) are deleted afterwards, even on
failure.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import sqlite3
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.fleet_support import wait_no_descendants, write_scenario
from utm.fleet.run import processes
from utm.fleet.run.logreport import write_log_report
from utm.fleet.run.processes import Child
from utm.scenario import load_scenario
from utm.sim import simulate

UTM = str(Path(sys.executable).with_name("utm"))
PORT = 7447
SPEEDUP = 5.0
# machine -> its interfaces: (name, address/30, peer machine, peer interface)
LINKS = [("a", "ab", "10.231.0.1", "b", "ba", "10.231.0.2"),
         ("a", "am", "10.231.0.5", "m", "ma", "10.231.0.6"),
         ("b", "bm", "10.231.0.9", "m", "mb", "10.231.0.10")]  # fmt: skip
AGENTS = {"a": (0, 2), "b": (1, 3)}  # scenario UAV indices flown on each router's machine


def _why_not() -> str | None:
    """Why this machine cannot run the test, or None."""
    if os.geteuid() != 0:
        return "needs root to create network namespaces (ip netns)"
    if shutil.which("ip") is None:
        return "needs the `ip` command (iproute2)"
    probe = f"utm-probe-{os.getpid()}"
    made = subprocess.run(["ip", "netns", "add", probe], capture_output=True, text=True)
    if made.returncode != 0:
        return f"`ip netns add` is not permitted here: {made.stderr.strip()}"
    subprocess.run(["ip", "netns", "del", probe], capture_output=True)
    return None


REASON = _why_not()
pytestmark = pytest.mark.skipif(REASON is not None, reason=REASON or "")


def _ip(*args: str) -> None:
    done = subprocess.run(["ip", *args], capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"ip {' '.join(args)}: {done.stderr.strip()}")


@contextlib.contextmanager
def machines() -> Iterator[dict[str, str]]:
    """The three namespaces, linked; machine -> namespace name. Deleted on the way out."""
    tag = f"{os.getpid()}"
    names = {m: f"utm-{m}-{tag}" for m in ("a", "b", "m")}
    made: list[str] = []
    try:
        for ns in names.values():
            _ip("netns", "add", ns)
            made.append(ns)
            _ip("-n", ns, "link", "set", "lo", "up")
        for m1, if1, addr1, m2, if2, addr2 in LINKS:
            # Both ends are created inside their namespaces: nothing appears on this host.
            _ip("link", "add", "name", if1, "netns", names[m1], "type", "veth",
                "peer", "name", if2, "netns", names[m2])  # fmt: skip
            for m, interface, address in ((m1, if1, addr1), (m2, if2, addr2)):
                _ip("-n", names[m], "addr", "add", f"{address}/30", "dev", interface)
                _ip("-n", names[m], "link", "set", "dev", interface, "up")
        yield names
    finally:
        for ns in made:
            subprocess.run(["ip", "netns", "del", ns], capture_output=True)


def _endpoint(address: str) -> str:
    return f"tls/{address}:{PORT}"


def _spawn(ns: str, name: str, module: str, args: list[str], logs: Path, ready: bool) -> Child:
    return processes.spawn(
        name,
        module,
        args,
        log=logs / f"{name}.log",
        ready=ready,
        prefix=["ip", "netns", "exec", ns],
    )


def test_a_fleet_over_two_meshed_routers_in_three_namespaces(tmp_path: Path) -> None:
    scenario = write_scenario(tmp_path, uavs=(0, 1, 2, 3))
    names = [u.name for u in load_scenario(scenario).uavs]
    out = tmp_path / "out"
    logs = out / "logs"
    logs.mkdir(parents=True)
    creds = out / "credentials"
    made = subprocess.run(
        [UTM, "credentials", str(creds), "--scenario", str(scenario),
         "--router", "router-a=10.231.0.1,10.231.0.5",
         "--router", "router-b=10.231.0.2,10.231.0.9"],
        capture_output=True, text=True,
    )  # fmt: skip
    assert made.returncode == 0, made.stderr
    children: list[Child] = []
    with machines() as ns:
        try:
            common = ["--fleet", "utm", "--credentials", str(creds)]
            routers = {
                "a": ["--name", "router-a", "--listen", _endpoint("10.231.0.1"),
                      "--listen", _endpoint("10.231.0.5"), "--connect", _endpoint("10.231.0.2")],
                "b": ["--name", "router-b", "--listen", _endpoint("10.231.0.2"),
                      "--listen", _endpoint("10.231.0.9"), "--connect", _endpoint("10.231.0.1")],
            }  # fmt: skip
            for m, args in routers.items():
                child = _spawn(
                    ns[m], f"router-{m}", "utm.fleet.run.router", args + common, logs, True
                )
                children.append(child)
            for child in children:
                processes.wait_ready(child, 30.0)
            epoch = time.time() + 4.0 + 1.5 * len(names)
            manager = _spawn(
                ns["m"], "manager", "utm.fleet.manager",
                [str(scenario), "--log", str(out / "fleet.sqlite"), "--speedup", repr(SPEEDUP),
                 "--epoch", repr(epoch),
                 "--connect", _endpoint("10.231.0.5"), "--connect", _endpoint("10.231.0.9"),
                 *common],
                logs, True,
            )  # fmt: skip
            children.append(manager)
            processes.wait_ready(manager, 30.0)  # it connected to both routers
            home = {"a": ("10.231.0.1", "10.231.0.2"), "b": ("10.231.0.2", "10.231.0.1")}
            agents: list[Child] = []
            for m, indices in AGENTS.items():
                near, far = home[m]
                for i in indices:
                    args = [names[i], "--index", str(i), "--scenario", str(scenario),
                            "--epoch", repr(epoch), "--speedup", repr(SPEEDUP), "--mode", "client",
                            "--connect", _endpoint(near), "--connect", _endpoint(far),
                            "--time-limit", "120", *common]  # fmt: skip
                    agents.append(_spawn(ns[m], names[i], "agents.agent", args, logs, False))
            children += agents
            limit = time.monotonic() + (epoch - time.time()) + 120.0 / SPEEDUP + 10.0
            while any(a.alive() for a in agents) and time.monotonic() < limit:
                time.sleep(0.1)
            codes = {a.name: a.popen.poll() for a in agents}
        finally:
            processes.stop(children, grace=5.0)
        assert wait_no_descendants() == []
        for namespace in ns.values():
            pids = subprocess.run(
                ["ip", "netns", "pids", namespace], capture_output=True, text=True
            )
            assert pids.stdout.strip() == "", f"processes left in {namespace}"
    assert codes == dict.fromkeys(names, 0), {a.name: a.tail(5) for a in agents}
    metrics = write_log_report(out, figures=False)
    sim = simulate(load_scenario(scenario)).metrics
    assert sim["all_completed"]
    assert metrics["all_completed"], metrics["not_completed"]
    assert metrics["separation_violations"] == 0 and metrics["tube_violations"] == 0
    assert metrics["n_lost"] == 0 and metrics["never_seen_uavs"] == []
    # The manager is a client of one router: the other machine's states and events reached it
    # across the router mesh, and every agent heard neighbours (uav1 on A flies beside uav2 on B).
    with sqlite3.connect(out / "fleet.sqlite") as db:
        rows = db.execute("select uav, detail from events where kind = 'completed'").fetchall()
    heard = {uav: json.loads(detail)["info"]["states_received"] for uav, detail in rows}
    assert set(heard) == set(names) and min(heard.values()) > 0, heard
    assert not list(Path("/run/netns").glob(f"utm-*-{os.getpid()}"))
