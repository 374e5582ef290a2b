"""A neighbour whose process is alive but starved of CPU: silent, its tokens still there.

Replayed from the log of a 1,000-UAV host flight (README, Fleet): uav873's host stepped at
about 1.5 Hz for 4 s, its UAV braking after each step, while uav308 of another host flew up
behind it at 10 m/s and came within 0.73 m (2 r_s = 4 m). After the time-out the table then
let uav873 go as one that "may have left earshot" (``far + v_max (T - h) > r_d``: 9.1 + 2 >
11 m), so uav308's law never saw it again. Now a silent, live neighbour is held (braked) until
positive news lets it go: a newer state (heard, or the manager's) that puts all of where it
may be out of earshot, or its landing.
"""

from __future__ import annotations

import json
import os
import threading
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tests.fleet_support import free_port, wait_no_descendants
from tests.test_silent_neighbours import _agent_pid, _someone_behind
from utm.errors import FleetError
from utm.fleet.manager import recorder
from utm.fleet.manager.monitor import Monitor
from utm.fleet.manager.recorder import StateRow
from utm.fleet.run.processes import STALL_SIGNAL
from utm.fleet.run.runner import Fault, RunOptions, run_fleet
from utm.fleet.uav.neighbours import NeighbourTable
from utm.fleet.wire.last_states import plausible_news
from utm.fleet.wire.plausibility import Bounds
from utm.fleet.wire.protocol import (
    LANDED,
    MAX_LAST_STATES,
    Event,
    LastReply,
    LastRequest,
    State,
    encode,
)
from utm.scenario import load_scenario
from utm.shipped import shipped_file

PERIOD = 0.05
TIMEOUT = 5 * PERIOD  # the agents' and hosts' default neighbour time-out
R_D = 11.0  # r_s + r_a + 2 v_max / l of the flight: 2 + 5 + 2 * 10 / 5

# uav873's last state before a stall of 0.7 s (the log, t = 401.80 s), braked, command held.
STALLED = State(
    uav="uav873", seq=6134, t=401.8, wall=0.0,
    p=(412.9268, 857.4650), v=(-0.0184, -0.2333), xi=(412.9231, 857.4184),
    v_c=(-0.7870, -9.9690), l=5.0, v_max=10.0, leg=20, tube="n-205-m51_n-446-m210", area="tube",
)  # fmt: skip
FOLLOWER_P = (413.9137, 866.5418)  # uav308's position at t = 402.10 s, 9.1 m behind


def _table() -> NeighbourTable:
    table = NeighbourTable(TIMEOUT, period=PERIOD, hold_silent=True)
    table.token("alive", STALLED.uav, True, 401.0)  # its process is up: the token stays
    assert table.offer(STALLED, 401.8)
    table.listen(FOLLOWER_P, R_D)
    return table


def test_a_silent_live_neighbour_is_held_within_the_time_out():
    heard = _table().heard(401.8 + TIMEOUT - PERIOD)
    assert heard.uavs == [STALLED.uav]


def test_a_starved_neighbour_is_still_held_after_the_time_out():
    # 0.3 s of silence: past the time-out; it braked within v_max (T - h) of its last state.
    heard = _table().heard(402.1)
    assert heard.uavs == [STALLED.uav]


# uav658 of host-0 in the second 1,000-UAV flight (log, t = 530.40 s): committed on the west arm
# of junction n-172-m33, its host lagging; host-1's held UAV on the east arm 48 m away.
WEST = replace(
    STALLED, uav="uav658", seq=10608, t=530.4, p=(1587.6, 307.9), xi=(1587.68, 308.03),
    v=(0.4, 0.7), v_c=(9.56, 2.95), tube="n-253-m182_n-172-m33",
)  # fmt: skip
EAST_P = (1636.6, 320.5)
REGION = ((1609.456, 316.629), 51.772)  # the cluster's listen_region, which host-1 subscribes to


def _east_table(region: bool) -> NeighbourTable:
    table = NeighbourTable(TIMEOUT, period=PERIOD, hold_silent=True)
    table.token("alive", WEST.uav, True, 500.0)
    assert table.offer(WEST, 530.4)
    table.listen(EAST_P, R_D, ([REGION[0]], [REGION[1]]) if region else None)
    return table


def test_a_silent_neighbour_in_a_junction_region_we_hear_is_held():
    # 0.30 s of silence, 48 m from every UAV of the host: out of every r_d disk, but inside
    # the cluster region the junction rule reads. Let go there, the rule saw the arm empty
    # and released the opposite arm head-on into the core (the flight's gridlock).
    assert _east_table(region=False).heard(530.7).uavs == []
    assert _east_table(region=True).heard(530.7).uavs == [WEST.uav]


def test_a_neighbour_let_go_is_recalled_when_a_region_we_hear_covers_it():
    table = _east_table(region=False)
    assert table.heard(530.7).uavs == []
    table.listen(EAST_P, R_D, ([REGION[0]], [REGION[1]]))  # the host's UAV now approaches it
    assert table.heard(530.75).uavs == [WEST.uav]
    assert table.recalled == 1


# -- how a held silent neighbour is let go: only on positive news ---------------------------

FAR_P = (600.0, 857.0)  # where a neighbour that really left is, by the manager's newer word


def _newer(p: tuple[float, float], t: float, seq: int, area: str = "tube") -> State:
    return State(
        uav=STALLED.uav, seq=seq, t=t, wall=0.0, p=p, v=(0.0, -10.0), xi=p, v_c=(0.0, -10.0),
        l=5.0, v_max=10.0, leg=20, tube=STALLED.tube, area=area,
    )  # fmt: skip


def _asking_table() -> NeighbourTable:
    table = NeighbourTable(TIMEOUT, period=PERIOD, hold_silent=True, ask_every=1.0)
    table.token("alive", STALLED.uav, True, 401.0)
    assert table.offer(STALLED, 401.8)
    table.listen(FOLLOWER_P, R_D)
    return table


def test_a_held_silent_neighbour_is_asked_about_about_once_a_second():
    table = _asking_table()
    assert table.asking(401.9) == []  # not silent yet
    table.heard(402.1)
    assert table.asking(402.1) == [STALLED.uav]
    assert table.asking(402.5) == []  # asked 0.4 s ago
    assert table.asking(403.1) == [STALLED.uav]
    # no answer (the manager is down): held for as long as that lasts, asked again and again
    assert table.heard(430.0).uavs == [STALLED.uav] and table.asking(430.0) == [STALLED.uav]
    assert NeighbourTable(TIMEOUT, period=PERIOD, hold_silent=True).asking(500.0) == []


def test_asking_names_at_most_so_many_the_longest_unasked_first():
    table = NeighbourTable(TIMEOUT, period=PERIOD, hold_silent=True, ask_every=1.0)
    for k in range(5):
        table.offer(replace(_newer((0.0, float(k)), 1.0, 0), uav=f"u{k}"), 1.0)
    table.heard(2.0)
    first = table.asking(2.0, most=3)
    assert len(first) == 3
    rest = table.asking(2.1, most=3)  # the two not asked yet: asked about as soon as due
    assert sorted(first + rest) == [f"u{k}" for k in range(5)]


def test_the_managers_older_or_same_state_is_no_news_the_starved_neighbour_stays():
    table = _asking_table()
    table.heard(402.1)
    assert not table.offer_news(STALLED, 402.2)  # the manager heard no more than we did
    heard = table.heard(403.0)
    assert heard.uavs == [STALLED.uav] and table.news == 0
    # braked where it hung: its reach stays capped at v_max (T - h) = 2 m
    assert heard.reach[0] == pytest.approx(10.0 * (TIMEOUT - PERIOD), rel=1e-5)


def test_the_managers_newer_state_out_of_earshot_lets_a_neighbour_go():
    # lost messages (drop_rate): it flew on and away; the manager heard it
    table = _asking_table()
    table.heard(402.1)
    assert table.offer_news(_newer(FAR_P, 402.3, STALLED.seq + 10), 402.35)
    assert table.news == 1 and table.silent == 1  # still unheard by us
    assert table.heard(402.35).uavs == [STALLED.uav]  # fresh news: a neighbour like any other
    assert table.heard(402.7).uavs == [] and table.left == 1  # then silent, far out: let go


def test_a_newer_state_still_within_earshot_keeps_it_held_where_it_now_is():
    table = _asking_table()
    table.heard(402.1)
    moved = (STALLED.p[0], STALLED.p[1] + 0.5)
    assert table.offer_news(_newer(moved, 402.5, STALLED.seq + 1), 402.6)
    heard = table.heard(404.0)
    assert heard.uavs == [STALLED.uav] and tuple(heard.p[0]) == moved


def test_the_managers_landed_word_lets_it_go_for_good():
    table = _asking_table()
    table.heard(402.1)
    table.landed_news(STALLED.uav)
    assert table.heard(402.2).uavs == [] and table.landed == 1
    assert not table.offer(STALLED, 402.2)  # a late state does not bring it back
    assert not table.offer_news(_newer(FAR_P, 402.3, 1, area=LANDED), 402.3)
    table.landed_news("never-held")  # news about one not held changes nothing
    assert len(table) == 0 and table.landed == 1


def test_a_host_holds_it_while_any_of_its_uavs_may_hear_it():
    table = _asking_table()
    far_away = (FOLLOWER_P[0] + 500.0, FOLLOWER_P[1])
    table.listen([far_away, FOLLOWER_P], R_D)
    assert table.heard(402.1).uavs == [STALLED.uav]
    table.listen([far_away, (far_away[0] + 40.0, far_away[1])], R_D)  # none of them near
    assert table.heard(402.2).uavs == [] and table.left == 1


def test_the_bad_interval_between_questions_is_refused():
    with pytest.raises(FleetError):
        NeighbourTable(TIMEOUT, ask_every=0.0)


def test_by_name_requests_and_replies_round_trip_and_refuse_bad_input():
    request = LastRequest((0.0, 0.0), 0.0, ("uav873", "uav1"))
    assert LastRequest.decode(encode(request)) == request
    assert LastRequest.decode(encode(LastRequest((1.0, 2.0), 3.0))).uavs is None
    too_many = [f"u{k}" for k in range(MAX_LAST_STATES + 1)]
    for bad in (
        {"centre": [0, 0], "radius": 0, "uavs": "uav1"},
        {"centre": [0, 0], "radius": 0, "uavs": ["a/b"]},
        {"centre": [0, 0], "radius": 0, "uavs": [3]},
        {"centre": [0, 0], "radius": 0, "uavs": too_many},
    ):
        with pytest.raises(FleetError):
            LastRequest.decode(json.dumps(bad))
    reply = LastReply((STALLED,), ("uav9",))
    assert LastReply.decode(encode(reply)) == reply
    assert LastReply.decode(b'{"states": []}').landed == ()
    for bad in ({"states": [], "landed": "uav9"}, {"states": [], "landed": ["*"]}):
        with pytest.raises(FleetError):
            LastReply.decode(json.dumps(bad))


def test_only_news_of_uavs_asked_about_passes_and_is_checked_like_any_state():
    other = replace(STALLED, uav="uav999")
    wild = replace(STALLED, p=(1e9, 857.0), xi=(1e9, 857.0))
    answer = LastReply((STALLED, other, wild), ("uav873", "uav5"))
    bounds = Bounds(0.0, 2000.0, 0.0, 2000.0, 10.0, TIMEOUT, PERIOD)
    states, down = plausible_news(answer, {"uav873"}, 402.0, bounds)
    assert states == [STALLED] and down == ["uav873"]


def test_the_monitor_answers_by_name_with_those_in_the_air_and_those_down():
    sc = load_scenario(shipped_file("scenarios", "three_tubes.yaml"))
    monitor = Monitor(sc.params.r_s, sc.airspace.tubes)
    tube = next(iter(sc.airspace.tubes))
    for uav, area in (("up", "tube"), ("down", LANDED), ("failed", "tube")):
        monitor.appeared(uav, 0.0)
        monitor.state(StateRow(uav=uav, seq=1, t=1.0, sent_wall=0.0, recv_wall=0.0, px=0.0,
                               py=0.0, vx=0.0, vy=0.0, xi_x=0.0, xi_y=0.0, vc_x=0.0, vc_y=0.0,
                               l=5.0, v_max=1.0, leg=0, tube=tube, area=area))  # fmt: skip
    monitor.agent_event(Event("failed", "failed", 1.1, 0.0, 0, tube, (0.0, 0.0)))
    rows, down = monitor.last_of(["up", "down", "failed", "unknown"])
    assert [r.uav for r in rows] == ["up"] and down == ["down"]


def test_one_let_go_far_off_is_held_again_when_we_come_near_where_it_hung():
    # a follower far behind lets the silent one go (all of where it may be is beyond r_d);
    # a process starved of CPU publishes nothing, so coming near must bring it back
    table = _asking_table()
    behind = (FOLLOWER_P[0], FOLLOWER_P[1] + 30.0)
    table.listen(behind, R_D)
    assert table.heard(402.1).uavs == [] and table.left == 1
    table.listen(FOLLOWER_P, R_D)  # 2 s later, 9.1 m behind it
    heard = table.heard(404.1)
    assert heard.uavs == [STALLED.uav] and table.recalled == 1 and table.silent == 1
    assert table.asking(404.1) == [STALLED.uav]  # and asked about: it may have flown on
    # the manager says it did: let go again, at its newer state
    assert table.offer_news(_newer(FAR_P, 404.0, STALLED.seq + 44), 404.2)
    assert table.heard(404.6).uavs == [] and table.left == 2
    table.listen((FAR_P[0] + 200.0, FAR_P[1]), R_D)
    assert table.heard(405.0).uavs == []  # its newer state is not near us either


def test_a_host_recalls_among_hundreds_of_uavs():
    table = NeighbourTable(TIMEOUT, period=PERIOD, hold_silent=True, ask_every=1.0)
    for k in range(300):
        table.offer(replace(STALLED, uav=f"u{k}", p=(float(k) * 50.0, 0.0)), 401.8)
    table.listen(np.array([[-1000.0, 0.0]] * 400), R_D)
    assert table.heard(402.1).uavs == [] and table.left == 300
    ours = np.array([[50.0 * k + 5.0, 0.0] for k in (3, 7)] + [[-1000.0, 0.0]] * 398)
    table.listen(ours, R_D)  # 400 x 300: the tree
    assert sorted(table.heard(402.2).uavs) == ["u3", "u7"] and table.recalled == 2


# -- a real fleet: one agent's loop stalled while its session lives --------------------------


def test_the_stall_fault_parses_and_refuses_bad_input():
    fault = Fault.parse("stall-agent:uav3@60:4.5")
    assert (fault.kind, fault.uav, fault.at, fault.down) == ("stall-agent", "uav3", 60.0, 4.5)
    for bad in ("stall-agent:uav3@60", "stall-agent:uav3@-1:2", "stall-agent:@1:2"):
        with pytest.raises(FleetError):
            Fault.parse(bad)


@pytest.mark.slow
def test_a_starved_agent_is_flown_around_not_through(root: Path, tmp_path: Path) -> None:
    """Stall one agent's control loop for 10 s (processes.STALL_SIGNAL, what ``--fault
    stall-agent`` sends) when another UAV comes up behind it: its session and its alive token
    live on, so it is not lost, and it publishes nothing. Its neighbours hold it, braked, and
    fly around it; the others complete with no violation."""
    shipped = root / "scenarios" / "three_tubes.yaml"
    path = tmp_path / "three_tubes_one_lap.yaml"
    path.write_text(
        shipped.read_text()
        .replace("laps: 2", "laps: 1")
        .replace("../airspaces/", f"{root / 'airspaces'}/")
    )
    log = tmp_path / "run" / "fleet.sqlite"
    stalled: dict[str, float] = {}

    def stall() -> None:
        deadline = time.monotonic() + 120.0
        while time.monotonic() < deadline and "at" not in stalled:
            time.sleep(0.2)
            pid = _agent_pid("uav1")  # the slow UAV: the others come up behind it
            if pid is not None and _someone_behind(log, "uav1", 1.0, after=10.0):
                os.kill(pid, STALL_SIGNAL)
                stalled["at"] = time.time()
                time.sleep(10.0)
                os.kill(pid, STALL_SIGNAL)
                stalled["for"] = time.time() - stalled["at"]

    worker = threading.Thread(target=stall, daemon=True)
    worker.start()
    options = RunOptions(path, tmp_path / "run", speedup=3.0,
                         listen=f"tls/127.0.0.1:{free_port()}", figures=False)  # fmt: skip
    m = run_fleet(options).metrics
    worker.join(15.0)
    assert wait_no_descendants() == []
    assert stalled.get("for", 0.0) >= 10.0, "the agent was not stalled"
    assert m["all_completed"], m["completion_times_s"]
    assert m["separation_violations"] == 0 and m["physical_separation_violations"] == 0
    db = recorder.connect(log, readonly=True)
    try:
        infos = {e.uav: (e.detail or {})["info"] for e in recorder.read_events(db, "completed")}
        lost = [e.uav for e in recorder.read_events(db, "agent_lost")]
        gap = db.execute(
            "SELECT MAX(t - prev) FROM (SELECT t, LAG(t) OVER (ORDER BY t) AS prev "
            "FROM states WHERE uav = 'uav1')"
        ).fetchone()[0]
    finally:
        db.close()
    assert gap >= 3 * 10.0 * 0.9  # it published nothing for the 10 wall s (30 scenario s)
    assert "uav1" not in lost  # its session lived on: starved, not hung
    assert max(info["neighbours_silent_max"] for uav, info in infos.items() if uav != "uav1") >= 1
