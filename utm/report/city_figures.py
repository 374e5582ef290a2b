"""Figures of city-scale runs (hundreds to thousands of UAVs), from recorded trajectories.

- :func:`city_motion_figure`: snapshots of the whole network with every UAV a dot coloured by
  its state (waiting at its start, flying, slow, stalled; completed counted in the title) over
  faint tubes, the busiest junction zoomed in an inset with the UAVs' safety areas to scale;
- :func:`density_figure`: where UAVs spend their time (UAV-seconds per cell, log scale), all
  flying UAVs and those held slow (queues), side by side;
- :func:`throughput_figure`: completions and departures per minute, and the fleet's states
  over time (stacked).

Every figure is computed from one :class:`CityView` (:func:`city_view`), which replays the
record once through the metrics accumulator to know, frame by frame, which UAVs are stalled
(the accumulator's definition: no progress along the route for the stall window,
docs/simulator.md "Stalls"). Drawn on bare Agg figures, never through pyplot.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import IntEnum
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import EllipseCollection, LineCollection, PolyCollection
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from utm.airspace import Airspace
from utm.report.metrics import MetricsAccumulator
from utm.report.trajectories import Trajectories, leg_frames, record_accumulator, replay_into
from utm.sim.fleet import Status

CITY_SCALE_UAVS = 60
"""From this many UAVs on, ``write_figures`` draws the motion figure in the city style and adds
the density and throughput figures."""

SLOW_FRACTION = 0.25
"""A flying UAV is *slow* below this fraction of its v_m,i (held in a queue or at a stop line)."""

BAND_COLOUR = "#8e6bbf"
ZOOM_WIDTH = 0.42
"""Width of a junction zoom, as a fraction of its map's."""


class Activity(IntEnum):
    """What a UAV is doing in a frame (the colour it is drawn in)."""

    WAITING = 0
    FLYING = 1
    SLOW = 2
    STALLED = 3
    COMPLETED = 4


ACTIVITY_COLOURS = {
    Activity.WAITING: "#7f7f7f",
    Activity.FLYING: "#1f77b4",
    Activity.SLOW: "#ff8c00",
    Activity.STALLED: "#d62728",
    Activity.COMPLETED: "#2ca02c",
}
ACTIVITY_LABELS = {
    Activity.WAITING: "waiting to depart (at its start)",
    Activity.FLYING: "flying",
    Activity.SLOW: f"slow (< {SLOW_FRACTION:.0%} of v_m)",
    Activity.STALLED: "stalled (no progress for the stall window)",
    Activity.COMPLETED: "completed",
}


@dataclass(frozen=True)
class Junction:
    """The busiest junction: its node, centre (m), radius counted (m) and UAV-seconds in it."""

    node: str
    centre: tuple[float, float]
    radius: float
    uav_seconds: float


@dataclass(frozen=True)
class CityView:
    """What the city figures and the animation draw, computed once from a record.

    Attributes
    ----------
    traj, airspace :
        The record and its airspace.
    states : (T, N) int8
        :class:`Activity` of every UAV in every frame.
    starts : (N, 2) float
        Where each UAV starts: its first flying position, or its first tube's start if it
        never flew (a waiting UAV is drawn there).
    accumulator : MetricsAccumulator
        The replayed metrics (its ``series`` draws the distance figure).
    junction : Junction or None
        The busiest junction (None: the airspace has no node where three tubes meet).
    """

    traj: Trajectories
    airspace: Airspace
    states: NDArray[np.int8]
    starts: NDArray[np.float64]
    accumulator: MetricsAccumulator
    junction: Junction | None

    def counts(self, k: int) -> dict[Activity, int]:
        """Number of UAVs in each state at frame ``k``."""
        c = np.bincount(self.states[k], minlength=len(Activity))
        return {s: int(c[s]) for s in Activity}


def city_view(
    traj: Trajectories,
    airspace: Airspace,
    progress: Callable[[int, int], None] | None = None,
) -> CityView:
    """Replay ``traj`` once: per-frame states, starts, metrics and the busiest junction.

    ``progress(k, T)`` is called every few frames of the replay (a progress bar).
    """
    p_t1, _, _ = leg_frames(traj, airspace)
    acc = record_accumulator(traj)  # as replay_metrics builds it from a record alone
    n_frames = traj.status.shape[0]
    states = np.full(traj.status.shape, Activity.WAITING, dtype=np.int8)
    states[traj.status == Status.FLYING] = Activity.FLYING
    states[traj.status == Status.COMPLETED] = Activity.COMPLETED
    v_max = np.array([u.v_max for u in traj.uavs])
    speed = np.hypot(traj.v[..., 0].astype(float), traj.v[..., 1].astype(float))
    with np.errstate(invalid="ignore"):
        slow = (traj.status == Status.FLYING) & (speed < SLOW_FRACTION * v_max)
    states[slow] = Activity.SLOW

    def each(k: int, status: NDArray[np.int8]) -> None:
        states[k, acc.stalled & (status == Status.FLYING)] = Activity.STALLED
        if progress is not None and k % 200 == 0:
            progress(k, n_frames)

    replay_into(acc, traj, airspace, each)  # the report's own replay
    if progress is not None:
        progress(n_frames, n_frames)
    return CityView(
        traj, airspace, states, _starts(traj, p_t1), acc, busiest_junction(traj, airspace)
    )


def _starts(traj: Trajectories, p_t1: NDArray[np.float64]) -> NDArray[np.float64]:
    flew = traj.status == Status.FLYING
    first = np.argmax(flew, axis=0)
    starts = np.asarray(traj.p[first, np.arange(traj.n_uav)], dtype=float)
    never = ~flew.any(axis=0)
    starts[never] = p_t1[never, 0]
    return starts


def _sample(n_frames: int, most: int = 400) -> NDArray[np.intp]:
    return np.unique(np.linspace(0, n_frames - 1, min(n_frames, most)).astype(np.intp))


def busiest_junction(traj: Trajectories, airspace: Airspace) -> Junction | None:
    """The node where three or more tubes meet with the most UAV-time around it.

    Counted over (up to 400 evenly spaced) frames: flying UAVs whose xi is within the radius
    of the node, twice the widest half-width of its tubes (its crossing area and the queues at
    its stop lines), times the time a frame stands for.
    """
    g = airspace.graph
    nodes = [v for v in g.nodes if g.in_degree(v) + g.out_degree(v) >= 3]
    if not nodes or traj.t.size == 0:
        return None
    radius = np.array(
        [
            2.0 * max(t.half_width for *_, t in g.in_edges(v, data="tube"))
            if g.in_degree(v)
            else 2.0 * max(t.half_width for *_, t in g.out_edges(v, data="tube"))
            for v in nodes
        ]
    )
    centres = np.array([airspace.nodes[v].position for v in nodes])
    frames = _sample(traj.t.size)
    dt = traj.t[-1] - traj.t[0] if traj.t.size > 1 else 1.0
    per_frame = float(dt) / max(1, frames.size)
    xy = np.asarray(traj.xi[frames], dtype=float).reshape(-1, 2)
    xy = xy[np.isfinite(xy).all(axis=1)]
    score = np.zeros(len(nodes))
    if xy.size:
        tree = cKDTree(xy)
        for j, (c, r) in enumerate(zip(centres, radius, strict=True)):
            score[j] = len(tree.query_ball_point(c, float(r))) * per_frame
    j = int(np.argmax(score))
    return Junction(
        nodes[j], (float(centres[j][0]), float(centres[j][1])), float(radius[j]), float(score[j])
    )


# ----------------------------------------------------------------------------------- drawing
def draw_faint_tubes(ax: Axes, airspace: Airspace, *, arrows: bool = False) -> None:
    """Every tube band faint, its centreline thin; direction arrows when ``arrows``."""
    bands, lines = [], []
    for tube in airspace.tubes.values():
        s, e = np.asarray(tube.start), np.asarray(tube.end)
        w = tube.half_width * tube.normal
        bands.append([s - w, e - w, e + w, s + w])
        lines.append([s, e])
    ax.add_collection(PolyCollection(bands, facecolor=BAND_COLOUR, alpha=0.10, edgecolor="none"))
    ax.add_collection(LineCollection(lines, colors=BAND_COLOUR, linewidths=0.4, alpha=0.5))
    if arrows:
        for tube in airspace.tubes.values():
            s, e = np.asarray(tube.start), np.asarray(tube.end)
            ax.annotate(
                "",
                xy=s + 0.58 * (e - s),
                xytext=s + 0.42 * (e - s),
                arrowprops={"arrowstyle": "-|>", "color": BAND_COLOUR, "lw": 0.8, "alpha": 0.7},
            )


def map_limits(view: CityView) -> tuple[float, float, float, float]:
    """(x0, x1, y0, y1) showing every tube and every recorded position, padded."""
    b = view.airspace.bounds()
    with np.errstate(all="ignore"):
        xs = np.asarray(view.traj.xi[..., 0], dtype=float)
        ys = np.asarray(view.traj.xi[..., 1], dtype=float)
        x0 = np.nanmin([b[0], np.nanmin(xs) if np.isfinite(xs).any() else b[0]])
        x1 = np.nanmax([b[2], np.nanmax(xs) if np.isfinite(xs).any() else b[2]])
        y0 = np.nanmin([b[1], np.nanmin(ys) if np.isfinite(ys).any() else b[1]])
        y1 = np.nanmax([b[3], np.nanmax(ys) if np.isfinite(ys).any() else b[3]])
    pad = 0.03 * max(x1 - x0, y1 - y0, 1.0)
    return float(x0 - pad), float(x1 + pad), float(y0 - pad), float(y1 + pad)


def dot_size(n_uav: int, axes_inches: float) -> float:
    """Marker area (pt^2) of a UAV's dot: smaller for more UAVs and smaller axes."""
    return float(np.clip(6.0 * axes_inches / np.sqrt(max(n_uav, 1) / 100.0), 2.5, 30.0))


class Snapshot:
    """The artists of one map panel (and its inset), updated frame by frame.

    Used by :func:`city_motion_figure` (one per panel) and by the animation (one, updated).
    """

    def __init__(
        self,
        ax: Axes,
        view: CityView,
        zoom: Axes | None = None,
        *,
        size: float = 4.0,
        animated: bool = False,
    ) -> None:
        self.ax, self.view, self.animated = ax, view, animated
        x0, x1, y0, y1 = map_limits(view)
        draw_faint_tubes(ax, view.airspace)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
        self.dot = dot_size(view.traj.n_uav, size)
        self.flying = ax.scatter([], [], s=self.dot, linewidths=0, zorder=3)
        self.waiting = ax.scatter(
            [],
            [],
            s=[],
            facecolor="white",
            zorder=2,
            edgecolor=ACTIVITY_COLOURS[Activity.WAITING],
            linewidths=0.9,
        )
        self.flying.set_animated(animated)
        self.waiting.set_animated(animated)
        self.wait_labels: list[Any] = []
        self.zoom: Axes | None = None
        self.circles: EllipseCollection | None = None
        if zoom is not None and view.junction is not None:
            self._zoom(zoom, view.junction)
        elif zoom is not None:
            zoom.set_axis_off()

    def _zoom(self, zoom: Axes, j: Junction) -> None:
        """The busiest junction in ``zoom``: safety areas to scale, tube directions."""
        cx, cy = j.centre
        half = max(1.8 * j.radius, 12 * self.view.traj.r_s)
        draw_faint_tubes(zoom, self.view.airspace, arrows=False)
        self._inset_arrows(zoom, j, half)
        zoom.set_xlim(cx - half, cx + half)
        zoom.set_ylim(cy - half, cy + half)
        zoom.set_aspect("equal", anchor="N")
        zoom.tick_params(labelsize=6)
        zoom.set_title(f"busiest junction {j.node}\n(safety areas r_s to scale)", fontsize=7)
        self.ax.indicate_inset_zoom(zoom, edgecolor="0.3", lw=0.6)
        self.zoom = zoom

    def _inset_arrows(self, zoom: Axes, j: Junction, half: float) -> None:
        c = np.asarray(j.centre)
        for tube in self.view.airspace.tubes.values():
            s, e = np.asarray(tube.start), np.asarray(tube.end)
            d = e - s
            length = float(np.hypot(*d)) or 1.0
            # Arrow at the tube's point nearest the junction, a little way in.
            u = float(np.clip(np.dot(c - s, d) / length**2, 0.0, 1.0))
            mid = s + d * u
            if np.max(np.abs(mid - c)) > half:
                continue
            step = min(0.35 * half, 0.4 * length) / length
            a = s + d * float(np.clip(u + (0.55 if u < 0.5 else -0.55) * step * 2, 0, 1))
            ax_tail = a - d * step * 0.5
            zoom.annotate(
                "",
                xy=a,
                xytext=ax_tail,
                arrowprops={"arrowstyle": "-|>", "color": BAND_COLOUR, "lw": 0.8, "alpha": 0.8},
            )

    def artists(self) -> list[Any]:
        """What :meth:`show` changes (drawn over a saved background by the animation)."""
        out = [self.waiting, *self.wait_labels, self.flying]
        return out if self.circles is None else [*out, self.circles]

    def show(self, k: int) -> dict[Activity, int]:
        """Draw frame ``k``; returns the counts of each state."""
        v = self.view
        st = v.states[k]
        air = np.flatnonzero(
            (st == Activity.FLYING) | (st == Activity.SLOW) | (st == Activity.STALLED)
        )
        # Stalled on top of slow on top of flying.
        air = air[np.argsort(st[air], kind="stable")]
        xy = np.asarray(v.traj.xi[k, air], dtype=float).reshape(-1, 2)
        colours = [ACTIVITY_COLOURS[Activity(s)] for s in st[air]]
        self.flying.set_offsets(xy)
        self.flying.set_facecolor(colours)
        self._show_waiting(np.flatnonzero(st == Activity.WAITING))
        if self.zoom is not None:
            if self.circles is not None:
                self.circles.remove()
            r = 2 * v.traj.r_s
            self.circles = EllipseCollection(
                np.full(len(air), r),
                np.full(len(air), r),
                np.zeros(len(air)),
                units="xy",
                offsets=xy,
                offset_transform=self.zoom.transData,
                facecolors=colours,
                edgecolors="none",
                alpha=0.85,
            )
            self.circles.set_animated(self.animated)
            self.zoom.add_collection(self.circles)
        return v.counts(k)

    def _show_waiting(self, waiting: NDArray[np.intp]) -> None:
        for label in self.wait_labels:
            label.remove()
        self.wait_labels = []
        if waiting.size == 0:
            self.waiting.set_offsets(np.empty((0, 2)))
            self.waiting.set_sizes([])
            return
        keys, count = np.unique(np.round(self.view.starts[waiting], 0), axis=0, return_counts=True)
        self.waiting.set_offsets(keys)
        self.waiting.set_sizes(self.dot * 2.5 * np.sqrt(count))
        for (x, y), c in zip(keys, count, strict=True):
            if c > 1:
                self.wait_labels.append(
                    self.ax.annotate(
                        str(c),
                        (x, y),
                        fontsize=5.5,
                        color="0.25",
                        ha="center",
                        va="center",
                        zorder=4,
                        animated=self.animated,
                    )
                )


def state_legend_handles(counts: dict[Activity, int] | None = None) -> list[Line2D]:
    """Legend entries of the states (with their counts when given)."""
    handles = []
    for s in Activity:
        label = ACTIVITY_LABELS[s] + ("" if counts is None else f": {counts[s]}")
        if s == Activity.WAITING:
            h = Line2D(
                [],
                [],
                ls="none",
                marker="o",
                markerfacecolor="white",
                markeredgecolor=ACTIVITY_COLOURS[s],
                label=label + " (number: how many)",
            )
        elif s == Activity.COMPLETED:
            h = Line2D([], [], ls="none", marker="s", color=ACTIVITY_COLOURS[s], label=label)
        else:
            h = Line2D([], [], ls="none", marker="o", color=ACTIVITY_COLOURS[s], label=label)
        handles.append(h)
    return handles


def snapshot_title(t: float, c: dict[Activity, int], n_uav: int) -> str:
    """``t = ...: flying (slow, stalled), waiting, done`` of one frame."""
    air = c[Activity.FLYING] + c[Activity.SLOW] + c[Activity.STALLED]
    return (
        f"t = {t:.0f} s: {air} in the air "
        f"({c[Activity.SLOW]} slow, {c[Activity.STALLED]} stalled), "
        f"{c[Activity.WAITING]} waiting, {c[Activity.COMPLETED]} of {n_uav} done"
    )


def snapshot_frames(view: CityView, n: int = 6) -> list[int]:
    """Frames worth showing, in time order: a third of the way to the peak in the air, the
    peak, 25/50/75 % completed, and the end, or 95 % completed if every UAV completed (the
    end is then an empty sky); gaps filled up to ``n``."""
    st = view.states
    air = ((st == Activity.FLYING) | (st == Activity.SLOW) | (st == Activity.STALLED)).sum(axis=1)
    done = (st == Activity.COMPLETED).sum(axis=1)
    n_uav = view.traj.n_uav
    last = len(view.traj.t) - 1
    flying_any = np.flatnonzero(air > 0)
    start = int(flying_any[0]) if flying_any.size else 0
    picks = [start + (int(np.argmax(air)) - start) // 3, int(np.argmax(air))]
    for q in (0.25, 0.5, 0.75):
        reached = np.flatnonzero(done >= q * n_uav)
        if reached.size:
            picks.append(int(reached[0]))
    if done[last] < n_uav:
        picks.append(last)  # how it ended: a gridlock, the time limit
    else:
        picks.append(int(np.flatnonzero(done >= 0.95 * n_uav)[0]))
    picks = sorted(set(picks))
    while len(picks) < n and len(picks) < last + 1:
        gaps = np.diff(picks)
        g = int(np.argmax(gaps))
        if gaps[g] < 2:
            break
        picks.insert(g + 1, picks[g] + int(gaps[g]) // 2)
    return picks[:n] if len(picks) <= n else [picks[0], *picks[-(n - 1) :]]


def map_and_zoom(fig: Figure, rows: int, cols: int) -> list[tuple[Axes, Axes]]:
    """``rows`` x ``cols`` pairs of axes (a map, its junction zoom on its right)."""
    gs = fig.add_gridspec(rows, 2 * cols, width_ratios=[1.0, ZOOM_WIDTH] * cols)
    return [
        (fig.add_subplot(gs[r, 2 * c]), fig.add_subplot(gs[r, 2 * c + 1]))
        for r in range(rows)
        for c in range(cols)
    ]


def figure_size(view: CityView, rows: int, cols: int, panel: float) -> tuple[float, float]:
    """Inches for ``rows`` x ``cols`` map panels ``panel`` wide with their zooms."""
    x0, x1, y0, y1 = map_limits(view)
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    return panel * (1 + ZOOM_WIDTH) * cols, max(panel * aspect, 0.9 * panel * ZOOM_WIDTH) * rows


def city_motion_figure(view: CityView, frames: list[int] | None = None) -> Figure:
    """Snapshots of the whole network, UAVs as dots coloured by state, each beside a zoom on
    the busiest junction (safety areas of radius r_s to scale)."""
    if frames is None:
        frames = snapshot_frames(view)
    cols = 2 if len(frames) > 1 else 1
    rows = int(np.ceil(len(frames) / cols))
    panel = 5.0
    w, h = figure_size(view, rows, cols, panel)
    fig = Figure(figsize=(w, h + 1.0), layout="constrained")
    pairs = map_and_zoom(fig, rows, cols)
    for (ax, zoom), k in zip(pairs, frames, strict=False):
        snap = Snapshot(ax, view, zoom, size=panel)
        c = snap.show(k)
        ax.set_title(snapshot_title(float(view.traj.t[k]), c, view.traj.n_uav), fontsize=8)
        ax.set_xlabel("x (m)", fontsize=7)
        ax.set_ylabel("y (m)", fontsize=7)
    for ax, zoom in pairs[len(frames) :]:
        ax.set_axis_off()
        zoom.set_axis_off()
    fig.legend(
        handles=state_legend_handles(),
        loc="outside lower center",
        ncol=3,
        fontsize=8,
        frameon=False,
    )
    fig.suptitle(
        f"{view.traj.n_uav} UAVs over {len(view.airspace.tubes)} tubes (dots at xi, not to scale)",
        fontsize=10,
    )
    return fig


# ----------------------------------------------------------------------------------- density
def _frame_weights(t: NDArray[np.float64]) -> NDArray[np.float64]:
    """The time each frame stands for (half the gaps to its neighbours), s."""
    if t.size < 2:
        return np.ones_like(t)
    gaps = np.diff(t)
    w = np.zeros_like(t)
    w[:-1] += gaps / 2
    w[1:] += gaps / 2
    return w


def nice_cell(span: float, cells: int = 160) -> float:
    """A round cell size (1, 2 or 5 x 10^k m) giving about ``cells`` cells across ``span``."""
    raw = max(span / cells, 1e-3)
    k = 10 ** np.floor(np.log10(raw))
    return float(min((m * k for m in (1, 2, 5, 10) if m * k >= raw), default=10 * k))


def density_figure(view: CityView) -> Figure:
    """UAV-seconds per cell: all flying UAVs (left) and slow or stalled ones (right, queues)."""
    traj = view.traj
    x0, x1, y0, y1 = map_limits(view)
    cell = nice_cell(max(x1 - x0, y1 - y0))
    xe = np.arange(x0, x1 + cell, cell)
    ye = np.arange(y0, y1 + cell, cell)
    w = _frame_weights(traj.t)
    st = view.states
    xi = np.asarray(traj.xi, dtype=float)
    air = (st == Activity.FLYING) | (st == Activity.SLOW) | (st == Activity.STALLED)
    held = (st == Activity.SLOW) | (st == Activity.STALLED)
    weights = np.broadcast_to(w[:, None], st.shape)
    grids = []
    for mask in (air, held):
        h, _, _ = np.histogram2d(
            xi[..., 0][mask], xi[..., 1][mask], bins=(xe, ye), weights=weights[mask]
        )
        grids.append(h.T)
    top = max(float(g.max()) for g in grids)
    positive = [g[g > 0] for g in grids if (g > 0).any()]
    low = min(float(np.percentile(p, 5)) for p in positive) if positive else 1e-3
    norm = LogNorm(vmin=max(low, 1e-3), vmax=max(top, low * 10, 1e-2))
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    fig = Figure(figsize=(12.0, 5.6 * aspect + 1.0), layout="constrained")
    titles = ("all UAVs in the air", f"slow or stalled UAVs (< {SLOW_FRACTION:.0%} of v_m): queues")
    image = None
    for n, (g, title) in enumerate(zip(grids, titles, strict=True)):
        ax = fig.add_subplot(1, 2, n + 1)
        draw_faint_tubes(ax, view.airspace)
        image = ax.imshow(
            np.ma.masked_less_equal(g, 0),
            origin="lower",
            extent=(xe[0], xe[-1], ye[0], ye[-1]),
            norm=norm,
            cmap="inferno_r",
            interpolation="nearest",
            zorder=2,
        )
        if view.junction is not None:
            j = view.junction
            ax.add_patch(_ring(j.centre, j.radius))
            ax.annotate(
                j.node, j.centre, xytext=(6, 6), textcoords="offset points", fontsize=7, color="0.2"
            )
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
        total = float(g.sum())
        ax.set_title(f"{title}: {total / 3600:.1f} UAV-hours", fontsize=9)
        ax.tick_params(labelsize=7)
        ax.set_xlabel("x (m)", fontsize=8)
        ax.set_ylabel("y (m)", fontsize=8)
    if image is not None:
        bar = fig.colorbar(image, ax=fig.axes, shrink=0.8)
        bar.set_label(f"UAV-seconds per {cell:g} m x {cell:g} m cell (log)", fontsize=8)
    fig.suptitle(
        f"Where the UAVs spend their time ({traj.t[0]:.0f} to {traj.t[-1]:.0f} s; "
        "ring: the busiest junction)",
        fontsize=10,
    )
    return fig


def _ring(centre: tuple[float, float], radius: float) -> Any:
    from matplotlib.patches import Circle

    return Circle(centre, radius, facecolor="none", edgecolor="#1f77b4", lw=1.0, ls="--", zorder=3)


# -------------------------------------------------------------------------------- throughput
def throughput_figure(view: CityView, bin_s: float = 60.0) -> Figure:
    """Completions and departures per minute (upper), the fleet's states over time (lower)."""
    traj, st = view.traj, view.states
    t = traj.t
    times = view.accumulator.completion_times
    done_t = times[np.isfinite(times)]
    flew = (st != Activity.WAITING) & (st != Activity.COMPLETED)
    first = np.argmax(flew, axis=0)
    dep_t = t[first[flew.any(axis=0)]]
    end = float(t[-1]) if t.size else 0.0
    edges = np.arange(float(t[0]) if t.size else 0.0, end + bin_s, bin_s)
    if edges.size < 2:
        edges = np.array([0.0, bin_s])
    done_n, _ = np.histogram(done_t, bins=edges)
    dep_n, _ = np.histogram(dep_t, bins=edges)
    per_min = 60.0 / bin_s
    fig = Figure(figsize=(9.0, 6.4), layout="constrained")
    up = fig.add_subplot(2, 1, 1)
    low = fig.add_subplot(2, 1, 2, sharex=up)
    minutes = edges / 60.0
    up.bar(
        minutes[:-1],
        done_n * per_min,
        width=np.diff(minutes),
        align="edge",
        color=ACTIVITY_COLOURS[Activity.COMPLETED],
        alpha=0.8,
        label="completions",
    )
    up.step(
        minutes,
        np.append(dep_n, dep_n[-1]) * per_min,
        where="post",
        color="k",
        lw=1.0,
        label="departures",
    )
    busy = done_n[done_n > 0]
    rate = (
        f"peak {done_n.max() * per_min:.0f}/min, median {np.median(busy) * per_min:.0f}/min "
        "over the minutes with completions"
        if busy.size
        else "no completion"
    )
    up.set_ylabel("UAVs per minute")
    up.set_title(f"Completions per minute: {len(done_t)} of {traj.n_uav}; {rate}", fontsize=10)
    up.legend(fontsize=8, loc="upper right")
    counts = np.stack([(st == s).sum(axis=1) for s in Activity])
    order = [Activity.STALLED, Activity.SLOW, Activity.FLYING, Activity.WAITING, Activity.COMPLETED]
    low.stackplot(
        t / 60.0,
        counts[order],
        colors=[ACTIVITY_COLOURS[s] for s in order],
        labels=[ACTIVITY_LABELS[s] for s in order],
        alpha=0.85,
        lw=0,
    )
    low.set_xlim(minutes[0], max(end / 60.0, minutes[0] + 1e-6))
    low.set_ylim(0, traj.n_uav)
    low.set_xlabel("t (min)")
    low.set_ylabel("UAVs")
    low.set_title("The fleet's states over time", fontsize=10)
    low.legend(fontsize=7, loc="center right", reverse=True)
    return fig
