"""``utm validate``, ``utm show`` and ``utm route``: airspace files and routes over them."""

from __future__ import annotations

import json
import math
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table
from rich.text import Text

from utm.airspace import load_airspace
from utm.airspace.junctions import compile_junctions, junction_problems
from utm.cli.app import app, err, out, report_errors
from utm.cli.options import output_file
from utm.errors import AirspaceError, Problem
from utm.report.airspace_figure import save_airspace_figure
from utm.routing import route as find_route
from utm.routing import route_summary

JUNCTION_R_S = 5.0
"""Default r_s of ``utm validate``'s junction checks, m (the gallery's and the city's UAVs)."""
JUNCTION_R_A = 10.0
"""Default r_a of ``utm validate``'s junction checks, m."""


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
        warnings = junction_problems(path, compile_junctions(a, r_s, r_a))
        if strict:
            problems += warnings
        else:
            for w in warnings:
                err.print(str(w), markup=False, highlight=False, soft_wrap=True)
        nodes, tubes = len(a.nodes), len(a.tubes)
        summary = (
            f"ok: {path} ({a.name}: {nodes} node{'s' * (nodes != 1)}, "
            f"{tubes} tube{'s' * (tubes != 1)})"
        )
        out.print(summary, markup=False, highlight=False, soft_wrap=True)
    if problems:
        raise AirspaceError(problems)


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
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
) -> None:
    """Plan a route: the tube sequence, its length and the minimum flight time."""
    tubes = find_route(load_airspace(airspace), origin, destination, weight=weight.value)
    summary = route_summary(origin, destination, tubes)
    if as_json:
        typer.echo(json.dumps(summary))
        return
    table = Table(title=Text(f"Route {origin} -> {destination} in {airspace}"))
    for column in ("#", "tube", "from", "to", "length (m)", "max speed (m/s)", "min time (s)"):
        table.add_column(column, justify="right" if "(" in column or column == "#" else "left")
    for i, tube in enumerate(tubes, start=1):
        speed = tube.max_speed
        table.add_row(
            str(i),
            tube.id,
            tube.from_node,
            tube.to_node,
            f"{tube.length:.2f}",
            "-" if speed is None else f"{speed:g}",
            "-" if speed is None else f"{tube.length / speed:.1f}",
        )
    total_time = summary["min_time_s"]
    table.add_section()
    table.add_row(
        "",
        f"{len(tubes)} tubes",
        "",
        "",
        f"{summary['length_m']:.2f}",
        "",
        "-" if total_time is None else f"{total_time:.1f}",
    )
    out.print(table)
    if total_time is None:
        out.print("min time unknown: some tube has no max_speed (set one, or defaults.max_speed)")
