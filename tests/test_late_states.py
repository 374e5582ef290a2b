"""Late states: older than the neighbour time-out when they arrive, newer than what is held.

In the 1,000-UAV flights a host whose step took about 130 ms (its work p99) published states
that reached the other host more than the 0.25 s time-out after their stamps. Every receiver
refused them ("time stamp too old": 35,742 and 53,017 at the two hosts), so it held the older
state it had, as silent, with its reach capped as if its sender had braked, while that host's
UAVs flew on; its junction rule took them as braked where they stood. In the second flight's
gridlock (t = 530.7 s) host-1 released the east arm of n-172-m33 on such a view of host-0's
west-arm UAVs (uav658's state of 530.40 s had reached the manager 0.146 s late, the next one,
530.50 s, 0.285 s late).

Now a receiver takes a late state if it is newer than the one held (up to 40 periods old:
``plausibility.LATE_PERIODS``), and a sender is silent (hung, braked) only once nothing has
arrived from it for the time-out: its reach grows from the stamp until then
(docs/protocol.md, "Late states").
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from agents.link import RejectionLog, StateGate
from utm.control import vehicle
from utm.fleet.uav.neighbours import Heard, Inbox, NeighbourTable
from utm.fleet.uav.pilot import DONE, FLYING, LANDING, Pilot, PilotUAV, junctions_of
from utm.fleet.wire.plausibility import Bounds, SenderBudget, check_state
from utm.fleet.wire.protocol import LANDED, State, TubeSpec
from utm.scenario import Scenario, load_scenario

PERIOD = 0.05
TIMEOUT = 5 * PERIOD
V_MAX = 10.0
SPEED = math.hypot(9.56, 2.95)  # WEST's command, a little above its v_max: its reach's speed
SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"

# uav658 (host-0, west arm of n-172-m33) at t = 530.40 s in the second flight's log.
WEST = State(
    uav="uav658", seq=10608, t=530.4, wall=0.0, p=(1587.6, 307.9), v=(0.4, 0.7),
    xi=(1587.68, 308.04), v_c=(9.56, 2.95), l=5.0, v_max=V_MAX, leg=20,
    tube="n-253-m182_n-172-m33", area="tube",
)  # fmt: skip


def _bounds() -> Bounds:
    tube = TubeSpec("t", "a", "b", (0.0, 0.0), (2000.0, 2000.0), 10.0)
    return Bounds.of_tubes([tube], [], margin=11.0, v_max=V_MAX, timeout=TIMEOUT, period=PERIOD)


def test_the_gate_takes_a_late_state_and_refuses_one_from_the_far_past() -> None:
    inbox, log = Inbox(), RejectionLog()
    gate = StateGate(0.0, 1.0, inbox, SenderBudget(1e6, 1e6), log, [])
    gate.bounds = _bounds()
    gate.take(WEST, 0.0, WEST.t + 0.285)  # 530.50's lateness: past the 0.25 s time-out
    assert [s for s, _ in inbox.take(math.inf)] == [WEST]
    gate.take(replace(WEST, seq=1), 0.0, WEST.t + 2.5)
    assert inbox.take(math.inf) == [] and log.rejections.summary() == {"time stamp too old": 1}


def test_a_receiver_that_stalled_takes_the_backlog_it_missed() -> None:
    # The manager in the first flights: host-0's first 2 s of states came at once, and a
    # burst of one second's worth refused half of each UAV's. Now 2 wall s worth pass at once.
    budget = SenderBudget.for_states(20.0, 1.0)
    assert all(budget.take_each(["uav3"] * 40, 100.0))
    assert not budget.take("uav3", 100.0)  # beyond it, a flood is cut to twice the rate


def _lagging(lag: float, until: float) -> NeighbourTable:
    """A table that heard WEST's sender every period up to ``until``, each state ``lag`` s
    after its stamp."""
    table = NeighbourTable(TIMEOUT, period=PERIOD, hold_silent=True)
    table.token("alive", WEST.uav, True, 500.0)
    k = 0
    while WEST.t + k * PERIOD + lag <= until + 1e-9:
        s = replace(WEST, seq=WEST.seq + k, t=WEST.t + k * PERIOD)
        assert table.offer(s, s.t + lag)
        k += 1
    table.listen((1590.0, 310.0), 11.0)
    return table


def test_a_neighbour_whose_states_arrive_late_is_not_braked() -> None:
    # Every state 0.30 s old on arrival: older than the time-out, yet its sender flies on.
    table = _lagging(0.30, until=531.0)
    heard = table.heard(531.0)
    assert heard.uavs == [WEST.uav]
    assert heard.age[0] == pytest.approx(0.30)
    assert heard.braked is not None and not heard.braked[0]
    # What it may have flown since its stamp, on commands not heard: not capped at T - h.
    assert heard.reach[0] == pytest.approx(SPEED * (0.30 - PERIOD))
    assert table.silent == 0 and table.late > 0 and table.lag(WEST.uav) == pytest.approx(0.30)


def test_silence_counts_from_the_last_arrival() -> None:
    table = _lagging(0.30, until=531.0)  # the last state, 530.70 s, came at 531.00 s
    held = table.heard(531.0 + TIMEOUT - 0.01)
    assert held.braked is not None and not held.braked[0]
    gone = table.heard(531.0 + TIMEOUT + 0.2)  # nothing for longer than the time-out: hung
    assert gone.uavs == [WEST.uav] and gone.braked is not None and gone.braked[0]
    assert gone.reach[0] == pytest.approx(SPEED * (0.30 + TIMEOUT - PERIOD))  # frozen
    assert table.silent == 1


def test_a_lag_is_remembered_for_a_second() -> None:
    # One state 0.28 s late among timely ones: the next may be as late, so a gap that long
    # after a timely state is not yet silence; a second later the lag is forgotten.
    table = NeighbourTable(TIMEOUT, period=PERIOD, hold_silent=True)
    table.offer(WEST, WEST.t + 0.28)
    table.offer(replace(WEST, seq=WEST.seq + 1, t=WEST.t + PERIOD), WEST.t + PERIOD + 0.01)
    assert table.lag(WEST.uav) == pytest.approx(0.28)
    later = replace(WEST, seq=WEST.seq + 30, t=WEST.t + 1.5)
    table.offer(later, later.t + 0.01)
    assert table.lag(WEST.uav) == pytest.approx(0.01)


def test_the_manager_s_word_does_not_make_a_sender_late() -> None:
    # A held silent neighbour's newer state from the manager may be seconds old: it moves
    # the neighbour on, but it is no sign that its states arrive late.
    table = NeighbourTable(TIMEOUT, period=PERIOD, hold_silent=True, ask_every=1.0)
    table.token("alive", WEST.uav, True, 500.0)
    assert table.offer(WEST, WEST.t)
    table.listen((1590.0, 310.0), 11.0)
    assert table.heard(WEST.t + 1.0).braked.tolist() == [True]  # type: ignore[union-attr]
    news = replace(WEST, seq=WEST.seq + 20, t=WEST.t + 0.5)
    assert table.offer_news(news, WEST.t + 3.0)  # 2.5 s old: beyond the outer bound, taken
    assert table.lag(WEST.uav) == 0.0
    assert table.heard(WEST.t + 3.0).reach[0] == pytest.approx(SPEED * (TIMEOUT - PERIOD))


def test_a_state_from_the_far_past_is_not_taken() -> None:
    table = NeighbourTable(TIMEOUT, period=PERIOD, hold_silent=True)
    assert not table.offer(WEST, WEST.t + 2.01)
    assert table.offer(WEST, WEST.t + 1.99)


def test_a_late_neighbour_far_off_does_not_hold_a_start() -> None:
    # Departures: each aged neighbour anywhere within its own reach. Before, every start was
    # kept clear of every neighbour by the largest reach heard: one state 1.4 s late (the
    # flights' worst, reach 13.5 m) 100 m away held a start 10 m from a fresh neighbour.
    scenario = load_scenario(SCENARIOS / "junctions" / "t_head_on.yaml")
    scenario = replace(scenario, uavs=(replace(scenario.uavs[0], departure=1.0),))
    pilot = Pilot([PilotUAV.of_scenario(scenario, 0)], scenario.params, scenario.r_d,
                  PERIOD, margin=0.0, junctions=None, history_steps=7)  # fmt: skip
    start = pilot.starts[0]
    near = (start[0] + 2 * scenario.params.r_s + 1.0, start[1])  # fresh, just clear of it

    def heard(reach_far: float, reach_near: float = 0.0) -> Heard:
        xi = np.array([near, (start[0] + 100.0, start[1])])
        return Heard(xi, np.array([reach_near, reach_far]), np.array([PERIOD, 1.4]), xi.copy(),
                     ["WJ", "WJ"], ["fresh", "late"])  # fmt: skip

    assert pilot.departures(1.0, heard(13.5)).tolist() == [0]
    pilot.phase[0] = 0  # WAITING again
    assert pilot.departures(1.0, heard(0.0, reach_near=1.5)).tolist() == []  # its own: held


# -- two hosts in-process, one heard late: the law and the junction rule on late views --------


def _state(pilot: Pilot, k: int, step: int, p, v, xi, v_c, area: str = "tube") -> State:
    return State(
        uav=pilot.names[k], seq=step, t=step * PERIOD, wall=0.0, p=tuple(p), v=tuple(v),
        xi=tuple(xi), v_c=tuple(v_c), l=float(pilot.l[k]), v_max=float(pilot.v_max[k]),
        leg=int(pilot.leg[k]), tube=pilot.tube(k), area=area,
    )  # fmt: skip


def fly_two_hosts(
    scenario: Scenario, lag_steps: int, window: int, steps: int
) -> tuple[float, int, int, list[int]]:
    """Two hosts (the first and the second half of the UAVs), each a Pilot on its own
    NeighbourTable behind the plausibility check, over an in-memory bus: every state reaches
    its own host one step later, the other host one step later too but, in every second
    spell of ``window`` steps, ``lag_steps`` steps later (both hosts slow at once, their
    steps taking longer than the time-out, as in the flights' loaded spells). The smallest
    filtered distance between two flying UAVs of different hosts, how many completed, of how
    many, and the refusals."""
    n, h = scenario.n_uav, scenario.period
    timeout = 5 * h
    geometry = junctions_of(scenario)
    groups = [list(range(n // 2)), list(range(n // 2, n))]
    bounds = Bounds.of_fleet(
        [TubeSpec.from_tube(t) for t in scenario.airspace.tubes.values()],
        [u.start for u in scenario.uavs], r_a=scenario.params.r_a, r_s=scenario.params.r_s,
        r_d=scenario.r_d, v_max=max(u.v_max for u in scenario.uavs), timeout=timeout, period=h,
    )  # fmt: skip
    pilots, tables = [], []
    for group in groups:
        pilots.append(Pilot(
            [PilotUAV.of_scenario(scenario, i) for i in group], scenario.params, scenario.r_d,
            h, margin=0.0, junctions=geometry, history_steps=2 + 40, neighbour_timeout=timeout,
        ))  # fmt: skip
        tables.append(NeighbourTable(timeout, n, period=h, hold_silent=True))
    p = [np.full((len(g), 2), np.nan) for g in groups]
    v = [np.zeros((len(g), 2)) for g in groups]
    bus: list[tuple[int, int, State]] = []  # (due step, receiving host, state)
    refused = [0, 0]
    closest, done = math.inf, 0
    for step in range(steps):
        t = step * h
        slow = (step // window) % 2 == 1
        for host, table in enumerate(tables):
            due = [s for k, r, s in bus if r == host and k <= step]
            for s in due:
                if check_state(s, t, bounds) is None:
                    table.offer(s, t)
                else:
                    refused[host] += 1
        bus = [(k, r, s) for k, r, s in bus if k > step]
        xis = []
        for host, (pilot, table) in enumerate(zip(pilots, tables, strict=True)):
            air = np.flatnonzero(pilot.phase == FLYING)
            table.listen(p[host][air] if air.size else np.zeros((0, 2)), scenario.r_d)
            heard = table.heard(t)
            go = pilot.departures(t, heard)
            p[host][go], v[host][go] = pilot.starts[go], pilot.v0[go]
            c = pilot.commands(step, t, p[host], v[host], heard)
            rows = c.rows
            xis.append(c.xi)
            new_p, new_v = vehicle.step(p[host][rows], v[host][rows], c.v_c,
                                        pilot.l[rows, None], h)  # fmt: skip
            for n_row, k in enumerate(rows.tolist()):
                s = _state(pilot, k, step, p[host][k], v[host][k], c.xi[n_row], c.v_c[n_row])
                for receiver, lag in ((host, 1), (1 - host, lag_steps if slow else 1)):
                    bus.append((step + lag, receiver, s))
            p[host][rows], v[host][rows] = new_p, new_v
            landed = pilot.arrivals(p[host])
            for k in landed.completed.tolist():
                xi = p[host][k] + v[host][k] / pilot.l[k]
                s = _state(pilot, k, step + 1, p[host][k], v[host][k], xi, (0.0, 0.0), LANDED)
                for receiver, lag in ((host, 1), (1 - host, lag_steps if slow else 1)):
                    bus.append((step + lag, receiver, s))
            done += landed.completed.size
            pilot.phase[pilot.phase == LANDING] = DONE
        if len(xis[0]) and len(xis[1]):
            gaps = np.hypot(xis[0][:, None, 0] - xis[1][None, :, 0],
                            xis[0][:, None, 1] - xis[1][None, :, 1])  # fmt: skip
            closest = min(closest, float(gaps.min()))
        if done == n:
            break
    return closest, done, n, refused


def test_two_hosts_heard_late_in_spells_pass_a_head_on_t() -> None:
    """The gridlock's junction, small: 6 + 6 UAVs meet head-on at a T, each arm one host,
    each hearing the other's states 0.30 s after their stamps (6 periods, past the 0.25 s
    time-out) in every second spell of 1.5 s. With late states refused (the old rule) the
    junction locks: 1 of 12 completed in 200 s; late states taken, all complete, apart."""
    scenario = load_scenario(SCENARIOS / "junctions" / "t_head_on.yaml")
    scenario = replace(scenario, uavs=scenario.uavs[:6] + scenario.uavs[30:36])
    closest, done, n, refused = fly_two_hosts(scenario, lag_steps=6, window=30, steps=4000)
    assert closest >= 2 * scenario.params.r_s - 1e-6
    assert done == n
    assert refused == [0, 0]
