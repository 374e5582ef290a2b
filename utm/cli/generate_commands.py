"""``utm generate grid|city|demand``: generated airspaces and the missions flown over them."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from utm.airspace import load_airspace
from utm.cli.app import app, out, report_errors
from utm.cli.options import SEED_MIN, RoutingChoice
from utm.errors import ParameterError
from utm.generate.city import city_airspace
from utm.generate.demand import DemandParams, demand_document
from utm.generate.grid import grid_airspace
from utm.generate.output import write_generated_airspace, write_yaml
from utm.scenario import load_scenario

generate_app = typer.Typer(
    name="generate",
    help="Generate airspaces (a Manhattan grid, an irregular city) and demand over them.",
    no_args_is_help=True,
)
app.add_typer(generate_app)

OutFile = Annotated[Path, typer.Option("--out", "-o", help="YAML file to write.")]


def _say(text: str) -> None:
    out.print(text, markup=False, highlight=False, soft_wrap=True)


def _check_written(path: Path) -> None:
    """Load what was written, so that a generator bug can never leave an invalid file."""
    a = load_airspace(path)
    _say(f"wrote {path} ({a.name}: {len(a.nodes)} nodes, {len(a.tubes)} tubes; valid)")


@generate_app.command()
@report_errors
def grid(
    out_file: OutFile,
    rows: Annotated[int, typer.Option(min=2, help="Intersections south to north.")] = 4,
    cols: Annotated[int, typer.Option(min=2, help="Intersections west to east.")] = 4,
    spacing: Annotated[float, typer.Option(help="Block length, m.")] = 300.0,
    half_width: Annotated[float, typer.Option(help="Half-width r_t of every tube, m.")] = 20.0,
    max_speed: Annotated[float | None, typer.Option(help="Speed limit, m/s.")] = None,
    vertiport_every: Annotated[
        int,
        typer.Option(
            min=1, help="Intersections (r, c) with r, c multiples of this are vertiports."
        ),
    ] = 2,
    waypoints: Annotated[
        int, typer.Option(min=0, help="Waypoints on every block (block = chain of tubes).")
    ] = 0,
) -> None:
    """A Manhattan grid of one-way streets alternating in direction (perimeter: one loop)."""
    a = grid_airspace(
        rows,
        cols,
        spacing,
        half_width,
        max_speed=max_speed,
        vertiport_every=vertiport_every,
        waypoints=waypoints,
        name=out_file.stem,
    )
    header = (
        f"# utm generate grid --rows {rows} --cols {cols} --spacing {spacing:g} "
        f"--half-width {half_width:g} --vertiport-every {vertiport_every} --waypoints {waypoints}"
        + ("" if max_speed is None else f" --max-speed {max_speed:g}")
        + "\n"
    )
    write_generated_airspace(a, out_file, header)
    _check_written(out_file)


@generate_app.command()
@report_errors
def city(
    out_file: OutFile,
    seed: Annotated[int, typer.Option(min=SEED_MIN, help="Seed of every random draw.")] = 0,
    size: Annotated[float, typer.Option(help="Side of the square city, m.")] = 1500.0,
    block: Annotated[float, typer.Option(help="Mean block size, m.")] = 120.0,
    jitter: Annotated[float, typer.Option(help="Seed jitter, fraction of a block.")] = 0.35,
    half_width: Annotated[float, typer.Option(help="Widest half-width r_t, m.")] = 8.0,
    min_half_width: Annotated[
        float, typer.Option(help="Narrower airways are dropped (r_s plus a margin), m.")
    ] = 3.0,
    two_way: Annotated[float, typer.Option(help="Share of two-way streets.")] = 0.2,
    lane_gap: Annotated[
        float,
        typer.Option(
            help="Least distance between the bands of a two-way street's two lanes, m "
            "(r_s + r_a of the fleet)."
        ),
    ] = 7.0,
    vertiports: Annotated[float, typer.Option(help="Share of nodes that are vertiports.")] = 0.15,
    max_speed: Annotated[float | None, typer.Option(help="Speed limit, m/s.")] = None,
) -> None:
    """An irregular city: perturbed Voronoi streets, one- and two-way, strongly connected.

    A two-way street is two parted one-way lanes, keep-right, --lane-gap apart.
    """
    a, report = city_airspace(
        seed,
        size,
        block=block,
        jitter=jitter,
        half_width=half_width,
        min_half_width=min_half_width,
        two_way=two_way,
        lane_gap=lane_gap,
        vertiports=vertiports,
        max_speed=max_speed,
        name=out_file.stem,
    )
    for line in report.lines(a):
        _say(line)
    options = (
        f"--seed {seed} --size {size:g} --block {block:g} --jitter {jitter:g} "
        f"--half-width {half_width:g} --min-half-width {min_half_width:g} --two-way {two_way:g} "
        f"--lane-gap {lane_gap:g} --vertiports {vertiports:g}"
        + ("" if max_speed is None else f" --max-speed {max_speed:g}")
    )
    write_generated_airspace(a, out_file, f"# utm generate city {options}\n")
    _check_written(out_file)


@generate_app.command()
@report_errors
def demand(
    airspace: Annotated[Path, typer.Argument(help="Airspace YAML file.", show_default=False)],
    out_file: OutFile,
    uavs: Annotated[int, typer.Option(min=1, help="Number of missions.")] = 50,
    seed: Annotated[int, typer.Option(min=SEED_MIN, help="Seed of every random draw.")] = 0,
    poisson: Annotated[
        float | None, typer.Option(help="Poisson departures, per second (network-wide).")
    ] = None,
    schedule: Annotated[
        float | None, typer.Option(help="Instead: one departure every this many s (0: all at 0).")
    ] = None,
    r_s: Annotated[float, typer.Option("--r-s", help="Safety radius, m.")] = 2.0,
    r_a: Annotated[float, typer.Option("--r-a", help="Avoidance radius, m.")] = 5.0,
    v_max: Annotated[float, typer.Option(help="Maximum speed, m/s.")] = 10.0,
    gain: Annotated[float, typer.Option("--l", help="Autopilot gain l, 1/s.")] = 5.0,
    routing: Annotated[
        RoutingChoice,
        typer.Option(
            help="shortest: write {origin, destination} (planned by shortest path at load); "
            "capacity: write capacity-aware tube lists (each mission routed against the "
            "occupancy booked by those departing before it)."
        ),
    ] = RoutingChoice.shortest,
) -> None:
    """Missions between vertiports (nodes vp-*), routed by origin/destination, seeded."""
    if poisson is not None and schedule is not None:
        raise ParameterError("give --poisson or --schedule, not both")
    if poisson is None and schedule is None:
        poisson = 0.5
    params = DemandParams(
        uavs=uavs,
        seed=seed,
        poisson_rate=poisson,
        schedule=schedule,
        r_s=r_s,
        r_a=r_a,
        v_max=v_max,
        gain=gain,
        routing=routing.value,
    )
    document = demand_document(load_airspace(airspace), airspace, out_file, params)
    how = f"--poisson {poisson:g}" if poisson is not None else f"--schedule {schedule:g}"
    header = (
        f"# utm generate demand {airspace} --uavs {uavs} --seed {seed} {how} --r-s {r_s:g} "
        f"--r-a {r_a:g} --v-max {v_max:g} --l {gain:g}"
        + ("" if routing is RoutingChoice.shortest else f" --routing {routing.value}")
        + "\n"
    )
    write_yaml(document, out_file, header)
    load_scenario(out_file)  # every mission routed and placed, or the error says why
    _say(
        f"wrote {out_file}: {uavs} missions, departures up to "
        f"{document['uavs'][-1]['departure']:g} s, time_limit {document['time_limit']} s"
    )
