"""The fleet's one pilot (``utm.fleet.uav.pilot.Pilot``) flown in-process against ``simulate``.

Agents (M = 1) and hosts (M UAVs) fly with :class:`Pilot`, which knows the others only from
the states it hears. Here every UAV of a scenario is one row of one pilot, over a perfect
in-memory bus: each state is heard by everyone at the next step, exact (what a receiver gets
from ``xi + v_c h``), a landed UAV's last state is dropped (it says it landed), and the
vehicles are stepped as the simulator steps them. The run must then be ``utm sim``'s: the
simulator and a fleet of processes flying the same scenario differ only by the messages.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from utm.control import vehicle
from utm.fleet.uav.neighbours import Heard
from utm.fleet.uav.pilot import DONE, FLYING, LANDING, Pilot, PilotUAV, junctions_of
from utm.routing.detour import DETOUR_AFTER_S, DetourPlanner
from utm.scenario import Scenario, load_scenario
from utm.sim import SimResult, simulate

pytestmark = pytest.mark.slow

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"


def _heard(pilot: Pilot, rows: np.ndarray, xi: np.ndarray, p: np.ndarray) -> Heard:
    """The states of ``rows`` as heard one period after they were sent: exact (reach 0)."""
    return Heard(
        xi, np.zeros(rows.size), np.full(rows.size, pilot.h), p.copy(),
        [pilot.tube(int(r)) for r in rows], [pilot.names[r] for r in rows],
    )  # fmt: skip


def fly_over_a_perfect_bus(
    scenario: Scenario,
    steps: int,
    every: int,
    detour_after: float | None = DETOUR_AFTER_S,
    flown: list[Pilot] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Completion times (NaN: not completed) and filtered positions every ``every`` steps
    (NaN where not flying), the frames ``simulate`` records (``detour_after`` as there);
    the pilot is appended to ``flown`` if given."""
    n, h = scenario.n_uav, scenario.period
    geometry = junctions_of(scenario)
    detours = None if detour_after is None else DetourPlanner(scenario.airspace, geometry)
    pilot = Pilot(
        [PilotUAV.of_scenario(scenario, i) for i in range(n)], scenario.params, scenario.r_d,
        h, margin=0.0, junctions=geometry, history_steps=4, detours=detours,
        detour_after=DETOUR_AFTER_S if detour_after is None else detour_after,
    )  # fmt: skip
    if flown is not None:
        flown.append(pilot)
    p, v = np.full((n, 2), np.nan), np.zeros((n, 2))
    heard = _heard(pilot, np.zeros(0, np.intp), np.zeros((0, 2)), np.zeros((0, 2)))
    completed = np.full(n, np.nan)
    frames = []
    for k in range(steps):
        t = k * h
        go = pilot.departures(t, heard)
        p[go], v[go] = pilot.starts[go], pilot.v0[go]
        if k == 0:  # those in the air at t = 0 are heard before the first step (handshake)
            heard = _heard(pilot, go, p[go] + v[go] / pilot.l[go, None], p[go])
        c = pilot.commands(k, t, p, v, heard)
        if k % every == 0:
            xi = p + v / pilot.l[:, None]
            frames.append(np.where((pilot.phase == FLYING)[:, None], xi, np.nan))
        rows = c.rows
        p[rows], v[rows] = vehicle.step(p[rows], v[rows], c.v_c, pilot.l[rows, None], h)
        heard = _heard(pilot, rows, p[rows] + v[rows] / pilot.l[rows, None], p[rows])
        done = pilot.arrivals(p)
        if done.completed.size:
            heard = heard.where(~np.isin(rows, done.completed))
            completed[done.completed] = (k + 1) * h
        pilot.phase[pilot.phase == LANDING] = DONE
        if np.isfinite(completed).all():
            break
    return completed, np.array(frames)


def _both(name: str) -> tuple[SimResult, np.ndarray, np.ndarray, np.ndarray, Pilot]:
    """``simulate``'s result and times, and the pilot's times, frames and end, for one
    scenario."""
    scenario = load_scenario(SCENARIOS / name)
    sim = simulate(scenario)
    every = round(sim.trajectories.record_period_s / scenario.period)
    flown: list[Pilot] = []
    times, frames = fly_over_a_perfect_bus(scenario, sim.metrics["steps"] + 5, every, flown=flown)
    sim_times = np.array(sim.metrics["completion_times_s"], dtype=float)
    return sim, sim_times, times, frames, flown[0]


def _sim_frames(sim: SimResult, m: int) -> np.ndarray:
    tr = sim.trajectories
    return np.where((tr.status[:m] == 1)[..., None], tr.xi[:m], np.nan)


def test_three_tubes_flies_as_utm_sim_step_for_step():
    # Flight experiment 2: legs, leg switching, the law and the remedy on every lap.
    sim, sim_times, times, frames, pilot = _both("three_tubes.yaml")
    assert sim.metrics["all_completed"]
    np.testing.assert_allclose(times, sim_times, rtol=0, atol=1e-9)
    # One convention after the last leg (utm.sim.legs.Legs.switch): the number of legs, in
    # the simulator's fleet state and the pilot alike; the states still name the last leg.
    np.testing.assert_array_equal(pilot.leg, sim.state.leg)
    np.testing.assert_array_equal(pilot.leg, [len(u.route) for u in sim.scenario.uavs])
    assert pilot.tubes(np.arange(len(pilot.names))) == [u.route[-1] for u in sim.scenario.uavs]
    m = len(sim.trajectories.t)
    assert len(frames) >= m - 1
    m = min(m, len(frames))
    # The simulator records float32: the pilot's filtered positions, so rounded, are its own.
    np.testing.assert_array_equal(frames[:m].astype(np.float32), _sim_frames(sim, m))


def test_paper_40_uavs_complete_when_they_do_in_utm_sim():
    # Initial conflicts, 40 neighbours in one band: the pairs are found one way (heard) in
    # the pilot and mutually in the simulator, so only rounding may differ.
    sim, sim_times, times, _, _ = _both("paper_40_uavs.yaml")
    assert sim.metrics["all_completed"]
    np.testing.assert_allclose(times, sim_times, rtol=0, atol=1e-9)


def test_a_head_on_t_junction_is_decided_as_utm_sim_decides_it():
    # The junction rule decided on the states heard: 60 UAVs meeting head-on at a T. The
    # runs agree until the rounding of the pair sums (see above) moves a decision; then
    # both still complete every UAV, none closer than 2 r_s.
    scenario = load_scenario(SCENARIOS / "junctions" / "t_head_on.yaml")
    sim, _, times, frames, _ = _both("junctions/t_head_on.yaml")
    assert sim.metrics["all_completed"] and np.isfinite(times).all()
    first = round(5.0 / sim.trajectories.record_period_s)  # the first 5 s: the queues form
    np.testing.assert_allclose(frames[:first], _sim_frames(sim, first), rtol=0, atol=1e-4)
    gaps = []
    for xi in frames:
        q = xi[np.isfinite(xi[:, 0])]
        if len(q) > 1:
            d = np.linalg.norm(q[:, None] - q[None], axis=2)
            gaps.append(d[np.triu_indices(len(q), 1)].min())
    assert min(gaps) > 2 * scenario.params.r_s
