"""The states the manager's log lacks, taken from their publishers' flight logs.

A host started by ``utm run`` also writes every state it publishes to ``DIR/logs/<host>.states``
(``agents.flight_log``; format ``utm.fleet.wire.flight_log``), as a UAV keeps an onboard log.
A state there that ``fleet.sqlite`` lacks (a hole in its numbers: lost on the way, refused,
sent in a manager outage) is what the UAV really published: the report takes it as logged,
so the frames around it are logged or replayed instead of unverifiable
(``utm.fleet.run.gap_replay``). The manager's own losses are still counted from
``fleet.sqlite`` alone (``states_missing_*``).
"""

from __future__ import annotations

import math
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from utm.errors import FleetError
from utm.fleet.manager.recorder import StateRow
from utm.fleet.wire.flight_log import read_flight_log

LOGS = "logs"
SUFFIX = ".states"


def states_from_flight_logs(
    directory: Path, states: list[StateRow], names: set[str]
) -> tuple[list[StateRow], dict[str, Any]]:
    """The states of ``names`` in ``DIR/logs/*.states`` whose (uav, seq) ``states`` lacks,
    and the keys that say so: ``flight_logs`` (files read), ``flight_log_records``,
    ``states_from_flight_logs`` and ``flight_logs_unreadable`` (files that are not flight
    logs, or cannot be read, left out: the report does without them)."""
    files = sorted((Path(directory) / LOGS).glob(f"*{SUFFIX}"))
    keys: dict[str, Any] = {
        "flight_logs": 0,
        "flight_log_records": 0,
        "states_from_flight_logs": 0,
        "flight_logs_unreadable": [],
    }
    if not files:
        return [], keys
    held: defaultdict[str, list[int]] = defaultdict(list)
    for s in states:
        held[s.uav].append(s.seq)
    known = {u: np.asarray(q, dtype=np.int64) for u, q in held.items()}
    extra: list[StateRow] = []
    for path in files:
        try:
            rec = read_flight_log(path)
        except (FleetError, OSError):
            keys["flight_logs_unreadable"].append(path.name)
            continue
        keys["flight_logs"] += 1
        keys["flight_log_records"] += len(rec)
        uavs, which = np.unique(rec["uav"], return_inverse=True)
        order = np.argsort(which, kind="stable")
        bounds = np.searchsorted(which[order], np.arange(len(uavs) + 1))
        for n, raw in enumerate(uavs.tolist()):
            name = raw.decode("ascii", "replace")
            if name not in names:
                continue
            mine = rec[order[bounds[n] : bounds[n + 1]]]
            have = known.get(name, np.empty(0, dtype=np.int64))
            new = mine[~np.isin(mine["seq"], have)]
            extra.extend(StateRow.of_records(new, math.nan))  # never received
    keys["states_from_flight_logs"] = len(extra)
    return extra, keys
