"""The agent's command line behind ``utm agent`` / ``python -m agents.agent`` (docs/agents.md).

``utm.cli.agent_commands`` reads the options (Typer, as every ``utm`` command);
:func:`config_from_args` resolves them (and the scenario file) into an
:class:`~agents.config.AgentConfig`, and :func:`fly` flies the agent under the stop-signal
watchdog: SIGTERM or SIGINT make it land, say ``stopped`` and exit 0
within ``EXIT_DEADLINE`` s, whatever happens.

Exit codes: 0 completed or stopped on request; 1 could not fly (bad input, no route, manager
unreachable, time limit passed); 2 wrong usage.
"""

from __future__ import annotations

import argparse
import contextlib
import faulthandler
import json
import math
import os
import signal
import sys
import threading
import time
from dataclasses import replace

from agents.agent import Agent
from agents.config import EXIT_DEADLINE, PLAIN_ENDPOINT, AgentConfig, default_cell
from utm.control import ControlParams
from utm.errors import FleetError, UTMError
from utm.fleet.run.processes import stall_on_signal
from utm.fleet.uav.neighbours import DEFAULT_TIMEOUT_PERIODS
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.zenoh_config import DEFAULT_ENDPOINT, Security
from utm.routing.detour import DETOUR_AFTER_S, DetourPlanner
from utm.stop_signals import StopSignals


def config_from_args(args: argparse.Namespace) -> AgentConfig:
    """Resolve the parsed command line (``utm.cli.agent_commands``; and the scenario file)
    into an :class:`AgentConfig`.

    Raises
    ------
    UTMError
        Bad scenario, unknown index or tube, inconsistent options.
    """
    epoch = time.time() if args.epoch is None else args.epoch
    default = DEFAULT_ENDPOINT if args.credentials is not None else PLAIN_ENDPOINT
    connect = tuple(args.connect or [default])
    if args.scenario is not None:
        cfg = _from_scenario(args, epoch, connect)
    else:
        cfg = _from_explicit(args, epoch, connect)
    rate = args.rate_hz if args.rate_hz is not None else cfg.rate_hz
    timeout = args.neighbour_timeout or DEFAULT_TIMEOUT_PERIODS / rate + args.delay_ms / 1e3
    cell = args.cell_size or cfg.cell_side
    cfg = replace(
        cfg,
        speedup=args.speedup,
        rate_hz=rate,
        neighbour_timeout=timeout,
        cell_side=cell,
        drop_rate=args.drop_rate,
        delay=args.delay_ms / 1e3,
        seed=args.seed,
        time_limit=args.time_limit or cfg.time_limit,
        lease=args.lease,
        security=(
            None
            if args.credentials is None
            else Security.load(args.credentials, cfg.uav, cfg.fleet)
        ),
    )
    proto.check_name(cfg.uav, "UAV id")
    proto.check_name(cfg.fleet, "fleet name")
    return cfg


def _from_scenario(args: argparse.Namespace, epoch: float, connect: tuple[str, ...]) -> AgentConfig:
    from utm.scenario import load_scenario  # only agents started from a scenario need it
    from utm.sim.junction_rule import JunctionRule  # compiles the scenario's junctions

    if args.index is None:
        raise FleetError("--scenario needs --index I (0-based) to pick this UAV")
    scenario = load_scenario(args.scenario)
    if not 0 <= args.index < scenario.n_uav:
        raise FleetError(
            f"{args.scenario}: --index {args.index} is out of range: the scenario has "
            f"{scenario.n_uav} UAVs (0..{scenario.n_uav - 1})"
        )
    spec = scenario.uavs[args.index]
    geometry = None if args.no_junction_rule else JunctionRule.for_scenario(scenario).geometry
    detour_after = getattr(args, "detour_after", DETOUR_AFTER_S)
    detours = None
    if geometry is not None and spec.od is not None and detour_after > 0:
        detours = DetourPlanner(scenario.airspace, geometry)  # as utm sim's and the hosts'
    route = None
    if args.local_route:
        route = tuple(proto.TubeSpec.from_tube(scenario.airspace.tube(t)) for t in spec.route)
    return AgentConfig(
        uav=args.uav,
        fleet=args.fleet,
        connect=connect,
        mode=args.mode,
        start=spec.start,
        velocity=spec.velocity,
        v_max=spec.v_max,
        l=spec.l,
        params=scenario.params,
        r_d=scenario.r_d,
        cell_side=default_cell(scenario.r_d, scenario.params),
        mission=proto.RouteRequest(tubes=spec.route),
        route=route,
        departure=spec.departure,
        epoch=epoch,
        rate_hz=1.0 / scenario.period,
        time_limit=scenario.time_limit,
        airspace=tuple(proto.TubeSpec.from_tube(t) for t in scenario.airspace.tubes.values()),
        starts=tuple(u.start for u in scenario.uavs),
        fleet_v_max=max(u.v_max for u in scenario.uavs),
        fleet_size=scenario.n_uav,
        junctions=geometry,
        reroute_to=spec.od[1] if args.reroute and spec.od is not None else None,
        detours=detours,
        destination=None if spec.od is None else spec.od[1],
        detour_after=detour_after if detour_after > 0 else DETOUR_AFTER_S,
    )


def _from_explicit(args: argparse.Namespace, epoch: float, connect: tuple[str, ...]) -> AgentConfig:
    missing = [
        opt
        for opt, value in (
            ("--start", args.start),
            ("--v-max", args.v_max),
            ("--r-s", args.r_s),
            ("--r-a", args.r_a),
        )
        if value is None
    ]
    if missing:
        raise FleetError(f"without --scenario, give {', '.join(missing)}")
    ways = [x for x in (args.route_json, args.tubes, args.origin or args.destination) if x]
    if len(ways) != 1:
        raise FleetError(
            "give the route one way: --route-json, --tubes, or --origin and --destination"
        )
    route = None
    mission = None
    if args.route_json:
        route = proto.RouteReply.decode(args.route_json).tubes
    elif args.tubes:
        mission = proto.RouteRequest(tubes=tuple(t for t in args.tubes.split(",") if t))
    else:
        if not (args.origin and args.destination):
            raise FleetError("--origin and --destination go together")
        mission = proto.RouteRequest(
            origin=args.origin, destination=args.destination, weight=args.weight
        )
    params = ControlParams.for_scale(
        r_s=args.r_s, r_a=args.r_a, v_max=args.scale_v_max or args.v_max
    )
    r_d = args.r_d if args.r_d is not None else math.inf
    return AgentConfig(
        uav=args.uav,
        fleet=args.fleet,
        connect=connect,
        mode=args.mode,
        start=args.start,
        velocity=args.velocity,
        v_max=args.v_max,
        l=args.l,
        params=params,
        r_d=r_d,
        cell_side=default_cell(r_d, params),
        mission=mission,
        route=route,
        departure=args.departure,
        epoch=epoch,
        fleet_v_max=args.scale_v_max,
        reroute_to=args.destination if args.reroute and mission is not None else None,
    )


def _hard_exit(uav: str, running: dict[str, Agent], print_stats: bool) -> None:
    agent = running.get("agent")
    if print_stats and agent is not None:
        summary = agent.summary()
        print(json.dumps({"uav": uav, **summary, "hard_exit": True}), flush=True)
    print(
        f"agent {uav}: did not stop within {EXIT_DEADLINE} s of the signal; exiting",
        file=sys.stderr,
    )
    sys.stderr.flush()
    os._exit(1)


def fly(args: argparse.Namespace) -> int:
    """Run one agent of the resolved command line; the process exit code (see the module
    docstring)."""
    running: dict[str, Agent] = {}  # for the watchdog's last statistics

    def exit_backstop(_signum: int) -> None:
        # In the handler, at the first signal: a backstop that needs no Python thread to be
        # scheduled (a starved, overloaded host): the kernel ends the process with SIGALRM's
        # default action; and a watchdog that exits with the last statistics.
        signal.signal(signal.SIGALRM, signal.SIG_DFL)
        signal.setitimer(signal.ITIMER_REAL, EXIT_DEADLINE + 0.08)
        watchdog = threading.Timer(
            EXIT_DEADLINE, _hard_exit, args=(args.uav, running, args.print_stats)
        )
        watchdog.daemon = True
        watchdog.start()

    # SIGTERM, SIGINT or the parent gone (--exit-with-parent): the agent lands and exits.
    signals = StopSignals(args.exit_with_parent, on_signal=exit_backstop)
    stop = signals.as_event(poll=0.25)
    # `kill -USR1 PID` prints every thread's stack to stderr, even if the process is stuck.
    with contextlib.suppress(ValueError, OSError):  # stderr without a file descriptor
        faulthandler.register(signal.SIGUSR1, all_threads=True)
    stall_on_signal(stop.is_set)  # fault injection: utm run --fault stall-agent:UAV@T:FOR
    try:
        config = config_from_args(args)
        agent = Agent(config, stop)
        running["agent"] = agent
        code = agent.run()
    except UTMError as error:
        print(f"agent {args.uav}: {error}", file=sys.stderr)
        return 1
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signals.restore()
    if args.print_stats:
        print(
            json.dumps(
                {
                    "uav": config.uav,
                    **agent.summary(),
                }
            )
        )
    return code
