"""The agent's mission logic around the law, for its one UAV (M = 1), from what it heard.

Each control step the agent (``agents.agent``) asks :class:`AgentPilot`: may it depart (due,
and its start clear of every neighbour heard, with the entry margin of ``utm sim``), has it
arrived at the end of its leg (``utm.control.arrived``), and which command to fly: the law's
neighbours (``utm.fleet.pilot.heard_pairs``), what the remedy may assume of aged ones
(``utm.fleet.pilot.aged_pairs``), the junction rule's wall (``agent_wall``) and the law
itself (``utm.control.fleet_commands`` with M = 1).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from agents.config import AgentConfig
from agents.statistics import LoopStats
from utm.control import Area, arrived, fleet_commands
from utm.control.remedy import AgedPairs
from utm.fleet import protocol as proto
from utm.fleet.neighbours import Heard, NeighbourTable
from utm.fleet.pilot import OwnHistory, aged_pairs, heard_pairs
from utm.sim.junction_rule import agent_wall, listen_region
from utm.sim.link_faults import LinkFaults, entry_margin

Vec = np.ndarray


class AgentPilot:
    """One UAV's rules around the law, on its neighbour table.

    Parameters
    ----------
    config : AgentConfig
    table : NeighbourTable
        What the agent heard (filled by its loop from its link).
    stats : LoopStats
        Where the most neighbours and silent neighbours seen are kept.
    """

    def __init__(self, config: AgentConfig, table: NeighbourTable, stats: LoopStats) -> None:
        self.cfg = config
        self.table = table
        self.stats = stats
        # Our xi at the last steps, for the gap floors of aged neighbours.
        self.history = OwnHistory(1, 2 + math.ceil(config.neighbour_timeout / config.period))
        g = config.junctions
        self._core_tree = cKDTree(g.core_xy) if g is not None and g.n_clusters > 0 else None

    def may_depart(self, t: float) -> bool:
        """Due, and (unless departing at t = 0, as ``utm sim``) the start is clear."""
        cfg = self.cfg
        if t < cfg.departure - 1e-9:
            return False
        if cfg.departure <= 0.0:
            return True
        heard = self.table.heard(t)
        start = np.asarray(cfg.start, dtype=float)
        # The others have not heard us yet: clear by 2 r_s, plus what they may close unaware
        # (utm.sim.link_faults.entry_margin, as utm sim), plus where each may be unseen.
        fastest = max(cfg.fleet_v_max or cfg.v_max, cfg.v_max)
        margin = entry_margin(LinkFaults(cfg.drop_rate, cfg.delay), cfg.period, fastest)
        gap = np.sqrt(np.sum((heard.xi - start) ** 2, axis=1)) - heard.reach
        return bool(np.all(gap >= 2.0 * cfg.params.r_s + margin))

    def arrived(self, p: Vec, tube: proto.TubeSpec) -> bool:
        """Assumption 4: ``p`` has passed the end of ``tube`` (``utm.control.arrived``)."""
        ends = (np.array([tube.start]), np.array([tube.end]), np.array([tube.half_width]))
        return bool(arrived(p[None], *ends, self.cfg.params.eps_0)[0])

    def command(
        self, t: float, p: Vec, xi: Vec, route: tuple[proto.TubeSpec, ...], leg: int
    ) -> tuple[Vec, str]:
        """The velocity command at ``t`` on leg ``leg`` of ``route``, and the law's area."""
        cfg = self.cfg
        tube = route[leg]
        near, heard = self._neighbours(t, p, xi)
        xi_j, aged = near.xi, self._aged(t, xi, near)
        g = cfg.junctions
        if g is not None:
            ahead = [u.id for u in route[leg + 1 :]]  # its exit: room there?
            wall = agent_wall(g, t, xi, tube.id, heard.xi, heard.tubes, self._core_tree, ahead)
            if wall is not None:  # a fixed point: known exactly
                xi_j = np.vstack([xi_j, wall[None]])
                aged = AgedPairs.concat(aged, AgedPairs.exact(1))
        v_max = min(cfg.v_max, tube.max_speed) if tube.max_speed is not None else cfg.v_max
        v_c, area = fleet_commands(
            xi[None],
            np.array([v_max]),
            np.array([tube.start]),
            np.array([tube.end]),
            np.array([tube.half_width]),
            np.zeros(len(xi_j), dtype=np.intp),
            xi_j,
            cfg.params,
            period=cfg.period,
            aged=aged,
        )
        self.history.keep(round(t / cfg.period), np.zeros(1, dtype=np.intp), xi[None])
        return v_c[0], Area(int(area[0])).label

    def listen_region(
        self, route: tuple[proto.TubeSpec, ...], leg: int
    ) -> tuple[np.ndarray, float] | None:
        """The disk the junction rule needs heard for the current (or first) tube, if any."""
        g = self.cfg.junctions
        if g is None or g.n_clusters == 0 or not route:
            return None
        tube = route[leg if 0 <= leg < len(route) else 0]
        return listen_region(g, tube.id)

    def _neighbours(self, t: float, p: Vec, xi: Vec) -> tuple[Heard, Heard]:
        """The neighbours the law must see (as ``utm sim``: xi within r_a + r_s, or within it
        once their reach is counted), and every state the table holds (for the junction rule)."""
        self.table.listen(p, self.cfg.r_d)  # within r_d of p every cell is subscribed
        heard = self.table.heard(t)
        self.stats.max_neighbours = max(self.stats.max_neighbours, len(heard.xi))
        self.stats.max_silent = max(self.stats.max_silent, self.table.silent)
        if not len(heard.xi):
            return heard, heard
        r_avoid = self.cfg.params.r_a + self.cfg.params.r_s
        others = np.full(len(heard.xi), -1, dtype=np.intp)  # we never hear ourselves (REMOTE)
        _, j = heard_pairs(xi[None], p[None], heard.xi, heard.reach, heard.p, others, r_avoid,
                           self.cfg.r_d)  # fmt: skip
        keep = np.zeros(len(heard.xi), dtype=bool)
        keep[j] = True
        return heard.where(keep), heard

    def _aged(self, t: float, xi: Vec, near: Heard) -> AgedPairs:
        """What the remedy may assume of aged neighbours (``utm.fleet.pilot.aged_pairs``, as
        a host's: their reach, and the gap floor from our xi when each was last exact)."""
        e = len(near.xi)
        h = self.cfg.period
        return aged_pairs(round(t / h), h, np.tile(xi, (e, 1)), np.zeros(e, dtype=np.intp),
                          near.xi, near.age, near.reach, self.history, self.cfg.params)  # fmt: skip
