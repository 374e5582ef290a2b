"""``utm validate``, ``utm show`` and ``utm route``: airspace files and routes over them."""

from __future__ import annotations

import json
import math
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.table import Table
from rich.text import Text

from utm.airspace import Airspace, Tube, load_airspace
from utm.airspace.junctions import JunctionGeometry, compile_junctions, junction_problems
from utm.cli.app import app, err, out, report_errors
from utm.cli.options import output_file
from utm.errors import AirspaceError, ParameterError, Problem
from utm.report.airspace_figure import save_airspace_figure
from utm.routing import (
    Bookings,
    CapacityModel,
    Mission,
    PlannedRoute,
    route_summary,
)
from utm.routing import route as find_route
from utm.routing.capacity import CapacityRouter
from utm.routing.replan import book_flown, model_of
from utm.scenario import UAVSpec, load_scenario

JUNCTION_R_S = 5.0
"""Default r_s of ``utm validate``'s junction checks, m (the gallery's and the city's UAVs)."""
JUNCTION_R_A = 10.0
"""Default r_a of ``utm validate``'s junction checks, m."""
DEFAULT_SPEED = 10.0
"""``utm route --capacity-aware``'s speed without --traffic, m/s (``utm generate demand``'s)."""
DEFAULT_R_S, DEFAULT_R_A = 2.0, 5.0
"""Its radii without --traffic, m (``utm generate demand``'s defaults)."""


class RouteWeight(StrEnum):
    """What ``utm route`` minimises."""

    length = "length"
    time = "time"


@app.command()
@report_errors
def validate(
    airspaces: Annotated[
        list[Path], typer.Argument(help="Airspace YAML files to check.", show_default=False)
    ],
    r_s: Annotated[
        float,
        typer.Option("--r-s", help="Safety radius of the junction checks, m."),
    ] = JUNCTION_R_S,
    r_a: Annotated[
        float,
        typer.Option("--r-a", help="Avoidance radius of the junction checks, m."),
    ] = JUNCTION_R_A,
    strict: Annotated[
        bool, typer.Option(help="Junction warnings are problems too (exit 1).")
    ] = False,
) -> None:
    """Check airspace files and print every problem (exit 1 if any file is invalid).

    Junction geometry the junction rule cannot handle well (docs/junctions.md: arms shorter
    than their stop lines need, tubes at a node less than 10 degrees apart, clusters of many
    close nodes) is printed as a warning for UAVs of radii --r-s, --r-a; the file is still
    valid unless --strict.
    """
    if not 0.0 < r_s < r_a < math.inf:
        raise typer.BadParameter(
            f"need 0 < --r-s < --r-a, finite; got --r-s {r_s:g}, --r-a {r_a:g}",
            param_hint="--r-a",
        )
    problems: list[Problem] = []
    for path in airspaces:
        try:
            a = load_airspace(path)
        except AirspaceError as e:
            problems += e.problems
            continue
        geometry = compile_junctions(a, r_s, r_a)
        if strict:
            problems += junction_problems(path, geometry)
        else:
            print_junction_warnings(path, geometry)
        nodes, tubes = len(a.nodes), len(a.tubes)
        summary = (
            f"ok: {path} ({a.name}: {nodes} node{'s' * (nodes != 1)}, "
            f"{tubes} tube{'s' * (tubes != 1)})"
        )
        out.print(summary, markup=False, highlight=False, soft_wrap=True)
    if problems:
        raise AirspaceError(problems)


def print_junction_warnings(path: str | Path, geometry: JunctionGeometry) -> None:
    """Print the junction warnings of the airspace file ``path`` (file:line:col, place) on
    stderr: ``utm validate`` for --r-s/--r-a, ``utm sim`` for its scenario's own radii."""
    for w in junction_problems(path, geometry):
        err.print(str(w), markup=False, highlight=False, soft_wrap=True)


@app.command()
@report_errors
def show(
    airspace: Annotated[Path, typer.Argument(help="Airspace YAML file.", show_default=False)],
    out_file: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            parser=output_file,
            help="Image to write (.png, .pdf or .svg).",
            show_default=False,
        ),
    ],
) -> None:
    """Draw an airspace: tubes as bands with their direction, nodes labelled, a scale."""
    written = save_airspace_figure(load_airspace(airspace), out_file)
    out.print(f"wrote {written}", markup=False, highlight=False, soft_wrap=True)


@app.command()
@report_errors
def route(
    airspace: Annotated[Path, typer.Argument(help="Airspace YAML file.", show_default=False)],
    origin: Annotated[str, typer.Option("--from", help="Start node id.", show_default=False)],
    destination: Annotated[
        str, typer.Option("--to", help="End node id (= --from: one loop).", show_default=False)
    ],
    weight: Annotated[
        RouteWeight, typer.Option(help="Minimise total length (m) or flight time (s).")
    ] = RouteWeight.length,
    capacity_aware: Annotated[
        bool,
        typer.Option(
            "--capacity-aware",
            help="Minimise expected flight time with congestion: free time plus a penalty "
            "from the tube occupancy booked by --traffic against each tube's capacity.",
        ),
    ] = False,
    traffic: Annotated[
        Path | None,
        typer.Option(
            help="With --capacity-aware: a scenario on this airspace whose missions (as it "
            "routes them) are already booked.",
            show_default=False,
        ),
    ] = None,
    departure: Annotated[
        float, typer.Option(help="With --capacity-aware: departure time, s (scenario time).")
    ] = 0.0,
    speed: Annotated[
        float | None,
        typer.Option(
            help="With --capacity-aware: the UAV's speed, m/s [default: the fastest v_max "
            f"of --traffic, else {DEFAULT_SPEED:g}].",
            show_default=False,
        ),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
) -> None:
    """Plan a route: the tube sequence, its length and the minimum flight time."""
    space = load_airspace(airspace)
    if not capacity_aware:
        if traffic is not None or speed is not None or departure != 0.0:
            raise typer.BadParameter(
                "--traffic, --speed and --departure need --capacity-aware",
                param_hint="--capacity-aware",
            )
        tubes = find_route(space, origin, destination, weight=weight.value)
        summary = route_summary(origin, destination, tubes)
        planned = None
    else:
        planned = _capacity_route(space, origin, destination, traffic, departure, speed)
        tubes = planned.tubes
        summary = route_summary(origin, destination, tubes)
        summary["capacity_aware"] = {
            "departure_s": departure,
            "times_s": planned.times,
            "free_time_s": planned.free_time,
            "expected_time_s": planned.expected_time,
        }
    if as_json:
        typer.echo(json.dumps(summary))
        return
    _route_table(airspace, origin, destination, tubes, summary, planned)


def _capacity_route(
    space: Airspace,
    origin: str,
    destination: str,
    traffic: Path | None,
    departure: float,
    speed: float | None,
) -> PlannedRoute:
    """The capacity-aware route against the missions of ``traffic`` (none: an empty sky)."""
    for name, value in (("--departure", departure), ("--speed", speed)):
        if value is not None and not math.isfinite(value):
            raise typer.BadParameter(f"must be a finite number, got {value}", param_hint=name)
    if speed is not None and speed <= 0:
        raise typer.BadParameter(f"must be > 0 m/s, got {speed:g}", param_hint="--speed")
    model = CapacityModel(DEFAULT_R_S, DEFAULT_R_A)
    uavs: tuple[UAVSpec, ...] = ()
    if traffic is not None:
        sc = load_scenario(traffic)
        missing = sorted({t for u in sc.uavs for t in u.route} - set(space.tubes))
        if missing:
            raise ParameterError(
                f"--traffic {traffic} flies tubes that {space.name!r} lacks: "
                + ", ".join(missing[:5])
                + (" ..." if len(missing) > 5 else "")
            )
        model = model_of(sc)
        uavs = sc.uavs
        if speed is None:
            speed = max(u.v_max for u in sc.uavs)
    router = CapacityRouter(space, model, Bookings())
    book_flown(router, uavs)
    return router.route(Mission(origin, destination, departure, speed or DEFAULT_SPEED))


def _route_table(
    airspace: Path,
    origin: str,
    destination: str,
    tubes: list[Tube],
    summary: dict[str, Any],
    planned: PlannedRoute | None,
) -> None:
    table = Table(title=Text(f"Route {origin} -> {destination} in {airspace}"))
    columns = ["#", "tube", "from", "to", "length (m)", "max speed (m/s)", "min time (s)"]
    if planned is not None:
        columns += ["enters at (s)", "expected (s)"]
    for column in columns:
        table.add_column(column, justify="right" if "(" in column or column == "#" else "left")
    for i, tube in enumerate(tubes, start=1):
        speed = tube.max_speed
        row = [
            str(i),
            tube.id,
            tube.from_node,
            tube.to_node,
            f"{tube.length:.2f}",
            "-" if speed is None else f"{speed:g}",
            "-" if speed is None else f"{tube.length / speed:.1f}",
        ]
        if planned is not None:
            row += [
                f"{planned.times[i - 1]:.1f}",
                f"{planned.times[i] - planned.times[i - 1]:.1f}",
            ]
        table.add_row(*row)
    total_time = summary["min_time_s"]
    table.add_section()
    total = [
        "",
        f"{len(tubes)} tubes",
        "",
        "",
        f"{summary['length_m']:.2f}",
        "",
        "-" if total_time is None else f"{total_time:.1f}",
    ]
    if planned is not None:
        total += ["", f"{planned.expected_time:.1f}"]
    table.add_row(*total)
    out.print(table)
    if planned is not None:
        out.print(
            f"capacity-aware: free flight {planned.free_time:.1f} s at the UAV's speed, "
            f"expected {planned.expected_time:.1f} s with the booked traffic",
            highlight=False,
        )
    if total_time is None:
        out.print("min time unknown: some tube has no max_speed (set one, or defaults.max_speed)")
