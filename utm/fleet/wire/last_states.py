"""Asking the manager for the last states of the UAVs in the air (docs/protocol.md, "Last
states"): the one request and the one check of its answer, for agents and hosts alike.

A UAV that starts listening to a cell cannot know who hung there before it listened (a hung
process sends nothing); the manager, which logs every state, can tell. Only the manager may
answer (the ACL), and its answer can only add obstacles (``NeighbourTable.offer_last``): no
manager, no answer, and the table holds what it heard itself. Asked by name about silent
neighbours (:func:`ask_about`), its newer word is what lets the table release one that left
unheard (``NeighbourTable.offer_news``, ``landed_news``).
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable, Container, Sequence

import zenoh

from utm.errors import FleetError
from utm.fleet.uav.neighbours import NeighbourTable
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.plausibility import Bounds, check_state

LAST_TIMEOUT = 2.0
"""How long a last-state query waits for the manager, s."""


def ask_last(
    session: zenoh.Session,
    fleet: str,
    asker: str,
    centre: tuple[float, float],
    radius: float | None,
    on_states: Callable[[list[proto.State] | None], None],
) -> None:
    """Ask, as UAV ``asker`` (its own key: the ACL), for the last states of the UAVs in the
    air within ``radius`` of ``centre`` (None: all). ``on_states`` gets them on a Zenoh
    thread, or None for a malformed answer; no call at all without an answer."""
    request = proto.LastRequest((float(centre[0]), float(centre[1])), radius)
    _ask(session, fleet, asker, request, lambda r: on_states(None if r is None else list(r.states)))


def ask_about(
    session: zenoh.Session,
    fleet: str,
    asker: str,
    uavs: Sequence[str],
    on_news: Callable[[proto.LastReply | None], None],
) -> None:
    """Ask, as UAV ``asker``, for the last states of the silent neighbours ``uavs`` by name
    (``NeighbourTable.asking``). ``on_news`` gets the reply (its ``states`` and ``landed``)
    on a Zenoh thread, or None for a malformed one; no call at all without an answer."""
    names = tuple(uavs[: proto.MAX_LAST_STATES])
    _ask(session, fleet, asker, proto.LastRequest((0.0, 0.0), 0.0, names), on_news)


def _ask(
    session: zenoh.Session,
    fleet: str,
    asker: str,
    request: proto.LastRequest,
    on_reply_decoded: Callable[[proto.LastReply | None], None],
) -> None:
    def on_reply(reply: zenoh.Reply) -> None:
        if reply.ok is None:
            return
        try:
            answer = proto.LastReply.decode(reply.ok.payload.to_bytes())
        except FleetError:
            on_reply_decoded(None)
            return
        on_reply_decoded(answer)

    try:
        session.get(
            proto.last_key(fleet, asker),
            # Direct: on Zenoh's thread. A plain callable gets a Python thread of its own per
            # query (indirect), which a host asking about a few cells every step paid for:
            # ~1 ms of its step to start each, and thousands of threads over a flight.
            zenoh.handlers.Callback(on_reply, indirect=False),
            payload=proto.encode(request),
            encoding=proto.ENCODING,
            timeout=LAST_TIMEOUT,
            consolidation=zenoh.ConsolidationMode.NONE,
        )
    except zenoh.ZError:
        return  # the session is closing


def plausible_last(
    states: list[proto.State], own: Container[str], t_now: float, bounds: Bounds | None
) -> list[proto.State]:
    """The answer's states that are not ours and pass the checks of any state, but for their
    age (they are old on purpose); at most :data:`protocol.MAX_LAST_STATES`."""
    if bounds is None:
        return []
    fine = [
        s for s in states if s.uav not in own and check_state(s, min(s.t, t_now), bounds) is None
    ]
    return fine[: proto.MAX_LAST_STATES]


def plausible_news(
    answer: proto.LastReply, asked: Container[str], t_now: float, bounds: Bounds | None
) -> tuple[list[proto.State], list[str]]:
    """Of the manager's answer to :func:`ask_about`: the states of UAVs we asked about that
    pass the checks of any state but their age, and the asked UAVs it says are down."""
    states = plausible_last([s for s in answer.states if s.uav in asked], (), t_now, bounds)
    return states, [u for u in answer.landed if u in asked]


ASK_SILENT_EVERY = 1.0
"""Wall s between two questions about one silent neighbour (``NeighbourTable(ask_every=)``
takes it in scenario s: times the speed-up)."""

ASK_GAP = 0.25
"""Least wall s between two by-name questions of one process (the manager's answer budget
per asker, docs/protocol.md): the names due meanwhile go together."""


class SilentQuestions:
    """A process's questions to the manager about its table's silent neighbours, by name,
    and the answers, from Zenoh's threads to the control loop (agents and hosts alike).

    Parameters
    ----------
    fleet : str
        The fleet's name (the key of the manager's ``last/`` service).
    """

    def __init__(self, fleet: str) -> None:
        self.fleet = fleet
        self.asked = 0
        self._lock = threading.Lock()
        self._answers: list[tuple[proto.LastReply, frozenset[str]]] = []  # with what we asked
        self._last_ask = -math.inf

    def step(
        self,
        table: NeighbourTable,
        session: zenoh.Session | None,
        asker: str,
        t_now: float,
        bounds: Bounds | None,
    ) -> None:
        """On the loop: the answers received since the last step into ``table`` (a newer
        state, checked like any state but for its age; or its landing; names it had nothing
        newer on are asked about less often, ``table.no_news``), then a question about the
        silent neighbours due (``table.asking``), in the name of UAV ``asker``."""
        with self._lock:
            answers, self._answers = self._answers, []
        for answer, asked in answers:
            states, down = plausible_news(answer, asked, t_now, bounds)
            news = set(down)
            for state in states:
                if table.offer_news(state, t_now):
                    news.add(state.uav)
            for uav in down:
                table.landed_news(uav)
            table.no_news(asked - news)
        wall = time.time()
        if session is None or wall - self._last_ask < ASK_GAP:
            return
        names = table.asking(t_now, proto.MAX_LAST_STATES)
        if not names:
            return
        self._last_ask = wall
        self.asked += 1
        asked = frozenset(names)
        ask_about(session, self.fleet, asker, names, lambda a: self._on_news(a, asked))

    def _on_news(self, answer: proto.LastReply | None, asked: frozenset[str]) -> None:
        """Zenoh callback thread: one answer to the question about ``asked`` (None,
        malformed: nothing learnt)."""
        if answer is None:
            return
        with self._lock:
            if len(self._answers) < 100:  # bounded even if the loop is stalled
                self._answers.append((answer, asked))
