"""From a fleet log to the simulator's report: time-aligned frames, metrics and figures.

``utm report DIR`` and the end of ``utm run`` go through :func:`write_log_report`:

1. read every state and event of ``DIR/fleet.sqlite`` (:mod:`utm.fleet.manager.recorder`);
2. build :class:`~utm.report.trajectories.Trajectories` frames at the control period (the rate
   at which agents publish, and at which ``utm sim`` accumulates its metrics) by
   :mod:`utm.fleet.run.gap_replay`: at frame time t_k each UAV shows its latest state with
   t <= t_k, brought to t_k by its vehicle model (``utm.control.vehicle.step``: the command it
   carries for one period, then zero, as the hosts and agents move their vehicles over
   skipped steps) where that replay lands on the next logged state (**replayed**), or where
   it is the UAV's last state and it fell silent while the log listened (**held** where its
   vehicle braked: a hung or lost agent, which its neighbours hold as an obstacle,
   docs/agents.md); a frame over states the log lacks (a hole in the sequence numbers, a
   replay that misses, a silence in a manager outage, flight before a first state that is not
   the UAV's first) is **unverifiable**: not in the frames, bounded apart
   (:mod:`utm.fleet.run.frame_accounting`); a UAV is gone after it landed (its ``landed``
   states, its ``completed`` event);
3. feed them to the simulator's own metrics accumulator, built from the scenario
   (``utm.report.trajectories.replay_metrics``: the same recovery deadlines, physical bound
   and stall window as ``utm sim``), with the exact completion times of the agents'
   ``completed`` events, and the run's end reason (:func:`end_reason`), and draw the
   simulator's figures, so ``utm run`` and ``utm sim`` write the same keys and figures;
4. add the fleet's own keys (:func:`fleet_metrics`): lost UAVs, manager outages, state loss,
   fault settings; and what the violations rest on (``uav_frames`` of each kind, the headline
   on logged frames alone, the replays' residuals, the violations unverifiable frames could
   hide).
"""

from __future__ import annotations

import itertools
import json
import math
import sqlite3
from collections import defaultdict
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from utm.control import Area
from utm.errors import FleetError
from utm.fleet.manager import recorder
from utm.fleet.manager.recorder import EventRow, StateRow
from utm.fleet.run.flight_log_states import states_from_flight_logs
from utm.fleet.run.frame_accounting import accounting_keys
from utm.fleet.run.gap_replay import FleetGaps, Reach, Residuals, StateArrays, uav_frames
from utm.fleet.uav.reroute import rerouting_summary, with_flown_routes
from utm.report.figures import write_figures
from utm.report.metrics import MetricsAccumulator, write_metrics
from utm.report.trajectories import Trajectories, UAVRecord, replay_metrics
from utm.scenario import Scenario, load_scenario
from utm.sim.fleet import Status
from utm.sim.legs import recorded_legs

LOG_FILE = "fleet.sqlite"
RUN_FILE = "run.json"

_AREA_OF = {a.label: int(a) for a in Area}


def read_log(path: Path) -> tuple[dict[str, Any], list[StateRow], list[EventRow]]:
    """Meta, states (scenario-time order) and events of a log file.

    Raises
    ------
    FleetError
        The file is missing or not a fleet log.
    """
    db = recorder.connect(path, readonly=True)
    try:
        return recorder.read_meta(db), list(recorder.iter_states(db)), recorder.read_events(db)
    except sqlite3.Error as error:
        raise FleetError(f"{path}: cannot read the fleet log: {error}") from error
    finally:
        db.close()


def frames(
    scenario: Scenario,
    states: list[StateRow],
    events: list[EventRow],
    *,
    t_end: float | None,
    blind: Sequence[tuple[float, float]] = (),
) -> Trajectories:
    """Time-aligned frames of a logged run (see the module docstring); :func:`frames_and_gaps`
    without the gaps."""
    return frames_and_gaps(scenario, states, events, t_end=t_end, blind=blind)[0]


def frames_and_gaps(
    scenario: Scenario,
    states: list[StateRow],
    events: list[EventRow],
    *,
    t_end: float | None,
    blind: Sequence[tuple[float, float]] = (),
) -> tuple[Trajectories, FleetGaps]:
    """Time-aligned frames of a logged run (see the module docstring), and what each UAV's
    frame rests on (``utm.fleet.run.gap_replay``): logged, replayed by the vehicle model
    between two states, held (silent), or unverifiable. Unverifiable frames are not flying
    in the frames (status waiting, no position): the metrics are counted without them, and
    :class:`~utm.fleet.run.gap_replay.Reach` bounds where those UAVs may have been.

    Parameters
    ----------
    scenario : Scenario
        The run's scenario: UAV names (the log's ``uav`` tokens), routes, l, v_max.
    states, events : list
        From :func:`read_log`.
    t_end : float or None
        Last frame time, s; None: the last logged state or completion.
    blind : sequence of (from_t, to_t)
        Scenario-time windows the log heard nobody in (manager outages): a UAV silent then is
        unverifiable, not held.
    """
    names = [u.name for u in scenario.uavs]
    index = {name: i for i, name in enumerate(names)}
    n = len(names)
    h = scenario.period
    completed_at = np.full(n, np.inf)
    departed_at = np.full(n, np.inf)
    for e in events:
        if e.kind == "completed" and e.uav in index and e.t is not None:
            i = index[e.uav]
            completed_at[i] = min(completed_at[i], e.t)
        if e.kind == "departed" and e.uav in index and e.t is not None:
            departed_at[index[e.uav]] = min(departed_at[index[e.uav]], e.t)
    last_t = max([s.t for s in states] + [c for c in completed_at if np.isfinite(c)], default=0.0)
    end = last_t if t_end is None else t_end
    step = h
    t = np.arange(0.0, end + 0.5 * step, step)
    if t.size == 0 or t[-1] < end:
        t = np.append(t, end)
    T = t.size
    p = np.full((T, n, 2), np.nan, dtype=np.float32)
    v = np.full((T, n, 2), np.nan, dtype=np.float32)
    xi = np.full((T, n, 2), np.nan, dtype=np.float32)
    leg = np.full((T, n), -1, dtype=np.int16)
    area = np.full((T, n), -1, dtype=np.int8)
    status = np.zeros((T, n), dtype=np.int8)
    kind = np.zeros((T, n), dtype=np.int8)
    blind_t = _within(t, blind)
    by_uav: dict[int, list[StateRow]] = defaultdict(list)
    for s in states:
        if s.uav in index:
            by_uav[index[s.uav]].append(s)
    reaches, residuals = [], []
    for i, rows in by_uav.items():
        u = scenario.uavs[i]
        ordered = sorted(rows, key=lambda r: (r.t, r.seq))
        got = uav_frames(
            StateArrays.of_rows(ordered), t, h, row=i, completed_at=float(completed_at[i]),
            flew_from=float(departed_at[i] if np.isfinite(departed_at[i]) else u.departure),
            blind=blind_t,
            n_legs=len(u.route),
        )  # fmt: skip
        kind[:, i] = got.kind
        shown = got.state >= 0
        p[shown, i], v[shown, i], xi[shown, i] = got.p[shown], got.v[shown], got.xi[shown]
        which = got.state[shown]
        leg[shown, i] = np.array([r.leg for r in ordered])[which]
        area[shown, i] = np.array([_AREA_OF.get(r.area, -1) for r in ordered])[which]
        status[shown, i] = Status.FLYING
        reaches.append(got.reach)
        residuals.append(got.residuals)
    status[t[:, None] >= completed_at[None, :]] = Status.COMPLETED
    n_legs = np.array([len(u.route) for u in scenario.uavs], dtype=np.int64)
    traj = Trajectories(
        t=t,
        p=p,
        v=v,
        xi=xi,
        leg=recorded_legs(leg, status, n_legs).astype(np.int16),  # as utm sim records it
        area=area,
        status=status,
        uavs=tuple(UAVRecord(u.name, u.route, u.l, u.v_max) for u in scenario.uavs),
        airspace=scenario.airspace_file,
        r_s=scenario.params.r_s,
        r_a=scenario.params.r_a,
        control_period_s=h,
        record_period_s=step,
    )
    return traj, FleetGaps(kind, Reach.concat(reaches), Residuals.concat(residuals))


def _within(t: np.ndarray, windows: Sequence[tuple[float, float]]) -> np.ndarray:
    """Which times lie in any of the windows (closed)."""
    inside = np.zeros(t.shape, dtype=bool)
    for a, b in windows:
        inside |= (t >= a) & (t <= b)
    return inside


def outages(meta: Mapping[str, Any], events: list[EventRow]) -> list[dict[str, float]]:
    """Manager outages marked in the log, in wall and scenario time (s)."""
    epoch = float(meta.get("epoch_wall", 0.0))
    speedup = float(meta.get("speedup", 1.0))
    found = []
    for e in events:
        if e.kind == "outage" and e.detail is not None:
            a, b = float(e.detail["from_wall"]), float(e.detail["to_wall"])
            found.append(
                {
                    "from_wall": a,
                    "to_wall": b,
                    "from_t_s": (a - epoch) * speedup,
                    "to_t_s": (b - epoch) * speedup,
                    "duration_wall_s": b - a,
                }
            )
    return found


def state_gaps(
    scenario: Scenario,
    states: list[StateRow],
    spans: list[dict[str, float]],
) -> dict[str, Any]:
    """How many states each UAV's stream lacks, because of the outages and otherwise.

    Every agent numbers its states (``seq`` +1 per control period), so a hole in the logged
    sequence numbers is a state the manager never logged. A hole that overlaps an outage is
    the outage's (it includes the agents' reconnection to the restarted manager, measured as
    ``reconnect_max_s``: from the restart to the first state heard again); any other hole is
    a loss the log should not have.
    """
    by_uav: dict[str, list[StateRow]] = defaultdict(list)
    for s in states:
        by_uav[s.uav].append(s)
    missing_in, missing_out, longest_out, reconnect = 0, 0, 0.0, 0.0
    h = scenario.period
    for rows in by_uav.values():
        rows.sort(key=lambda r: r.seq)
        for a, b in itertools.pairwise(rows):
            hole = b.seq - a.seq - 1
            if hole <= 0:
                continue
            spanned = [o for o in spans if a.t <= o["to_t_s"] and b.t >= o["from_t_s"] - h]
            if spanned:
                missing_in += hole
                reconnect = max(reconnect, b.t - max(o["to_t_s"] for o in spanned))
            else:
                missing_out += hole
                longest_out = max(longest_out, b.t - a.t)
    return {
        "states_logged": len(states),
        "states_missing_in_outages": missing_in,
        "states_missing_outside_outages": missing_out,
        "longest_state_gap_outside_outages_s": longest_out,
        "reconnect_max_s": reconnect,
    }


def fleet_metrics(
    scenario: Scenario,
    meta: Mapping[str, Any],
    states: list[StateRow],
    events: list[EventRow],
    run: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The keys a fleet run adds to the simulator's (docs/fleet.md, "Metrics")."""
    names = [u.name for u in scenario.uavs]
    lost = sorted({e.uav for e in events if e.kind == "agent_lost" and e.uav is not None})
    lost_at = {e.uav: e.t for e in events if e.kind == "agent_lost" and e.uav is not None}
    completed = {e.uav for e in events if e.kind == "completed"}
    still_lost = [u for u in lost if u not in completed]
    spans = outages(meta, events)
    ready: dict[str, float] = {}
    for e in events:
        if e.kind == "ready" and e.uav is not None and e.t is not None:
            ready.setdefault(e.uav, e.t)
    count: defaultdict[str, int] = defaultdict(int)
    for e in events:
        count[e.kind] += 1
    fleet: dict[str, Any] = {
        "lost_uavs": still_lost,
        "n_lost": len(still_lost),
        "lost_at_s": {u: lost_at[u] for u in still_lost},
        "stopped_uavs": sorted({e.uav for e in events if e.kind == "stopped" and e.uav}),
        "failed_uavs": sorted({e.uav for e in events if e.kind == "failed" and e.uav}),
        "never_seen_uavs": sorted(set(names) - {s.uav for s in states} - completed),
        "manager_sessions": count["manager_start"],
        "outages": spans,
        "n_outages": len(spans),
        "late_start_max_s": max([0.0, *(t - d for t, d in _ready_vs_departure(scenario, ready))]),
        "conflict_events": count["conflict_start"],
        "conformance_lost_events": count["conformance_lost"],
        "speedup": meta.get("speedup"),
        # Fault settings are the runner's (run.json); a bare `utm serve` log has none.
        "drop_rate": (run or {}).get("drop_rate", 0.0),
        "delay_ms": (run or {}).get("delay_ms", 0.0),
        **state_gaps(scenario, states, spans),
        **loop_metrics(names, events),
    }
    if run:
        fleet["faults"] = run.get("faults", [])
        fleet["agent_exit_codes"] = run.get("agent_exit_codes", {})
        ended = completed | set(fleet["stopped_uavs"]) | set(fleet["failed_uavs"])
        # An agent that exited 0 by itself completed; if the log lacks its `completed` event,
        # the event was sent while no manager listened.
        fleet["completed_unlogged"] = sorted(
            u for u in run.get("agents_exited_by_themselves", {}) if u not in ended
        )
        fleet["run_wall_s"] = run.get("wall_s")
    return fleet


def loop_metrics(names: list[str], events: list[EventRow]) -> dict[str, Any]:
    """The fleet's control loops, summed over its processes (docs/fleet.md, "The report").

    Each process reports its loop statistics (``agents.statistics.LoopStats``) in the
    ``info`` of its UAVs' ``completed`` and ``stopped`` events; a host (``agents/host.py``)
    names itself there (``host``) and reports for all its UAVs at once, its counts growing
    from one report to the next. So the latest report of each process (most steps due) is
    its own, and the fleet-wide fraction is the misses over the steps due of all of them: a
    host of 50 UAVs weighs as one loop, as it runs one. A process killed before it could
    report (SIGKILL) is missing: its UAVs are listed.
    """
    latest: dict[str, tuple[int, int]] = {}  # process -> (steps due, missed)
    reported: set[str] = set()
    for e in events:
        info = (e.detail or {}).get("info") if e.kind in ("completed", "stopped") else None
        if not isinstance(info, Mapping) or e.uav is None:
            continue
        counts = [_count(info.get(k)) for k in ("steps", "skipped_steps", "missed_deadlines")]
        steps, skipped, missed = counts
        if steps is None or skipped is None or missed is None:  # an older agent's, or garbled
            continue
        host = info.get("host")
        process = f"host:{host}" if isinstance(host, str) else e.uav
        due = steps + skipped
        if due >= latest.get(process, (-1, 0))[0]:
            latest[process] = (due, min(missed, due))
        reported.add(e.uav)
    due_all = sum(d for d, _ in latest.values())
    missed_all = sum(m for _, m in latest.values())
    return {
        "deadline_miss_fraction": missed_all / due_all if due_all else None,
        "deadline_miss_fraction_worst": max((m / d for d, m in latest.values() if d), default=None),
        "deadline_misses": missed_all,
        "deadline_steps_due": due_all,
        "loop_processes_reported": len(latest),
        "loop_unreported_uavs": sorted(set(names) - reported),
    }


def _count(value: object) -> int | None:
    """A count as a report gives it, or None if it is not one."""
    if isinstance(value, int) and not isinstance(value, bool) and value >= 0:
        return value
    return None


def _ready_vs_departure(
    scenario: Scenario, ready: Mapping[str, float]
) -> list[tuple[float, float]]:
    """(time each agent was ready, its scheduled departure), s: ready later is a late start."""
    return [(ready[u.name], u.departure) for u in scenario.uavs if u.name in ready]


def write_log_report(directory: Path, *, figures: bool = True) -> dict[str, Any]:
    """Turn ``DIR/fleet.sqlite`` (and ``DIR/run.json`` if present) into ``DIR/metrics.json``,
    ``trajectories.npz``, ``routes.json`` and the figures; returns the metrics.

    Raises
    ------
    FleetError
        No readable log in ``directory``, or its scenario cannot be found.
    ScenarioError, AirspaceError
        The scenario the log names no longer loads.
    """
    directory = Path(directory)
    log = directory / LOG_FILE
    if not log.is_file():
        raise FleetError(f"{directory}: no fleet log ({LOG_FILE}) in this directory")
    meta, states, events = read_log(log)
    run: dict[str, Any] = {}
    run_file = directory / RUN_FILE
    if run_file.is_file():
        try:
            run = json.loads(run_file.read_text())
        except (OSError, ValueError) as error:
            raise FleetError(f"{run_file}: unreadable: {error}") from error
    scenario_path = meta.get("scenario")
    if not scenario_path:
        raise FleetError(f"{log}: the log does not name its scenario")
    if not Path(scenario_path).is_file():
        raise FleetError(f"{log}: its scenario {scenario_path} is gone")
    # The routes flown: re-routed UAVs' from their events (utm.fleet.uav.reroute).
    scenario = with_flown_routes(load_scenario(scenario_path, seed=meta.get("seed")), events)
    t_end = run.get("t_end_s")
    states, events, out_of_time = within_run(scenario, states, events, t_end)
    blind = [(o["from_t_s"], o["to_t_s"]) for o in outages(meta, events)]
    # States the manager missed, from the hosts' own flight logs: logged, for the frames.
    published, from_hosts = states_from_flight_logs(
        directory, states, {u.name for u in scenario.uavs}
    )
    published = within_run(scenario, published, [], t_end)[0]
    framed = states + published
    traj, gaps = frames_and_gaps(scenario, framed, events, t_end=t_end, blind=blind)
    acc = replay_metrics(traj, scenario.airspace, scenario)
    # Exact completion times from the agents' events, not rounded to the frame period.
    for e in events:
        if e.kind == "completed" and e.t is not None and e.uav in traj_index(traj):
            i = traj_index(traj)[e.uav]
            acc.completion_times[i] = e.t
    wall = run.get("wall_s")
    if wall is None:
        walls = [s.recv_wall for s in states]
        wall = (max(walls) - min(walls)) if walls else 0.0
    # Agents always fly the remedied law (agents/agent.py passes the control period).
    reason = end_reason(acc, run)
    metrics = {
        "law": "remedied",
        # The agents' switch (run.json; agents apply the rule unless told not to).
        "junction_rule": bool(run.get("junction_rule", True)),
        **acc.result(steps=len(traj.t), wall_s=float(wall), end_reason=reason),
    }
    metrics.update(fleet_metrics(scenario, meta, states, events, run))
    metrics["log_rows_out_of_time"] = out_of_time
    metrics.update(from_hosts)
    metrics.update(accounting_keys(traj, gaps, metrics, scenario))
    rerouting = rerouting_summary(events)
    if rerouting is not None:
        metrics["rerouting"] = rerouting
    write_metrics(metrics, directory)
    traj.save(directory)
    if figures:
        write_figures(traj, scenario.airspace, directory)
    return metrics


def within_run(
    scenario: Scenario, states: list[StateRow], events: list[EventRow], t_end: float | None
) -> tuple[list[StateRow], list[EventRow], int]:
    """The states and events not dated after the run's end, and how many were.

    A row dated after the end (end: the run's last time, else the scenario's time limit)
    cannot be a state of this run: one future-dated row would otherwise stretch the frames to
    its time (one such row made ``utm report`` take 4 GB and fail).
    """
    end = float(scenario.time_limit if t_end is None else t_end) + scenario.period

    def before_end(t: float | None) -> bool:
        return t is None or (math.isfinite(t) and t <= end)

    kept_states = [s for s in states if before_end(s.t)]
    kept_events = [e for e in events if before_end(e.t)]
    dropped = len(states) - len(kept_states) + len(events) - len(kept_events)
    return kept_states, kept_events, dropped


def end_reason(acc: MetricsAccumulator, run: Mapping[str, Any]) -> str:
    """``interrupted`` if the runner says so (run.json), else ``all_completed`` if every UAV
    completed, else ``time_limit`` (the runner has no gridlock stop)."""
    if run.get("interrupted"):
        return "interrupted"
    return "all_completed" if not np.isnan(acc.completion_times).any() else "time_limit"


def traj_index(traj: Trajectories) -> dict[str, int]:
    """UAV name -> row of a trajectory record."""
    return {u.name: i for i, u in enumerate(traj.uavs)}
