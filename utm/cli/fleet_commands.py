"""``utm serve``, ``utm run``, ``utm demo`` and ``utm report``: fleets of agent processes."""

from __future__ import annotations

import math
import signal
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.progress import BarColumn, TextColumn, TimeElapsedColumn
from rich.progress import Progress as Bar

from utm.cli.app import app, err, out, report_errors
from utm.cli.options import output_directory
from utm.errors import FleetError
from utm.fleet import credentials
from utm.fleet.logreport import write_log_report
from utm.fleet.manager import ManagerConfig
from utm.fleet.manager import serve as serve_manager
from utm.fleet.runner import Progress, RunOptions, parse_faults, run_fleet
from utm.fleet.zenoh_config import DEFAULT_ENDPOINT, is_loopback, split_endpoint
from utm.scenario import load_scenario
from utm.shipped import shipped_file

DEMO_SCENARIO = ("scenarios", "three_tubes.yaml")
DEMO_SPEEDUP = 3.0
"""The demo's speed-up: its 287 s of scenario time take about 100 s of wall time."""

MAX_SPEEDUP = 20.0
"""Largest speed-up: at 20 Hz and 20x an agent has 2.5 ms of wall time per control step."""

INSECURE_ENDPOINT = "tcp/127.0.0.1:7447"


def _check(accept: Callable[[float], bool], expected: str) -> Callable[[float | None], Any]:
    """A typer callback that makes a value outside sense a usage error (exit 2)."""

    def check(value: float | None) -> float | None:
        if value is not None and not accept(value):
            raise typer.BadParameter(f"expected {expected}, got {value}")
        return value

    return check


def _check_listen(value: str | None) -> str | None:
    if value is None:
        return None
    try:
        _kind, _host, port = split_endpoint(value)
    except FleetError as error:
        raise typer.BadParameter(str(error)) from None
    if port == 0:
        raise typer.BadParameter(f"{value}: the manager needs a fixed port (1..65535)")
    return value


_speedup = _check(
    lambda k: math.isfinite(k) and 0 < k <= MAX_SPEEDUP, f"a speed-up in (0, {MAX_SPEEDUP:g}]"
)
_time_limit = _check(lambda t: math.isfinite(t) and t > 0, "a finite time limit > 0 s")
_fraction = _check(lambda x: 0.0 <= x <= 1.0, "a fraction in [0, 1]")
_delay = _check(lambda x: math.isfinite(x) and 0.0 <= x <= 10_000.0, "a delay in [0, 10000] ms")
_epoch = _check(math.isfinite, "a finite Unix time")

ListenOption = Annotated[
    str | None,
    typer.Option(
        help=f"Zenoh endpoint the manager's router listens on: tls/HOST:PORT (default "
        f"{DEFAULT_ENDPOINT}), or tcp/127.0.0.1:PORT with --insecure "
        f"(default {INSECURE_ENDPOINT}).",
        callback=_check_listen,
    ),
]
InsecureOption = Annotated[
    bool,
    typer.Option(
        "--insecure",
        help="Plain TCP on loopback without certificates or access control (anyone on this "
        "host can join the fleet): only to compare with the default mutual TLS.",
    ),
]


def _endpoint(listen: str | None, insecure: bool) -> str:
    """The endpoint to listen on; a usage error if it does not go with ``--insecure``."""
    endpoint = (
        listen if listen is not None else (INSECURE_ENDPOINT if insecure else DEFAULT_ENDPOINT)
    )
    kind, host, _port = split_endpoint(endpoint)  # checked by _check_listen already
    if insecure and (kind != "tcp" or not is_loopback(host)):
        raise typer.BadParameter(
            f"--insecure listens only on tcp/ loopback endpoints, not {endpoint} (anyone who "
            "reaches another address could join the fleet)",
            param_hint="--listen",
        )
    if not insecure and kind != "tls":
        raise typer.BadParameter(
            f"{endpoint}: the fleet's sessions are mutual TLS, use tls/HOST:PORT (or "
            "--insecure on loopback)",
            param_hint="--listen",
        )
    return endpoint


@app.command()
@report_errors
def serve(
    scenario: Annotated[Path, typer.Argument(help="Scenario YAML: its airspace, r_s and UAVs.")],
    log: Annotated[Path, typer.Option(help="SQLite log file (appended to if it exists).")] = Path(
        "fleet.sqlite"
    ),
    listen: ListenOption = None,
    fleet: Annotated[str, typer.Option(help="Fleet name, the key prefix utm/<fleet>/.")] = "utm",
    speedup: Annotated[
        float, typer.Option(help="Scenario seconds per wall second.", callback=_speedup)
    ] = 1.0,
    epoch: Annotated[
        float | None,
        typer.Option(help="Unix time of scenario t = 0 (default: now).", callback=_epoch),
    ] = None,
    credentials_dir: Annotated[
        Path | None,
        typer.Option(
            "--credentials",
            help="The fleet's credentials directory (default: 'credentials' beside the log). "
            "If it holds none, a CA and the certificates of the manager, the observer and "
            "every UAV of the scenario are created there; give each outside agent ca.pem, "
            "fleet.json and its own UAV.pem and UAV.key.",
        ),
    ] = None,
    insecure: InsecureOption = False,
) -> None:
    """Run the traffic manager: Zenoh router, route service, monitor, status and log.

    Every session is mutual TLS with the fleet's certificates and its access-control rules
    (docs/protocol.md, "Security"). An agent on another host joins with its own certificate:

        python -m agents.agent UAV --credentials DIR --connect tls/HOST:PORT --scenario S --index I

    where DIR holds ca.pem, fleet.json, UAV.pem and UAV.key copied from the manager's
    credentials directory (never ca.key, and never another UAV's key). A read-only observer
    uses observer.pem and observer.key the same way.
    """
    endpoint = _endpoint(listen, insecure)
    _kind, host, _port = split_endpoint(endpoint)
    cred = None
    if not insecure:
        cred = credentials_dir if credentials_dir is not None else log.parent / "credentials"
        if not (cred / credentials.MEMBERS_FILE).exists():
            names = [u.name for u in load_scenario(scenario).uavs]
            credentials.create_fleet(cred, fleet, names, hosts=[host])
            out.print(f"created the fleet's credentials in {cred}/")
    config = ManagerConfig(scenario, log, endpoint, fleet, epoch, speedup, credentials=cred)
    stop = threading.Event()
    # SIGTERM closes the log cleanly, as Ctrl-C does (else the next start logs an outage).
    signal.signal(signal.SIGTERM, lambda _signum, _frame: stop.set())
    out.print(f"traffic manager on {endpoint}, fleet {fleet!r}, log {log} (Ctrl-C to stop)")
    try:
        serve_manager(config, stop)
    except KeyboardInterrupt:
        stop.set()


@app.command()
@report_errors
def run(
    scenario: Annotated[Path, typer.Argument(help="Scenario YAML file (docs/scenario-format.md).")],
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out", parser=output_directory, help="Directory for the report and the log."
        ),
    ],
    speedup: Annotated[
        float,
        typer.Option(
            help=f"K: scenario time runs K times faster than the wall clock (0 < K <= "
            f"{MAX_SPEEDUP:g}).",
            callback=_speedup,
        ),
    ] = 1.0,
    listen: ListenOption = None,
    drop_rate: Annotated[
        float,
        typer.Option(
            help="Fraction of neighbour states each agent drops (0..1).", callback=_fraction
        ),
    ] = 0.0,
    delay_ms: Annotated[
        float,
        typer.Option(
            help="Delay added to every neighbour state, ms of scenario time.", callback=_delay
        ),
    ] = 0.0,
    fault: Annotated[
        list[str] | None,
        typer.Option(
            help="Inject a fault (repeatable): kill-agent:UAV@T (SIGKILL an agent at scenario "
            "time T), kill-manager@T:DOWN (SIGKILL the manager, restart it DOWN s later)."
        ),
    ] = None,
    time_limit: Annotated[
        float | None,
        typer.Option(
            help="Scenario time limit, s (default: the scenario's).", callback=_time_limit
        ),
    ] = None,
    figures: Annotated[bool, typer.Option(help="Draw the figures.")] = True,
    insecure: InsecureOption = False,
    junction_rule: Annotated[
        bool,
        typer.Option(
            help="Every agent holds before junctions by the junction rule (docs/junctions.md), "
            "as utm sim; --no-junction-rule flies the law alone (junctions may gridlock)."
        ),
    ] = True,
) -> None:
    """Fly a scenario as one process per UAV over Zenoh, with the manager; write the report.

    The fleet's credentials (a CA, the manager's, the observer's and each UAV's certificate)
    are created in OUT/credentials and every session uses them; a stock Zenoh client watches
    with OUT/credentials/observer.pem and observer.key (docs/protocol.md).
    """
    options = RunOptions(
        scenario=scenario,
        out=out_dir,
        speedup=speedup,
        listen=_endpoint(listen, insecure),
        secure=not insecure,
        drop_rate=drop_rate,
        delay_ms=delay_ms,
        faults=parse_faults(fault or []),
        time_limit=time_limit,
        figures=figures,
        junction_rule=junction_rule,
    )
    _run(options)


@app.command()
@report_errors
def demo(
    out_dir: Annotated[
        Path, typer.Option("--out", parser=output_directory, help="Report directory.")
    ] = Path("utm-demo"),
    listen: ListenOption = None,
) -> None:
    """Six UAVs fly two clockwise laps of three tubes as 7 processes (about two minutes)."""
    scenario = shipped_file(*DEMO_SCENARIO)
    out.print(
        f"utm demo: {scenario.name}, the manager and 6 agent processes at "
        f"{DEMO_SPEEDUP:g}x speed-up"
    )
    endpoint = _endpoint(listen, insecure=False)
    _run(RunOptions(scenario=scenario, out=out_dir, speedup=DEMO_SPEEDUP, listen=endpoint))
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
