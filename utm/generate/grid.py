"""A Manhattan grid of one-way streets whose direction alternates, as ``airspaces/city_grid.yaml``.

Rows run east and west in turn, columns north and south in turn, and the perimeter is one
anticlockwise loop (the bottom row east, the right column north, the top row west, the left
column south): every interior street then runs from the perimeter to the perimeter, so every
intersection can reach every other (the network is strongly connected).
"""

from __future__ import annotations

from utm.airspace.model import Airspace, Node, Tube
from utm.errors import ParameterError

#: Prefix of the ids of the nodes that are vertiports (where missions start and end).
VERTIPORT_PREFIX = "vp"


def _row_east(r: int, rows: int) -> bool:
    if r == 0:
        return True
    if r == rows - 1:
        return False
    return r % 2 == 0


def _col_north(c: int, cols: int) -> bool:
    if c == 0:
        return False
    if c == cols - 1:
        return True
    return c % 2 == 1


def grid_airspace(
    rows: int,
    cols: int,
    spacing: float,
    half_width: float,
    *,
    max_speed: float | None = None,
    vertiport_every: int = 2,
    waypoints: int = 0,
    name: str | None = None,
) -> Airspace:
    """A rows x cols grid of intersections ``spacing`` m apart joined by one-way streets.

    Parameters
    ----------
    rows, cols : int
        Intersections south-north and west-east (each >= 2).
    spacing : float
        Block length, m (> 2 half_width, so that streets are clear of each other).
    half_width : float
        r_t of every tube, m.
    max_speed : float, optional
        Speed limit of every tube, m/s.
    vertiport_every : int
        Intersection (r, c) is a vertiport (id ``vp-r-c``, else ``n-r-c``) if both r and c
        are multiples of this; 1 makes every intersection one.
    waypoints : int
        Evenly spaced waypoints on every block, so that each street block is an airway of
        ``waypoints + 1`` straight tubes (a larger airspace on the same layout).
    name : str, optional
        Default ``grid-<rows>x<cols>``.

    Returns
    -------
    Airspace
        Block airways named ``<from>_<to>`` (parts ``<from>_<to>.k`` if waypoints > 0).
    """
    if rows < 2 or cols < 2:
        raise ParameterError(f"a grid needs at least 2 x 2 intersections, got {rows} x {cols}")
    if not spacing > 2.0 * half_width > 0.0:
        raise ParameterError(
            f"spacing {spacing:g} m must exceed twice the half-width {half_width:g} m"
        )
    if vertiport_every < 1 or waypoints < 0:
        raise ParameterError("vertiport_every must be >= 1 and waypoints >= 0")

    def node_id(r: int, c: int) -> str:
        vertiport = r % vertiport_every == 0 and c % vertiport_every == 0
        return f"{VERTIPORT_PREFIX if vertiport else 'n'}-{r}-{c}"

    nodes = {
        node_id(r, c): Node(node_id(r, c), c * spacing, r * spacing)
        for r in range(rows)
        for c in range(cols)
    }
    blocks: list[tuple[str, str]] = []
    for r in range(rows):
        for c in range(cols - 1):
            a, b = node_id(r, c), node_id(r, c + 1)
            blocks.append((a, b) if _row_east(r, rows) else (b, a))
    for c in range(cols):
        for r in range(rows - 1):
            a, b = node_id(r, c), node_id(r + 1, c)
            blocks.append((a, b) if _col_north(c, cols) else (b, a))

    tubes: dict[str, Tube] = {}
    airways: dict[str, tuple[str, ...]] = {}
    for a, b in blocks:
        airway = f"{a}_{b}"
        pa, pb = nodes[a], nodes[b]
        n = waypoints + 1
        points = [
            (pa.x + (pb.x - pa.x) * k / n, pa.y + (pb.y - pa.y) * k / n) for k in range(n + 1)
        ]
        ids = [airway] if n == 1 else [f"{airway}.{k}" for k in range(1, n + 1)]
        ends = [a] + [f"{airway}.{k}" for k in range(1, n)] + [b]
        for k in range(1, n):
            nodes[ends[k]] = Node(ends[k], *points[k])
        for k, tube_id in enumerate(ids):
            tubes[tube_id] = Tube(
                tube_id, ends[k], ends[k + 1], points[k], points[k + 1], half_width, max_speed
            )
        airways[airway] = tuple(ids)
    description = (
        f"{rows} x {cols} grid of one-way streets, {spacing:g} m blocks, alternating "
        f"directions; vertiports are the nodes {VERTIPORT_PREFIX}-*"
    )
    return Airspace(
        name or f"grid-{rows}x{cols}", nodes, tubes, airways=airways, description=description
    )
