"""The agent's mission logic: the fleet's one pilot (``utm.fleet.uav.pilot.Pilot``) with M = 1.

A host flies M UAVs with one :class:`~utm.fleet.uav.pilot.Pilot`; an agent flies one, through
the same object: leg switching and arrival, departures (``clear_to_enter`` with the entry
margin), the neighbours heard with the gap floors of aged ones, the junction walls decided
on the states heard, the per-leg speed cap and the law (``utm.sim.step.commands(heard=)``,
the simulator's step). :class:`AgentPilot` only turns the agent's single row into the
pilot's arrays and back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from agents.config import AgentConfig
from agents.statistics import LoopStats
from utm.control import Area
from utm.fleet.uav.neighbours import Heard, NeighbourTable
from utm.fleet.uav.pilot import FLYING, WAITING, Pilot, PilotUAV
from utm.fleet.wire import protocol as proto
from utm.sim.junction_rule import listen_region
from utm.sim.link_faults import LinkFaults, entry_margin

Vec = np.ndarray


@dataclass(frozen=True)
class Command:
    """One step's command of the agent's UAV.

    Attributes
    ----------
    v_c, xi : (2,) float
        Velocity command (m/s) and the filtered position it was computed at (m).
    area : str
        The law's area (``utm.control.Area`` label).
    """

    v_c: Vec
    xi: Vec
    area: str


class AgentPilot:
    """The agent's UAV as row 0 of a :class:`~utm.fleet.uav.pilot.Pilot`, on its neighbour table.

    Parameters
    ----------
    config : AgentConfig
    route : tuple of TubeSpec
        Its legs (from the route service, or given).
    table : NeighbourTable
        What the agent heard (filled by its loop from its link).
    stats : LoopStats
        Where the most neighbours and silent neighbours seen are kept.
    """

    def __init__(
        self,
        config: AgentConfig,
        route: tuple[proto.TubeSpec, ...],
        table: NeighbourTable,
        stats: LoopStats,
    ) -> None:
        self.cfg = config
        self.route = route
        self.table = table
        self.stats = stats
        fastest = max(config.fleet_v_max or config.v_max, config.v_max)
        uav = PilotUAV(
            config.uav,
            route,
            config.start,
            config.velocity,
            config.l,
            config.v_max,
            config.departure,
            destination=config.destination if config.detours is not None else None,
        )
        self.pilot = Pilot(
            [uav],
            config.params,
            config.r_d,
            config.period,
            margin=entry_margin(LinkFaults(config.drop_rate, config.delay), config.period, fastest),
            junctions=config.junctions,
            history_steps=2 + math.ceil(config.neighbour_timeout / config.period),
            neighbour_timeout=config.neighbour_timeout,
            detours=config.detours,  # as utm sim's and the hosts' (utm.routing.detour)
            detour_after=config.detour_after,
        )
        self._routes_seen = 0  # Pilot.route_changes of the route we last gave out

    @property
    def leg(self) -> int:
        """The current leg as states and events name it (-1 before departure, the last once
        completed: ``Pilot.named_legs``)."""
        if self.pilot.phase[0] == WAITING:
            return -1
        return int(self.pilot.named_legs(np.zeros(1, dtype=np.intp))[0])

    def heard(self, t: float, p: Vec) -> Heard:
        """Every state the table holds at ``t``, listening within r_d of ``p`` and to the
        junction region of its tube (a silent neighbour is let go once it may have left
        earshot)."""
        region = self.listen_region()  # subscribed too: the junction rule needs it whole
        regions = None if region is None else ([region[0]], [region[1]])
        self.table.listen(p, self.cfg.r_d, regions)  # within r_d of p every cell is subscribed
        heard = self.table.heard(t)
        self.stats.max_neighbours = max(self.stats.max_neighbours, len(heard.xi))
        self.stats.max_silent = max(self.stats.max_silent, self.table.silent)
        return heard

    def departs(self, t: float, heard: Heard) -> bool:
        """Due, and (unless departing at t <= 0, as ``utm sim``) the start is clear of every
        neighbour heard: it is flying from now on."""
        return bool(self.pilot.departures(t, heard).size)

    def arrives(self, p: Vec) -> tuple[int | None, bool]:
        """Leg switching on Assumption 4 at position ``p``: the leg it arrived at the end of
        (None: not arrived), and whether it was the last (completed)."""
        done = self.pilot.arrivals(p[None])
        left = int(done.left[0]) if done.left.size else None
        return left, bool(done.completed.size)

    def command(self, t: float, p: Vec, v: Vec, heard: Heard) -> Command:
        """The command at ``t`` (a step of the control period) from position and velocity."""
        k = round(t / self.cfg.period)
        assert self.pilot.phase[0] == FLYING
        c = self.pilot.commands(k, t, p[None], v[None], heard)
        return Command(c.v_c[0], c.xi[0], Area(int(c.area[0])).label)

    def reroute(self, route: tuple[proto.TubeSpec, ...]) -> None:
        """Fly ``route`` from now on: the same legs up to the current one, another way after
        it (re-routing in flight, ``utm.fleet.uav.reroute``)."""
        self.pilot.reroute(0, route[self.leg + 1 :])
        self.route = route
        self._routes_seen = int(self.pilot.route_changes[0])

    def detoured(self) -> tuple[proto.TubeSpec, ...] | None:
        """The whole new route if the pilot took a detour out of a full exit since the last
        call (``Pilot._detour``, as ``utm sim``), else None."""
        changes = int(self.pilot.route_changes[0])
        if changes == self._routes_seen:
            return None
        self._routes_seen = changes
        self.route = tuple(proto.TubeSpec.from_tube(t) for t in self.pilot.uavs[0].route)
        return self.route

    def listen_region(self) -> tuple[np.ndarray, float] | None:
        """The disk the junction rule needs heard for the current (or first) tube, if any."""
        g = self.cfg.junctions
        if g is None or g.n_clusters == 0 or not self.route:
            return None
        return listen_region(g, self.route[max(self.leg, 0)].id)
