"""``utm sim``: fly a scenario in fast time and write its report."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from utm.cli.airspace_commands import print_junction_warnings
from utm.cli.app import app, err, out, report_errors
from utm.cli.fleet_commands import _delay, _fraction
from utm.cli.options import SEED_MIN, RoutingChoice, output_directory
from utm.routing.detour import DETOUR_AFTER_S
from utm.routing.inflight import ReroutePolicy
from utm.routing.replan import replan_capacity
from utm.scenario import Scenario, load_scenario
from utm.sim import simulate
from utm.sim.junction_rule import JunctionRule
from utm.sim.link_faults import LinkFaults
from utm.sim.output import write_report

EXIT_INTERRUPTED = 130


class LawChoice(StrEnum):
    """The law ``utm sim`` flies (``utm.sim.step.Law``)."""

    remedied = "remedied"
    printed = "printed"


@app.command()
@report_errors
def sim(
    scenario: Annotated[Path, typer.Argument(help="Scenario YAML file (docs/scenario-format.md).")],
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            parser=output_directory,
            help="Directory for metrics.json, trajectories and figures.",
        ),
    ],
    period: Annotated[
        float | None, typer.Option(help="Control period h in s (default: the scenario's).")
    ] = None,
    seed: Annotated[
        int | None,
        typer.Option(min=SEED_MIN, help="Seed for the scenario's random draws (another trial)."),
    ] = None,
    time_limit: Annotated[
        float | None, typer.Option(help="Simulated time limit in s (default: the scenario's).")
    ] = None,
    law: Annotated[
        LawChoice,
        typer.Option(
            help="remedied: the law with the discrete-time remedy for the period; printed: "
            "the paper's law as printed (safe only in continuous time)."
        ),
    ] = LawChoice.remedied,
    junction_rule: Annotated[
        bool,
        typer.Option(
            help="Hold UAVs before junctions by the junction rule (docs/junctions.md); "
            "--no-junction-rule flies the law alone (junctions may gridlock)."
        ),
    ] = True,
    routing: Annotated[
        RoutingChoice,
        typer.Option(
            help="shortest: the file's routes (origin/destination missions by shortest path); "
            "capacity: re-plan origin/destination missions capacity-aware, in order of "
            "departure, each against the tube occupancy booked by those before it."
        ),
    ] = RoutingChoice.shortest,
    reroute: Annotated[
        bool,
        typer.Option(
            help="Re-route origin/destination missions in flight: at each junction a mission "
            "whose next tubes are expected saturated takes a faster way if one is clearly "
            "faster (README, 'Re-routing in flight'); each re-route is listed in metrics.json."
        ),
    ] = False,
    detour_after: Annotated[
        float,
        typer.Option(
            help="A mission held by the junction rule this long (s) because its exit is full "
            "leaves by another exit of that junction that has room and flies the shortest way "
            "on (docs/junctions.md, 'Detours out of a full exit'); 0: never. Each detour is "
            "listed in metrics.json.",
            min=0.0,
        ),
    ] = DETOUR_AFTER_S,
    drop_rate: Annotated[
        float,
        typer.Option(
            help="Fraction of neighbour states each UAV loses (0..1), as utm run's agents.",
            callback=_fraction,
        ),
    ] = 0.0,
    delay_ms: Annotated[
        float,
        typer.Option(
            help="Delay of every neighbour state, ms of scenario time, as utm run's agents.",
            callback=_delay,
        ),
    ] = 0.0,
    figures: Annotated[bool, typer.Option(help="Draw the figures.")] = True,
) -> None:
    """Simulate a scenario in fast time: metrics, trajectories and the paper's figures.

    Ends when every UAV has completed, on gridlock (every flying UAV stalled) or at the time
    limit. Ctrl-C ends it too: the report of what was flown is still written, exit code 130.
    """
    sc = load_scenario(scenario, seed=seed).with_overrides(period=period, time_limit=time_limit)
    if routing is RoutingChoice.capacity:
        sc = _replanned(sc)
    if junction_rule and sc.airspace_file:  # the junction checks for this fleet's r_s, r_a
        print_junction_warnings(sc.airspace_file, JunctionRule.for_scenario(sc).geometry)
    columns = (TextColumn("[bold]{task.description}"), BarColumn(),
               TextColumn("t = {task.completed:.1f} / {task.total:.0f} s  {task.fields[done]}"),
               TimeElapsedColumn())  # fmt: skip
    with Progress(*columns, console=out, transient=True) as bar:
        task = bar.add_task(sc.name, total=sc.time_limit, done="")

        def progress(t: float, completed: int, n_uav: int) -> None:
            bar.update(task, completed=t, done=f"{completed}/{n_uav} completed")

        links = LinkFaults(drop_rate, delay_ms / 1e3, sc.seed)
        result = simulate(
            sc, law=law.value, progress=progress, junctions=junction_rule, links=links,
            reroute=ReroutePolicy() if reroute else None,
            detour_after=detour_after if detour_after > 0 else None,
        )  # fmt: skip
    write_report(result, out_dir, figures=figures)
    _summary(result.metrics, out_dir, junction_rule)
    if result.end_reason == "interrupted":
        err.print(
            f"interrupted at t = {result.t_end:.2f} s; the report covers the run so far",
            highlight=False,
        )
        raise typer.Exit(EXIT_INTERRUPTED)


def _replanned(sc: Scenario) -> Scenario:
    """``sc`` with capacity-aware routes, and a line saying how many changed."""
    planned = replan_capacity(sc)
    n_od = sum(u.od is not None for u in sc.uavs)
    changed = sum(a.route != b.route for a, b in zip(sc.uavs, planned.uavs, strict=True))
    out.print(
        f"capacity-aware routing: {n_od} origin/destination missions re-planned, "
        f"{changed} on another route than the shortest",
        highlight=False,
    )
    return planned


def _summary(m: dict[str, Any], out_dir: Path, junction_rule: bool = True) -> None:
    """A few lines: how the run ended, the safety minima against their bounds, violations."""

    def f(x: float | None) -> str:
        return "n/a" if x is None else f"{x:.4g} m"

    r_s = m["safety_radius_m"]
    when = m["t_all_completed_s"]
    out.print(
        f"{m['completed']}/{m['n_uav']} completed"
        + (f", all at {when:.2f} s" if when is not None else "")
        + f"; ended: {m['end_reason']}"
        + f" ({m['steps']} steps of {m['control_period_s']} s, {m['wall_s']:.1f} s wall, "
        f"law {m['law']}" + (", junction rule" if junction_rule else ", no junction rule") + ")"
    )
    out.print(
        f"min filtered separation {f(m['min_filtered_separation_m'])} (after recovery "
        f"{f(m['min_filtered_separation_after_recovery_m'])}, bound 2 r_s = {2 * r_s:g} m); "
        f"min physical {f(m['min_separation_m'])}"
    )
    out.print(
        f"min tube-edge distance {f(m['min_tube_edge_distance_m'])} (after recovery "
        f"{f(m['min_tube_edge_distance_after_recovery_m'])}, bound r_s = {r_s:g} m)"
    )
    sv, tv = m["separation_violations"], m["tube_violations"]
    pv = m["physical_separation_violations"]
    stalled, unrecovered = _count(m["stalled_uavs"]), _count(m["unrecovered_uavs"])
    missing = _count(m["not_completed"])
    clean = sv == tv == pv == stalled == unrecovered == missing == 0
    style = "green" if clean else "yellow"
    out.print(
        f"[{style}]violations: separation {sv}, tube {tv}, physical separation {pv}; "
        f"unrecovered {unrecovered}, stalled {stalled}, not completed {missing}[/{style}]"
    )
    rerouting = m.get("rerouting")
    if rerouting is not None:
        out.print(
            f"in-flight re-routing: {rerouting['reroutes']} re-routes of "
            f"{rerouting['uavs_rerouted']} missions ({rerouting['saturated']} of "
            f"{rerouting['junction_decisions']} junction looks saw the tubes ahead saturated)",
            highlight=False,
        )
    detours = m.get("detours")
    if detours is not None and detours["detours"]:
        out.print(
            f"detours out of full exits: {detours['detours']} of {detours['uavs_detoured']} "
            f"missions (held {detours['after_s']:g} s for room)",
            highlight=False,
        )
    faults = m.get("link_faults")
    if faults is not None:
        out.print(
            f"links: {faults['drop_rate']:g} of states lost, {faults['delay_ms']:g} ms delay "
            f"({faults['states_lost']} states lost; neighbour time-out "
            f"{faults['neighbour_timeout_s']:g} s)"
        )
    out.print(f"report written to {out_dir}/ (metrics.json, trajectories.npz, routes.json, *.png)")


def _count(value: int | list[Any]) -> int:
    """A count given as a number or as the list of what it counts."""
    return value if isinstance(value, int) else len(value)
