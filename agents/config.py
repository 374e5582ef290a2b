"""What an agent is told: its :class:`AgentConfig` and the fixed times of its life.

The command line (``agents.command_line``) resolves a scenario file or explicit options into
one :class:`AgentConfig`; everything else of the agent reads it and nothing else.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from utm.airspace.junctions import JunctionGeometry
from utm.control import ControlParams
from utm.fleet.uav.neighbours import DEFAULT_TIMEOUT_PERIODS
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.zenoh_config import DEFAULT_LEASE, Security
from utm.routing.detour import DETOUR_AFTER_S, DetourPlanner

PLAIN_ENDPOINT = "tcp/127.0.0.1:7447"
"""The manager's endpoint for an agent without credentials (a plain, loopback-only fleet)."""

ROUTE_TIMEOUT = 10.0
"""Wall seconds to wait for the route service before giving up (it may be starting)."""

HANDSHAKE_TIMEOUT = 3.0
"""Wall seconds to wait for a subscriber of our events (the manager) before going on."""

GOODBYE_PERIODS = 10
"""A landed agent sends this many ``landed`` states, a period apart (each may be lost)."""

GOODBYE_WAIT = 5.0
"""Wall seconds a landed agent waits for a listener of its state key before saying goodbye."""

LOST_SLACK = 1.0
"""Wall seconds, beyond two leases, within which a neighbour's alive token may go after its
last state for it to count as hung where it was last heard (NeighbourTable.lost_within)."""

FLUSH_TIMEOUT = 0.5
"""Wall seconds to wait at exit for queued events to reach a subscriber."""

EXIT_DEADLINE = 0.9
"""Wall seconds after SIGTERM/SIGINT within which the process is gone, whatever happens: if
the orderly stop (land, ``stopped`` event, session close) has not finished by then, a watchdog
thread ends the process (exit 1), and 0.08 s later SIGALRM does if even that thread did not
run; its links close and its liveliness token vanishes with it."""


@dataclass(frozen=True)
class AgentConfig:
    """Everything an agent needs, resolved from its command line (and scenario).

    Times are scenario time (s) unless named ``wall``; lengths m; speeds m/s.

    Attributes
    ----------
    uav, fleet : str
        UAV id and fleet name (key chunks, docs/protocol.md).
    connect : tuple of str
        Zenoh endpoints to connect to (the manager's router).
    mode : str
        Zenoh mode of the agent's session, ``peer`` (default) or ``client``.
    start, velocity : (float, float)
        Position and velocity at departure.
    v_max, l : float
        Maximum speed v_m (m/s) and autopilot gain l (1/s).
    params : ControlParams
    r_d : float
        Detection radius; inf: hear the whole fleet.
    cell_side : float
        Side of the fleet's state cells (docs/protocol.md, "Cells").
    mission : RouteRequest or None
        Asked of the route service when ``route`` is None.
    route : tuple of TubeSpec or None
        The legs, when given.
    departure : float
        Scheduled departure; <= 0: in the air at t = 0 (no clear-start check, as ``utm sim``).
    epoch : float
        Unix time of scenario t = 0 (shared by every process of a run).
    speedup : float
        K: scenario time runs K times faster than the wall clock.
    rate_hz : float
        Control rate in scenario time; the period is h = 1 / rate_hz.
    neighbour_timeout : float
        Neighbour states older than this are dropped (default: 5 periods plus the injected
        delay, so that a delayed link still delivers states within the time-out).
    drop_rate, delay : float
        Injected loss probability and delay (scenario s) of received states.
    seed : int
        Seed of the injected loss (mixed with the UAV id).
    time_limit : float
        Scenario time after which the agent stops and exits 1 (inf: none).
    lease : float
        Zenoh link lease, wall s: the manager declares a hung agent gone after it.
    security : Security or None
        The agent's certificate and the fleet's ACL (mutual TLS); None: plain TCP on loopback.
    airspace : tuple of TubeSpec or None
        Every tube of the airspace, if known (from the scenario): received states must lie
        in its bounds (utm.fleet.wire.plausibility). None: the bounds of the route.
    starts : tuple of (float, float)
        The fleet's start positions (they may lie outside every tube), for those bounds.
    fleet_v_max : float or None
        The fleet's largest v_m: faster states are refused. None: this UAV's own v_max.
    fleet_size : int or None
        Most neighbours the table holds (the fleet's size); None: 1024.
    junctions : JunctionGeometry or None
        The junction rule's geometry (docs/junctions.md), compiled as ``utm sim`` does
        (``JunctionRule.for_scenario``), identical in every agent; None: the law alone.
    reroute_to : str or None
        The mission's destination node, to be re-routed in flight: the agent asks the route
        service again at each leg (``--reroute``, utm.fleet.uav.reroute). None: it keeps its route.
    detours : DetourPlanner or None
        Detours out of full exits and departures waiting for room, as ``utm sim`` (an
        origin/destination mission of a scenario, with the junction rule); None: neither.
    destination : str or None
        The mission's destination node (for the detours).
    detour_after : float
        s held for room before a detour (``--detour-after``).
    """

    uav: str
    fleet: str
    connect: tuple[str, ...]
    mode: str
    start: tuple[float, float]
    velocity: tuple[float, float]
    v_max: float
    l: float  # noqa: E741 (the paper's l_i)
    params: ControlParams
    r_d: float
    cell_side: float
    mission: proto.RouteRequest | None
    route: tuple[proto.TubeSpec, ...] | None
    departure: float
    epoch: float
    speedup: float = 1.0
    rate_hz: float = 20.0
    neighbour_timeout: float = DEFAULT_TIMEOUT_PERIODS / 20.0
    drop_rate: float = 0.0
    delay: float = 0.0
    seed: int = 0
    time_limit: float = math.inf
    lease: float = DEFAULT_LEASE
    security: Security | None = None
    airspace: tuple[proto.TubeSpec, ...] | None = None
    starts: tuple[tuple[float, float], ...] = ()
    fleet_v_max: float | None = None
    fleet_size: int | None = None
    junctions: JunctionGeometry | None = None
    reroute_to: str | None = None
    detours: DetourPlanner | None = None
    destination: str | None = None
    detour_after: float = DETOUR_AFTER_S

    @property
    def period(self) -> float:
        """Control period h, s of scenario time."""
        return 1.0 / self.rate_hz


def default_cell(r_d: float, params: ControlParams) -> float:
    """The state cell side an agent uses unless told: r_d (docs/protocol.md, "Cells")."""
    # With r_d infinite the cells only shape the keys (everyone subscribes to state/**).
    return r_d if math.isfinite(r_d) else 4.0 * (params.r_a + params.r_s)
