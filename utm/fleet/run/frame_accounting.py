"""What the fleet report's violations rest on (docs/fleet.md, "The report"; issue 11).

The report's frames are logged, replayed by the vehicle model, held (silent UAVs) or
unverifiable (``utm.fleet.run.gap_replay``). The headline ``separation_violations`` and
``tube_violations`` are counted on the first three, by the simulator's accumulator. Here:

- :func:`accounting_keys`: all of them;
- :func:`replay_keys`: how far the replays landed from the states after them;
- :func:`split_keys`: the headline counted again on logged and held frames alone (the
  difference rests on replayed frames), and the frame counts of each kind;
- :func:`unverifiable_keys`: the violations unverifiable frames could hide, by a bound that
  cannot miss one: each such UAV's xi is somewhere in its reach (``gap_replay.Reach``: a
  disc, or the segment between two known points); a pair is a possible separation
  violation where the two reaches (a point for a UAV shown) come closer than 2 r_s, a UAV a
  possible tube violation where its reach goes further than r_t - r_s from the centreline
  of a leg it may be on. Recovery windows are not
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
    FleetGaps,
    Reach,
    Residuals,
)
from utm.report.trajectories import Trajectories, leg_frames, replay_metrics
from utm.scenario import Scenario
from utm.sim.fleet import Status
from utm.tube_frame import dot, norm, to_tube_frame

FloatArray = NDArray[np.float64]


def accounting_keys(
    traj: Trajectories, gaps: FleetGaps, metrics: Mapping[str, Any], scenario: Scenario
) -> dict[str, Any]:
    """All of the keys below, for the frames and headline ``metrics`` of a fleet log."""
    return {
        **split_keys(traj, gaps.kind, metrics, scenario),
        **replay_keys(gaps.residuals),
        **unverifiable_keys(traj, gaps.reach, scenario.airspace, scenario.params.r_s),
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
    traj: Trajectories, reach: Reach, airspace: Airspace, r_s: float
) -> dict[str, Any]:
    """``unverifiable``: its UAV-frames, first and last times, and the possible violations
    they could hide (module docstring), with the smallest bounds found."""
    rows = np.unique(reach.frame)
    sep = _possible_separations(traj, reach, r_s)
    tube = _possible_tube_exits(traj, reach, airspace, r_s)
    return {
        "unverifiable": {
            "uav_frames": int(reach.frame.size),
            "uavs": int(np.unique(reach.uav).size),
            "first_s": float(traj.t[rows[0]]) if rows.size else None,
            "last_s": float(traj.t[rows[-1]]) if rows.size else None,
            "radius_max_m": float(reach.radius.max()) if reach.radius.size else None,
            "uav_frames_on_segments": int((reach.radius == 0).sum()),
            **sep,
            **tube,
        }
    }


EXAMPLES = 10
"""Possible violations listed by time, UAVs and bound (the first ones), to look them up."""


def _possible_separations(traj: Trajectories, reach: Reach, r_s: float) -> dict[str, Any]:
    """Pairs whose filtered separation may have been under 2 r_s in an unverifiable frame,
    and the smallest bound on the separation of a pair within 4 r_s (None: none that near)."""
    two = 2.0 * r_s
    shown = (traj.status == Status.FLYING) & ~np.isnan(traj.xi[..., 0])
    episodes, pair_frames, low = 0, 0, np.inf
    pairs: set[tuple[int, int]] = set()
    before: set[tuple[int, int]] = set()
    examples: list[dict[str, Any]] = []
    previous = -2
    bounds = np.searchsorted(reach.frame, np.append(np.unique(reach.frame), np.iinfo(np.int64).max))
    for a, b in itertools.pairwise(bounds.tolist()):
        f = int(reach.frame[a])
        known = np.flatnonzero(shown[f])
        xi = traj.xi[f, known].astype(float)
        start = np.concatenate([xi, reach.start[a:b]])
        end = np.concatenate([xi, reach.end[a:b]])
        radius = np.concatenate([np.zeros(known.size), reach.radius[a:b]])
        who = np.concatenate([known, reach.uav[a:b]])
        i, j = _candidates(start, end, radius, known.size, 2.0 * two)  # the minimum: to 4 r_s
        keep = who[i] != who[j]
        i, j = i[keep], j[keep]
        gap = segment_gaps(start[i], end[i], start[j], end[j]) - radius[i] - radius[j]
        if gap.size:
            low = min(low, float(gap.min()))
        close = gap < two
        lo, hi = np.minimum(who[i], who[j])[close], np.maximum(who[i], who[j])[close]
        now = dict(
            zip(zip(lo.tolist(), hi.tolist(), strict=True), gap[close].tolist(), strict=False)
        )
        if f != previous + 1:
            before = set()
        onsets = now.keys() - before
        episodes += len(onsets)
        for key in sorted(onsets)[: max(EXAMPLES - len(examples), 0)]:
            examples.append(_example(traj, f, key, now[key]))
        pair_frames += len(now)
        pairs |= now.keys()
        before, previous = set(now), f
    return {
        "separation_possible": episodes,
        "separation_possible_pairs": len(pairs),
        "separation_possible_pair_frames": pair_frames,
        "min_filtered_separation_bound_m": max(low, 0.0) if np.isfinite(low) else None,
        "separation_possible_first": examples,
    }


def _example(traj: Trajectories, f: int, uavs: tuple[int, ...], bound: float) -> dict[str, Any]:
    """One possible violation as a user looks it up."""
    return {
        "t_s": float(traj.t[f]),
        "uavs": [traj.uavs[u].name for u in uavs],
        "bound_m": round(float(bound), 4),
    }


def _candidates(
    start: FloatArray, end: FloatArray, radius: FloatArray, first: int, margin: float
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Index pairs (i, j), j >= ``first`` (an unverifiable reach), i != j, of reaches that may
    come within ``margin`` of each other: their centres within both spreads and the margin.
    Reaches wider than the margin are looked up each with its own radius."""
    centre = 0.5 * (start + end)
    spread = 0.5 * norm(end - start) + radius  # every point of a reach is this near its centre
    wide = spread > margin
    wide[:first] = False
    narrow_max = float(spread[~wide].max()) if (~wide).any() else 0.0
    tree = cKDTree(centre)
    found = tree.query_pairs(2.0 * narrow_max + margin, output_type="ndarray")
    found = found[found.max(axis=1) >= first] if found.size else found.reshape(0, 2)
    parts = [found]
    for q in np.flatnonzero(wide).tolist():
        near = tree.query_ball_point(centre[q], spread[q] + float(spread.max()) + margin)
        js = np.asarray(near, dtype=np.intp)
        parts.append(np.stack([js, np.full(js.size, q, dtype=np.intp)], axis=1))
    both = np.unique(np.sort(np.concatenate(parts).astype(np.intp), axis=1), axis=0)
    both = both[both[:, 0] != both[:, 1]]
    return both[:, 0], both[:, 1]


def segment_gaps(a1: FloatArray, b1: FloatArray, a2: FloatArray, b2: FloatArray) -> FloatArray:
    """Distances (K,) between the segments a1-b1 and a2-b2 (K, 2) (points where a = b): 0
    where they cross, else the least of the four endpoint-to-segment distances."""
    d = np.minimum(
        np.minimum(_to_segment(a1, a2, b2), _to_segment(b1, a2, b2)),
        np.minimum(_to_segment(a2, a1, b1), _to_segment(b2, a1, b1)),
    )
    o1, o2 = _cross(b1 - a1, a2 - a1), _cross(b1 - a1, b2 - a1)
    o3, o4 = _cross(b2 - a2, a1 - a2), _cross(b2 - a2, b1 - a2)
    return np.where((o1 * o2 < 0) & (o3 * o4 < 0), 0.0, d)


def _to_segment(p: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Distances from points p to the segments a-b (rows)."""
    d = b - a
    length2 = dot(d, d)
    s = np.clip(dot(p - a, d) / np.where(length2 > 0, length2, 1.0), 0.0, 1.0)
    return norm(p - (a + s[:, None] * d))


def _cross(u: FloatArray, v: FloatArray) -> FloatArray:
    return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]


def _possible_tube_exits(
    traj: Trajectories, reach: Reach, airspace: Airspace, r_s: float
) -> dict[str, Any]:
    """UAVs whose reach goes past r_t - r_s from a leg they may be on, and the least bound on
    the tube-edge distance (r_t - |y|)."""
    if not reach.frame.size:
        return {
            "tube_possible": 0,
            "tube_possible_uavs": 0,
            "min_tube_edge_distance_bound_m": None,
            "tube_possible_first": [],
        }
    p_t1, p_t2, r_t = leg_frames(traj, airspace)
    edge = np.full(reach.frame.size, np.inf)
    for step in range(int((reach.leg_hi - reach.leg_lo).max()) + 1):
        leg = reach.leg_lo + step
        on = leg <= reach.leg_hi
        u, g = reach.uav[on], leg[on]
        # |y| is convex along a segment: its largest at an end.
        y = np.maximum(
            np.abs(to_tube_frame(reach.start[on], p_t1[u, g], p_t2[u, g])[:, 1]),
            np.abs(to_tube_frame(reach.end[on], p_t1[u, g], p_t2[u, g])[:, 1]),
        )
        edge[on] = np.minimum(edge[on], r_t[u, g] - y - reach.radius[on])
    out = edge < r_s
    # An episode starts where the UAV's previous frame was not a possible exit.
    key = reach.uav * (traj.t.size + 1) + reach.frame
    order = np.argsort(key, kind="stable")
    k, o = key[order], out[order]
    follows = np.append(False, (k[1:] == k[:-1] + 1) & o[:-1])
    onset = order[o & ~follows]
    first = onset[np.argsort(reach.frame[onset], kind="stable")][:EXAMPLES].tolist()
    return {
        "tube_possible": int((o & ~follows).sum()),
        "tube_possible_uavs": int(np.unique(reach.uav[out]).size),
        "min_tube_edge_distance_bound_m": float(edge.min()),
        "tube_possible_first": [
            _example(traj, int(reach.frame[x]), (int(reach.uav[x]),), float(edge[x])) for x in first
        ],
    }
