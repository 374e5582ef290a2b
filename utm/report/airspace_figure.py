"""The drawing of an airspace (``utm show``): bands, directions, node labels and a scale.

Drawn on a bare :class:`matplotlib.figure.Figure` (Agg canvas), never through pyplot, so
that it needs no display and keeps no global state.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Polygon
from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

from utm.airspace.model import Airspace
from utm.errors import UTMError

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def nice_length(span: float) -> float:
    """A round length (1, 2 or 5 times a power of ten) of about a fifth of ``span``, m."""
    target = max(span, 1e-9) / 5.0
    power = 10.0 ** math.floor(math.log10(target))
    return max((m * power for m in (1.0, 2.0, 5.0) if m * power <= target), default=power)


def draw_airspace(airspace: Airspace, ax: Axes | None = None) -> Figure:
    """Draw every tube as a translucent band with an arrow along its direction.

    Parameters
    ----------
    airspace : Airspace
    ax : matplotlib Axes, optional
        Where to draw; a new 8-inch figure if not given.

    Returns
    -------
    Figure
        The figure drawn on.
    """
    if ax is None:
        fig = Figure(figsize=(8.0, 8.0), layout="constrained")
        ax = fig.add_subplot()
    else:
        fig = ax.get_figure()  # type: ignore[assignment]
    x0, y0, x1, y1 = airspace.bounds()
    span = max(x1 - x0, y1 - y0, 1e-9)
    implicit: set[str] = set()
    for i, (airway, part_ids) in enumerate(airspace.airways.items()):
        colour = _COLOURS[i % len(_COLOURS)]
        parts = [airspace.tubes[p] for p in part_ids]
        implicit.update(p.to_node for p in parts[:-1])
        for tube in parts:
            corners = np.asarray(tube.polygon.exterior.coords)
            ax.add_patch(
                Polygon(
                    corners, closed=True, facecolor=colour, alpha=0.18, lw=0.8, edgecolor=colour
                )
            )
            s, e = np.asarray(tube.start), np.asarray(tube.end)
            ax.plot([s[0], e[0]], [s[1], e[1]], color=colour, lw=0.8, ls="--")
            # One arrow over the middle third says which way the one-way tube runs.
            ax.annotate(
                "",
                xy=s + (2 / 3) * (e - s),
                xytext=s + (1 / 3) * (e - s),
                arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 1.6},
            )
        middle = parts[len(parts) // 2]
        label_at = (np.asarray(middle.start) + np.asarray(middle.end)) / 2
        label_at = label_at + 0.35 * middle.half_width * middle.normal
        ax.annotate(airway, label_at, color=colour, fontsize=8, ha="center", va="center")
    for node in airspace.nodes.values():
        small = node.id in implicit
        ax.plot(node.x, node.y, "o", color="0.5" if small else "black", ms=3 if small else 5)
        if not small:
            ax.annotate(
                node.id,
                (node.x, node.y),
                xytext=(4, 4),
                textcoords="offset points",
                fontsize=9,
                fontweight="bold",
            )
    margin = 0.1 * span  # room for labels at the edge and for the scale bar
    ax.set_xlim(x0 - margin, x1 + margin)
    ax.set_ylim(y0 - margin, y1 + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x, east (m)")
    ax.set_ylabel("y, north (m)")
    ax.set_title(
        f"{airspace.name}: {_count(len(airspace.nodes), 'node')}, "
        f"{_count(len(airspace.tubes), 'tube')}"
    )
    length = nice_length(span)
    scale = AnchoredSizeBar(
        ax.transData,
        length,
        f"{length:g} m",
        "lower right",
        frameon=True,
        size_vertical=span / 200,
        borderpad=0.5,
    )
    scale.patch.set_alpha(0.8)
    ax.add_artist(scale)
    return fig


def _count(n: int, word: str) -> str:
    return f"{n} {word}{'' if n == 1 else 's'}"


def save_airspace_figure(airspace: Airspace, path: str | Path, dpi: int = 150) -> Path:
    """Draw ``airspace`` and write it to ``path`` (format from the suffix: .png, .pdf, .svg).

    Raises
    ------
    UTMError
        The file cannot be written or its format is unknown.
    """
    path = Path(path)
    fig = draw_airspace(airspace)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=dpi)
    except OSError as e:
        raise UTMError(f"cannot write {path}: {e.strerror or e}") from e
    except ValueError as e:  # matplotlib: unknown file format
        raise UTMError(f"cannot write {path}: {e}") from e
    return path
