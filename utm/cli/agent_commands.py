"""``utm agent``: fly one UAV as a Zenoh agent (docs/agents.md).

The same command is ``python -m agents.agent`` (what ``utm run`` starts, one per UAV): that
entry point runs :data:`agent_app`, this command alone, without importing the rest of the
command line. The options resolve into an ``agents.config.AgentConfig``
(``agents.command_line.config_from_args``); ``agents.command_line.fly`` runs the agent under
its stop-signal watchdog.

Exit codes: 0 completed or stopped on request; 1 could not fly (bad input, no route, manager
unreachable, time limit passed); 2 wrong usage.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable, Sequence
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

import typer

from utm.cli.app import app
from utm.fleet.uav.neighbours import DEFAULT_TIMEOUT_PERIODS
from utm.fleet.wire.zenoh_config import DEFAULT_ENDPOINT, DEFAULT_LEASE
from utm.routing.detour import DETOUR_AFTER_S

agent_app = typer.Typer(add_completion=False, pretty_exceptions_enable=False)
"""``utm agent`` alone: ``python -m agents.agent`` runs it."""


class Mode(StrEnum):
    peer = "peer"
    client = "client"


class Weight(StrEnum):
    length = "length"
    time = "time"
    capacity = "capacity"


def _pair(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    try:
        x, y = (float(v) for v in str(text).split(","))
    except ValueError:
        raise typer.BadParameter(f"expected X,Y (two numbers), got {text!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise typer.BadParameter(f"expected finite numbers, got {text!r}")
    return (x, y)


def _pair_option(text: str | None) -> str | None:
    """Callback: ``X,Y`` as two finite numbers (a usage error naming the option otherwise)."""
    _pair(text)
    return text


def _number(accept: Callable[[float], bool], expected: str) -> Callable[[Any], Any]:
    """A callback admitting a float (or None: not given) that ``accept`` admits."""

    def check(value: float | None) -> float | None:
        if value is not None and not accept(value):
            raise typer.BadParameter(f"expected {expected}, got {value!r}")
        return value

    return check


_positive = _number(lambda x: x > 0 and math.isfinite(x), "a finite number > 0")
_fraction = _number(lambda x: 0.0 <= x <= 1.0, "a probability in [0, 1]")
_nonnegative = _number(lambda x: x >= 0 and math.isfinite(x), "a finite number >= 0")
_finite = _number(math.isfinite, "a finite number")

SCENARIO = "Mission from a scenario file"
EXPLICIT = "Explicit mission (without --scenario)"
RUN = "Clock, rate and faults"


def agent(
    uav: Annotated[str, typer.Argument(help="UAV id (letters, digits, _ . -)")],
    fleet: Annotated[str, typer.Option(help="Fleet name, the key prefix utm/<fleet>/.")] = "utm",
    connect: Annotated[
        list[str] | None,
        typer.Option(
            metavar="ENDPOINT",
            help=f"Zenoh endpoint of the manager's router (repeatable; default {DEFAULT_ENDPOINT}"
            ", or tcp/127.0.0.1:7447 without --credentials).",
        ),
    ] = None,
    mode: Annotated[
        Mode,
        typer.Option(help="peer (keeps hearing neighbours while the manager is down) or client."),
    ] = Mode.peer,
    credentials: Annotated[
        Path | None,
        typer.Option(
            metavar="DIR",
            help="The fleet's credentials directory: ca.pem, fleet.json, UAV.pem, UAV.key "
            "(mutual TLS as this UAV; default: plain TCP on loopback).",
        ),
    ] = None,
    scenario: Annotated[
        Path | None,
        typer.Option(help="Scenario YAML (docs/scenario-format.md).", rich_help_panel=SCENARIO),
    ] = None,
    index: Annotated[
        int | None,
        typer.Option(help="0-based index of this UAV in the scenario.", rich_help_panel=SCENARIO),
    ] = None,
    local_route: Annotated[
        bool,
        typer.Option(
            "--local-route",
            help="Take the route's geometry from the scenario's airspace, not the route service.",
            rich_help_panel=SCENARIO,
        ),
    ] = False,
    start: Annotated[
        str | None,
        typer.Option(
            metavar="X,Y",
            callback=_pair_option,
            help="Start position, m.",
            rich_help_panel=EXPLICIT,
        ),
    ] = None,
    velocity: Annotated[
        str,
        typer.Option(
            metavar="VX,VY",
            callback=_pair_option,
            help="Initial velocity, m/s.",
            rich_help_panel=EXPLICIT,
        ),
    ] = "0,0",
    v_max: Annotated[
        float | None,
        typer.Option(callback=_positive, help="Maximum speed v_m, m/s.", rich_help_panel=EXPLICIT),
    ] = None,
    l: Annotated[  # noqa: E741 (the paper's l_i)
        float,
        typer.Option(
            "--l", callback=_positive, help="Autopilot gain l, 1/s.", rich_help_panel=EXPLICIT
        ),
    ] = 5.0,
    r_s: Annotated[
        float | None,
        typer.Option(callback=_positive, help="Safety radius r_s, m.", rich_help_panel=EXPLICIT),
    ] = None,
    r_a: Annotated[
        float | None,
        typer.Option(callback=_positive, help="Avoidance radius r_a, m.", rich_help_panel=EXPLICIT),
    ] = None,
    r_d: Annotated[
        float | None,
        typer.Option(
            callback=_positive,
            help="Detection radius r_d, m (default: no limit).",
            rich_help_panel=EXPLICIT,
        ),
    ] = None,
    scale_v_max: Annotated[
        float | None,
        typer.Option(
            callback=_positive,
            help="The fleet's largest v_m, for the scale-aware gains (default: --v-max).",
            rich_help_panel=EXPLICIT,
        ),
    ] = None,
    tubes: Annotated[
        str | None,
        typer.Option(
            help="Route as tube ids t1,t2,... asked of the route service.",
            rich_help_panel=EXPLICIT,
        ),
    ] = None,
    origin: Annotated[
        str | None,
        typer.Option(
            help="Route from this node (with --destination), via the route service.",
            rich_help_panel=EXPLICIT,
        ),
    ] = None,
    destination: Annotated[
        str | None, typer.Option(help="Route to this node.", rich_help_panel=EXPLICIT)
    ] = None,
    weight: Annotated[
        Weight,
        typer.Option(
            help="Route weight asked of the service with --origin/--destination: length, time, "
            "or capacity (against the occupancy the manager hears, utm.routing.live).",
            rich_help_panel=EXPLICIT,
        ),
    ] = Weight.length,
    route_json: Annotated[
        str | None,
        typer.Option(
            help="The route itself: a route reply JSON object (docs/protocol.md).",
            rich_help_panel=EXPLICIT,
        ),
    ] = None,
    departure: Annotated[
        float,
        typer.Option(callback=_finite, help="Departure time, s.", rich_help_panel=EXPLICIT),
    ] = 0.0,
    epoch: Annotated[
        float | None,
        typer.Option(
            callback=_finite,
            help="Unix time of scenario t = 0 (default: now).",
            rich_help_panel=RUN,
        ),
    ] = None,
    speedup: Annotated[
        float,
        typer.Option(callback=_positive, help="K, scenario time / wall time.", rich_help_panel=RUN),
    ] = 1.0,
    rate_hz: Annotated[
        float | None,
        typer.Option(
            callback=_positive,
            help="Control rate, Hz of scenario time (20, or the scenario's).",
            rich_help_panel=RUN,
        ),
    ] = None,
    cell_size: Annotated[
        float | None,
        typer.Option(
            callback=_positive, help="State cell side, m (default: r_d).", rich_help_panel=RUN
        ),
    ] = None,
    neighbour_timeout: Annotated[
        float | None,
        typer.Option(
            callback=_positive,
            help=f"Drop neighbour states older than this, s ({DEFAULT_TIMEOUT_PERIODS} periods "
            "plus --delay-ms).",
            rich_help_panel=RUN,
        ),
    ] = None,
    drop_rate: Annotated[
        float,
        typer.Option(callback=_fraction, help="Injected loss, 0..1.", rich_help_panel=RUN),
    ] = 0.0,
    delay_ms: Annotated[
        float,
        typer.Option(
            callback=_nonnegative,
            help="Injected delay, ms of scenario time.",
            rich_help_panel=RUN,
        ),
    ] = 0.0,
    no_junction_rule: Annotated[
        bool,
        typer.Option(
            "--no-junction-rule",
            help="Fly the law alone at junctions (as utm sim --no-junction-rule).",
            rich_help_panel=RUN,
        ),
    ] = False,
    reroute: Annotated[
        bool,
        typer.Option(
            "--reroute",
            help="An origin/destination mission asks the route service again at each leg and "
            "may take another way (as utm sim --reroute; utm.fleet.uav.reroute).",
            rich_help_panel=RUN,
        ),
    ] = False,
    detour_after: Annotated[
        float,
        typer.Option(
            callback=_nonnegative,
            help="With --scenario, an origin/destination mission held for room in its exit "
            "this long (s) takes another exit, and a departure from a junction node waits for "
            "room, as utm sim --detour-after; 0: neither.",
            rich_help_panel=RUN,
        ),
    ] = DETOUR_AFTER_S,
    seed: Annotated[int, typer.Option(help="Seed of the injected loss.", rich_help_panel=RUN)] = 0,
    time_limit: Annotated[
        float | None,
        typer.Option(
            callback=_positive, help="Stop and exit 1 after this time, s.", rich_help_panel=RUN
        ),
    ] = None,
    lease: Annotated[
        float,
        typer.Option(
            callback=_positive,
            help="Zenoh link lease, s: a hung agent is declared gone after it.",
            rich_help_panel=RUN,
        ),
    ] = DEFAULT_LEASE,
    exit_with_parent: Annotated[
        int | None,
        typer.Option(
            metavar="PID",
            help="Land and exit when process PID (the runner that started this agent) is no "
            "longer its parent: a runner killed with SIGKILL leaves no agent flying.",
            rich_help_panel=RUN,
        ),
    ] = None,
    print_stats: Annotated[
        bool,
        typer.Option(
            "--print-stats", help="Print the loop statistics as JSON at exit.", rich_help_panel=RUN
        ),
    ] = False,
) -> None:
    """Fly one UAV as a Zenoh agent with the virtual-tube control law (docs/agents.md).

    Give the mission either as --scenario S --index I, or explicitly: --start, --v-max,
    --r-s, --r-a and one way to the route (--route-json, --tubes, or --origin and
    --destination).
    """
    from agents.command_line import fly  # the agent itself, only once the options are good

    args = argparse.Namespace(**_resolved(locals()))
    raise typer.Exit(fly(args))


def _resolved(given: dict[str, Any]) -> dict[str, Any]:
    """The options as ``agents.command_line.config_from_args`` reads them."""
    values = dict(given)
    values["start"] = _pair(values["start"])
    velocity = _pair(values["velocity"])
    values["velocity"] = velocity if velocity is not None else (0.0, 0.0)
    values["mode"] = str(values["mode"])
    values["weight"] = str(values["weight"])
    values["connect"] = list(values["connect"] or []) or None
    return values


def agent_args(argv: Sequence[str]) -> argparse.Namespace:
    """The resolved options of an agent command line, without flying (for tests and tools).

    Raises
    ------
    click.exceptions.UsageError
        What ``utm agent`` would refuse with exit code 2.
    """
    command = typer.main.get_command(agent_app)
    with command.make_context("agent", list(argv)) as context:
        return argparse.Namespace(**_resolved(context.params))


def run_agent(argv: Sequence[str] | None = None, prog_name: str = "python -m agents.agent") -> int:
    """Run the agent command on ``argv``; its exit code (2 on usage errors, as Click's)."""
    command = typer.main.get_command(agent_app)
    try:
        command.main(args=list(argv) if argv is not None else None, prog_name=prog_name)
    except SystemExit as done:
        return int(done.code or 0) if not isinstance(done.code, str) else 1
    return 0


agent_app.command(name="agent")(agent)
app.command(name="agent")(agent)
