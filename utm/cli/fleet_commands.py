"""``utm serve``, ``utm run``, ``utm demo`` and ``utm report``: fleets of agent processes."""

from __future__ import annotations

import signal
import threading
import time
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.progress import BarColumn, TextColumn, TimeElapsedColumn
from rich.progress import Progress as Bar

from utm.cli.app import app, err, out, report_errors
from utm.fleet.logreport import write_log_report
from utm.fleet.manager import ManagerConfig
from utm.fleet.manager import serve as serve_manager
from utm.fleet.runner import Progress, RunOptions, parse_faults, run_fleet
from utm.fleet.zenoh_config import DEFAULT_ENDPOINT
from utm.shipped import shipped_file

DEMO_SCENARIO = ("scenarios", "three_tubes.yaml")
DEMO_SPEEDUP = 3.0
"""The demo's speed-up: its 287 s of scenario time take about 100 s of wall time."""

ListenOption = Annotated[
    str, typer.Option(help="Zenoh endpoint the manager's router listens on (tcp/HOST:PORT).")
]


@app.command()
@report_errors
def serve(
    scenario: Annotated[Path, typer.Argument(help="Scenario YAML: its airspace, r_s and UAVs.")],
    log: Annotated[Path, typer.Option(help="SQLite log file (appended to if it exists).")] = Path(
        "fleet.sqlite"
    ),
    listen: ListenOption = DEFAULT_ENDPOINT,
    fleet: Annotated[str, typer.Option(help="Fleet name, the key prefix utm/<fleet>/.")] = "utm",
    speedup: Annotated[float, typer.Option(help="Scenario seconds per wall second.")] = 1.0,
    epoch: Annotated[
        float | None, typer.Option(help="Unix time of scenario t = 0 (default: now).")
    ] = None,
) -> None:
    """Run the traffic manager: Zenoh router, route service, monitor, status and log."""
    config = ManagerConfig(scenario, log, listen, fleet, epoch, speedup)
    stop = threading.Event()
    # SIGTERM closes the log cleanly, as Ctrl-C does (else the next start logs an outage).
    signal.signal(signal.SIGTERM, lambda _signum, _frame: stop.set())
    out.print(f"traffic manager on {listen}, fleet {fleet!r}, log {log} (Ctrl-C to stop)")
    try:
        serve_manager(config, stop)
    except KeyboardInterrupt:
        stop.set()


@app.command()
@report_errors
def run(
    scenario: Annotated[Path, typer.Argument(help="Scenario YAML file (docs/scenario-format.md).")],
    out_dir: Annotated[Path, typer.Option("--out", help="Directory for the report and the log.")],
    speedup: Annotated[
        float, typer.Option(help="K: scenario time runs K times faster than the wall clock.")
    ] = 1.0,
    listen: ListenOption = DEFAULT_ENDPOINT,
    drop_rate: Annotated[
        float, typer.Option(help="Fraction of neighbour states each agent drops (0..1).")
    ] = 0.0,
    delay_ms: Annotated[
        float, typer.Option(help="Delay added to every neighbour state, ms of scenario time.")
    ] = 0.0,
    fault: Annotated[
        list[str] | None,
        typer.Option(
            help="Inject a fault (repeatable): kill-agent:UAV@T (SIGKILL an agent at scenario "
            "time T), kill-manager@T:DOWN (SIGKILL the manager, restart it DOWN s later)."
        ),
    ] = None,
    time_limit: Annotated[
        float | None, typer.Option(help="Scenario time limit, s (default: the scenario's).")
    ] = None,
    figures: Annotated[bool, typer.Option(help="Draw the figures.")] = True,
) -> None:
    """Fly a scenario as one process per UAV over Zenoh, with the manager; write the report."""
    options = RunOptions(
        scenario=scenario,
        out=out_dir,
        speedup=speedup,
        listen=listen,
        drop_rate=drop_rate,
        delay_ms=delay_ms,
        faults=parse_faults(fault or []),
        time_limit=time_limit,
        figures=figures,
    )
    _run(options)


@app.command()
@report_errors
def demo(
    out_dir: Annotated[Path, typer.Option("--out", help="Report directory.")] = Path("utm-demo"),
    listen: ListenOption = DEFAULT_ENDPOINT,
) -> None:
    """Six UAVs fly two clockwise laps of three tubes as 7 processes (about two minutes)."""
    scenario = shipped_file(*DEMO_SCENARIO)
    out.print(
        f"utm demo: {scenario.name}, the manager and 6 agent processes at "
        f"{DEMO_SPEEDUP:g}x speed-up"
    )
    _run(RunOptions(scenario=scenario, out=out_dir, speedup=DEMO_SPEEDUP, listen=listen))
    out.print(f"[bold]demo report: {out_dir.resolve()}[/bold]")


@app.command()
@report_errors
def report(
    directory: Annotated[Path, typer.Argument(help="A run directory holding fleet.sqlite.")],
    figures: Annotated[bool, typer.Option(help="Draw the figures.")] = True,
) -> None:
    """Turn a fleet log into metrics.json, trajectories and figures (as utm sim writes)."""
    metrics = write_log_report(directory, figures=figures)
    _summary(metrics, directory)


def _run(options: RunOptions) -> None:
    columns = (
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        TextColumn("t = {task.completed:.1f} / {task.total:.0f} s  {task.fields[info]}"),
        TimeElapsedColumn(),
    )
    began = time.time()
    with Bar(*columns, console=out, transient=True) as bar:
        task = bar.add_task(options.scenario.stem, total=1.0, info="starting")

        def progress(p: Progress) -> None:
            for note in p.notes:
                bar.console.print(f"[yellow]{note}[/yellow]", highlight=False)
            s = p.status
            info = f"{p.agents_running}/{p.n_uav} agents running"
            if s is not None:
                info += (
                    f", flying {s.flying}, completed {s.completed}, lost {s.lost}, "
                    f"conflicts {s.conflicts}"
                )
            bar.update(task, total=p.t_limit, completed=max(0.0, p.t), info=info)

        result = run_fleet(options, progress)
    _summary(result.metrics, result.out)
    out.print(f"wall time {time.time() - began:.1f} s")


def _summary(m: dict[str, Any], directory: Path) -> None:
    def f(x: object, unit: str) -> str:
        return "n/a" if not isinstance(x, int | float) else f"{x:.4g} {unit}"

    when = m.get("t_all_completed_s")
    done = f"{m['completed']}/{m['n_uav']} completed"
    out.print(done + (f", all at {when:.2f} s" if isinstance(when, int | float) else ""))
    r_s = float(m["safety_radius_m"])
    out.print(
        f"min filtered separation {f(m['min_filtered_separation_m'], 'm')} "
        f"(after recovery {f(m['min_filtered_separation_after_recovery_m'], 'm')}, "
        f"bound 2 r_s = {2 * r_s:g} m); min physical {f(m['min_separation_m'], 'm')}"
    )
    out.print(
        f"min tube-edge distance {f(m['min_tube_edge_distance_m'], 'm')} "
        f"(after recovery {f(m['min_tube_edge_distance_after_recovery_m'], 'm')}, "
        f"bound r_s = {r_s:g} m)"
    )
    out.print(
        f"violations after recovery: separation {m['separation_violations']}, "
        f"tube {m['tube_violations']}; lost UAVs {m.get('n_lost', 0)}, "
        f"manager outages {m.get('n_outages', 0)}"
    )
    if m.get("failed_uavs"):
        err.print(f"[yellow]agents that could not fly: {', '.join(m['failed_uavs'])}[/yellow]")
    out.print(f"report written to {directory}/ (metrics.json, fleet.sqlite, *.png)")
