"""A fleet log's report keeps to the run's time: a future-dated row cannot stretch it."""

from __future__ import annotations

import math

import numpy as np

from utm.fleet.manager.recorder import EventRow, StateRow
from utm.fleet.run.logreport import frames, within_run
from utm.scenario import load_scenario
from utm.shipped import shipped_file


def _state(t: float) -> StateRow:
    return StateRow(
        uav="uav1", seq=0, t=t, sent_wall=0.0, recv_wall=0.0, px=0.0, py=0.0,
        vx=0.0, vy=0.0, xi_x=0.0, xi_y=0.0, vc_x=0.0, vc_y=0.0, l=1.0, v_max=0.1, leg=0,
        tube="AB", area="tube",
    )  # fmt: skip


def test_rows_dated_after_the_run_are_dropped_and_counted() -> None:
    """Before: one state dated 1e12 s made the frames span 2e13 control periods (4 GB, then
    a failure); now it and a future-dated `completed` are dropped, and counted."""
    sc = load_scenario(shipped_file("scenarios", "three_tubes.yaml"))
    states = [_state(0.0), _state(1.0), _state(1e12), _state(math.inf)]
    events = [
        EventRow(wall=0.0, kind="agent_ready", t=-3.0, uav="uav1"),
        EventRow(wall=0.0, kind="completed", t=1e12, uav="uav1"),
    ]
    kept_states, kept_events, dropped = within_run(sc, states, events, t_end=2.0)
    assert [s.t for s in kept_states] == [0.0, 1.0]
    assert [e.kind for e in kept_events] == ["agent_ready"]  # events before t = 0 stay
    assert dropped == 3
    traj = frames(sc, kept_states, kept_events, t_end=2.0)
    assert traj.t[-1] == 2.0 and len(traj.t) == 41


def _moving(t: float, seq: int) -> StateRow:
    """uav1 at xi = (t, 0), commanded 1 m/s along x."""
    return StateRow(
        uav="uav1", seq=seq, t=t, sent_wall=0.0, recv_wall=0.0, px=t, py=0.0,
        vx=1.0, vy=0.0, xi_x=t, xi_y=0.0, vc_x=1.0, vc_y=0.0, l=5.0, v_max=1.0, leg=0,
        tube="AB", area="tube",
    )  # fmt: skip


def test_a_state_is_carried_on_one_period_after_skipped_steps_and_on_over_lost_ones() -> None:
    """States at t = 0 and 0.05, then the next at 0.2. Numbered 0, 1, 2 the agent skipped
    two steps (it sent nothing): its vehicle held the command one period, then braked, so xi
    stops at 0.1. Numbered 0, 1, 4 two states were lost on the way: it flew on."""
    sc = load_scenario(shipped_file("scenarios", "three_tubes.yaml"))
    h = sc.period
    assert h == 0.05
    at = {0.1: 2, 0.15: 3}  # frame times -> frame index (frames every h from 0)
    skipped = frames(sc, [_moving(0.0, 0), _moving(h, 1), _moving(4 * h, 2)], [], t_end=0.2)
    lost = frames(sc, [_moving(0.0, 0), _moving(h, 1), _moving(4 * h, 4)], [], t_end=0.2)
    for t, k in at.items():
        assert skipped.xi[k, 0, 0] == np.float32(h + h)  # one period past the last state
        assert lost.xi[k, 0, 0] == np.float32(t)  # on along the command
