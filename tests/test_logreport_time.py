"""A fleet log's report keeps to the run's time: a future-dated row cannot stretch it."""

from __future__ import annotations

import math

import numpy as np

from tests.logged_flight import flight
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


def test_a_state_is_replayed_over_skipped_steps_and_not_guessed_over_lost_ones() -> None:
    """States at steps 0, 1 and 4. Numbered 0, 1, 2 the agent skipped two steps (it sent
    nothing): its vehicle held the command one period, then braked, so xi stops at 0.1 and
    the replay lands on the state at step 4. Numbered 0, 1, 4 two states were lost on the
    way: after its own command's period (step 2) where it was is not known."""
    sc = load_scenario(shipped_file("scenarios", "three_tubes.yaml"))
    h = sc.period
    assert h == 0.05
    skipped = frames(sc, flight("uav1", [0, 1, 4], lambda k, p: (1.0, 0.0), p0=(0.0, 0.0)),
                     [], t_end=0.2)  # fmt: skip
    lost = frames(sc, flight("uav1", [0, 1, 2, 3, 4], lambda k, p: (1.0, 0.0), p0=(0.0, 0.0),
                             lost=(2, 3)), [], t_end=0.2)  # fmt: skip
    for k in (2, 3):
        assert skipped.xi[k, 0, 0] == np.float32(h + h)  # one period past the last state
    assert lost.xi[2, 0, 0] == np.float32(h + h) and lost.status[2, 0] == 1
    assert np.isnan(lost.xi[3, 0, 0]) and lost.status[3, 0] == 0
