"""The report takes the states the manager missed from the hosts' own flight logs.

A host started by ``utm run`` writes every state it publishes to ``logs/<host>.states``. A
state the manager's log lacks is then known: the frames around it are logged or replayed,
not unverifiable, and the manager's own losses are still counted from its log.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from agents.flight_log import FlightLog
from tests.logged_flight import H
from tests.test_report_gaps import ONE, SIX, _pair, _scenario
from utm.fleet.manager.recorder import StateRow
from utm.fleet.run.flight_log_states import states_from_flight_logs
from utm.fleet.run.gap_replay import UNVERIFIABLE
from utm.fleet.run.logreport import frames_and_gaps
from utm.fleet.wire.protocol import RECORD


def _records(rows: list[StateRow]) -> np.ndarray:
    rec = np.zeros(len(rows), RECORD)
    for k, r in enumerate(rows):
        rec[k] = (r.uav.encode(), r.seq, r.t, r.sent_wall, (r.px, r.py), (r.vx, r.vy),
                  (r.xi_x, r.xi_y), (r.vc_x, r.vc_y), r.l, r.v_max, r.leg, r.tube.encode(),
                  r.area.encode())  # fmt: skip
    return rec


def _flight_log(path: Path, rows: list[StateRow]) -> None:
    log = FlightLog(path)
    log.append(_records(rows))
    log.close()


def test_states_the_manager_missed_come_from_the_flight_logs(tmp_path: Path) -> None:
    steps = [*range(11), 15, *range(20, 41)]
    flown = _pair(steps)
    heard = [r for r in flown if r.seq != 11]  # the manager lost state 11 of each
    (tmp_path / "logs").mkdir()
    _flight_log(tmp_path / "logs" / "host-0.states", flown)
    (tmp_path / "logs" / "host-9.states").write_bytes(b"not a flight log")
    extra, keys = states_from_flight_logs(tmp_path, heard, {"uav1", "uav6"})
    assert sorted((r.uav, r.seq) for r in extra) == [("uav1", 11), ("uav6", 11)]
    assert keys == {
        "flight_logs": 1,
        "flight_log_records": len(flown),
        "states_from_flight_logs": 2,
        "flight_logs_unreadable": ["host-9.states"],
    }
    got = {(r.uav, r.seq): r for r in extra}
    want = next(r for r in flown if (r.uav, r.seq) == ("uav6", 11))
    assert got["uav6", 11]._replace(recv_wall=0.0) == want
    sc = _scenario()
    _, without = frames_and_gaps(sc, sorted(heard, key=lambda r: r.t), [], t_end=40 * H)
    _, with_logs = frames_and_gaps(sc, sorted(heard + extra, key=lambda r: r.t), [],
                                   t_end=40 * H)  # fmt: skip
    assert (without.kind[12:20, [SIX, ONE]] == UNVERIFIABLE).all()
    assert not (with_logs.kind == UNVERIFIABLE).any()
    assert with_logs.residuals.holes == 0 and with_logs.residuals.p.max() < 1e-9


def test_without_flight_logs_nothing_changes(tmp_path: Path) -> None:
    extra, keys = states_from_flight_logs(tmp_path, _pair(list(range(5))), {"uav1"})
    assert extra == [] and keys["flight_logs"] == 0 and keys["states_from_flight_logs"] == 0
