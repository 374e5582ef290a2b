"""The report says when a violation rests on frames carried forward over states the log lacks.

A UAV whose states stop in the log is held where it was last heard, braked (a hung agent's
vehicle brakes), so flying through it counts. But in the 1,000-UAV flights the manager refused
host-0's first 2 s of states (too old, over the rate budget): those UAVs flew on, the report
held them braked, and counted 35 separation violations on the frames it made up (all 35 of the
second flight's; its tube violations rest on logged states).
The sequence numbers tell the two apart: a hung UAV's next state is numbered right after its
last (it sent nothing), one whose states the log lacks jumps. Now the report counts such
``unlogged`` frames and, if there are violations, counts them again without those frames.
"""

from __future__ import annotations

from utm.fleet.manager.recorder import EventRow, StateRow
from utm.fleet.run.logreport import frames_and_gaps, unlogged_metrics
from utm.report.trajectories import replay_metrics
from utm.scenario import load_scenario
from utm.shipped import shipped_file

H = 0.05


def _row(uav: str, seq: int, t: float, x: float, vx: float, leg: int) -> StateRow:
    return StateRow(
        uav=uav, seq=seq, t=t, sent_wall=0.0, recv_wall=0.0, px=x, py=-1.5, vx=vx, vy=0.0,
        xi_x=x + vx / 5.0, xi_y=-1.5, vc_x=vx, vc_y=0.0, l=5.0, v_max=0.5, leg=leg,
        tube="CA", area="tube",
    )  # fmt: skip


def _log(next_seq: int) -> tuple[list[StateRow], list[EventRow]]:
    """uav6 on CA at x = 1.4 - 0.1 t until t = 1 s, then nothing logged until t = 4 s, its
    next state numbered ``next_seq``; uav1 flies along the same line at 0.4 m/s and passes
    x = 1.4 at t = 2.5 s, through where uav6 was last heard."""
    six = [_row("uav6", k, k * H, 1.5 - 0.1 * k * H, -0.1, 0) for k in range(21)]
    six.append(_row("uav6", next_seq, 4.0, 1.4 - (0.3 if next_seq > 21 else 0.0), -0.1, 0))
    one = [_row("uav1", k, k * H, 0.4 + 0.4 * k * H, 0.4, 1) for k in range(81)]
    states = sorted(six + one, key=lambda r: r.t)
    events = [EventRow(wall=0.0, kind="departed", t=0.0, uav=u) for u in ("uav1", "uav6")]
    return states, events


def _report(next_seq: int) -> dict:
    sc = load_scenario(shipped_file("scenarios", "three_tubes.yaml"))
    states, events = _log(next_seq)
    traj, unlogged = frames_and_gaps(sc, states, events, t_end=4.0)
    metrics = replay_metrics(traj, sc.airspace, sc).result(steps=len(traj.t), wall_s=0.0)
    return {**metrics, **unlogged_metrics(traj, unlogged, metrics, sc)}


def test_a_violation_on_a_uav_whose_states_the_log_lacks_is_said_to_rest_on_them() -> None:
    m = _report(next_seq=80)  # 59 states published between, none logged: it flew on
    assert m["separation_violations"] >= 1  # counted, as before: held braked at x = 1.4
    assert m["unlogged_uav_frames"] > 0
    assert 1.0 < m["unlogged_first_s"] < m["unlogged_last_s"] < 4.0
    assert m["separation_violations_logged"] == 0
    assert m["violations_on_unlogged_frames"]["separation"] == m["separation_violations"]


def test_a_violation_on_a_silent_uav_stands() -> None:
    m = _report(next_seq=21)  # numbered right after: it sent nothing, it hung there
    assert m["separation_violations"] >= 1
    assert m["unlogged_uav_frames"] == 0 and m["unlogged_first_s"] is None
    assert "separation_violations_logged" not in m  # nothing to count again


def test_a_uav_whose_first_states_are_missing_is_unlogged_until_its_first() -> None:
    sc = load_scenario(shipped_file("scenarios", "three_tubes.yaml"))
    states = [_row("uav6", 18 + k, 1.0 + k * H, 1.4, -0.1, 0) for k in range(10)]
    events = [EventRow(wall=0.0, kind="departed", t=0.1, uav="uav6")]
    traj, unlogged = frames_and_gaps(sc, states, events, t_end=1.5)
    i = [u.name for u in traj.uavs].index("uav6")
    before = (traj.t >= 0.1) & (traj.t < 1.0)
    assert unlogged[before, i].all() and not unlogged[~before, i].any()


def test_a_state_brought_on_over_lost_ones_is_unlogged_beyond_its_period() -> None:
    # The second flight's first "violation" (t = 69.1 s, 3.99996 m against 4): two UAVs held
    # at the bound by commands that flip each step; one state of each lost (seq 574 and 447),
    # the report brought both on along their last commands for two periods.
    sc = load_scenario(shipped_file("scenarios", "three_tubes.yaml"))
    states = [_row("uav6", 0, 0.0, 1.0, -0.1, 0), _row("uav6", 2, 3 * H, 1.0, -0.1, 0)]
    traj, unlogged = frames_and_gaps(sc, states, [], t_end=3 * H)
    i = [u.name for u in traj.uavs].index("uav6")
    assert unlogged[:, i].tolist() == [False, False, True, False]  # 2 h, 3 h: past the period
