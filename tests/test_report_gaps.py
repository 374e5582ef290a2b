"""The fleet report fills the frames between logged states as the vehicles flew them.

In the third 1,000-UAV flight no two published states of one stamp were closer than 4.118 m
(2 r_s = 4), yet the report counted 168 separation violations: pairs held at the bound by
commands flipping each step, a state of each missing from the log, brought on along their
last commands for several periods into each other. Now a gap between two states numbered one
after the other is replayed by the vehicle model (the command one period, then zero) and
checked against the next state; frames over states the log lacks are unverifiable: out of
the headline, bounded apart (``utm.fleet.run.gap_replay``, ``frame_accounting``).
"""

from __future__ import annotations

import numpy as np
import pytest

from agents.vehicle import SimulatedVehicle
from tests.logged_flight import H, flight
from utm.fleet.manager.recorder import EventRow, StateRow
from utm.fleet.run.frame_accounting import accounting_keys, segment_gaps
from utm.fleet.run.gap_replay import HELD, LOGGED, REPLAYED, UNVERIFIABLE
from utm.fleet.run.logreport import frames_and_gaps
from utm.report.trajectories import replay_metrics
from utm.scenario import load_scenario
from utm.shipped import shipped_file

Y = -1.5  # the centreline of tube CA, which uav6 (leg 0) and uav1 (leg 1) both fly
SIX, ONE = 5, 0  # their rows


def _scenario():
    return load_scenario(shipped_file("scenarios", "three_tubes.yaml"))


def _report(
    states: list[StateRow], t_end: float, blind=(), completed: float | None = None
) -> tuple[dict, object, object]:
    sc = _scenario()
    states = sorted(states, key=lambda r: r.t)
    events = [EventRow(wall=0.0, kind="departed", t=0.0, uav=u) for u in ("uav1", "uav6")]
    if completed is not None:
        events.append(EventRow(wall=0.0, kind="completed", t=completed, uav="uav6"))
    traj, gaps = frames_and_gaps(sc, states, events, t_end=t_end, blind=blind)
    metrics = replay_metrics(traj, sc.airspace, sc).result(steps=len(traj.t), wall_s=0.0)
    return {**metrics, **accounting_keys(traj, gaps, metrics, sc)}, traj, gaps


def _flipping(sign: float):
    """Held at the bound: 0.2 m/s towards the other on even steps, away on odd ones."""
    return lambda k, p: (sign * (0.2 if k % 2 == 0 else -0.2), 0.0)


def _pair(steps: list[int], lost: tuple[int, ...] = ()) -> list[StateRow]:
    """uav6 at xi = 1.0 and uav1 at 1.4 on CA (x decreasing along it), 2 r_s = 0.32 m: each
    step they come 0.02 m closer, the next 0.02 m apart again (0.38-0.40 m)."""
    six = flight("uav6", steps, _flipping(+1.0), p0=(1.0, Y), v_max=0.2, lost=lost, leg=0)
    one = flight("uav1", steps, _flipping(-1.0), p0=(1.4, Y), v_max=0.2, lost=lost, leg=1)
    return six + one


def test_skipped_steps_are_replayed_as_the_vehicles_flew_them() -> None:
    # Both skip steps 11-19 (a late host): states numbered 0..10, then 11 at step 20.
    steps = [*range(11), *range(20, 41)]
    m, traj, gaps = _report(_pair(steps), t_end=40 * H)
    assert m["separation_violations"] == 0 and m["tube_violations"] == 0
    assert (gaps.kind[11:20, [SIX, ONE]] == REPLAYED).all()
    assert (gaps.kind[:11, [SIX, ONE]] == LOGGED).all() and m["uav_frames"]["unverifiable"] == 0
    # The frames are where the vehicle was: the command one period, then braked.
    truth = SimulatedVehicle((1.0, Y), (0.0, 0.0), 5.0, 0.0, hold=H)
    for k in range(20):
        p, _ = truth.state(k * H)
        if k in steps:
            truth.command(k * H, np.array(_flipping(+1.0)(k, p)))
        np.testing.assert_allclose(traj.p[k, SIX], p, atol=1e-6)
    replay = m["replay"]
    assert replay["gaps_of_skipped_steps"] == 2 and replay["gaps_missed"] == 0
    assert replay["skipped_steps"]["residual_p_max_m"] < 1e-9


def test_a_hole_in_the_numbers_is_unverifiable_and_bounded_not_guessed() -> None:
    # Both step at 0..10, 15 and 20..40; state 11 (step 15) of each is lost. The last state
    # before the hole (step 10) carries a command towards the other: brought on along it for
    # five periods (as the report did) the two met at 0.30 m, which they never did.
    steps = [*range(11), 15, *range(20, 41)]
    m, traj, gaps = _report(_pair(steps, lost=(11,)), t_end=40 * H)
    assert m["separation_violations"] == 0  # on logged and replayed frames
    assert (gaps.kind[11, [SIX, ONE]] == REPLAYED).all()  # its own command's period
    assert (gaps.kind[12:20, [SIX, ONE]] == UNVERIFIABLE).all()
    assert traj.status[12:20, [SIX, ONE]].max() == 0 and np.isnan(traj.xi[12:20, SIX]).all()
    un = m["unverifiable"]
    assert un["uav_frames"] == 16 and un["first_s"] == pytest.approx(12 * H)
    # One command unseen, held one period: xi went straight from where step 10's command
    # left it to where step 20 found it (1 cm), and the pair was never nearer than 0.38 m.
    assert un["radius_max_m"] == 0.0 and un["uav_frames_on_segments"] == 16
    assert un["separation_possible"] == 0
    assert un["min_filtered_separation_bound_m"] == pytest.approx(0.38, abs=1e-6)
    assert un["tube_possible"] == 0
    assert m["replay"]["gaps_over_holes"] == 2


def test_a_long_hole_may_hide_a_violation_and_says_so() -> None:
    # 19 states of each lost over a second: each may have come 0.19 m closer.
    steps = list(range(41))
    m, _, _ = _report(_pair(steps, lost=tuple(range(11, 30))), t_end=40 * H)
    assert m["separation_violations"] == 0
    un = m["unverifiable"]
    # 0.01 m a period from either end: at most 0.09 m in the middle of the second.
    assert un["radius_max_m"] == pytest.approx(0.09) and un["uav_frames_on_segments"] == 0
    assert un["separation_possible"] == 1 and un["separation_possible_pairs"] == 1
    assert un["min_filtered_separation_bound_m"] < 0.32
    (first,) = un["separation_possible_first"]
    assert first["uavs"] == ["uav1", "uav6"] and first["bound_m"] < 0.32
    assert 11 * H < first["t_s"] < 30 * H


def test_a_violation_on_logged_states_still_counts() -> None:
    # Head-on at 0.2 m/s each, every step logged (a few skipped, replayed): they pass.
    steps = [k for k in range(41) if k not in (5, 6, 7)]
    six = flight("uav6", steps, lambda k, p: (0.2, 0.0), p0=(1.0, Y), v_max=0.2, leg=0)
    one = flight("uav1", steps, lambda k, p: (-0.2, 0.0), p0=(1.8, Y), v_max=0.2, leg=1)
    m, _, _ = _report(six + one, t_end=40 * H)
    assert m["separation_violations"] >= 1
    assert m["separation_violations_logged"] == m["separation_violations"]
    assert m["separation_violations_replayed"] == 0
    assert m["uav_frames"]["replayed"] == 6 and m["uav_frames"]["unverifiable"] == 0


def test_a_state_the_model_cannot_reach_makes_its_gap_unverifiable() -> None:
    # Numbered on, but 5 cm from where the vehicle could be: not what the model flew.
    steps = [*range(11), *range(20, 41)]
    states = _pair(steps)
    k = next(i for i, r in enumerate(states) if r.uav == "uav6" and r.seq == 11)
    states[k] = states[k]._replace(px=states[k].px + 0.05, xi_x=states[k].xi_x + 0.05)
    m, _, gaps = _report(states, t_end=40 * H)
    assert (gaps.kind[11:20, SIX] == UNVERIFIABLE).all()
    assert (gaps.kind[11:20, ONE] == REPLAYED).all()
    assert m["replay"]["gaps_missed"] == 2  # into the moved state and out of it
    assert m["replay"]["skipped_steps"]["residual_p_max_m"] == pytest.approx(0.05, rel=0.01)


def test_a_silent_uav_is_held_where_it_braked_but_not_in_an_outage() -> None:
    # uav6 steps to 10, then nothing: held where its vehicle braked (it is an obstacle).
    six = flight("uav6", range(11), _flipping(+1.0), p0=(1.0, Y), v_max=0.2, leg=0)
    m, traj, gaps = _report(six, t_end=40 * H)
    assert (gaps.kind[12:, SIX] == HELD).all() and (traj.status[12:, SIX] == 1).all()
    assert m["uav_frames"]["held"] == 29 and m["uav_frames"]["unverifiable"] == 0
    truth = SimulatedVehicle((1.0, Y), (0.0, 0.0), 5.0, 0.0, hold=H)
    for k in range(11):
        p, _ = truth.state(k * H)
        truth.command(k * H, np.array(_flipping(+1.0)(k, p)))
    np.testing.assert_allclose(traj.p[30, SIX], truth.state(30 * H)[0], atol=1e-6)
    # Silent, then its completion logged: it flew on and its states are lost; unverifiable.
    _, traj, gaps = _report(six, t_end=40 * H, completed=1.5)
    assert (gaps.kind[12:30, SIX] == UNVERIFIABLE).all() and traj.status[12:30, SIX].max() == 0
    assert (traj.status[30:, SIX] == 2).all()
    # The same silence inside a manager outage: nobody could hear it; unverifiable.
    _, traj, gaps = _report(six, t_end=40 * H, blind=[(0.6, 2.0)])
    assert (gaps.kind[12:, SIX] == UNVERIFIABLE).all() and traj.status[12:, SIX].max() == 0


def test_a_uav_whose_first_states_are_missing_is_unverifiable_until_its_first() -> None:
    six = flight("uav6", range(41), _flipping(+1.0), p0=(1.0, Y), v_max=0.2, lost=range(10))
    m, _, gaps = _report(six, t_end=40 * H)
    assert (gaps.kind[:10, SIX] == UNVERIFIABLE).all() and (gaps.kind[10:, SIX] == LOGGED).all()
    assert m["unverifiable"]["radius_max_m"] == pytest.approx(0.1)  # 10 commands unseen


def test_segment_gaps_are_the_least_distance_between_two_segments() -> None:
    a1, b1 = np.array([[0.0, 0.0]] * 4), np.array([[2.0, 0.0]] * 4)
    a2 = np.array([[1.0, -1.0], [3.0, 1.0], [1.0, 0.5], [4.0, 0.0]])
    b2 = np.array([[1.0, 1.0], [3.0, 2.0], [1.0, 0.5], [5.0, 0.0]])
    # crossing; apart (corner to corner); a point above; collinear, beyond the end
    np.testing.assert_allclose(segment_gaps(a1, b1, a2, b2), [0.0, np.sqrt(2.0), 0.5, 2.0])
    rng = np.random.default_rng(5)
    p = rng.uniform(-1, 1, (200, 4, 2))
    s = np.linspace(0.0, 1.0, 201)[:, None, None]
    for a, b, c, d in p[:20]:
        one, two = a + s * (b - a), c + s * (d - c)
        brute = np.linalg.norm(one[:, None] - two[None, :], axis=-1).min()
        got = segment_gaps(a[None], b[None], c[None], d[None])[0]
        assert got <= brute + 1e-12 and brute - got < 0.02


def test_the_report_says_what_unverifiable_frames_could_hide(capsys, tmp_path) -> None:
    from utm.cli.fleet_commands import _summary

    m, _, _ = _report(_pair(list(range(41)), lost=tuple(range(11, 30))), t_end=40 * H)
    _summary(m, tmp_path)
    said = capsys.readouterr().out
    assert "violations after recovery: separation 0, tube 0" in said
    assert "unverifiable (states the log lacks): 36 UAV-frames of 2 UAVs" in said
    assert "could hide up to 1 separation and 0 tube violations" in said


def test_a_long_hole_near_the_tube_edge_may_hide_a_tube_violation() -> None:
    # 0.65 m off the centreline (r_t - r_s = 0.69 m): in the band; 19 states lost.
    six = flight("uav6", range(41), lambda k, p: (-0.2, 0.0), p0=(1.0, Y + 0.65), v_max=0.2,
                 lost=range(11, 30))  # fmt: skip
    m, _, _ = _report(six, t_end=40 * H)
    assert m["tube_violations"] == 0
    un = m["unverifiable"]
    assert un["tube_possible"] == 1 and un["tube_possible_uavs"] == 1
    assert un["min_tube_edge_distance_bound_m"] < 0.16
    assert [e["uavs"] for e in un["tube_possible_first"]] == [["uav6"]]
    # Two states lost: 2 cm at most, still in the band.
    six = flight("uav6", range(41), lambda k, p: (-0.2, 0.0), p0=(1.0, Y + 0.65), v_max=0.2,
                 lost=(11, 12))  # fmt: skip
    assert _report(six, t_end=40 * H)[0]["unverifiable"]["tube_possible"] == 0


def test_two_states_lost_keep_xi_within_one_move_of_the_segment() -> None:
    # Steps 15 and 18 (states 11, 12) lost between steps 10 and 25: two moves of 1 cm each
    # at most, so xi stays within 1 cm of the segment between its known points (a disc
    # around one of them would take 2 cm).
    steps = [*range(11), 15, 18, *range(25, 41)]
    m, _, _ = _report(_pair(steps, lost=(11, 12)), t_end=40 * H)
    un = m["unverifiable"]
    assert un["radius_max_m"] == pytest.approx(0.01) and un["separation_possible"] == 0
    assert un["min_filtered_separation_bound_m"] == pytest.approx(0.36, abs=1e-6)
