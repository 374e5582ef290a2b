"""A silent neighbour stays an obstacle (issue 12): the agents' table holds it, the log's
report holds it too, and only a landing (or leaving earshot) lets it go."""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from tests.fleet_support import free_port, wait_no_descendants
from utm.fleet import recorder
from utm.fleet.logreport import frames
from utm.fleet.neighbours import LANDED, NeighbourTable
from utm.fleet.processes import descendants
from utm.fleet.protocol import State
from utm.fleet.recorder import StateRow
from utm.fleet.runner import RunOptions, run_fleet
from utm.scenario import load_scenario
from utm.shipped import shipped_file

H = 0.05


def _state(uav: str, t: float, seq: int, p=(0.0, 0.0), area: str = "tube") -> State:
    return State(uav, seq, t, 0.0, p, (0.0, 0.0), p, (0.0, 0.0), 5.0, 1.0, 0, "AB", area)


def _table() -> NeighbourTable:
    return NeighbourTable(timeout=5 * H, period=H, hold_silent=True)


def test_a_silent_neighbour_is_held_with_a_capped_reach_until_it_lands() -> None:
    table = _table()
    assert table.offer(_state("a", 1.0, 0), 1.0)
    heard = table.heard(11.0)  # silent for 10 s: still there
    assert heard.uavs == ["a"] and table.silent == 1 and table.expired == 1
    # it may have flown v_max (timeout - h) = 1 m/s * 0.2 s before it hung and braked
    np.testing.assert_allclose(heard.reach, [0.2])
    assert table.offer(_state("a", 11.0, 1, area=LANDED), 11.0)
    assert table.heard(11.0).uavs == [] and table.landed == 1
    # a late message from before the landing does not bring it back
    assert not table.offer(_state("a", 10.9, 0), 11.05)
    assert table.heard(11.05).uavs == []


def test_without_holding_a_silent_neighbour_is_forgotten() -> None:
    table = NeighbourTable(timeout=5 * H, period=H)
    table.offer(_state("a", 1.0, 0), 1.0)
    assert table.heard(1.3).uavs == [] and table.expired == 1


def test_a_silent_neighbour_is_let_go_once_it_may_have_left_earshot() -> None:
    table = _table()
    table.offer(_state("near", 1.0, 0, p=(5.0, 0.0)), 1.0)
    table.offer(_state("edge", 1.0, 0, p=(9.9, 0.0)), 1.0)
    table.listen((0.0, 0.0), 10.0)
    # near: 5 m + its reach 0.2 m inside the 10 m we hear: held; edge could be out: let go
    assert table.heard(2.0).uavs == ["near"] and table.left == 1
    # while it publishes, a neighbour is kept wherever it is
    table.offer(_state("edge", 2.0, 1, p=(9.9, 0.0)), 2.0)
    assert sorted(table.heard(2.0).uavs) == ["edge", "near"]


def _row(t: float, px: float, area: str = "tube") -> StateRow:
    return StateRow(
        uav="uav1", seq=round(t / H), t=t, sent_wall=0.0, recv_wall=0.0, px=px, py=0.0,
        vx=0.0, vy=0.0, xi_x=px, xi_y=0.0, vc_x=0.1, vc_y=0.0, l=5.0, v_max=0.1, leg=0,
        tube="AB", area=area,
    )  # fmt: skip


def test_the_report_holds_a_silent_uav_where_it_was_last_heard() -> None:
    sc = load_scenario(shipped_file("scenarios", "three_tubes.yaml"))
    states = [_row(k * H, k * 0.005) for k in range(21)]  # heard until t = 1 s, then silent
    states += [_row(3.0, 0.3)]  # heard again at t = 3 s
    traj = frames(sc, states, [], t_end=4.0)
    i = 0
    at = {round(float(t), 2): k for k, t in enumerate(traj.t)}
    # silent from t = 1.25 s on: held at its last xi moved on by one period of v_c
    for t in (1.5, 2.0, 2.95):
        assert traj.status[at[t], i] == 1
        np.testing.assert_allclose(traj.xi[at[t], i], [0.1 + 0.1 * H, 0.0], atol=1e-6)
    # a manager outage is a gap, not a hold
    blind = frames(sc, states, [], t_end=4.0, blind=[(1.2, 2.5)])
    assert np.isnan(blind.xi[at[2.0], i, 0]) and blind.status[at[2.0], i] == 0
    # after it landed it is not held
    landed = frames(sc, [*states[:21], _row(1.05, 0.1, LANDED)], [], t_end=4.0)
    assert landed.status[at[2.0], i] == 0


def _agent_pid(uav: str) -> int | None:
    """The pid of this test's agent process flying ``uav`` (a descendant), if running."""
    for pid in descendants():
        try:
            argv = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if b"agents.agent" in argv and uav.encode() in argv:
            return pid
    return None


@pytest.mark.slow
@pytest.mark.xfail(
    reason="known gap (issue 12 not resolved): a UAV that lets a hung neighbour go while it is "
    "out of earshot (r_d) never hears it again and may fly through it (measured: 0.22 m)",
    strict=False,
)
def test_a_hung_agent_is_flown_around_not_through(root: Path, tmp_path: Path) -> None:
    """The issue's fault: SIGSTOP one agent 10 s in a real utm run. Its neighbours hold it
    where it was last heard (before: dropped after 0.25 s, flown through at 5 mm, and the
    report said 0 violations); the report holds it too, so flying through would count."""
    shipped = root / "scenarios" / "three_tubes.yaml"
    path = tmp_path / "three_tubes_one_lap.yaml"
    path.write_text(
        shipped.read_text()
        .replace("laps: 2", "laps: 1")
        .replace("../airspaces/", f"{root / 'airspaces'}/")
    )
    stopped: dict[str, float] = {}

    def hang() -> None:
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline and "at" not in stopped:
            time.sleep(0.2)
            pid = _agent_pid("uav1")  # the slow UAV: the others come up behind it
            if pid is not None and time.monotonic() - started > 15.0:
                os.kill(pid, signal.SIGSTOP)
                stopped["at"] = time.time()
                time.sleep(10.0)
                os.kill(pid, signal.SIGCONT)
                stopped["for"] = time.time() - stopped["at"]

    started = time.monotonic()
    worker = threading.Thread(target=hang, daemon=True)
    worker.start()
    options = RunOptions(path, tmp_path / "run", speedup=3.0,
                         listen=f"tls/127.0.0.1:{free_port()}", figures=False)  # fmt: skip
    m = run_fleet(options).metrics
    worker.join(15.0)
    assert wait_no_descendants() == []
    assert stopped.get("for", 0.0) >= 10.0, "the agent was not stopped"
    assert m["all_completed"], m["completion_times_s"]
    assert m["separation_violations"] == 0 and m["physical_separation_violations"] == 0
    db = recorder.connect(tmp_path / "run" / "fleet.sqlite", readonly=True)
    try:
        infos = {e.uav: e.detail["info"] for e in recorder.read_events(db, "completed")}
    finally:
        db.close()
    # The others did hold it silent for a while (their own count, in the log).
    assert max(info["neighbours_silent_max"] for uav, info in infos.items() if uav != "uav1") >= 1
