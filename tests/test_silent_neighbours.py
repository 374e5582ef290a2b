"""A silent neighbour stays an obstacle (issue 12): the agents' table holds it, the log's
report holds it too, and only a landing (or leaving earshot) lets it go."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import threading
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import zenoh

from tests.fleet_support import free_port, wait_no_descendants
from tests.logged_flight import flight
from tests.test_manager import FLEET, _ask, _stop, manager  # noqa: F401 (manager: a fixture)
from tests.test_manager import _state as _manager_state
from utm.errors import FleetError
from utm.fleet.manager import recorder
from utm.fleet.manager.monitor import Monitor
from utm.fleet.manager.recorder import StateRow
from utm.fleet.run.logreport import frames
from utm.fleet.run.processes import descendants
from utm.fleet.run.runner import RunOptions, run_fleet
from utm.fleet.uav.neighbours import LANDED, NeighbourTable
from utm.fleet.wire.last_states import ask_about, ask_last
from utm.fleet.wire.protocol import (
    MAX_LAST_STATES,
    LastReply,
    LastRequest,
    RouteRequest,
    State,
    encode,
    last_key,
    state_key,
)
from utm.fleet.wire.zenoh_config import session_config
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


def test_a_silent_neighbour_is_let_go_once_all_of_where_it_may_be_is_out_of_earshot() -> None:
    table = _table()
    table.offer(_state("near", 1.0, 0, p=(5.0, 0.0)), 1.0)
    table.offer(_state("edge", 1.0, 0, p=(9.9, 0.0)), 1.0)
    table.offer(_state("out", 1.0, 0, p=(10.3, 0.0)), 1.0)
    table.listen((0.0, 0.0), 10.0)
    # its reach 0.2 m: near and edge (9.7 m at the closest: maybe starved of CPU within
    # earshot) are held; all of where out may be is beyond 10 m: let go
    assert table.heard(2.0).uavs == ["near", "edge"] and table.left == 1
    # while it publishes, a neighbour is kept wherever it is
    table.offer(_state("out", 2.0, 1, p=(10.3, 0.0)), 2.0)
    assert sorted(table.heard(2.0).uavs) == ["edge", "near", "out"]


def _table_with_tokens() -> NeighbourTable:
    return NeighbourTable(timeout=5 * H, period=H, hold_silent=True, lost_within=3.0)


def test_a_neighbour_whose_session_ended_unannounced_is_held_even_out_of_earshot() -> None:
    table = _table_with_tokens()
    table.token("alive", "edge", True, 1.0)
    table.offer(_state("edge", 1.0, 0, p=(9.9, 0.0)), 1.0)
    table.listen((0.0, 0.0), 10.0)
    table.token("alive", "edge", False, 1.1)  # hung beyond the lease, or dead
    assert table.heard(2.0).uavs == ["edge"] and table.left == 0


def test_a_neighbour_let_go_is_held_again_if_its_session_ends_soon_after() -> None:
    table = _table_with_tokens()
    for uav in ("soon", "late"):
        table.token("alive", uav, True, 0.0)
        table.offer(_state(uav, 1.0, 0, p=(10.3, 0.0)), 1.0)
    table.listen((0.0, 0.0), 10.0)
    assert table.heard(2.0).uavs == [] and table.left == 2  # alive, out of earshot
    table.token("alive", "soon", False, 3.5)  # within lost_within of its last state: hung there
    table.token("alive", "late", False, 4.5)  # it flew on for 3.5 s unheard: not hung there
    assert table.heard(4.5).uavs == ["soon"] and table.reinstated == 1
    # its states resume (SIGCONT): it is a neighbour like any other
    table.token("alive", "soon", True, 5.0)
    assert table.offer(_state("soon", 5.0, 1, p=(10.3, 0.0)), 5.0)
    assert table.heard(5.0).uavs == ["soon"] and table.silent == 0


def test_a_done_token_lets_a_neighbour_go_for_good() -> None:
    table = _table_with_tokens()
    table.token("alive", "a", True, 0.0)
    table.offer(_state("a", 1.0, 0, p=(10.3, 0.0)), 1.0)
    table.listen((0.0, 0.0), 10.0)
    assert table.heard(2.0).uavs == []
    table.token("done", "a", True, 2.5)  # it landed where we did not hear its goodbye
    table.token("alive", "a", False, 2.6)
    assert table.heard(3.0).uavs == [] and table.reinstated == 0
    assert not table.offer(_state("a", 1.5, 1), 3.0)  # a late state does not bring it back
    table.offer(_state("b", 3.0, 0), 3.0)
    table.token("done", "b", True, 3.1)  # a held one goes too
    assert table.heard(3.1).uavs == []


def test_the_managers_last_states_add_only_uavs_never_heard() -> None:
    table = _table_with_tokens()
    table.offer(_state("known", 9.0, 5, p=(1.0, 0.0)), 9.0)
    assert table.offer_last(_state("hung", 1.0, 0, p=(2.0, 0.0)), 10.0)
    assert not table.offer_last(_state("known", 1.0, 0, p=(5.0, 0.0)), 10.0)
    heard = table.heard(10.0)
    assert sorted(heard.uavs) == ["hung", "known"] and table.from_manager == 1
    # held at its last position, reach capped (hung, braked)
    np.testing.assert_allclose(heard.reach[heard.uavs.index("hung")], [0.2])
    table.offer(_state("gone", 9.0, 3, area=LANDED), 9.0)
    assert not table.offer_last(_state("gone", 8.0, 2), 10.0)


def test_last_state_requests_and_replies_round_trip_and_refuse_bad_input() -> None:
    request = LastRequest((1.5, -2.0), 0.64)
    assert LastRequest.decode(encode(request)) == request
    assert LastRequest.decode(b'{"centre":[0,0],"radius":null}').radius is None
    for bad in (b'{"centre":[0,0],"radius":-1}', b'{"centre":[1e999,0],"radius":1}', b"[]"):
        with pytest.raises(FleetError):
            LastRequest.decode(bad)
    reply = LastReply((_state("a", 1.0, 0), _state("b", 2.0, 1)))
    assert LastReply.decode(encode(reply)) == reply
    too_many = {"states": [_state("a", 1.0, k).to_dict() for k in range(MAX_LAST_STATES + 1)]}
    for bad in (json.dumps(too_many).encode(), b'{"states":[{"uav":"a"}]}', b'{"states":3}'):
        with pytest.raises(FleetError):
            LastReply.decode(bad)


def test_the_monitor_answers_with_uavs_in_the_air_however_old() -> None:
    sc = load_scenario(shipped_file("scenarios", "three_tubes.yaml"))
    monitor = Monitor(sc.params.r_s, sc.airspace.tubes)
    monitor.appeared("uav1", 0.0)
    monitor.state(_row(1.0, 0.1))
    monitor.vanished("uav1", 2.0)  # lost: its UAV is where it was last heard
    assert [r.uav for r in monitor.in_air()] == ["uav1"]
    assert monitor.in_air()[0].to_state() == _row(1.0, 0.1).to_state()
    monitor.state(_row(1.05, 0.1, LANDED)._replace(uav="uav2"))
    assert [r.uav for r in monitor.in_air()] == ["uav1"]  # landed: not in the air


def _row(t: float, px: float, area: str = "tube") -> StateRow:
    return StateRow(
        uav="uav1", seq=round(t / H), t=t, sent_wall=0.0, recv_wall=0.0, px=px, py=0.0,
        vx=0.0, vy=0.0, xi_x=px, xi_y=0.0, vc_x=0.1, vc_y=0.0, l=5.0, v_max=0.1, leg=0,
        tube="AB", area=area,
    )  # fmt: skip


def test_the_report_holds_a_silent_uav_where_it_was_last_heard() -> None:
    sc = load_scenario(shipped_file("scenarios", "three_tubes.yaml"))
    # heard until t = 1 s, then silent (its loop hung: nothing sent), heard again at t = 3 s
    states = flight("uav1", [*range(21), 60], lambda k, p: (0.1, 0.0), p0=(0.0, 0.0))
    traj = frames(sc, states, [], t_end=4.0)
    i = 0
    at = {round(float(t), 2): k for k, t in enumerate(traj.t)}
    # silent from t = 1.05 s on: held at its last xi moved on by one period of v_c
    xi_last = np.array([states[20].xi_x, states[20].xi_y])
    for t in (1.5, 2.0, 2.95):
        assert traj.status[at[t], i] == 1
        np.testing.assert_allclose(traj.xi[at[t], i], xi_last + np.array([0.1 * H, 0.0]), atol=1e-6)
    # its numbers say it sent nothing: the same in a manager outage
    blind = frames(sc, states, [], t_end=4.0, blind=[(1.2, 2.5)])
    assert blind.status[at[2.0], i] == 1
    # silent to the end in an outage: nobody could tell where it was
    blind = frames(sc, states[:21], [], t_end=4.0, blind=[(1.2, 2.5)])
    assert np.isnan(blind.xi[at[2.0], i, 0]) and blind.status[at[2.0], i] == 0
    # after it landed it is not held
    landed = flight("uav1", range(22), lambda k, p: (0.1, 0.0), p0=(0.0, 0.0))
    landed[21] = landed[21]._replace(area=LANDED)
    assert frames(sc, landed, [], t_end=4.0).status[at[2.0], i] == 0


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


def _someone_behind(log: Path, uav: str, within: float, after: float) -> bool:
    """Whether, in the log a run is writing, ``uav`` has flown for ``after`` s (scenario
    time) and another UAV's latest filtered position is less than ``within`` behind its (on
    its way: their offset against its velocity)."""
    if not log.exists():
        return False
    db = sqlite3.connect(f"file:{log}?mode=ro", uri=True, timeout=1.0)
    try:
        rows = db.execute(
            "SELECT uav, xi_x, xi_y, vx, vy, t FROM states WHERE id IN "
            "(SELECT MAX(id) FROM states GROUP BY uav) AND area != 'landed'"
        ).fetchall()
    except sqlite3.Error:
        return False
    finally:
        db.close()
    latest = {r[0]: np.array(r[1:5], dtype=float) for r in rows}
    t = {r[0]: float(r[5]) for r in rows}
    if uav not in latest or t[uav] < after:
        return False
    xi, v = latest[uav][:2], latest[uav][2:]
    for other, row in latest.items():
        offset = row[:2] - xi
        if other != uav and np.hypot(*offset) < within and float(offset @ v) < 0.0:
            return True
    return False


@pytest.mark.slow
def test_a_hung_agent_is_flown_around_not_through(root: Path, tmp_path: Path) -> None:
    """The issue's fault: SIGSTOP one agent 10 s in a real utm run, when another UAV comes
    up behind it. Its neighbours hold it where it was last heard (before: dropped after
    0.25 s, flown through at 5 mm, and the report said 0 violations): while its alive token
    lives, and after it went (a lease later) since no done token came; one that never heard
    it learns of it from the manager's last states. The report holds it too, so flying
    through would count."""
    shipped = root / "scenarios" / "three_tubes.yaml"
    path = tmp_path / "three_tubes_one_lap.yaml"
    path.write_text(
        shipped.read_text()
        .replace("laps: 2", "laps: 1")
        .replace("../airspaces/", f"{root / 'airspaces'}/")
    )
    log = tmp_path / "run" / "fleet.sqlite"
    stopped: dict[str, float] = {}

    def hang() -> None:
        deadline = time.monotonic() + 120.0
        while time.monotonic() < deadline and "at" not in stopped:
            time.sleep(0.2)
            pid = _agent_pid("uav1")  # the slow UAV: the others come up behind it
            if pid is not None and _someone_behind(log, "uav1", 1.0, after=10.0):
                os.kill(pid, signal.SIGSTOP)
                stopped["at"] = time.time()
                time.sleep(10.0)
                os.kill(pid, signal.SIGCONT)
                stopped["for"] = time.time() - stopped["at"]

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
    db = recorder.connect(log, readonly=True)
    try:
        infos = {e.uav: (e.detail or {})["info"] for e in recorder.read_events(db, "completed")}
        lost = [e.uav for e in recorder.read_events(db, "agent_lost")]
    finally:
        db.close()
    # Its lease ran out while it was stopped (others' may too, under load): held all the same.
    assert "uav1" in lost
    # The others did hold it silent for a while (their own count, in the log).
    assert max(info["neighbours_silent_max"] for uav, info in infos.items() if uav != "uav1") >= 1


def _last(session: zenoh.Session, uav: str, request: bytes) -> list[zenoh.Reply]:
    """The answers to a last-state query, retried while the queryable is not known yet."""
    deadline = time.monotonic() + 5
    while True:
        replies = list(session.get(last_key(FLEET, uav), payload=request, timeout=2))
        if replies or time.monotonic() > deadline:
            return replies
        time.sleep(0.05)


def test_the_manager_answers_with_the_last_states_of_uavs_in_the_air(
    manager: tuple[subprocess.Popen[str], int, Path],  # noqa: F811 (the imported fixture)
) -> None:
    proc, port, _log = manager
    endpoint = f"tcp/127.0.0.1:{port}"
    block = zenoh.CongestionControl.BLOCK
    with zenoh.open(session_config("peer", connect=[endpoint], listen=["tcp/127.0.0.1:0"])) as s:
        assert _ask(s, RouteRequest(tubes=("ab",), uav="uav1")).ok is not None  # routes exist
        for seq, (uav, x) in enumerate((("uav1", 1.0), ("uav3", 9.0), ("uav4", 1.5))):
            s.put(state_key(FLEET, (0, 0), uav), _manager_state(uav, seq, x, 0.0),
                  congestion_control=block)  # fmt: skip
        landed = replace(State.decode(_manager_state("uav4", 9, 1.5, 0.0)), area=LANDED)
        s.put(state_key(FLEET, (0, 0), "uav4"), encode(landed), congestion_control=block)
        time.sleep(0.5)
        near = _last(s, "uav2", encode(LastRequest((0.0, 0.0), 3.0)))
        assert len(near) == 1 and near[0].ok is not None
        # uav1 is near and flying; uav3 is too far; uav4 has landed
        assert [st.uav for st in LastReply.decode(near[0].ok.payload.to_bytes()).states] == ["uav1"]
        everywhere = _last(s, "uav2", b'{"centre":[10,0],"radius":null}')
        assert everywhere[0].ok is not None
        states = LastReply.decode(everywhere[0].ok.payload.to_bytes()).states
        assert [st.uav for st in states] == ["uav3", "uav1"]  # nearest first
        assert states[0].p == (9.0, 0.0) and states[0].seq == 1
        bad = _last(s, "uav2", b'{"centre":"here"}')
        assert bad and bad[0].err is not None
        # what agents and hosts call (utm.fleet.wire.last_states): the same answer, decoded
        answers: list[list[State] | None] = []
        answered = threading.Event()
        ask_last(s, FLEET, "uav2", (0.0, 0.0), 3.0, lambda st: (answers.append(st), answered.set()))
        assert answered.wait(5.0)
        assert answers[0] is not None and [st.uav for st in answers[0]] == ["uav1"]
        # by name (a silent neighbour, wherever it is): in the air, or known to be down
        news: list[LastReply | None] = []
        told = threading.Event()
        ask_about(
            s, FLEET, "uav2", ["uav3", "uav4", "nobody"], lambda r: (news.append(r), told.set())
        )
        assert told.wait(5.0) and news[0] is not None
        assert [st.uav for st in news[0].states] == ["uav3"] and news[0].landed == ("uav4",)
    assert _stop(proc) == 0
