"""What the fleet report's violations rest on (docs/fleet.md, "The report"; issue 11).

The report's frames are logged, replayed by the vehicle model, held (silent UAVs) or
unverifiable (``utm.fleet.run.gap_replay``). The headline ``separation_violations`` and
``tube_violations`` are counted on the first three, by the simulator's accumulator. Here:

- :func:`accounting_keys`: all of them;
- :func:`replay_keys`: how far the replays landed from the states after them;
- :func:`split_keys`: the headline counted again on logged and held frames alone (the
  difference rests on replayed frames), and the frame counts of each kind;
- :func:`unverifiable_keys`: the violations unverifiable frames could hide, by a bound that
  cannot miss one: each such UAV is somewhere in its disc of xi (``gap_replay.Discs``); a
  pair is a possible separation violation where the two discs (a point for a UAV shown)
  come closer than 2 r_s, a UAV a possible tube violation where its disc reaches further
  than r_t - r_s from the centreline of a leg it may be on. Recovery windows are not
  applied (a window might have closed in the gap), so the bound counts more, never fewer.
  Episodes are counted as the accumulator counts them: once when they start.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from utm.airspace import Airspace
from utm.fleet.run.gap_replay import (
    KIND_NAMES,
    REPLAY_TOLERANCE,
    REPLAYED,
    Discs,
    FleetGaps,
    Residuals,
)
from utm.report.trajectories import Trajectories, leg_frames, replay_metrics
from utm.scenario import Scenario
from utm.sim.fleet import Status
from utm.tube_frame import norm, to_tube_frame


def accounting_keys(
    traj: Trajectories, gaps: FleetGaps, metrics: Mapping[str, Any], scenario: Scenario
) -> dict[str, Any]:
    """All of the keys below, for the frames and headline ``metrics`` of a fleet log."""
    return {
        **split_keys(traj, gaps.kind, metrics, scenario),
        **replay_keys(gaps.residuals),
        **unverifiable_keys(traj, gaps.discs, scenario.airspace, scenario.params.r_s),
    }


def replay_keys(residuals: Residuals) -> dict[str, Any]:
    """``replay``: the gaps between states numbered one after the other, those of skipped
    steps (more than one period), how far their replays landed from the next state (largest,
    99th percentile; m and m/s), how many missed by more than the tolerance, and the gaps
    over holes in the numbers (not replayed)."""
    over = residuals.periods > 1.0 + 1e-6
    miss = (residuals.p > REPLAY_TOLERANCE) | (residuals.v > REPLAY_TOLERANCE)

    def stats(on: NDArray[np.bool_]) -> dict[str, float | None]:
        p, v = residuals.p[on], residuals.v[on]
        return {
            "residual_p_max_m": float(p.max()) if p.size else None,
            "residual_p_p99_m": float(np.quantile(p, 0.99)) if p.size else None,
            "residual_v_max_m_s": float(v.max()) if v.size else None,
        }

    return {
        "replay": {
            "tolerance": REPLAY_TOLERANCE,
            "gaps": int(residuals.periods.size),
            "gaps_of_skipped_steps": int(over.sum()),
            "gaps_missed": int(miss.sum()),
            "gaps_of_skipped_steps_missed": int((miss & over).sum()),
            "gaps_over_holes": residuals.holes,
            "all": stats(np.ones(residuals.periods.size, dtype=bool)),
            "skipped_steps": stats(over),
        }
    }


def split_keys(
    traj: Trajectories,
    kind: NDArray[np.int8],
    metrics: Mapping[str, Any],
    scenario: Scenario,
) -> dict[str, Any]:
    """UAV-frames of each kind, and the headline counted again on logged and held frames
    alone (``separation_violations_logged``, ``tube_violations_logged``) with the rest said
    to rest on replayed frames (``..._replayed``): a second pass of the accumulator, run
    only when there are both violations and replayed frames."""
    out: dict[str, Any] = {
        "uav_frames": {name: int((kind == k).sum()) for k, name in KIND_NAMES.items()}
    }
    counted = {k: int(metrics.get(k) or 0) for k in ("separation_violations", "tube_violations")}
    logged = dict(counted)
    if any(counted.values()) and (kind == REPLAYED).any():
        status = np.where(kind == REPLAYED, Status.WAITING, traj.status).astype(traj.status.dtype)
        again = replay_metrics(replace(traj, status=status), scenario.airspace, scenario)
        result = again.result(steps=len(traj.t), wall_s=0.0)
        logged = {k: int(result.get(k) or 0) for k in counted}
    for k, n in counted.items():
        out[f"{k}_logged"] = logged[k]
        out[f"{k}_replayed"] = n - logged[k]
    return out


def unverifiable_keys(
    traj: Trajectories, discs: Discs, airspace: Airspace, r_s: float
) -> dict[str, Any]:
    """``unverifiable``: its UAV-frames, first and last times, and the possible violations
    they could hide (module docstring), with the smallest bounds found."""
    rows = np.unique(discs.frame)
    sep = _possible_separations(traj, discs, r_s)
    tube = _possible_tube_exits(traj, discs, airspace, r_s)
    return {
        "unverifiable": {
            "uav_frames": int(discs.frame.size),
            "uavs": int(np.unique(discs.uav).size),
            "first_s": float(traj.t[rows[0]]) if rows.size else None,
            "last_s": float(traj.t[rows[-1]]) if rows.size else None,
            "radius_max_m": float(discs.radius.max()) if discs.radius.size else None,
            **sep,
            **tube,
        }
    }


def _possible_separations(traj: Trajectories, discs: Discs, r_s: float) -> dict[str, Any]:
    """Pairs whose filtered separation may have been under 2 r_s in an unverifiable frame,
    and the smallest bound on the separation of a pair within 4 r_s (None: none that near)."""
    two = 2.0 * r_s
    shown = (traj.status == Status.FLYING) & ~np.isnan(traj.xi[..., 0])
    episodes, pair_frames, low = 0, 0, np.inf
    pairs: set[tuple[int, int]] = set()
    before: set[tuple[int, int]] = set()
    previous = -2
    bounds = np.searchsorted(discs.frame, np.append(np.unique(discs.frame), np.iinfo(np.int64).max))
    for a, b in itertools.pairwise(bounds.tolist()):
        f = int(discs.frame[a])
        known = np.flatnonzero(shown[f])
        centre = np.concatenate([traj.xi[f, known].astype(float), discs.centre[a:b]])
        radius = np.concatenate([np.zeros(known.size), discs.radius[a:b]])
        who = np.concatenate([known, discs.uav[a:b]])
        tree = cKDTree(centre)
        now: set[tuple[int, int]] = set()
        mine = np.arange(known.size, centre.shape[0])
        reach = radius[mine] + radius.max() + 2.0 * two  # the bound's minimum: up to 4 r_s
        for q, near in zip(mine, tree.query_ball_point(centre[mine], reach), strict=True):
            js = np.asarray(near, dtype=np.intp)
            js = js[who[js] != who[q]]
            if not js.size:
                continue
            gap = norm(centre[js] - centre[q]) - radius[js] - radius[q]
            low = min(low, float(gap.min()))
            for j in js[gap < two].tolist():
                now.add((min(int(who[q]), int(who[j])), max(int(who[q]), int(who[j]))))
        if f != previous + 1:
            before = set()
        episodes += len(now - before)
        pair_frames += len(now)
        pairs |= now
        before, previous = now, f
    return {
        "separation_possible": episodes,
        "separation_possible_pairs": len(pairs),
        "separation_possible_pair_frames": pair_frames,
        "min_filtered_separation_bound_m": max(low, 0.0) if np.isfinite(low) else None,
    }


def _possible_tube_exits(
    traj: Trajectories, discs: Discs, airspace: Airspace, r_s: float
) -> dict[str, Any]:
    """UAVs whose disc reaches past r_t - r_s from a leg they may be on."""
    if not discs.frame.size:
        return {"tube_possible": 0, "tube_possible_uavs": 0, "min_tube_edge_distance_bound_m": None}
    p_t1, p_t2, r_t = leg_frames(traj, airspace)
    edge = np.full(discs.frame.size, np.inf)
    for step in range(int((discs.leg_hi - discs.leg_lo).max()) + 1):
        leg = discs.leg_lo + step
        on = leg <= discs.leg_hi
        u, g = discs.uav[on], leg[on]
        y = to_tube_frame(discs.centre[on], p_t1[u, g], p_t2[u, g])[:, 1]
        edge[on] = np.minimum(edge[on], r_t[u, g] - np.abs(y) - discs.radius[on])
    out = edge < r_s
    # An episode starts where the UAV's previous frame was not a possible exit.
    key = discs.uav * (traj.t.size + 1) + discs.frame
    order = np.argsort(key, kind="stable")
    k, o = key[order], out[order]
    follows = np.append(False, (k[1:] == k[:-1] + 1) & o[:-1])
    return {
        "tube_possible": int((o & ~follows).sum()),
        "tube_possible_uavs": int(np.unique(discs.uav[out]).size),
        "min_tube_edge_distance_bound_m": float(edge.min()),
    }
