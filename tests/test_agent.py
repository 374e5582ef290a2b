"""Agent processes against a real Zenoh router opened in the test (127.0.0.1, multicast off).

Every agent is a real ``python -m agents.agent`` subprocess; every test stops what it started
and asserts that no child process is left behind.
"""

from __future__ import annotations

import json
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
import zenoh
from typer.testing import CliRunner

from agents.agent import main as agent_main
from utm.cli import app
from utm.fleet.run.processes import descendants
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.zenoh_config import session_config

ROOT = Path(__file__).resolve().parent.parent
FLEET = "t"
R_S, R_A, R_D = 0.5, 1.0, 3.0


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@dataclass
class Watch:
    """What the test's router session saw of the fleet."""

    states: list[proto.State] = field(default_factory=list)
    events: list[proto.Event] = field(default_factory=list)
    alive: list[tuple[str, str]] = field(default_factory=list)
    lock: threading.RLock = field(default_factory=threading.RLock)

    def kinds(self, uav: str) -> list[str]:
        with self.lock:
            return [e.kind for e in self.events if e.uav == uav]

    def wait_for(self, predicate, timeout: float) -> bool:
        deadline = time.time() + timeout
        while time.time() < deadline:
            with self.lock:
                if predicate(self):
                    return True
            time.sleep(0.02)
        return False


@dataclass
class Fleet:
    endpoint: str
    session: zenoh.Session
    watch: Watch
    procs: list[subprocess.Popen[str]] = field(default_factory=list)

    def start(self, uav: str, *args: str, epoch_in: float = 2.5, speedup: float = 4.0):
        cmd = [
            sys.executable,
            "-m",
            "agents.agent",
            uav,
            "--fleet",
            FLEET,
            "--connect",
            self.endpoint,
            "--epoch",
            str(time.time() + epoch_in),
            "--speedup",
            str(speedup),
            "--print-stats",
            *args,
        ]
        proc = subprocess.Popen(
            cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        self.procs.append(proc)
        return proc


@pytest.fixture
def fleet() -> Iterator[Fleet]:
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    watch = Watch()

    def on_state(sample: zenoh.Sample) -> None:
        with watch.lock:
            watch.states.append(proto.State.decode(sample.payload.to_bytes()))

    def on_event(sample: zenoh.Sample) -> None:
        with watch.lock:
            watch.events.append(proto.Event.decode(sample.payload.to_bytes()))

    def on_alive(sample: zenoh.Sample) -> None:
        with watch.lock:
            uav = proto.uav_of_alive_key(FLEET, str(sample.key_expr))
            watch.alive.append((uav, str(sample.kind)))

    before = set(descendants())
    session = zenoh.open(session_config("router", listen=[endpoint]))
    f = Fleet(endpoint, session, watch)
    try:
        session.declare_subscriber(proto.state_wildcard(FLEET), on_state)
        session.declare_subscriber(proto.event_wildcard(FLEET), on_event)
        session.liveliness().declare_subscriber(proto.alive_wildcard(FLEET), on_alive)
        yield f
    finally:
        for proc in f.procs:
            if proc.poll() is None:
                proc.kill()
            proc.wait(timeout=5)
            proc.communicate()
        session.close()
    assert set(descendants()) <= before, "a child process was left behind"


def route_json(start: tuple[float, float], end: tuple[float, float], width: float = 2.0) -> str:
    tube = proto.TubeSpec("t" + str(start[0]), "A", "B", start, end, width)
    return proto.encode(proto.RouteReply((tube,))).decode()


EXPLICIT = ["--v-max", "1", "--r-s", str(R_S), "--r-a", str(R_A), "--r-d", str(R_D)]


def finish(proc: subprocess.Popen[str], timeout: float) -> tuple[int, dict, str]:
    out, err = proc.communicate(timeout=timeout)
    lines = [line for line in out.splitlines() if line.startswith("{")]
    return proc.returncode, json.loads(lines[-1]) if lines else {}, err


def min_filtered_separation(states: list[proto.State], a: str, b: str) -> float:
    # A landed UAV's goodbye states (area "landed") are not flight: it has left the airspace.
    at_a = {s.t: s.xi for s in states if s.uav == a and s.area != "landed"}
    at_b = {s.t: s.xi for s in states if s.uav == b and s.area != "landed"}
    common = sorted(set(at_a) & set(at_b))
    assert len(common) > 50, "the two agents did not fly at the same time"
    return min(float(np.hypot(*np.subtract(at_a[t], at_b[t]))) for t in common)


@pytest.mark.parametrize("drop_rate", [0.0, 1.0])
def test_two_agents_head_on(fleet: Fleet, drop_rate: float) -> None:
    """Head-on in overlapping opposite tubes: separated by the law, unless every state is lost.

    With ``--drop-rate 1`` the agents hear nobody and fly through each other: proof that the
    injected loss really drops what the law would have used.
    """
    faults = ["--drop-rate", str(drop_rate)]
    a = fleet.start(
        "a", "--start", "0,0.05", "--route-json", route_json((0, 0), (8, 0)), *EXPLICIT, *faults
    )
    b = fleet.start(
        "b", "--start", "8,-0.05", "--route-json", route_json((8, 0), (0, 0)), *EXPLICIT, *faults
    )
    code_a, stats_a, err_a = finish(a, 30)
    code_b, stats_b, err_b = finish(b, 30)
    assert (code_a, code_b) == (0, 0), err_a + err_b
    assert fleet.watch.wait_for(lambda w: len(w.kinds("a")) >= 4 and len(w.kinds("b")) >= 4, 2)
    for uav in "ab":
        assert fleet.watch.kinds(uav) == ["ready", "departed", "arrived", "completed"]
    separation = min_filtered_separation(fleet.watch.states, "a", "b")
    if drop_rate == 0.0:
        assert separation >= 2 * R_S
        assert stats_a["states_dropped"] == 0 and stats_a["max_neighbours"] == 1
    else:
        assert separation < 0.5 * R_S
        assert stats_a["states_received"] > 20
        assert stats_a["states_dropped"] == stats_a["states_received"]
        assert stats_b["states_dropped"] == stats_b["states_received"]
        assert stats_a["max_neighbours"] == 0
    completed = [e for e in fleet.watch.events if e.kind == "completed"]
    assert all("missed_deadlines" in e.info for e in completed)


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_signal_stops_the_agent_before_its_watchdog(fleet: Fleet, signum: int) -> None:
    proc = fleet.start(
        "s",
        "--start",
        "0,0",
        "--route-json",
        route_json((0, 0), (100, 0)),
        *EXPLICIT,
        epoch_in=1.0,
        speedup=1.0,
    )
    assert fleet.watch.wait_for(lambda w: any(s.uav == "s" for s in w.states), 15)
    proc.send_signal(signum)
    code, stats, err = finish(proc, 5)
    # An orderly stop, before the watchdog's deadline (EXIT_DEADLINE, 0.9 s): had it run out,
    # the watchdog would have ended the process with 1 (or SIGALRM), saying so on stderr and
    # printing its statistics marked hard_exit.
    assert code == 0, err
    assert "did not stop within" not in err and "hard_exit" not in stats
    assert stats["steps"] > 0
    assert fleet.watch.wait_for(lambda w: "stopped" in w.kinds("s"), 1)
    assert fleet.watch.wait_for(lambda w: ("s", "SampleKind.DELETE") in w.alive, 1)
    stopped = next(e for e in fleet.watch.events if e.kind == "stopped")
    assert stopped.info["reason"] == "signal"


def test_route_from_the_service_and_refusal(fleet: Fleet) -> None:
    tube = proto.TubeSpec("t1", "A", "B", (0.0, 0.0), (3.0, 0.0), 2.0)

    def on_query(query: zenoh.Query) -> None:
        request = proto.RouteRequest.decode(query.payload.to_bytes() if query.payload else b"")
        if request.tubes == ("t1",):
            query.reply(query.key_expr, proto.encode(proto.RouteReply((tube,))))
        else:
            message = f"unknown tube {request.tubes[0]!r}" if request.tubes else "?"
            query.reply_err(proto.encode(proto.ErrorReply("UnknownNameError", message)))

    # agents ask on their own id: utm/<fleet>/route/<uav>
    queryable = fleet.session.declare_queryable(proto.route_key(FLEET, "*"), on_query)
    try:
        good = fleet.start("g", "--start", "0,0", "--tubes", "t1", *EXPLICIT)
        bad = fleet.start("x", "--start", "0,0", "--tubes", "nowhere", *EXPLICIT)
        code_bad, _, err_bad = finish(bad, 20)
        code_good, _, err_good = finish(good, 20)
    finally:
        queryable.undeclare()
    assert code_good == 0, err_good
    assert code_bad == 1
    assert "unknown tube 'nowhere'" in err_bad and "Traceback" not in err_bad
    assert fleet.watch.wait_for(lambda w: w.kinds("x") == ["failed"], 1)
    assert fleet.watch.kinds("g")[-1] == "completed"


def test_agents_from_a_scenario_file(fleet: Fleet, tmp_path: Path) -> None:
    """``--scenario PATH --index I``, as ``utm run`` starts them; u2 departs later, when clear."""
    scenario = tmp_path / "two.yaml"
    scenario.write_text(
        f"""name: two_in_a_tube
airspace: {ROOT / "airspaces" / "experiment1.yaml"}
seed: 1
period: 0.05
time_limit: 60
control: {{r_s: 0.16, r_a: 0.4}}
vehicle: {{l: 5}}
uavs:
  - {{name: u1, start: [0.4, 0.05], v_max: 0.2, route: [tube]}}
  - {{name: u2, start: [0.4, -0.05], v_max: 0.2, route: [tube], departure: 1.0}}
"""
    )
    procs = [
        fleet.start(
            f"u{i + 1}",
            "--scenario",
            str(scenario),
            "--index",
            str(i),
            "--local-route",
            epoch_in=10.0,  # room for two agents loading numba on a busy machine
        )
        for i in range(2)
    ]
    for proc in procs:
        code, stats, err = finish(proc, 30)
        assert code == 0, err
        assert stats["steps"] > 0
    departed = {e.uav: e.t for e in fleet.watch.events if e.kind == "departed"}
    # u2's start is within 2 r_s of u1's: it waits past its departure time until u1 has moved.
    assert departed["u1"] <= 0.05 + 1e-9
    assert departed["u2"] > 1.0
    assert min_filtered_separation(fleet.watch.states, "u1", "u2") >= 2 * 0.16


def test_bad_input_is_a_clear_message(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert agent_main(["u1", "--scenario", str(tmp_path / "none.yaml"), "--index", "0"]) == 1
    err = capsys.readouterr().err
    assert "none.yaml" in err and "Traceback" not in err
    assert agent_main(["u1", "--start", "0,0"]) == 1
    assert "give --v-max, --r-s, --r-a" in capsys.readouterr().err
    assert agent_main(["u/1", "--start", "0,0", "--tubes", "a", *EXPLICIT]) == 1
    assert "invalid UAV id 'u/1'" in capsys.readouterr().err
    scenario = ROOT / "scenarios" / "experiment1.yaml"
    assert agent_main(["u1", "--scenario", str(scenario), "--index", "6"]) == 1
    assert "out of range: the scenario has 6 UAVs" in capsys.readouterr().err
    # Wrong usage is exit 2, named by the option, as every utm command (Typer).
    assert agent_main(["u1", "--drop-rate", "2"]) == 2
    assert "--drop-rate" in capsys.readouterr().err
    assert agent_main(["u1", "--start", "1,x", *EXPLICIT]) == 2
    assert "--start" in capsys.readouterr().err
    result = CliRunner().invoke(app, ["agent", "u1", "--speedup", "0"])
    assert result.exit_code == 2 and "--speedup" in result.output
