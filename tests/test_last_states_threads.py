"""Questions to the manager's last states cost no Python thread each: zenoh-python runs a
bare callable of ``Session.get`` on a thread of its own per query (its indirect mode), and a
host asks about a few cells every step (a profile of the 1,000-UAV city: ~6,000 such threads
in 420 s, ~1 ms of the host's step to start each)."""

from __future__ import annotations

import threading
import time

import pytest
import zenoh

from utm.fleet.wire import protocol as proto
from utm.fleet.wire.last_states import ask_last
from utm.fleet.wire.zenoh_config import session_config

ASKS = 30


def test_questions_are_answered_without_a_thread_each(monkeypatch: pytest.MonkeyPatch) -> None:
    session = zenoh.open(session_config("peer", listen=["tcp/127.0.0.1:0"]))
    try:
        reply = proto.encode(proto.LastReply(()))

        def answer(query: zenoh.Query) -> None:
            query.reply(query.key_expr, reply, encoding=zenoh.Encoding(proto.ENCODING))

        queryable = session.declare_queryable(proto.last_key("utm"), answer)
        got: list[object] = []
        lock = threading.Lock()

        def on_states(states: list[proto.State] | None) -> None:
            with lock:
                got.append(states)

        started = []
        start = threading.Thread.start

        def counted(thread: threading.Thread) -> None:
            started.append(thread.name)
            start(thread)

        monkeypatch.setattr(threading.Thread, "start", counted)
        for _ in range(ASKS):
            ask_last(session, "utm", "uav1", (0.0, 0.0), 10.0, on_states)
        deadline = time.time() + 10.0
        while len(got) < ASKS and time.time() < deadline:
            time.sleep(0.01)
        assert got == [[]] * ASKS  # every question answered (no states near)
        assert len(started) < 5, f"{len(started)} threads started for {ASKS} questions"
        queryable.undeclare()
    finally:
        session.close()
