"""A fleet process's own flight log: every state it published, as it published it.

The manager logs the states it hears; one lost on the way (a skipped step's backlog dropped,
a manager outage, a stalled receiver) is a hole in ``fleet.sqlite`` that the report can only
bound. A host (``python -m agents.host ... --flight-log FILE``) also appends each step's
records (``protocol.RECORD``, the bytes it puts on the wire, its own UAVs only) to FILE, as a
real UAV keeps an onboard log: the report can then take the states the manager missed from
their publisher. The loop never waits on the disk: a writer thread does the writing, and if it
falls :data:`MAX_QUEUED` steps behind, further steps are counted as dropped, not queued.

File: ``utm.fleet.wire.flight_log`` (:data:`MAGIC`, then the records back to back), read back
by its ``read_flight_log``, which the fleet report uses (re-exported here).
"""

from __future__ import annotations

import queue
import threading
from pathlib import Path
from typing import Any

from numpy.typing import NDArray

from utm.errors import FleetError
from utm.fleet.wire.flight_log import MAGIC, read_flight_log
from utm.fleet.wire.protocol import RECORD

MAX_QUEUED = 200
"""Steps the writer may fall behind (10 s at 20 Hz) before steps are dropped."""


class FlightLog:
    """Appends published records to a file from a thread of its own.

    Parameters
    ----------
    path : Path
        Created (or truncated) now; its directory must exist.
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        try:
            self._file = open(path, "wb")  # noqa: SIM115 (closed by close())
        except OSError as error:
            raise FleetError(f"cannot write the flight log {path}: {error.strerror}") from None
        self._file.write(MAGIC)
        self._queue: queue.Queue[bytes | None] = queue.Queue(maxsize=MAX_QUEUED)
        self.written = 0  # records
        self.dropped = 0  # records the writer could not keep up with
        self.failed: str | None = None  # the first write error, if any
        self._thread = threading.Thread(target=self._write, name="flight-log", daemon=True)
        self._thread.start()

    def append(self, rec: NDArray[Any]) -> None:
        """Queue one step's published records (never blocks)."""
        if len(rec) == 0:
            return
        try:
            self._queue.put_nowait(rec.astype(RECORD, copy=False).tobytes())
        except queue.Full:
            self.dropped += len(rec)

    def close(self) -> None:
        """Write what is queued, then close the file (idempotent)."""
        if self._thread.is_alive():
            self._queue.put(None)
            self._thread.join()
        if not self._file.closed:
            self._file.close()

    def _write(self) -> None:
        while (data := self._queue.get()) is not None:
            if self.failed is not None:
                continue
            try:
                self._file.write(data)
                self.written += len(data) // RECORD.itemsize
            except OSError as error:
                self.failed = str(error.strerror)
        self._file.flush()


__all__ = ["MAGIC", "MAX_QUEUED", "FlightLog", "read_flight_log"]
