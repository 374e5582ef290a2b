"""The fleet log: WAL mode, commits at least once a second, survives a crash, marks outages."""

from __future__ import annotations

import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from utm.errors import FleetError
from utm.fleet.manager import recorder
from utm.fleet.manager.recorder import EventRow, Recorder, StateRow


def _state(uav: str, t: float, wall: float) -> StateRow:
    return StateRow(
        uav=uav,
        seq=int(t),
        t=t,
        sent_wall=wall,
        recv_wall=wall,
        px=t,
        py=0.0,
        vx=1.0,
        vy=0.0,
        xi_x=t + 0.2,
        xi_y=0.0,
        vc_x=1.0,
        vc_y=0.0,
        l=5.0,
        v_max=1.0,
        leg=0,
        tube="AB",
        area="tube",
    )


def test_rows_are_committed_while_running(tmp_path: Path) -> None:
    path = tmp_path / "log.sqlite"
    with Recorder(path, listen="tcp/127.0.0.1:1", commit_interval=0.05) as rec:
        rec.set_meta({"speedup": 4.0})
        row = _state("a", 1.0, time.time())
        rec.state(row)
        rec.event(EventRow(wall=time.time(), kind="agent_appeared", uav="a"))
        time.sleep(0.3)
        # A second reader sees the rows before the recorder closes: they were committed.
        reader = recorder.connect(path, readonly=True)
        assert list(recorder.iter_states(reader)) == [row]
        assert recorder.read_meta(reader)["speedup"] == 4.0
        kinds = [e.kind for e in recorder.read_events(reader)]
        assert kinds == ["manager_start", "agent_appeared"]
        mode = reader.execute("PRAGMA journal_mode").fetchone()[0]
        assert mode == "wal"
        reader.close()
    reader = recorder.connect(path, readonly=True)
    assert recorder.read_events(reader)[-1].kind == "manager_stop"
    ended = reader.execute("SELECT ended_wall FROM sessions").fetchone()[0]
    assert ended is not None
    reader.close()


def test_unknown_event_kind_is_refused(tmp_path: Path) -> None:
    with Recorder(tmp_path / "log.sqlite") as rec, pytest.raises(FleetError, match="unknown"):
        rec.event(EventRow(wall=0.0, kind="gossip"))


def test_not_a_log_is_refused(tmp_path: Path) -> None:
    other = tmp_path / "other.sqlite"
    db = sqlite3.connect(other)
    db.execute("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
    db.execute("INSERT INTO meta VALUES ('schema_version', '99')")
    db.commit()
    db.close()
    with pytest.raises(FleetError, match="schema version"):
        recorder.connect(other)
    with pytest.raises(FleetError, match="no such log file"):
        recorder.connect(tmp_path / "missing.sqlite", readonly=True)


_WRITER = textwrap.dedent(
    """
    import sys, time
    from utm.fleet.manager.recorder import Recorder, StateRow
    rec = Recorder(sys.argv[1], commit_interval=0.2)
    print("ready", flush=True)
    i = 0
    while True:
        now = time.time()
        rec.state(StateRow("a", i, i, now, now, 0, 0, 0, 0, 0, 0, 0, 0, 5, 1, 0, "AB", "tube"))
        i += 1
        time.sleep(0.01)
    """
)


def test_a_crash_loses_at_most_the_last_second_and_a_restart_marks_the_outage(
    tmp_path: Path,
) -> None:
    path = tmp_path / "log.sqlite"
    writer = subprocess.Popen(
        [sys.executable, "-c", _WRITER, str(path)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert writer.stdout is not None
        assert writer.stdout.readline().strip() == "ready"
        time.sleep(1.5)
        killed_at = time.time()
        writer.send_signal(signal.SIGKILL)
    finally:
        writer.kill()
        writer.wait()
    reader = recorder.connect(path, readonly=True)
    last = max(s.recv_wall for s in recorder.iter_states(reader))
    reader.close()
    assert killed_at - last < 1.0
    time.sleep(0.2)
    with Recorder(path) as rec:
        rec.state(_state("a", 1000.0, time.time()))
    reader = recorder.connect(path, readonly=True)
    (outage,) = recorder.read_events(reader, "outage")
    assert outage.detail is not None
    # The outage runs from the dead session's last commit to the new session's start.
    assert outage.detail["from_wall"] <= last + 0.25
    assert outage.detail["to_wall"] > killed_at
    sessions = reader.execute("SELECT id, ended_wall FROM sessions ORDER BY id").fetchall()
    assert [s[1] is None for s in sessions] == [True, False]
    # Appended, not replaced: the first session's states are still there.
    assert len(list(recorder.iter_states(reader))) > 50
    reader.close()


def test_a_row_sqlite_cannot_store_is_dropped_and_the_writer_goes_on(tmp_path: Path) -> None:
    path = tmp_path / "log.sqlite"
    with Recorder(path, commit_interval=0.05) as rec:
        good = _state("a", 1.0, time.time())
        rec.state(good)
        rec.state(good._replace(seq=2**63))  # no SQLite INTEGER holds it
        nested: dict = {}
        for _ in range(5000):  # too deep for json.dumps
            nested = {"x": nested}
        rec.event(EventRow(wall=time.time(), kind="agent_appeared", uav="a", detail=nested))
        time.sleep(0.3)
        later = _state("a", 2.0, time.time())
        rec.state(later)  # committed by the same, still living, writer thread
        deadline = time.monotonic() + 3
        while True:
            reader = recorder.connect(path, readonly=True)
            rows = list(recorder.iter_states(reader))
            reader.close()
            if rows == [good, later] or time.monotonic() > deadline:
                break
            time.sleep(0.05)
        assert rows == [good, later]
        assert rec.dropped == 2


def test_an_unclean_close_is_an_outage_for_the_next_session(tmp_path: Path) -> None:
    path = tmp_path / "log.sqlite"
    Recorder(path, commit_interval=0.05).close(clean=False)  # the manager died of an error
    with Recorder(path, commit_interval=0.05):
        pass
    reader = recorder.connect(path, readonly=True)
    kinds = [e.kind for e in recorder.read_events(reader)]
    reader.close()
    assert kinds == ["manager_start", "outage", "manager_start", "manager_stop"]


def test_a_new_log_keeps_no_index_on_states_and_an_old_one_keeps_its_own(tmp_path: Path) -> None:
    # every state heard is inserted (20,000 a second at 1,000 UAVs): no index to keep up
    with Recorder(tmp_path / "new.sqlite") as rec:
        rec.states([_state("a", 1.0, 100.0), _state("b", 0.5, 100.1)])
    db = sqlite3.connect(tmp_path / "new.sqlite")
    assert db.execute("PRAGMA index_list(states)").fetchall() == []
    assert [r.uav for r in recorder.iter_states(db)] == ["b", "a"]  # in t order still
    db.execute("CREATE INDEX states_by_uav_t ON states (uav, t)")  # a log of before
    db.commit()
    db.close()
    with Recorder(tmp_path / "new.sqlite") as rec:  # appended to, the index kept
        rec.states([_state("a", 2.0, 101.0)])
    db = sqlite3.connect(tmp_path / "new.sqlite")
    assert [r[1] for r in db.execute("PRAGMA index_list(states)")] == ["states_by_uav_t"]
    assert db.execute("SELECT count(*) FROM states").fetchone() == (3,)
    db.close()
