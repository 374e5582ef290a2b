"""Figures of a run in the style of the paper's Section VI, from recorded trajectories.

- :func:`motion_figure`: UAVs' positions at several times over the tube bands, each UAV drawn
  as its safety area (radius r_s) around its filtered position (the paper's Fig. "motion");
- :func:`distance_figure`: minimum filtered distance between UAVs, with 2 r_s dashed, and
  minimum distance to the edge of the tube a UAV is in, with r_s dashed (Fig. "distance");
- :func:`speed_figure`: every UAV's speed over time against its v_m,i (at city scale, the
  spread of speeds relative to v_m,i).

From ``CITY_SCALE_UAVS`` UAVs on, :func:`write_figures` draws the city figures of
``utm.report.city_figures`` instead of the paper's motion figure, and adds a density heatmap
and the completions per minute.

Each takes a :class:`~utm.report.trajectories.Trajectories` and the airspace, so ``utm sim``
and ``utm run`` draw the same figures. Drawn on bare Agg figures, never through pyplot.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import PatchCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon
from scipy.ndimage import uniform_filter1d

from utm.airspace import Airspace
from utm.errors import UTMError
from utm.report.city_figures import (
    CITY_SCALE_UAVS,
    SLOW_FRACTION,
    city_motion_figure,
    city_view,
    density_figure,
    throughput_figure,
)
from utm.report.trajectories import Trajectories, replay_metrics

BAND_COLOUR = "#8e6bbf"  # the paper draws its tubes in purple


def _draw_bands(ax: Axes, airspace: Airspace) -> None:
    for tube in airspace.tubes.values():
        corners = np.asarray(tube.polygon.exterior.coords)
        ax.add_patch(
            Polygon(corners, closed=True, facecolor=BAND_COLOUR, alpha=0.12, edgecolor=BAND_COLOUR)
        )
        s, e = np.asarray(tube.start), np.asarray(tube.end)
        ax.plot([s[0], e[0]], [s[1], e[1]], color=BAND_COLOUR, lw=0.7, ls="--")
        w = tube.half_width * tube.normal
        ax.plot([e[0] - w[0], e[0] + w[0]], [e[1] - w[1], e[1] + w[1]], color=BAND_COLOUR, lw=1.6)
        ax.annotate(
            "",
            xy=s + 0.6 * (e - s),
            xytext=s + 0.4 * (e - s),
            arrowprops={"arrowstyle": "-|>", "color": BAND_COLOUR, "lw": 1.2},
        )


def _speed_colours(traj: Trajectories) -> list[tuple[float, float, float, float]]:
    """Slower UAVs blue, faster red, on the range of v_m,i."""
    from matplotlib import colormaps

    v = np.array([u.v_max for u in traj.uavs])
    span = float(v.max() - v.min()) or 1.0
    cmap = colormaps["coolwarm"]
    return [cmap(float((x - v.min()) / span)) for x in v]


def motion_figure(
    traj: Trajectories, airspace: Airspace, times: list[float] | None = None
) -> Figure:
    """Positions at several times (default: six, evenly from the start to the end).

    Parameters
    ----------
    traj : Trajectories
    airspace : Airspace
    times : list of float, optional
        Times to show, s; the nearest recorded frame of each is drawn.
    """
    if times is None:
        times = list(np.linspace(traj.t[0], traj.t[-1], 6))
    cols = 3 if len(times) > 4 else len(times)
    rows = int(np.ceil(len(times) / cols))
    fig = Figure(figsize=(4.2 * cols, 3.6 * rows), layout="constrained")
    colours = _speed_colours(traj)
    xs = np.asarray(traj.xi[..., 0], dtype=float)
    ys = np.asarray(traj.xi[..., 1], dtype=float)
    b = airspace.bounds()
    x0, y0 = np.nanmin([b[0], np.nanmin(xs)]), np.nanmin([b[1], np.nanmin(ys)])
    x1, y1 = np.nanmax([b[2], np.nanmax(xs)]), np.nanmax([b[3], np.nanmax(ys)])
    pad = 0.05 * max(x1 - x0, y1 - y0) + traj.r_s
    for n, when in enumerate(times):
        ax = fig.add_subplot(rows, cols, n + 1)
        k = int(np.argmin(np.abs(traj.t - when)))
        _draw_bands(ax, airspace)
        flying = traj.status[k] == 1
        circles = [
            Circle((float(traj.xi[k, i, 0]), float(traj.xi[k, i, 1])), traj.r_s)
            for i in np.flatnonzero(flying)
        ]
        ax.add_collection(
            PatchCollection(
                circles,
                facecolor="none",
                edgecolor=[colours[i] for i in np.flatnonzero(flying)],
                lw=1.0,
            )
        )
        if traj.n_uav <= 12:
            for i in np.flatnonzero(flying):
                ax.annotate(
                    str(i + 1),
                    (float(traj.xi[k, i, 0]), float(traj.xi[k, i, 1])),
                    fontsize=7,
                    ha="center",
                    va="center",
                )
        done = int((traj.status[k] == 2).sum())
        ax.set_title(f"t = {traj.t[k]:.1f} s   ({done} of {traj.n_uav} done)", fontsize=9)
        ax.set_xlim(x0 - pad, x1 + pad)
        ax.set_ylim(y0 - pad, y1 + pad)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
        ax.set_xlabel("x (m)", fontsize=8)
        ax.set_ylabel("y (m)", fontsize=8)
    fig.suptitle(
        "UAVs' positions at different times (safety areas of radius r_s around xi; "
        "blue slow, red fast)",
        fontsize=10,
    )
    return fig


LOG_SPAN = 20.0
"""The distance figure's upper panel goes to a log scale when the minimum distance among UAVs
reaches this many times 2 r_s (a few UAVs alone at the start or the end of a city run)."""


def distance_figure(
    traj: Trajectories, airspace: Airspace, series: dict[str, np.ndarray] | None = None
) -> Figure:
    """Minimum distance among UAVs and minimum distance to the tube edge, over time.

    Upper: minimum filtered distance |xi_i - xi_j| over flying pairs (and the physical
    |p_i - p_j|, thin), 2 r_s dashed. Lower: minimum distance r_t - |y| of xi to the edge of
    the tube a UAV is in (its current leg's band), all and after recovery, r_s dashed.
    Computed from the recorded frames (``replay_metrics``), or from ``series`` (an
    accumulator's, already replayed).

    The scale is not set by a few UAVs far apart (the first ones up, the last ones leaving,
    whose minimum distance is hundreds of metres): when the minimum reaches ``LOG_SPAN`` x 2 r_s
    the upper panel is logarithmic, so the margin over 2 r_s in the busy part stays readable
    and nothing is clipped, and the number of UAVs flying is drawn beside it (grey, right
    axis). The lower panel extends below 0 when a UAV was outside its band after recovery.
    """
    s = replay_metrics(traj, airspace).series if series is None else series
    t = s["t"]
    fig = Figure(figsize=(8.0, 6.0), layout="constrained")
    up = fig.add_subplot(2, 1, 1)
    low = fig.add_subplot(2, 1, 2, sharex=up)

    def clean(x: np.ndarray) -> np.ndarray:
        return np.where(np.isfinite(x), x, np.nan)

    physical, filtered = clean(s["min_separation"]), clean(s["min_filtered_separation"])
    bound = 2 * traj.r_s
    top = float(np.nanmax(filtered)) if np.isfinite(filtered).any() else bound
    log = top >= LOG_SPAN * bound
    up.plot(t, physical, color="0.6", lw=0.8, label="physical |p_i - p_j|")
    up.plot(t, filtered, color="tab:blue", lw=1.4, label="filtered |xi_i - xi_j|")
    up.axhline(bound, color="k", ls="--", lw=1.0, label="2 r_s")
    up.set_ylabel("min distance among UAVs (m)" + (", log" if log else ""))
    if traj.t.size and traj.t[-1] > traj.t[0]:
        up.set_xlim(float(traj.t[0]), float(traj.t[-1]))
    if log:
        up.set_yscale("log")
        lowest = np.nanmin(np.concatenate([physical, filtered, [bound]]))
        up.set_ylim(max(float(lowest), 1e-2) / 1.5, top * 1.5)
        if "n_flying" in s:
            count = up.twinx()
            count.fill_between(t, s["n_flying"], color="0.85", lw=0, step="post", zorder=0)
            count.set_ylabel("UAVs flying", color="0.5", fontsize=8)
            count.tick_params(labelsize=7, colors="0.5")
            count.set_ylim(bottom=0)
            up.set_zorder(count.get_zorder() + 1)
            up.patch.set_visible(False)
    else:
        up.set_ylim(bottom=0)
    up.legend(fontsize=8, loc="best")
    edge_all = clean(s["min_tube_edge_distance"])
    edge = clean(s["min_tube_edge_distance_after_recovery"])
    low.plot(t, edge_all, color="0.6", lw=0.8, label="all UAVs in a band")
    low.plot(t, edge, color="tab:red", lw=1.4, label="after recovery (per UAV and leg)")
    low.axhline(traj.r_s, color="k", ls="--", lw=1.0, label="r_s")
    low.set_ylabel("min distance to tube edge (m)")
    low.set_xlabel("t (s)")
    deepest = np.nanmin(np.concatenate([edge_all, edge, [0.0]]))
    low.set_ylim(bottom=min(0.0, float(deepest) * 1.1))
    low.legend(fontsize=8, loc="best")
    fig.suptitle("Minimum distance among all UAVs and from the tube edge to all UAVs", fontsize=10)
    return fig


def speed_figure(traj: Trajectories) -> Figure:
    """Every UAV's speed |v_i| over time, its v_m,i dotted; from ``CITY_SCALE_UAVS`` UAVs on,
    the share of the flying UAVs at full speed, cruising and slow instead (one line per UAV
    is a solid block there)."""
    if traj.n_uav >= CITY_SCALE_UAVS:
        return _speed_spread_figure(traj)
    fig = Figure(figsize=(8.0, 3.6), layout="constrained")
    ax = fig.add_subplot()
    colours = _speed_colours(traj)
    speed = np.hypot(traj.v[..., 0].astype(float), traj.v[..., 1].astype(float))
    for i in range(traj.n_uav):
        label = f"{traj.uavs[i].name} (v_m {traj.uavs[i].v_max:g})" if traj.n_uav <= 8 else None
        ax.plot(traj.t, speed[:, i], color=colours[i], lw=0.9, label=label)
    for v in sorted({u.v_max for u in traj.uavs}):
        ax.axhline(v, color="0.5", ls=":", lw=0.7)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("speed |v| (m/s)")
    ax.set_ylim(bottom=0)
    if traj.n_uav <= 8:
        ax.legend(fontsize=7, ncol=2, loc="best")
    ax.set_title("Speeds of the UAVs (maximum speeds dotted)", fontsize=10)
    return fig


SPEED_CLASSES = ((0.9, "at 90 % of v_m or more", "#1f77b4"),
                 (SLOW_FRACTION, f"{SLOW_FRACTION:.0%} to 90 % of v_m", "#9ecae1"),
                 (0.0, f"slow (< {SLOW_FRACTION:.0%} of v_m)", "#ff8c00"))  # fmt: skip
"""Speed classes of the city-scale speed figure: lower bound of |v| / v_m, label, colour."""


def _speed_spread_figure(traj: Trajectories, smooth_s: float = 5.0) -> Figure:
    """Share of the flying UAVs in each speed class (``SPEED_CLASSES``) over time, as a
    moving average over ``smooth_s``; the number flying on the right axis."""
    fig = Figure(figsize=(8.0, 3.8), layout="constrained")
    ax = fig.add_subplot()
    v_max = np.array([u.v_max for u in traj.uavs])
    ratio = np.hypot(traj.v[..., 0].astype(float), traj.v[..., 1].astype(float)) / v_max
    flying = traj.status == 1
    n_flying = flying.sum(axis=1)
    dt = float(np.median(np.diff(traj.t))) if traj.t.size > 1 else 1.0
    width = max(1, round(smooth_s / max(dt, 1e-9)))
    shares, upper = [], np.inf
    for lower, _, _ in SPEED_CLASSES:
        with np.errstate(invalid="ignore"):
            inside = (flying & (ratio >= lower) & (ratio < upper)).sum(axis=1)
        shares.append(uniform_filter1d(inside.astype(float), width, mode="nearest"))
        upper = lower
    total = uniform_filter1d(n_flying.astype(float), width, mode="nearest")
    with np.errstate(invalid="ignore", divide="ignore"):
        pct = [np.where(total > 0, 100 * x / total, np.nan) for x in shares]
    ax.stackplot(traj.t, pct, colors=[c for *_, c in SPEED_CLASSES],
                 labels=[label for _, label, _ in SPEED_CLASSES], lw=0)  # fmt: skip
    ax.set_xlabel("t (s)")
    ax.set_ylabel("% of the UAVs flying")
    ax.set_ylim(0, 100)
    if traj.t[-1] > traj.t[0]:
        ax.set_xlim(float(traj.t[0]), float(traj.t[-1]))
    count = ax.twinx()
    count.plot(traj.t, n_flying, color="k", lw=0.9, label="UAVs flying (right axis)")
    count.set_ylabel("UAVs flying", fontsize=8)
    count.set_ylim(bottom=0)
    count.tick_params(labelsize=7)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = count.get_legend_handles_labels()
    fig.legend(h1 + h2, l1 + l2, fontsize=7, ncol=4, loc="outside lower center", frameon=False)
    ax.set_title(
        f"Speeds of the {traj.n_uav} UAVs relative to their v_m ({smooth_s:g} s moving average)",
        fontsize=10,
    )
    return fig


def write_figures(
    traj: Trajectories, airspace: Airspace, directory: str | Path, dpi: int = 130
) -> list[Path]:
    """Write ``motion.png``, ``distance.png`` and ``speed.png`` into ``directory``; from
    ``CITY_SCALE_UAVS`` UAVs on, the city figures (``utm.report.city_figures``): the motion
    figure with dots coloured by state and the busiest junction zoomed, ``density.png`` and
    ``throughput.png``, all from one replay of the record.

    Raises
    ------
    UTMError
        A file cannot be written.
    """
    out = Path(directory)
    # A run in which some UAV never flew (or nobody did) has all-NaN columns: NumPy's
    # "All-NaN slice" warnings say only that there is nothing to draw there, so no user sees them.
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)
        if traj.n_uav >= CITY_SCALE_UAVS and traj.t.size:
            view = city_view(traj, airspace)
            figures = {
                "motion.png": city_motion_figure(view),
                "distance.png": distance_figure(traj, airspace, view.accumulator.series),
                "speed.png": speed_figure(traj),
                "density.png": density_figure(view),
                "throughput.png": throughput_figure(view),
            }
        else:
            figures = {
                "motion.png": motion_figure(traj, airspace),
                "distance.png": distance_figure(traj, airspace),
                "speed.png": speed_figure(traj),
            }
    paths = []
    try:
        out.mkdir(parents=True, exist_ok=True)
        for name, fig in figures.items():
            fig.savefig(out / name, dpi=dpi)
            paths.append(out / name)
    except OSError as e:
        raise UTMError(f"cannot write figures to {out}: {e.strerror or e}") from e
    return paths
