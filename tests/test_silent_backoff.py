"""Questions about silent neighbours back off when the manager has no news (the herd).

When a host stalls, every other process holds all its UAVs silent (~500 in the 1,000-UAV
flights) and asked the manager about each once a wall second: four questions of 128 names a
second, exactly while the machine is loaded, although the manager, which hears the stalled host
no more than they do, has nothing newer on any of them. Now a name the answer had no news of is
asked about after twice the interval each time, up to 8 s (``neighbours.ASK_BACKOFF``), and
news resets it.
"""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from utm.fleet.uav.neighbours import ASK_BACKOFF, NeighbourTable
from utm.fleet.wire import last_states
from utm.fleet.wire.last_states import SilentQuestions
from utm.fleet.wire.plausibility import Bounds
from utm.fleet.wire.protocol import LastReply, State, TubeSpec

PERIOD = 0.05
TIMEOUT = 5 * PERIOD
BASE = State(
    uav="u0", seq=1, t=10.0, wall=0.0, p=(100.0, 100.0), v=(0.0, 0.0), xi=(100.0, 100.0),
    v_c=(0.0, 0.0), l=5.0, v_max=10.0, leg=0, tube="t", area="tube",
)  # fmt: skip
BOUNDS = Bounds.of_tubes([TubeSpec("t", "a", "b", (0.0, 0.0), (400.0, 400.0), 10.0)], [],
                         margin=11.0, v_max=10.0, timeout=TIMEOUT, period=PERIOD)  # fmt: skip


def _stalled_host(n: int) -> NeighbourTable:
    """A table holding n neighbours of one stalled host, all silent since t = 10 s."""
    table = NeighbourTable(TIMEOUT, 2 * n, period=PERIOD, hold_silent=True, ask_every=1.0)
    for k in range(n):
        table.token("alive", f"u{k}", True, 0.0)
        assert table.offer(replace(BASE, uav=f"u{k}", p=(100.0 + k % 20, 100.0 + k // 20),
                                   xi=(100.0 + k % 20, 100.0 + k // 20)), 10.0)  # fmt: skip
    table.listen((110.0, 112.0), 50.0)  # every one of them within earshot
    table.heard(10.5)
    assert table.silent == n
    return table


class _Manager:
    """``ask_about`` stood in for: answers each question at once, from what it last heard."""

    def __init__(self, newer: dict[str, State] | None = None) -> None:
        self.newer = newer or {}
        self.names = 0

    def ask_about(self, session, fleet, asker, uavs, on_news) -> None:
        self.names += len(uavs)
        on_news(LastReply(tuple(self.newer[u] for u in uavs if u in self.newer)))


def _fly(monkeypatch: pytest.MonkeyPatch, table: NeighbourTable, manager: _Manager,
         start: float, seconds: float) -> None:  # fmt: skip
    """The loop's steps from ``start`` for ``seconds`` (scenario = wall at 1x), one question
    allowed at each."""
    monkeypatch.setattr(last_states, "ask_about", manager.ask_about)
    questions = SilentQuestions("utm")
    t = start
    while t < start + seconds:
        table.heard(t)
        questions._last_ask = -math.inf  # the wall-clock gap between questions: not tested here
        questions.step(table, object(), "me", t, BOUNDS)  # type: ignore[arg-type]
        t += PERIOD


def test_a_stalled_host_is_asked_about_ever_less_often(monkeypatch: pytest.MonkeyPatch) -> None:
    table, manager = _stalled_host(500), _Manager()
    _fly(monkeypatch, table, manager, 10.5, 30.0)
    # Once a second each (the rule before): 500 x 30 = 15,000 names. With the back-off, at
    # 10.5, 12.5, 16.5, 24.5 and 32.5 s: 5 a name.
    assert manager.names == table.asked == 500 * 5
    assert table.silent == 500  # still held: no news is no reason to let go


def test_news_still_lets_one_that_left_go(monkeypatch: pytest.MonkeyPatch) -> None:
    table = _stalled_host(3)
    _fly(monkeypatch, table, _Manager(), 10.5, 8.0)  # asked at 10.5, 12.5, 16.5 s: now 8 s
    # u1 flew on where we do not hear it: the manager now has a newer state of it.
    moved = replace(BASE, uav="u1", seq=90, t=17.0, p=(300.0, 300.0), xi=(300.0, 300.0))
    later = _Manager({"u1": moved})
    _fly(monkeypatch, table, later, 18.5, 6.5)  # asked again at 24.5 s: news, let go
    assert later.names == 3 and table.news == 1
    assert sorted(s.uav for s in table.states(25.0)) == ["u0", "u2"]  # u1 out of earshot
    _fly(monkeypatch, table, later, 25.0, 7.0)  # the others still wait 8 s (to 32.5 s)
    assert later.names == 3


def test_the_wait_doubles_to_its_cap_and_news_resets_it() -> None:
    table = _stalled_host(1)
    assert table.asking(11.0) == ["u0"]
    table.no_news(["u0"])
    assert table.asking(12.5) == []  # waits 2 s now
    assert table.asking(13.0) == ["u0"]
    table.no_news(["u0"])
    table.no_news(["u0"])
    table.no_news(["u0"])  # 16 s would be beyond the cap
    assert table.asking(13.0 + ASK_BACKOFF - 0.01) == []
    assert table.asking(13.0 + ASK_BACKOFF) == ["u0"]
    fresh = replace(BASE, seq=50, t=21.0)
    assert table.offer_news(fresh, 21.05)  # news (still near us: held) resets the wait
    assert table.asking(22.1) == ["u0"]
