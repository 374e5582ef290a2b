"""The file format of a fleet process's flight log (written by ``agents.flight_log``): every
state it published, as it put it on the wire, so the fleet report can take the states the
manager missed from their publisher (``utm.fleet.run.flight_log_states``).

File: :data:`MAGIC`, then ``protocol.RECORD`` records back to back. A process killed mid-write
leaves a last partial record, which :func:`read_flight_log` ignores.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from utm.errors import FleetError
from utm.fleet.wire.protocol import RECORD

MAGIC = b"utm flight log 1\n"
"""The file's first bytes: format and version (records are ``protocol.RECORD``)."""


def read_flight_log(path: Path) -> NDArray[Any]:
    """The records of a flight log, in the order written (a last partial record is left
    out: the process died writing it), mapped from the file, not read into memory (a host's
    log of a 1,000-s flight is about 1 GB); FleetError if the file is not a flight log."""
    path = Path(path)
    with path.open("rb") as file:
        head = file.read(len(MAGIC))
    if head != MAGIC:
        raise FleetError(f"{path} is not a utm flight log (version 1)")
    n = (path.stat().st_size - len(MAGIC)) // RECORD.itemsize
    if n == 0:
        return np.zeros(0, RECORD)
    return np.memmap(path, RECORD, mode="r", offset=len(MAGIC), shape=(n,))
