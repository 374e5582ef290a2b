"""``utm run`` and ``utm report`` end to end: real manager and agent processes on 127.0.0.1."""

from __future__ import annotations

import json
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from tests.fleet_support import assert_states_kept, free_port, wait_no_descendants, write_scenario
from utm.cli import app
from utm.errors import FleetError
from utm.fleet.manager import recorder
from utm.fleet.run.processes import descendants
from utm.scenario import load_scenario
from utm.sim import simulate

runner = CliRunner()
UTM = str(Path(sys.executable).with_name("utm"))  # the console script of this environment

SIM_KEYS = {
    "n_uav", "completed", "all_completed", "t_all_completed_s", "completion_times_s",
    "min_filtered_separation_m", "min_filtered_separation_after_recovery_m", "min_separation_m",
    "min_tube_edge_distance_m", "min_tube_edge_distance_after_recovery_m",
    "separation_violations", "tube_violations", "not_completed", "control_period_s", "steps",
    "wall_s",
}  # fmt: skip
FLEET_KEYS = {"lost_uavs", "n_lost", "outages", "n_outages", "drop_rate", "delay_ms", "speedup"}


def _run(args: list[str]) -> tuple[int, str]:
    result = runner.invoke(app, args)
    return result.exit_code, " ".join(result.output.split())  # undo Rich's line wrapping


def test_run_completes_and_writes_the_simulators_keys(tmp_path: Path) -> None:
    scenario = write_scenario(tmp_path)
    out = tmp_path / "out"
    code, text = _run(
        ["run", str(scenario), "--out", str(out), "--speedup", "5",
         "--listen", f"tls/127.0.0.1:{free_port()}"]
    )  # fmt: skip
    assert code == 0, text
    assert "3/3 completed" in text
    assert wait_no_descendants() == []
    metrics = json.loads((out / "metrics.json").read_text())
    assert set(metrics) >= SIM_KEYS | FLEET_KEYS
    # Every key utm sim writes for the same scenario, with the same meaning.
    sim = simulate(load_scenario(scenario)).metrics
    assert set(metrics) >= set(sim)
    assert sim["all_completed"] and metrics["n_uav"] == sim["n_uav"]
    assert metrics["all_completed"] and metrics["not_completed"] == []
    assert metrics["separation_violations"] == 0 and metrics["tube_violations"] == 0
    assert metrics["n_lost"] == 0 and metrics["n_outages"] == 0
    assert_states_kept(metrics)
    # uav2 (0.5 m/s) starts beside uav1 and ahead of uav3 (both 1 m/s): uav3 overtakes it.
    times = metrics["completion_times_s"]
    assert times[2] < times[1] and times[0] < times[1]
    # The fleet's deadline misses are the agents' own, summed over their loops.
    db = recorder.connect(out / "fleet.sqlite", readonly=True)
    reports = [e.detail["info"] for e in recorder.read_events(db, "completed") if e.detail]
    db.close()
    assert len(reports) == 3 and metrics["loop_processes_reported"] == 3
    due = sum(r["steps"] + r["skipped_steps"] for r in reports)
    assert metrics["deadline_steps_due"] == due > 0
    assert metrics["deadline_misses"] == sum(r["missed_deadlines"] for r in reports)
    assert metrics["deadline_miss_fraction"] == metrics["deadline_misses"] / due
    assert metrics["loop_unreported_uavs"] == []
    for name in ("fleet.sqlite", "run.json", "trajectories.npz", "motion.png", "distance.png"):
        assert (out / name).is_file(), name

    # `utm report` rebuilds the same metrics from the log alone.
    (out / "metrics.json").unlink()
    code, text = _run(["report", str(out), "--no-figures"])
    assert code == 0, text
    again = json.loads((out / "metrics.json").read_text())
    for key in SIM_KEYS - {"wall_s"}:
        assert again[key] == metrics[key], key


def test_unknown_scenario_path_is_a_clear_error(tmp_path: Path) -> None:
    code, text = _run(["run", str(tmp_path / "nope.yaml"), "--out", str(tmp_path / "o")])
    assert code == 1
    assert "nope.yaml" in text and "Traceback" not in text
    assert descendants() == []


def test_unknown_tube_in_a_route_is_a_clear_error(tmp_path: Path) -> None:
    scenario = write_scenario(tmp_path)
    scenario.write_text(scenario.read_text().replace("route: [ab, bc]}", "route: [ab, zz]}", 1))
    code, text = _run(["run", str(scenario), "--out", str(tmp_path / "o")])
    assert code == 1
    assert "zz" in text and "small.yaml" in text and "Traceback" not in text
    assert descendants() == []


def test_port_in_use_is_a_clear_error(tmp_path: Path) -> None:
    scenario = write_scenario(tmp_path)
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        code, text = _run(
            ["run", str(scenario), "--out", str(tmp_path / "o"),
             "--listen", f"tls/127.0.0.1:{port}"]
        )  # fmt: skip
    assert code == 1
    assert f"cannot listen on tls/127.0.0.1:{port}: port in use" in text
    assert descendants() == []


def test_report_of_a_directory_without_a_log_is_a_clear_error(tmp_path: Path) -> None:
    code, text = _run(["report", str(tmp_path)])
    assert code == 1
    assert "no fleet log" in text


def test_malformed_fault_is_a_clear_error(tmp_path: Path) -> None:
    scenario = write_scenario(tmp_path)
    code, text = _run(["run", str(scenario), "--out", str(tmp_path / "o"), "--fault", "boom@3"])
    assert code == 1 and "malformed fault" in text
    code, text = _run(
        ["run", str(scenario), "--out", str(tmp_path / "o"), "--fault", "kill-agent:uav9@3"]
    )
    assert code == 1 and "no UAV 'uav9'" in text
    assert descendants() == []


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_interrupting_a_run_stops_every_process(tmp_path: Path, sig: signal.Signals) -> None:
    scenario = write_scenario(tmp_path, uavs=(0, 1))
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [UTM, "run", str(scenario), "--out", str(out),
         "--speedup", "2", "--listen", f"tls/127.0.0.1:{free_port()}"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        # Wait for the manager and both agents to be up.
        deadline = time.monotonic() + 30
        while len(descendants(proc.pid)) < 3:
            assert proc.poll() is None, proc.stderr.read() if proc.stderr else ""
            assert time.monotonic() < deadline, "the run did not start its processes"
            time.sleep(0.1)
        started = descendants(proc.pid)
        time.sleep(1.0)
        proc.send_signal(sig)
        code = proc.wait(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert code == 130
    alive = [pid for pid in started if Path(f"/proc/{pid}").exists() and _not_zombie(pid)]
    assert alive == []
    run = json.loads((out / "run.json").read_text())
    assert run["interrupted"] is True
    assert (out / "metrics.json").is_file()


def _departed(log: Path) -> int:
    if not log.is_file():
        return 0
    try:
        db = recorder.connect(log, readonly=True)
    except FleetError:
        return 0  # not yet initialised
    try:
        return len(recorder.read_events(db, "departed"))
    finally:
        db.close()


def _not_zombie(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat[stat.rindex(")") + 2] != "Z"


def test_a_killed_runner_leaves_no_process_behind_for_long(tmp_path: Path) -> None:
    # SIGKILL gives the runner no chance to clean up: the managers and the agents notice they
    # lost their parent (--exit-with-parent) and stop within a second or so, long before the
    # scenario's time limit (120 s of scenario time, 24 s here).
    scenario = write_scenario(tmp_path, uavs=(0, 1), time_limit=120)
    proc = subprocess.Popen(
        [UTM, "run", str(scenario), "--out", str(tmp_path / "out"), "--speedup", "5",
         "--listen", f"tls/127.0.0.1:{free_port()}"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    log = tmp_path / "out" / "fleet.sqlite"
    try:
        deadline = time.monotonic() + 40
        while _departed(log) < 2:  # both agents in the air
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.1)
        started = descendants(proc.pid)
        assert len(started) == 4  # manager, standby, two agents
    finally:
        proc.kill()
        proc.wait()
    deadline = time.monotonic() + 5  # parent checks every 0.25-0.5 s, plus landing and jitter
    alive = started
    while alive and time.monotonic() < deadline:
        time.sleep(0.1)
        alive = [pid for pid in started if _not_zombie(pid)]
    assert alive == []


@pytest.mark.parametrize(
    "args",
    [
        ["--listen", "tls/127.0.0.1:99999"],
        ["--listen", "tls/127.0.0.1:0"],
        ["--listen", "udp/127.0.0.1:7447"],
        ["--speedup", "inf"],
        ["--speedup", "nan"],
        ["--speedup", "1e9"],
        ["--speedup", "0"],
        ["--time-limit", "-5"],
        ["--time-limit", "nan"],
        ["--time-limit", "inf"],
        ["--drop-rate", "1.5"],
        ["--delay-ms", "inf"],
        ["--insecure", "--listen", "tcp/0.0.0.0:7447"],
        ["--listen", "tcp/127.0.0.1:7447"],  # plain TCP needs --insecure
    ],
)
def test_values_outside_sense_are_usage_errors(tmp_path: Path, args: list[str]) -> None:
    scenario = write_scenario(tmp_path)
    out = tmp_path / "o"
    code, text = _run(["run", str(scenario), "--out", str(out), *args])
    assert code == 2, text
    assert "Traceback" not in text
    assert not out.exists()  # refused before anything started
    assert descendants() == []
