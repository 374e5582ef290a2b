"""``utm serve``, ``utm router``, ``utm credentials``, ``utm run``, ``utm demo`` and
``utm report``: fleets of agent processes."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.progress import BarColumn, TextColumn, TimeElapsedColumn
from rich.progress import Progress as Bar

from utm.cli.app import app, err, out, report_errors, run_alone
from utm.cli.endpoint_options import (
    ExitWithParentOption,
    InsecureOption,
    ReadyFdOption,
    check_endpoints,
    check_secure,
)
from utm.cli.options import output_directory
from utm.errors import FleetError
from utm.fleet.manager.service import ManagerConfig
from utm.fleet.manager.service import serve as serve_manager
from utm.fleet.run.logreport import write_log_report
from utm.fleet.run.runner import (
    MAX_ROUTERS,
    RunOptions,
    RunProgress,
    parse_faults,
    run_fleet,
)
from utm.fleet.wire import credentials
from utm.fleet.wire.zenoh_config import DEFAULT_ENDPOINT, is_loopback, split_endpoint
from utm.routing.detour import DETOUR_AFTER_S
from utm.scenario import load_scenario
from utm.shipped import shipped_file
from utm.stop_signals import StopSignals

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
ConnectOption = Annotated[
    list[str] | None,
    typer.Option(
        "--connect",
        help="Endpoint of a router run apart (utm router), repeatable.",
        callback=check_endpoints,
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
    connect: ConnectOption = None,
    exit_with_parent: ExitWithParentOption = None,
    ready_fd: ReadyFdOption = None,
    go_fd: Annotated[
        int | None,
        typer.Option(hidden=True, help="Hot standby: wait for a go line on this pipe (runner)."),
    ] = None,
) -> None:
    """Run the traffic manager: Zenoh router, route service, monitor, status and log.

    With --connect (repeatable), the manager is instead a Zenoh client of routers run apart
    (``utm router``), and --listen is not used: docs/deployment.md.

    Every session is mutual TLS with the fleet's certificates and its access-control rules
    (docs/protocol.md, "Security"). An agent on another host joins with its own certificate:

        python -m agents.agent UAV --credentials DIR --connect tls/HOST:PORT --scenario S --index I

    where DIR holds ca.pem, fleet.json, UAV.pem and UAV.key copied from the manager's
    credentials directory (never ca.key, and never another UAV's key). A read-only observer
    uses observer.pem and observer.key the same way.
    """
    endpoint = _endpoint(listen, insecure)
    routers = list(connect or [])
    check_secure(routers, insecure, "--connect")
    _kind, host, _port = split_endpoint(endpoint)
    cred = None
    if not insecure:
        cred = credentials_dir if credentials_dir is not None else log.parent / "credentials"
        if routers and not (cred / credentials.MEMBERS_FILE).exists():
            raise typer.BadParameter(
                f"no fleet credentials in {cred}: create them with `utm credentials` (the "
                "routers need certificates of the same CA)",
                param_hint="--credentials",
            )
        if not (cred / credentials.MEMBERS_FILE).exists():
            names = [u.name for u in load_scenario(scenario).uavs]
            credentials.create_fleet(cred, fleet, names, hosts=[host])
            out.print(f"created the fleet's credentials in {cred}/")
    config = ManagerConfig(
        scenario, log, endpoint, fleet, epoch, speedup, credentials=cred, connect=tuple(routers)
    )
    # SIGTERM closes the log cleanly, as Ctrl-C does (else the next start logs an outage), and
    # so does the death of the runner that started this manager (--exit-with-parent; a runner
    # killed with SIGKILL cannot stop it). The handlers only set a flag: an Event set from a
    # handler can deadlock the manager's loop, which waits on that Event in this same thread.
    stop = StopSignals(exit_with_parent).as_event(poll=0.05)
    where = f"client of {', '.join(routers)}" if routers else f"on {endpoint}"
    out.print(f"traffic manager {where}, fleet {fleet!r}, log {log} (Ctrl-C to stop)")
    try:
        serve_manager(config, stop, ready_fd=ready_fd, go_fd=go_fd)
    except KeyboardInterrupt:
        stop.set()


def run_serve(argv: Sequence[str] | None = None) -> int:
    """``utm serve`` alone: ``python -m utm.fleet.manager`` (what ``utm run`` starts)."""
    return run_alone(serve, "serve", "python -m utm.fleet.manager", argv)


@app.command(name="credentials")
@report_errors
def make_credentials(
    directory: Annotated[Path, typer.Argument(help="Directory to write them to (created).")],
    scenario: Annotated[
        Path | None, typer.Option(help="Take the UAV ids from this scenario's UAVs.")
    ] = None,
    uav: Annotated[list[str] | None, typer.Option(help="A UAV id (repeatable).")] = None,
    router_spec: Annotated[
        list[str] | None,
        typer.Option(
            "--router",
            help="A router run apart: NAME=HOST[,HOST...], the hosts or addresses it listens "
            "on (repeatable).",
        ),
    ] = None,
    manager_host: Annotated[
        list[str] | None,
        typer.Option(help="A host or address the manager listens on (repeatable)."),
    ] = None,
    fleet: Annotated[str, typer.Option(help="Fleet name.")] = "utm",
    keep_ca_key: Annotated[
        bool, typer.Option(help="Keep ca.key, to issue more certificates later.")
    ] = False,
) -> None:
    """Create a fleet's credentials: a CA, and certificates of the manager, the observer, each
    router and each UAV (docs/deployment.md says which files go to which machine)."""
    names = [u.name for u in load_scenario(scenario).uavs] if scenario is not None else []
    names += uav or []
    if not names:
        raise typer.BadParameter("give the UAVs: --scenario FILE or --uav ID", param_hint="--uav")
    routers: dict[str, list[str]] = {}
    for spec in router_spec or []:
        router_name, _, hosts = spec.partition("=")
        if not router_name or not hosts:
            raise typer.BadParameter(
                f"expected NAME=HOST[,HOST...], got {spec!r}", param_hint="--router"
            )
        routers[router_name] = [h for h in hosts.split(",") if h]
    made = credentials.create_fleet(
        directory, fleet, names, manager_host or [], keep_ca_key=keep_ca_key, routers=routers
    )
    out.print(
        f"fleet {fleet!r}: {len(made)} identities in {directory}/ ({len(names)} UAVs, "
        f"{len(routers)} routers)"
    )


class Partition(StrEnum):
    """How ``utm run --uavs-per-process`` gives UAVs to hosts (``runner.partition``)."""

    consecutive = "index"
    region = "region"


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
            "time T), kill-manager@T:DOWN (SIGKILL the manager, restart it DOWN s later), "
            "kill-router:I@T[:DOWN] (SIGKILL router I of --routers, restart it DOWN s later "
            "or never), stall-agent:UAV@T:FOR (stall the loop of the process flying UAV for FOR "
            "s, its session alive: starved of CPU)."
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
    routers: Annotated[
        int,
        typer.Option(
            min=0,
            max=MAX_ROUTERS,
            help="Run N Zenoh routers apart from the manager, linked as a mesh, on --listen's "
            "port and the next ones; the manager and the agents are their clients (a manager "
            "restart cuts no neighbour traffic; a dead router's clients use another). 0: the "
            "manager is the router and the agents its peers.",
        ),
    ] = 0,
    uavs_per_process: Annotated[
        int,
        typer.Option(
            min=1,
            help="Fly up to K UAVs in each process (a host, agents/host.py: one vectorised "
            "loop, each UAV still on the protocol with its own keys, the host's certificate "
            "speaking only for its UAVs). 1: one agent process per UAV.",
        ),
    ] = 1,
    partition: Annotated[
        Partition,
        typer.Option(
            help="With --uavs-per-process K > 1, how UAVs are given to hosts: index (K "
            "consecutive ones) or region (by where they start: hosts of nearby UAVs).",
        ),
    ] = Partition.consecutive,
    cell_size: Annotated[
        float | None,
        typer.Option(
            min=0.01,
            help="Side of the state cells every agent or host publishes and subscribes on, m "
            "(default: the scenario's r_d). Larger cells: fewer subscriptions declared as UAVs "
            "move (what costs a host most), more states heard.",
        ),
    ] = None,
    reroute: Annotated[
        bool,
        typer.Option(
            "--reroute",
            help="Re-route in flight: each origin/destination mission asks the manager's route "
            "service again at each leg, which takes another way when the tubes ahead saturate "
            "(the rule of utm sim --reroute; README 'Re-routing in flight'). One agent per UAV.",
        ),
    ] = False,
    detour_after: Annotated[
        float,
        typer.Option(
            help="A mission held by the junction rule this long (s) because its exit is full "
            "leaves by another exit of that junction that has room, and departures from a "
            "junction node wait for room in their first exit, as utm sim --detour-after "
            f"(default {DETOUR_AFTER_S:g}); 0: neither. Agents and hosts alike.",
            min=0.0,
        ),
    ] = DETOUR_AFTER_S,
) -> None:
    """Fly a scenario as one process per UAV over Zenoh, with the manager; write the report.

    The fleet's credentials (a CA, the manager's, the observer's and each UAV's certificate)
    are created in OUT/credentials and every session uses them; a stock Zenoh client watches
    with OUT/credentials/observer.pem and observer.key (docs/protocol.md).
    """
    if reroute and uavs_per_process > 1:
        raise typer.BadParameter(
            "needs one agent process per UAV (hosts do not re-route)", param_hint="--reroute"
        )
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
        routers=routers,
        uavs_per_process=uavs_per_process,
        partition=partition.value,
        cell_size=cell_size,
        reroute=reroute,
        detour_after=detour_after,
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

        def progress(p: RunProgress) -> None:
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
    un = m.get("unverifiable") or {}
    if un.get("uav_frames"):
        # Frames over states the log lacks are not counted above: what they could hide.
        out.print(
            f"[yellow]unverifiable (states the log lacks): {un['uav_frames']} UAV-frames of "
            f"{un['uavs']} UAVs, t = {un['first_s']:.2f}-{un['last_s']:.2f} s; they could "
            f"hide up to {un['separation_possible']} separation and {un['tube_possible']} "
            f"tube violations (bounds: separation {f(un['min_filtered_separation_bound_m'], 'm')}"
            f", tube edge {f(un['min_tube_edge_distance_bound_m'], 'm')})[/yellow]"
        )
    if m.get("failed_uavs"):
        err.print(f"[yellow]agents that could not fly: {', '.join(m['failed_uavs'])}[/yellow]")
    out.print(f"report written to {directory}/ (metrics.json, fleet.sqlite, *.png)")
