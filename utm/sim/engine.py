"""The fast-time simulator: one Python loop over control steps, arrays for everything else.

Each step, for the M flying UAVs at once:

1. departures: due UAVs whose starts are clear of every safety area enter;
2. neighbours: pairs within r_a + r_s (filtered positions) and r_d (positions), k-d tree;
3. commands: ``utm.control.fleet_commands`` in the frame of each UAV's current leg, with the
   discrete-time remedy for the control period h (specification §6) unless the law is run as
   printed;
4. vehicles: ``utm.control.vehicle.step``, the exact zero-order-hold update (specification §5);
5. legs: on ``utm.control.arrived`` a UAV goes to its next leg; after its last it has
   completed its mission and leaves the airspace (no one's neighbour any more);
6. metrics on the new state, every step; trajectory frames at the scenario's record rate.

The run ends (``end_reason`` in the metrics) when every UAV has completed
(``all_completed``), when every flying UAV is stalled (``gridlock``), at the time limit
(``time_limit``) or on Ctrl-C (``interrupted``); see docs/simulator.md.
"""

from __future__ import annotations

import signal
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from utm.control import arrived
from utm.control.vehicle import filtered_position
from utm.report.metrics import MetricsAccumulator
from utm.report.trajectories import Trajectories, TrajectoryRecorder, UAVRecord
from utm.routing.detour import DETOUR_AFTER_S, ExitRoom, first_exits, room_to_depart
from utm.routing.inflight import InFlightRerouter, ReroutePolicy
from utm.scenario import Scenario
from utm.sim.departures import clear_to_enter
from utm.sim.detours import Detours
from utm.sim.fleet import FleetState, Status
from utm.sim.junction_rule import JunctionRule
from utm.sim.legs import Legs, recorded_legs
from utm.sim.link_faults import AgedLinks, LinkFaults, entry_margin
from utm.sim.step import LAWS, Law, control_step
from utm.stop_signals import StopSignals

Progress = Callable[[float, int, int], None]
"""``progress(t, completed, n_uav)``: called now and then with the simulated time (s)."""

EndReason = Literal["all_completed", "time_limit", "gridlock", "interrupted"]

PROGRESS_CALLS = 200
"""About this many progress calls over a run..."""
PROGRESS_MAX_STEPS = 1000
"""...and at least one every this many steps (a huge time limit still shows progress)."""


@dataclass(frozen=True)
class SimResult:
    """What a run produced.

    Attributes
    ----------
    scenario : Scenario
        The scenario as run (with any overrides).
    metrics : dict
        The ``metrics.json`` content (utm.report.metrics), with ``law`` and ``end_reason``.
    trajectories : Trajectories
        The recorded frames.
    series : dict of str to (S,) float
        Per-step minima from the metrics accumulator (pooled pairwise on a long run).
    state : FleetState
        The fleet at the end.
    t_end : float
        Simulated time at the end, s.
    """

    scenario: Scenario
    metrics: dict[str, Any]
    trajectories: Trajectories
    series: dict[str, NDArray[np.float64]]
    state: FleetState
    t_end: float

    @property
    def end_reason(self) -> EndReason:
        """Why the run ended: ``all_completed``, ``time_limit``, ``gridlock``, ``interrupted``."""
        reason: EndReason = self.metrics["end_reason"]
        return reason


def simulate(
    scenario: Scenario,
    *,
    law: Law = "remedied",
    progress: Progress | None = None,
    max_steps: int | None = None,
    junctions: bool = True,
    links: LinkFaults | None = None,
    reroute: ReroutePolicy | None = None,
    detour_after: float | None = DETOUR_AFTER_S,
) -> SimResult:
    """Fly every UAV of ``scenario`` until all complete, gridlock, the time limit or Ctrl-C.

    Parameters
    ----------
    scenario : Scenario
    law : {"remedied", "printed"}
        ``remedied`` (default): the law with the discrete-time remedy for the control period;
        ``printed``: the paper's law as printed, no remedy (``utm.sim.step.control_step``).
    progress : callable, optional
        ``progress(t, completed, n_uav)``, called about 200 times over the run and at least
        every 1000 steps.
    max_steps : int, optional
        Stop after this many control steps (tests; reported as ``time_limit``).
    junctions : bool
        Apply the junction rule (docs/junctions.md, ``utm.sim.junction_rule``; default);
        False flies the law alone, as before the rule (junctions may gridlock).
    links : LinkFaults, optional
        Lose and delay the neighbour states each UAV sees, as ``utm run --drop-rate
        --delay-ms`` does to its agents (``utm.sim.link_faults``); None: perfect links.
    reroute : ReroutePolicy, optional
        Re-route origin/destination missions in flight at their junctions when the tubes
        ahead saturate (``utm.routing.inflight``, ``utm sim --reroute``); None: routes are
        flown as given. The result's scenario then has the routes flown.
    detour_after : float or None
        A UAV of an origin/destination mission that the junction rule has held for room in
        its exit this long (s) leaves by another exit of that cluster with room and flies the
        shortest way on from there (``utm.sim.detours``, ``utm sim --detour-after``; default
        ``DETOUR_AFTER_S``); None: never (only with the junction rule).

    Returns
    -------
    SimResult
        Also after Ctrl-C (SIGINT) or a ``KeyboardInterrupt`` raised by ``progress``: the run
        then ends after the step in flight, with ``end_reason`` ``interrupted``.
    """
    if law not in LAWS:
        raise ValueError(f"law must be one of {', '.join(LAWS)}, got {law!r}")
    h = scenario.period
    params = scenario.params
    n = scenario.n_uav
    # k < ceil(x) iff k < x for integer k; a float bound also survives T / h = inf.
    step_bound = scenario.time_limit / h - 1e-9
    if max_steps is not None:
        step_bound = min(step_bound, max_steps)
    state = FleetState.initial(scenario)
    legs = Legs.of(scenario)
    starts = scenario.starts()
    v0 = state.v.copy()
    departure = np.array([u.departure for u in scenario.uavs], dtype=float)
    acc = MetricsAccumulator.for_scenario(scenario)
    rule = JunctionRule.for_scenario(scenario) if junctions else None
    if rule is not None and not rule.active:
        rule = None
    rerouter = None if reroute is None else InFlightRerouter(scenario, legs, rule, reroute)
    detours = None
    if rule is not None and detour_after is not None:
        detours = Detours(scenario, legs, rule, detour_after)
    # Departures from a cluster node wait for room in their first exit (with the detours:
    # the same flow control, utm.routing.detour.room_to_depart).
    first_exit = None
    if detours is not None:
        first_exit = first_exits(detours.planner.geometry, [u.route for u in scenario.uavs])
    aged, r_enter = None, params.r_s
    if links is not None and links.active:
        aged = AgedLinks(links, n, h, state.v_max)
        fastest = float(state.v_max.max()) if n else 0.0
        r_enter = params.r_s + 0.5 * entry_margin(links, h, fastest)  # 2 r_enter clear
    recorder = TrajectoryRecorder(max(1, round(scenario.record_period / h)))
    report_every = max(1, min(PROGRESS_MAX_STEPS, int(min(step_bound, 1e15)) // PROGRESS_CALLS))

    def measure(t: float, stepped: tuple[Any, ...] | None = None) -> None:
        """Metrics of the flying UAVs now. ``stepped``: the rows just stepped, their legs'
        p_t1, p_t2, r_t and which of them arrived (reused: only those rows are gathered again)."""
        if stepped is None:
            rows = np.flatnonzero(state.flying)
            p1, p2, r_t, _ = legs.current(rows, state.leg[rows])
        else:
            # Nobody departs within a step: the flying UAVs are those stepped, less finishers.
            stepped_rows, p1, p2, r_t, done = stepped
            keep = state.flying[stepped_rows]
            rows = stepped_rows[keep]
            if done.any() or not keep.all():
                p1, p2, r_t = p1[keep], p2[keep], r_t[keep]
                moved = np.flatnonzero(done[keep])
                if moved.size:
                    q1, q2, rt, _ = legs.current(rows[moved], state.leg[rows[moved]])
                    p1[moved], p2[moved], r_t[moved] = q1, q2, rt
        xi = filtered_position(state.p[rows], state.v[rows], state.l[rows])
        acc.update_rows(t, rows, state.p[rows], xi, p1, p2, r_t, state.leg[rows])

    def record(t: float) -> None:
        leg = recorded_legs(state.leg, state.status, legs.n_legs)
        recorder.keep(t, state.p, state.v, state.xi, leg, state.area, state.status)

    def step(k: int) -> EndReason | None:
        """Control step k (from t = k h to (k + 1) h); a reason if the run ends after it."""
        nonlocal rule
        t = k * h
        gate = None
        if first_exit is not None and rule is not None:
            gate = _exit_gate(rule, state, first_exit, departure)
        _depart(state, t, departure, starts, v0, r_enter, gate)
        if k == 0:
            measure(t)
        rows = np.flatnonzero(state.flying)
        p1, p2, r_t, v_max = legs.flown(rows, state.leg[rows], state.v_max[rows])
        if rows.size:
            walls = None
            if rule is not None:
                xi_rows = filtered_position(state.p[rows], state.v[rows], state.l[rows])
                decided = rule.walls(t, rows, state.leg[rows], xi_rows)
                walls = decided.pairs()
                if detours is not None:  # may change the routes after the current legs
                    rule = detours.step(t, rows, state.leg[rows], decided, rule, rerouter)
            if aged is None:
                p, v, area = control_step(
                    state.p[rows], state.v[rows], state.l[rows], v_max, p1, p2, r_t,
                    params, scenario.r_d, h, law=law, walls=walls,
                )  # fmt: skip
            else:
                p, v, area = aged.control_step(
                    k, rows, state.p[rows], state.v[rows], state.l[rows], v_max, p1, p2, r_t,
                    params, scenario.r_d, h if law == "remedied" else None, walls,
                )  # fmt: skip
            state.area[rows] = area
        if recorder.tick():
            record(t)
        t = (k + 1) * h
        if rows.size:
            state.p[rows] = p
            state.v[rows] = v
            done = arrived(p, p1, p2, r_t, params.eps_0)
            if done.any():
                switched, finished = legs.switch(state.leg, rows, done)
                if rerouter is not None:  # may change the routes after these legs
                    rule = rerouter.at_junctions(t, switched, state)
                state.status[finished] = Status.COMPLETED
                state.area[finished] = -1
                acc.complete(finished, t)
            measure(t, (rows, p1, p2, r_t, done))
        else:
            measure(t)
        if (state.status == Status.COMPLETED).all():
            return "all_completed"
        flying = state.flying
        # Waiting UAVs do not hold off a gridlock (docs/simulator.md, "How a run ends").
        if flying.any() and acc.stalled[flying].all():
            return "gridlock"
        return None

    wall0 = time.perf_counter()
    steps = 0
    reason: EndReason = "time_limit"
    # SIGINT (Ctrl-C) ends the run after the step in flight, not in the middle of it.
    with StopSignals(signals=(signal.SIGINT,)) as interrupted:
        try:
            while steps < step_bound:
                ended = step(steps)
                steps += 1
                if ended is not None:
                    reason = ended
                    break
                if interrupted.requested:
                    reason = "interrupted"
                    break
                if progress is not None and steps % report_every == 0:
                    progress(steps * h, _n_completed(state), n)
        except KeyboardInterrupt:
            # Raised by the progress callback (the step itself defers SIGINT): the step
            # is complete, so the state and metrics are consistent.
            reason = "interrupted"
    wall = time.perf_counter() - wall0
    t = steps * h
    record(t)
    if progress is not None and reason != "interrupted":
        progress(t, _n_completed(state), n)
    metrics = {
        "law": law,
        **acc.result(steps=steps, wall_s=wall, end_reason=reason),
    }
    if aged is not None:  # only then: utm run's metrics carry every key of a plain utm sim
        metrics["link_faults"] = {
            **aged.faults.summary(),
            "states_lost": aged.lost,
            "neighbour_timeout_s": aged.timeout,
        }
    if detours is not None and detours.events:  # only then, as utm run's keys are sim's
        metrics["detours"] = detours.summary()
        scenario = detours.flown(scenario)
    if rerouter is not None:  # after: its routes have the detours too
        metrics["rerouting"] = rerouter.summary()
        scenario = rerouter.flown(scenario)
    return SimResult(
        scenario=scenario,
        metrics=metrics,
        trajectories=_trajectories(scenario, recorder),
        series=acc.series,
        state=state,
        t_end=t,
    )


def _n_completed(state: FleetState) -> int:
    return int((state.status == Status.COMPLETED).sum())


def _depart(
    state: FleetState,
    t: float,
    departure: NDArray[np.float64],
    starts: NDArray[np.float64],
    v0: NDArray[np.float64],
    r_s: float,
    gate: Callable[[NDArray[np.intp]], NDArray[np.bool_]] | None = None,
) -> None:
    """Let due, clear UAVs enter (in place); ``gate`` may hold some of them back."""
    due = np.flatnonzero((state.status == Status.WAITING) & (departure <= t + 1e-9))
    if due.size == 0:
        return
    flying = state.flying
    xi_flying = filtered_position(state.p[flying], state.v[flying], state.l[flying])
    enter = due[clear_to_enter(starts[due], xi_flying, r_s)]
    if gate is not None and enter.size:
        enter = enter[gate(enter)]
    state.p[enter] = starts[enter]
    state.v[enter] = v0[enter]
    state.status[enter] = Status.FLYING


def _exit_gate(
    rule: JunctionRule,
    state: FleetState,
    first_exit: NDArray[np.intp],
    departure: NDArray[np.float64],
) -> Callable[[NDArray[np.intp]], NDArray[np.bool_]]:
    """The departures of UAVs ``enter`` that fit in their first exit, counted on the flying
    (those due at t <= 0 are in the air at once, as in the fleet's pilot)."""

    def gate(enter: NDArray[np.intp]) -> NDArray[np.bool_]:
        e = np.where(departure[enter] > 0.0, first_exit[enter], -1)
        if not (e >= 0).any():
            return np.ones(len(enter), dtype=bool)
        rows = np.flatnonzero(state.flying)
        k = np.minimum(state.leg[rows], rule.leg_on_exit.shape[1] - 1)
        return room_to_depart(e, ExitRoom(rule.geometry, rule.leg_on_exit[rows, k]))

    return gate


def _trajectories(scenario: Scenario, recorder: TrajectoryRecorder) -> Trajectories:
    frames = recorder.arrays()
    return Trajectories(
        **frames,
        uavs=tuple(UAVRecord(u.name, u.route, u.l, u.v_max) for u in scenario.uavs),
        airspace=scenario.airspace_file,
        r_s=scenario.params.r_s,
        r_a=scenario.params.r_a,
        control_period_s=scenario.period,
        # The recorder doubles its interval to stay within its frame cap on a long run.
        record_period_s=recorder.every * scenario.period,
    )
