"""Faults of a fleet run, each reported in the metrics: a killed agent, a killed manager,
message loss and delay. Real processes on 127.0.0.1; small scenarios at a high speed-up."""

from __future__ import annotations

import contextlib
import json
import os
import threading
from pathlib import Path

import pytest

from tests.fleet_support import free_port, wait_no_descendants, write_scenario
from utm.fleet.manager import recorder
from utm.fleet.run.logreport import LOG_FILE
from utm.fleet.run.processes import wait_for_go
from utm.fleet.run.runner import Fault, RunOptions, RunResult, run_fleet


def _run(
    tmp_path: Path, speedup: float, uavs: tuple[int, ...] = (0, 1, 2), **options: object
) -> tuple[RunResult, dict]:
    scenario = write_scenario(tmp_path, uavs=uavs)
    result = run_fleet(
        RunOptions(
            scenario=scenario,
            out=tmp_path / "out",
            speedup=speedup,
            listen=f"tls/127.0.0.1:{free_port()}",
            figures=False,
            **options,  # type: ignore[arg-type]
        )
    )
    assert wait_no_descendants() == []
    run = json.loads((tmp_path / "out" / "run.json").read_text())
    return result, run


def _events(tmp_path: Path) -> list[recorder.EventRow]:
    db = recorder.connect(tmp_path / "out" / LOG_FILE, readonly=True)
    try:
        return recorder.read_events(db)
    finally:
        db.close()


def test_an_agent_killed_mid_flight_is_lost_and_the_others_complete(tmp_path: Path) -> None:
    # uav3 flies behind uav1 and uav2, within their detection radius, when it is killed.
    result, run = _run(tmp_path, 5.0, faults=(Fault.parse("kill-agent:uav3@6"),))
    m = result.metrics
    assert m["lost_uavs"] == ["uav3"] and m["n_lost"] == 1
    assert m["completion_times_s"][0] is not None and m["completion_times_s"][1] is not None
    assert m["completed"] == 2 and m["not_completed"] == ["uav3"]
    assert m["separation_violations"] == 0 and m["tube_violations"] == 0
    kill = next(f for f in run["faults"] if f["kind"] == "kill-agent")
    assert kill["uav"] == "uav3"
    lost = next(e for e in _events(tmp_path) if e.kind == "agent_lost")
    # The manager recorded the loss within one second of the SIGKILL.
    assert lost.uav == "uav3" and 0.0 <= lost.wall - kill["wall"] < 1.0
    assert run["agent_exit_codes"] == {"uav1": 0, "uav2": 0, "uav3": -9}
    # Its last state expired from the survivors' neighbour tables (their own count).
    infos = [e.detail["info"] for e in _events(tmp_path) if e.kind == "completed" and e.detail]
    assert len(infos) == 2
    assert all(info["neighbours_expired"] >= 1 for info in infos)


def test_a_manager_killed_and_restarted_leaves_only_the_outage_missing(tmp_path: Path) -> None:
    result, _run_file = _run(tmp_path, 2.0, faults=(Fault.parse("kill-manager@10:2"),))
    m = result.metrics
    # The agents flew on the routes they held and completed.
    assert m["all_completed"], m["completion_times_s"]
    assert m["separation_violations"] == 0 and m["tube_violations"] == 0
    assert m["manager_sessions"] == 2 and m["n_outages"] == 1
    (outage,) = m["outages"]
    assert 9.0 < outage["from_t_s"] < 10.5 and outage["to_t_s"] > outage["from_t_s"] + 2.0
    # Nothing else is missing: no state hole outside the outage, every completion logged.
    assert m["states_missing_in_outages"] > 0
    assert m["states_missing_outside_outages"] == 0
    assert m["completed_unlogged"] == []
    assert m["reconnect_max_s"] < 2.0
    events = _events(tmp_path)
    kinds = [e.kind for e in events]
    assert kinds.count("manager_start") == 2 and kinds.count("outage") == 1
    # Every agent came back to the new manager, and none had to ask for its route again.
    restart = kinds.index("outage")
    assert {e.uav for e in events[restart:] if e.kind == "agent_appeared"} == {
        "uav1",
        "uav2",
        "uav3",
    }
    assert "route_served" not in kinds[restart:]


@pytest.mark.parametrize(
    "options", [{"drop_rate": 0.1}, {"delay_ms": 100.0}], ids=["10% loss", "100 ms delay"]
)
def test_message_loss_and_delay_are_injected_and_reported(
    tmp_path: Path, options: dict[str, float]
) -> None:
    # Three UAVs of 1, 1 and 0.8 m/s, close enough to hear each other all the way.
    result, run = _run(tmp_path, 5.0, uavs=(0, 2, 3), **options)
    m = result.metrics
    assert m["all_completed"], m["completion_times_s"]
    assert m["drop_rate"] == run["drop_rate"] == options.get("drop_rate", 0.0)
    assert m["delay_ms"] == run["delay_ms"] == options.get("delay_ms", 0.0)
    for key in ("min_filtered_separation_after_recovery_m",
                "min_tube_edge_distance_after_recovery_m"):  # fmt: skip
        assert m[key] is not None and m[key] > 0.0, (key, m)
    infos = [e.detail["info"] for e in _events(tmp_path) if e.kind == "completed" and e.detail]
    dropped = sum(i["states_dropped"] for i in infos)
    received = sum(i["states_received"] for i in infos)
    if "drop_rate" in options:
        # About one state in ten dropped, counted by the agents themselves.
        assert 0.05 < dropped / received < 0.15
    else:
        assert dropped == 0


def test_a_standby_manager_waits_for_its_go_line_whole(tmp_path: Path) -> None:
    # The runner gives a standby manager its go (the epoch) as one line on a pipe: read whole
    # or not at all, never half-written (a manager that read a go file before its epoch was
    # in it took its own start as the epoch and refused every state as too old).
    stop = threading.Event()
    timers: list[threading.Timer] = []

    def later(text: bytes, delay: float = 0.2) -> int:
        read, write = os.pipe()

        def say() -> None:
            with contextlib.suppress(BrokenPipeError):  # the reader already gave up
                if text:
                    os.write(write, text)
            os.close(write)

        timer = threading.Timer(delay, say)
        timers.append(timer)
        timer.start()
        return read

    assert wait_for_go(later(b"1765929300.5\n"), stop.wait) == "1765929300.5"
    assert wait_for_go(later(b"\n"), stop.wait) == ""  # given its epoch on the command line
    assert wait_for_go(later(b""), stop.wait) is None  # the runner went without a word
    stop.set()
    assert wait_for_go(later(b"1\n", delay=0.5), stop.wait) is None  # asked to stop first
    for timer in timers:
        timer.join()
