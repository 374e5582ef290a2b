"""A host's flight log (``agents.flight_log``): every record appended is read back, in order;
a partial last record (a process killed writing it) is left out; a file that is not a
flight log is refused; a writer that cannot keep up drops steps instead of blocking."""

from __future__ import annotations

import threading
from pathlib import Path

import numpy as np
import pytest

import agents.flight_log as flight_log
from agents.flight_log import MAGIC, FlightLog, read_flight_log
from utm.errors import FleetError
from utm.fleet.wire.protocol import RECORD


def _records(n: int, first: int) -> np.ndarray:
    rec = np.zeros(n, RECORD)
    rec["uav"] = [f"uav{k % 3}".encode() for k in range(n)]
    rec["seq"] = np.arange(first, first + n)
    rec["p"] = np.arange(2 * n, dtype=float).reshape(n, 2)
    return rec


def test_what_is_appended_is_read_back_in_order(tmp_path: Path) -> None:
    log = FlightLog(tmp_path / "h.states")
    steps = [_records(5, 0), _records(0, 5), _records(3, 5)]
    for rec in steps:
        log.append(rec)
    log.close()
    log.close()  # idempotent
    got = read_flight_log(tmp_path / "h.states")
    assert got.tobytes() == np.concatenate(steps).tobytes()
    assert (log.written, log.dropped, log.failed) == (8, 0, None)


def test_a_partial_last_record_is_left_out(tmp_path: Path) -> None:
    path = tmp_path / "h.states"
    path.write_bytes(MAGIC + _records(2, 0).tobytes() + _records(1, 2).tobytes()[:100])
    assert read_flight_log(path)["seq"].tolist() == [0, 1]


def test_a_file_that_is_not_a_flight_log_is_refused(tmp_path: Path) -> None:
    (tmp_path / "x").write_bytes(b"SQLite format 3\0")
    with pytest.raises(FleetError, match="not a utm flight log"):
        read_flight_log(tmp_path / "x")
    with pytest.raises(FleetError, match="cannot write the flight log"):
        FlightLog(tmp_path / "no such dir" / "h.states")


def test_a_writer_that_falls_behind_drops_steps_and_never_blocks(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(flight_log, "MAX_QUEUED", 2)
    log = FlightLog(tmp_path / "h.states")
    gate = threading.Event()
    write = log._file.write

    def slow(data: bytes) -> int:
        gate.wait()  # the disk hangs until the test lets it go
        return write(data)

    log._file.write = slow  # type: ignore[method-assign]
    for k in range(6):  # one taken by the writer, two queued, the rest dropped
        log.append(_records(1, k))
    gate.set()
    log.close()
    assert log.written + log.dropped == 6 and log.dropped >= 3
    assert len(read_flight_log(tmp_path / "h.states")) == log.written
