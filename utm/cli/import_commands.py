"""``utm import streets``: a street graph file (GeoJSON, GraphML, CSV) to a valid airspace."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from utm.airspace import load_airspace
from utm.airspace.junctions import MAX_CLUSTER_NODES, compile_junctions
from utm.cli.app import app, out, report_errors
from utm.generate.output import write_generated_airspace
from utm.generate.streetfiles import read_street_file
from utm.generate.streets import streets_to_airspace

import_app = typer.Typer(
    name="import", help="Import airspaces from other formats.", no_args_is_help=True
)
app.add_typer(import_app)


class StreetFormat(StrEnum):
    """Street file formats ``utm import streets`` reads."""

    auto = "auto"
    geojson = "geojson"
    graphml = "graphml"
    csv = "csv"


def _say(text: str) -> None:
    out.print(text, markup=False, highlight=False, soft_wrap=True)


@import_app.command()
@report_errors
def streets(
    street_file: Annotated[
        Path, typer.Argument(help="GeoJSON, GraphML (OSMnx) or CSV (u, v, geometry) file.")
    ],
    out_file: Annotated[Path, typer.Option("--out", "-o", help="Airspace YAML file to write.")],
    half_width: Annotated[float, typer.Option(help="Widest half-width r_t, m.")] = 8.0,
    r_s: Annotated[
        float, typer.Option("--r-s", help="Safety radius the airspace is for, m.")
    ] = 2.0,
    r_a: Annotated[
        float,
        typer.Option(
            "--r-a",
            help="Avoidance radius the airspace is for, m: a two-way street's lanes are "
            "r_s + r_a apart.",
        ),
    ] = 5.0,
    margin: Annotated[
        float, typer.Option(help="Airways narrower than r_s + margin are dropped, m.")
    ] = 1.0,
    merge: Annotated[
        float | None,
        typer.Option(help="Merge nodes closer than this, m (default: 2 x --half-width)."),
    ] = None,
    simplify: Annotated[float, typer.Option(help="Polyline simplification tolerance, m.")] = 1.0,
    max_speed: Annotated[float | None, typer.Option(help="Speed limit of every tube, m/s.")] = None,
    fmt: Annotated[StreetFormat, typer.Option("--format", help="File format.")] = StreetFormat.auto,
) -> None:
    """Turn a street graph into an airspace that validates, and say what was changed.

    Streets are projected to their UTM zone; two-way streets become two parted one-way
    lanes (keep right, their bands r_s + r_a apart);
    near-duplicate nodes are merged, tiny edges and parallel duplicates dropped, polylines
    simplified (and kept as waypoint chains); each airway gets the widest half-width up to
    --half-width that keeps it clear of every tube it shares no node with; airways narrower
    than r_s + margin and streets outside the largest strongly connected component dropped.
    """
    streets_file = read_street_file(street_file, fmt.value)
    _say(
        f"read {street_file}: {streets_file.one_way} one-way and {streets_file.two_way} two-way "
        f"streets, projected to {streets_file.crs} about lat {streets_file.origin.lat:.6f}, "
        f"lon {streets_file.origin.lon:.6f}"
    )
    airspace, report = streets_to_airspace(
        streets_file.graph,
        name=out_file.stem,
        half_width=half_width,
        min_half_width=r_s + margin,
        merge_distance=2.0 * half_width if merge is None else merge,
        lane_gap=r_s + r_a,
        simplify=simplify,
        max_speed=max_speed,
        description=(
            f"Imported from {street_file.name} (utm import streets); x/y are {streets_file.crs} "
            "metres about the origin"
        ),
        origin=streets_file.origin,
    )
    for line in report.lines(airspace):
        _say(line)
    write_generated_airspace(airspace, out_file, f"# utm import streets {street_file.name}\n")
    a = load_airspace(out_file)
    _say(f"wrote {out_file} ({len(a.nodes)} nodes, {len(a.tubes)} tubes; valid)")
    g = compile_junctions(a, r_s, r_a)
    short = sum("shorter than" in w.message for w in g.warnings)
    largest = max((len(c) for c in g.cluster_nodes), default=0)
    _say(
        f"junctions (r_s {r_s:g}, r_a {r_a:g} m): {g.n_clusters} clusters, the largest of "
        f"{largest} nodes ({MAX_CLUSTER_NODES} is the cap); {short} arms shorter than their "
        f"stop line needs (utm validate lists them); {int(g.exit_tight.sum())} exits are "
        "the whole arm of the next cluster, too short to hold anyone (tight: those arms "
        "hold nobody, docs/junctions.md)"
    )
