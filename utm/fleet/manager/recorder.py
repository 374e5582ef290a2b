"""The traffic manager's durable log: every state and event, in SQLite (WAL mode).

Producers (Zenoh callback threads) append rows to an in-memory batch; one writer thread owns
the SQLite connection and commits the batch every ``commit_interval`` seconds (default 0.2 s),
so a crash of the manager loses at most the rows of the last interval, well under the one second
the fleet issue allows. WAL mode with ``synchronous=NORMAL`` makes every commit survive the death
of the process (not a power cut, which would need ``FULL``), and lets ``utm report`` read the log
while a run is still writing it.

A restarted manager opens the same file and appends. Each manager process is one row of
``sessions``; its ``heartbeat_wall`` is refreshed at every commit, so when a new session starts
and finds the previous one never closed cleanly, the gap between that heartbeat and the new start
is written as an ``outage`` event: the time during which nothing was recorded.

Schema (version 1; wall times are Unix seconds, ``t`` is scenario time in s, lengths in m)::

    meta(key TEXT PRIMARY KEY, value TEXT)          -- JSON values: schema_version, scenario,
                                                    -- speedup, epoch_wall, drop_rate, delay_ms...
    sessions(id INTEGER PRIMARY KEY, pid, listen, started_wall, heartbeat_wall,
             ended_wall)                            -- ended_wall NULL: did not close cleanly
    states(id INTEGER PRIMARY KEY, session, uav, seq, t, sent_wall, recv_wall, px, py, vx, vy,
           xi_x, xi_y, vc_x, vc_y, l, v_max, leg, tube, area)
                                            -- one row per state message received
    events(id INTEGER PRIMARY KEY, session, wall, t, kind, uav, detail)
                                                    -- detail: JSON object, kind-specific;
                                                    -- agents' own events keep their kind

``states`` has no index but its key: the manager inserts every state it hears (20,000 a
second at 1,000 UAVs), and an index on ``(uav, t)`` tripled the CPU of each (10.1 against
3.1 us a state over a minute of such a fleet, ``benchmarks/bench_fleet_log.py``) for no
reader in the code (the report reads in ``t`` order). Run ``CREATE INDEX states_by_uav_t ON
states (uav, t)`` on a log for ad-hoc queries by UAV; a log written before keeps its index.
"""

from __future__ import annotations

import json
import os
import sqlite3
import threading
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

from utm.errors import FleetError
from utm.fleet.wire import protocol
from utm.fleet.wire.protocol import State

SCHEMA_VERSION = 1

DEFAULT_COMMIT_INTERVAL = 0.2
"""Seconds between commits; a crash loses at most this much of the log."""

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS sessions (
    id INTEGER PRIMARY KEY,
    pid INTEGER NOT NULL,
    listen TEXT NOT NULL,
    started_wall REAL NOT NULL,
    heartbeat_wall REAL NOT NULL,
    ended_wall REAL
);
CREATE TABLE IF NOT EXISTS states (
    id INTEGER PRIMARY KEY,
    session INTEGER NOT NULL,
    uav TEXT NOT NULL,
    seq INTEGER NOT NULL,
    t REAL NOT NULL,
    sent_wall REAL NOT NULL,
    recv_wall REAL NOT NULL,
    px REAL NOT NULL, py REAL NOT NULL,
    vx REAL NOT NULL, vy REAL NOT NULL,
    xi_x REAL NOT NULL, xi_y REAL NOT NULL,
    vc_x REAL NOT NULL, vc_y REAL NOT NULL,
    l REAL NOT NULL,
    v_max REAL NOT NULL,
    leg INTEGER NOT NULL,
    tube TEXT NOT NULL,
    area TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS events (
    id INTEGER PRIMARY KEY,
    session INTEGER NOT NULL,
    wall REAL NOT NULL,
    t REAL,
    kind TEXT NOT NULL,
    uav TEXT,
    detail TEXT NOT NULL DEFAULT '{}'
);
CREATE INDEX IF NOT EXISTS events_by_kind ON events (kind);
"""

MANAGER_EVENT_KINDS = (
    "manager_start",
    "manager_stop",
    "outage",
    "agent_appeared",
    "agent_vanished",
    "agent_lost",
    "route_served",
    "route_refused",
    "conflict_start",
    "conflict_end",
    "conformance_lost",
    "conformance_regained",
    "message_rejected",
    "route_mismatch",
)
"""Event kinds the manager derives itself; docs/fleet.md describes each one's ``detail``."""

EVENT_KINDS = MANAGER_EVENT_KINDS + protocol.EVENT_KINDS
"""Every kind in ``events``: the manager's, and the agents' own (``utm.fleet.wire.protocol``)."""


class StateRow(NamedTuple):
    """One received state message (``utm.fleet.wire.protocol.State``), as stored in ``states``.

    Positions in m, velocities (v, the command v_c) in m/s, ``l`` in 1/s, ``t`` in scenario
    seconds, walls in Unix seconds (``sent_wall`` by the agent's clock, ``recv_wall`` by the
    manager's). A named tuple (immutable; its values in column order): the manager makes one
    per state it hears, and a frozen dataclass took 2.2 us to build against 0.2-0.4 us.
    """

    uav: str
    seq: int
    t: float
    sent_wall: float
    recv_wall: float
    px: float
    py: float
    vx: float
    vy: float
    xi_x: float
    xi_y: float
    vc_x: float
    vc_y: float
    l: float  # noqa: E741 (the paper's name)
    v_max: float
    leg: int
    tube: str
    area: str

    @classmethod
    def from_state(cls, state: State, recv_wall: float) -> StateRow:
        """The row of a decoded state message received at ``recv_wall``."""
        return cls(
            uav=state.uav,
            seq=state.seq,
            t=state.t,
            sent_wall=state.wall,
            recv_wall=recv_wall,
            px=state.p[0],
            py=state.p[1],
            vx=state.v[0],
            vy=state.v[1],
            xi_x=state.xi[0],
            xi_y=state.xi[1],
            vc_x=state.v_c[0],
            vc_y=state.v_c[1],
            l=state.l,
            v_max=state.v_max,
            leg=state.leg,
            tube=state.tube,
            area=state.area,
        )

    @classmethod
    def of_records(cls, rec: Any, recv_wall: float) -> list[StateRow]:
        """The rows of a batch's records (``protocol.RECORD``) received at ``recv_wall``,
        built column by column (as ``StateRecords.states``: no State object between)."""
        uav, tube, area = (
            list(map(bytes.decode, rec[f].tolist())) for f in ("uav", "tube", "area")
        )
        seq, t, wall, gain, v_max, leg = (
            rec[f].tolist() for f in ("seq", "t", "wall", "l", "v_max", "leg")
        )
        (px, py), (vx, vy), (xi_x, xi_y), (vc_x, vc_y) = (
            (rec[f][:, 0].tolist(), rec[f][:, 1].tolist()) for f in ("p", "v", "xi", "v_c")
        )
        recv = [recv_wall] * len(uav)
        return list(
            map(cls._make, zip(uav, seq, t, wall, recv, px, py, vx, vy, xi_x, xi_y, vc_x, vc_y,
                               gain, v_max, leg, tube, area, strict=True))
        )  # fmt: skip

    def to_state(self) -> State:
        """The state message this row was received as."""
        return State(
            uav=self.uav,
            seq=self.seq,
            t=self.t,
            wall=self.sent_wall,
            p=(self.px, self.py),
            v=(self.vx, self.vy),
            xi=(self.xi_x, self.xi_y),
            v_c=(self.vc_x, self.vc_y),
            l=self.l,
            v_max=self.v_max,
            leg=self.leg,
            tube=self.tube,
            area=self.area,
        )


@dataclass(frozen=True, slots=True)
class EventRow:
    """One event, as stored in ``events``; ``detail`` is a JSON-serialisable mapping."""

    wall: float
    kind: str
    t: float | None = None
    uav: str | None = None
    detail: Mapping[str, Any] | None = None


_STATE_COLUMNS = ", ".join(StateRow._fields)


def connect(path: str | os.PathLike[str], *, readonly: bool = False) -> sqlite3.Connection:
    """Open a log file, in WAL mode, creating its schema if needed.

    Raises
    ------
    FleetError
        If the file cannot be opened or is not a utm log.
    """
    path = Path(path)
    try:
        if readonly:
            if not path.is_file():
                raise FleetError(f"{path}: no such log file")
            db = sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=5.0)
        else:
            path.parent.mkdir(parents=True, exist_ok=True)
            db = sqlite3.connect(path, timeout=5.0, check_same_thread=False)
            db.execute("PRAGMA journal_mode=WAL")
            db.execute("PRAGMA synchronous=NORMAL")
            db.executescript(_SCHEMA)
            db.execute(
                "INSERT OR IGNORE INTO meta (key, value) VALUES ('schema_version', ?)",
                (json.dumps(SCHEMA_VERSION),),
            )
            db.commit()
        row = db.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
    except sqlite3.Error as error:
        raise FleetError(f"{path}: cannot open the fleet log: {error}") from error
    if row is None or json.loads(row[0]) != SCHEMA_VERSION:
        db.close()
        raise FleetError(f"{path}: not a utm fleet log of schema version {SCHEMA_VERSION}")
    return db


class Recorder:
    """Append states and events to a log file from any thread; commit in the background.

    Parameters
    ----------
    path : path-like
        The SQLite file; created if missing, appended to if it exists.
    listen : str
        The endpoint the manager listens on (stored with the session).
    commit_interval : float
        Seconds between commits of the pending batch.
    clock : callable
        Wall clock (Unix seconds); tests may pass a fake one.

    Use as a context manager, or call :meth:`close` (which commits what is pending).
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        listen: str = "",
        commit_interval: float = DEFAULT_COMMIT_INTERVAL,
        clock: Any = time.time,
    ) -> None:
        if not commit_interval > 0:
            raise FleetError(f"commit interval must be positive, got {commit_interval}")
        self.path = Path(path)
        self._clock = clock
        self._interval = commit_interval
        self._db = connect(self.path)
        self._lock = threading.Lock()
        self._states: list[StateRow] = []
        self._checked: list[StateRow] = []  # rows known storable (states())
        self._events: list[EventRow] = []
        self._meta: dict[str, Any] = {}
        self._closed = False
        self._error: BaseException | None = None
        self.dropped = 0
        """Rows refused because SQLite cannot store them (an integer beyond 64 bits, a detail
        that is not JSON): each is dropped and counted, the others are committed."""
        self.session = self._open_session(listen)
        self._stop = threading.Event()
        self._writer = threading.Thread(target=self._run, name="utm-recorder", daemon=True)
        self._writer.start()

    def __enter__(self) -> Recorder:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()

    def _open_session(self, listen: str) -> int:
        now = self._clock()
        db = self._db
        previous = db.execute(
            "SELECT id, heartbeat_wall, ended_wall FROM sessions ORDER BY id DESC LIMIT 1"
        ).fetchone()
        cursor = db.execute(
            "INSERT INTO sessions (pid, listen, started_wall, heartbeat_wall) VALUES (?, ?, ?, ?)",
            (os.getpid(), listen, now, now),
        )
        session = int(cursor.lastrowid or 0)
        if previous is not None and previous[2] is None:
            # The previous manager died without closing: nothing was recorded from its last
            # commit until now.
            detail = {"previous_session": previous[0], "from_wall": previous[1], "to_wall": now}
            db.execute(
                "INSERT INTO events (session, wall, kind, detail) VALUES (?, ?, 'outage', ?)",
                (session, now, json.dumps(detail)),
            )
        db.execute(
            "INSERT INTO events (session, wall, kind, detail) VALUES (?, ?, 'manager_start', ?)",
            (session, now, json.dumps({"pid": os.getpid(), "listen": listen})),
        )
        db.commit()
        return session

    def set_meta(self, values: Mapping[str, Any]) -> None:
        """Store run settings (JSON-serialisable), written with the next commit."""
        with self._lock:
            self._meta.update(values)

    def state(self, row: StateRow) -> None:
        """Queue one state row."""
        with self._lock:
            self._states.append(row)

    def states(self, rows: list[StateRow]) -> None:
        """Queue the rows of states that passed the plausibility checks
        (``utm.fleet.wire.plausibility.check_state``: integers in range, finite numbers, names of
        at most 64 characters, so SQLite stores every one as given), a host's batch under
        one lock, without the per-value check of :meth:`state`."""
        with self._lock:
            self._checked.extend(rows)

    def event(self, row: EventRow) -> None:
        """Queue one event row."""
        if row.kind not in EVENT_KINDS:
            raise FleetError(f"unknown event kind {row.kind!r}")
        with self._lock:
            self._events.append(row)

    def flush(self) -> None:
        """Commit everything queued so far (normally done by the writer thread).

        A row SQLite cannot store (see :attr:`dropped`) is left out; the rest is committed.
        """
        with self._lock:
            queued_states, self._states = self._states, []
            checked, self._checked = self._checked, []
            queued_events, self._events = self._events, []
            meta, self._meta = self._meta, {}
        states = [row for row in queued_states if _storable(row)]  # rows are their values
        stored = len(states)
        states += checked
        events = []
        for e in queued_events:
            try:
                detail = json.dumps(dict(e.detail or {}), allow_nan=False)
            except (TypeError, ValueError, RecursionError):
                continue
            if _storable((e.wall, e.t, e.kind, e.uav)):
                events.append((e, detail))
        self.dropped += len(queued_states) - stored + len(queued_events) - len(events)
        db = self._db
        with db:
            db.executemany(
                "INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)",
                [(k, json.dumps(v)) for k, v in meta.items()],
            )
            db.executemany(
                f"INSERT INTO states (session, {_STATE_COLUMNS})"
                f" VALUES ({', '.join('?' * (len(StateRow._fields) + 1))})",
                [(self.session, *v) for v in states],
            )
            db.executemany(
                "INSERT INTO events (session, wall, t, kind, uav, detail)"
                " VALUES (?, ?, ?, ?, ?, ?)",
                [(self.session, e.wall, e.t, e.kind, e.uav, detail) for e, detail in events],
            )
            db.execute(
                "UPDATE sessions SET heartbeat_wall = ? WHERE id = ?",
                (self._clock(), self.session),
            )

    def _run(self) -> None:
        while not self._stop.wait(self._interval):
            try:
                self.flush()
            except sqlite3.Error as error:  # disk full, file removed: stop, report at close
                self._error = error
                return
            except Exception:  # a bad batch must not end the log: count it, go on
                self.dropped += 1

    def close(self, clean: bool = True) -> None:
        """Commit what is pending, mark the session as ended cleanly, close the file.

        With ``clean=False`` the session is not marked as ended (nor ``manager_stop``
        logged): the next session on this log writes an ``outage`` for it, as after a crash.

        Raises
        ------
        FleetError
            If a background commit had failed.
        """
        if self._closed:
            return
        self._closed = True
        self._stop.set()
        self._writer.join()
        try:
            if self._error is None and not clean:
                self.flush()
            elif self._error is None:
                self.event(EventRow(wall=self._clock(), kind="manager_stop"))
                self.flush()
                with self._db:
                    self._db.execute(
                        "UPDATE sessions SET ended_wall = ? WHERE id = ?",
                        (self._clock(), self.session),
                    )
        finally:
            self._db.close()
        if self._error is not None:
            raise FleetError(f"{self.path}: writing the fleet log failed: {self._error}")


_SQLITE_INT = (-(2**63), 2**63)


def _storable(values: Any) -> bool:
    """Whether SQLite stores every value as given: None, a string of sane length, a float,
    or an integer of 64 bits (a larger one raises OverflowError inside the insert)."""
    for v in values:
        if v is None or isinstance(v, float):
            continue
        if isinstance(v, int):
            if not _SQLITE_INT[0] <= v < _SQLITE_INT[1]:
                return False
        elif isinstance(v, str):
            if len(v) > protocol.MAX_PAYLOAD:
                return False
        else:
            return False
    return True


def read_meta(db: sqlite3.Connection) -> dict[str, Any]:
    """Every ``meta`` entry, decoded from JSON."""
    return {k: json.loads(v) for k, v in db.execute("SELECT key, value FROM meta")}


def iter_states(db: sqlite3.Connection) -> Iterator[StateRow]:
    """Every stored state in scenario-time order (ties by arrival)."""
    for r in db.execute(f"SELECT {_STATE_COLUMNS} FROM states ORDER BY t, id"):
        yield StateRow(*r)


def read_events(db: sqlite3.Connection, kind: str | None = None) -> list[EventRow]:
    """Stored events (of one ``kind`` if given) in the order they were written."""
    query = "SELECT wall, kind, t, uav, detail FROM events"
    args: tuple[str, ...] = ()
    if kind is not None:
        query += " WHERE kind = ?"
        args = (kind,)
    return [
        EventRow(wall=w, kind=k, t=t, uav=u, detail=json.loads(d))
        for w, k, t, u, d in db.execute(query + " ORDER BY id", args)
    ]
