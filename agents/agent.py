"""One UAV as its own process: ``python -m agents.agent UAV [options]`` (docs/agents.md).

The agent opens a Zenoh peer session (docs/protocol.md, "Sessions"), declares its liveliness
token, gets its route (from the manager's route service, or given), waits for its departure
time and a clear start, then runs a fixed-rate control loop in scenario time with the same law
as ``utm sim`` (``utm.control.fleet_commands`` with M = 1), on its own state and the latest
states of the neighbours it hears in the cells within its detection radius. It publishes its
state every period and its events with congestion control BLOCK; on completing its last leg it
publishes ``completed`` and exits 0. SIGTERM or SIGINT: it lands, says ``stopped``, closes its
session and exits 0 within a second.

The agent is in small modules: ``agents.config`` (what it is told), ``agents.link`` (its
Zenoh side), ``agents.pilot_use`` (its mission logic around the law), ``agents.statistics``
(the loop's), ``agents.command_line`` (options, signals, exit codes); this module is its life:
the clock, the fixed-rate loop and one control step.

Exit codes: 0 completed or stopped on request; 1 could not fly (bad input, no route, manager
unreachable, time limit passed); 2 wrong usage.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from agents.clock import Clock, fixed_rate
from agents.config import (
    FLUSH_TIMEOUT,
    GOODBYE_PERIODS,
    HANDSHAKE_TIMEOUT,
    LOST_SLACK,
    PLAIN_ENDPOINT,
    ROUTE_TIMEOUT,
    AgentConfig,
)
from agents.goodbye import Goodbyes
from agents.link import AgentLink, check_route_against, uav_event
from agents.pilot_use import AgentPilot
from agents.statistics import LoopStats
from agents.vehicle import SimulatedVehicle, Vehicle
from utm.control.kernel import warm_up
from utm.control.vehicle import filtered_position
from utm.errors import FleetError, UTMError
from utm.fleet.run.processes import freeze_loaded
from utm.fleet.uav.neighbours import LANDED, NeighbourTable
from utm.fleet.uav.reroute import Rerouting
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.last_states import ASK_SILENT_EVERY, SilentQuestions
from utm.fleet.wire.plausibility import Bounds

Vec = np.ndarray
VehicleFactory = Callable[[Vec, Vec, float, float, float], Vehicle]
"""``factory(p, v, l, t0, hold)``: the vehicle at its start at departure, with a command
time-out ``hold`` (the control period)."""


class Agent:
    """The agent's state, its link and its pilot; :meth:`run` is the whole life of the process.

    Parameters
    ----------
    config : AgentConfig
    stop : threading.Event
        Set (by a signal handler's thread) to make the agent land and exit.
    vehicle_factory : callable
        Builds the vehicle at departure (default :class:`SimulatedVehicle`).
    """

    def __init__(
        self,
        config: AgentConfig,
        stop: threading.Event,
        vehicle_factory: VehicleFactory = SimulatedVehicle,
    ) -> None:
        self.cfg = config
        self.stop = stop
        self.vehicle_factory = vehicle_factory
        self.stats = LoopStats()
        self.clock = Clock(config.epoch, config.speedup, config.period)
        self.link = AgentLink(config, stop, self.stats.latency)
        self.table = NeighbourTable(
            config.neighbour_timeout,
            config.fleet_size or 1024,
            period=config.period,
            hold_silent=True,
            # A hung agent's alive token goes a lease after its last state (wall s), and we
            # hear of it a little later: scenario s (docs/protocol.md).
            lost_within=(2.0 * config.lease + LOST_SLACK) * config.speedup,
            ask_every=ASK_SILENT_EVERY * config.speedup,
        )
        self.silent = SilentQuestions(config.fleet)  # the manager's word on silent ones
        self.route: tuple[proto.TubeSpec, ...] = ()
        self.pilot: AgentPilot | None = None  # once the route is known
        self.rerouting: Rerouting | None = None
        if config.reroute_to is not None:  # re-routing in flight (utm.fleet.uav.reroute)
            self.rerouting = Rerouting(config.fleet, config.uav, config.reroute_to,
                                       config.params.r_a + config.params.r_s,
                                       lambda r: check_route_against(r, config.airspace),
                                       config.params.r_s)  # fmt: skip
        self.vehicle: Vehicle | None = None
        self.goodbyes = Goodbyes(1)  # its landed states (agents.goodbye, as a host's)
        self.seq = 0
        self._last_p = np.asarray(config.start, dtype=float)

    @property
    def leg(self) -> int:
        """The current leg of the route (-1 before departure)."""
        return -1 if self.pilot is None else self.pilot.leg

    def summary(self) -> dict[str, Any]:
        """The loop statistics as a JSON-ready dict (the ``info`` of completed/stopped)."""
        return self.stats.summary(self.link.inbox, self.table, self.link.rejections)

    # -- clock ---------------------------------------------------------------------------

    def now(self) -> float:
        """Scenario time now, s: ``(wall - epoch) * K``."""
        return self.clock.now()

    # -- life --------------------------------------------------------------------------------

    def run(self) -> int:
        """Open the session, fly, close; the process exit code."""
        # Load the law's compiled kernels now, before the epoch, not in the first step.
        warm_up(law_only=True)
        try:
            self.link.open()
            return self._fly()
        finally:
            self.link.close()

    def _fly(self) -> int:
        cfg = self.cfg
        try:
            self.route = cfg.route if cfg.route is not None else self.link.ask_route()
            self._check_route()
        except UTMError as error:
            self._event("failed", self.now(), info={"message": str(error)})
            self.link.flush(FLUSH_TIMEOUT)
            raise
        if self.stop.is_set():
            return 0
        self.pilot = AgentPilot(cfg, self.route, self.table, self.stats)
        self._event(
            "ready",
            self.now(),
            info={"route": [t.id for t in self.route], "departure": cfg.departure},
        )
        self.link.bounds = self._bounds()
        self._subscribe_around(np.asarray(cfg.start, dtype=float))
        freeze_loaded()  # what exists now lives to the end (as a host)
        try:
            outcome = self._loop()
        except UTMError as error:
            self._event("failed", self.now(), info={"message": str(error)})
            self.link.flush(FLUSH_TIMEOUT)
            raise
        t = self.now()
        if self.vehicle is not None and outcome != "completed":
            self._land(t)  # where it is
        if self.vehicle is not None:
            self.goodbyes.finish(self.clock, self.stop, self._say_landed, self.link.state_heard)
        info = self.summary()
        if outcome == "completed":
            self.link.flush(FLUSH_TIMEOUT)
            return 0
        info["reason"] = outcome
        self._event("stopped", t, info=info)
        self.link.flush(FLUSH_TIMEOUT if outcome == "time_limit" else 0.2)
        return 1 if outcome == "time_limit" else 0

    def _loop(self) -> str:
        """The fixed-rate loop (``agents.clock.fixed_rate``); returns ``completed``,
        ``signal`` or ``time_limit``."""
        return fixed_rate(
            self.clock, self.stop, self.stats, self.cfg.time_limit, lambda _, t: self._step(t)
        )

    # -- one control step ------------------------------------------------------------------

    def _step(self, t: float) -> bool:
        """Control step at scenario time ``t``; True once the mission is completed."""
        cfg = self.cfg
        pilot = self.pilot
        assert pilot is not None
        self._ingest(t)
        self._flush(0.0)
        heard = None
        if self.vehicle is None:
            start = np.asarray(cfg.start, dtype=float)
            heard = pilot.heard(t, start)
            if not pilot.departs(t, heard):
                return False
            self.vehicle = self.vehicle_factory(
                start, np.asarray(cfg.velocity, dtype=float), cfg.l, t, cfg.period
            )
            self._event("departed", t)
            p, v = self.vehicle.state(t)
        else:
            p, v = self.vehicle.state(t)
            if self._arrival(t, p):
                return True
        self._last_p = p
        self._subscribe_around(p)
        if self.rerouting is not None:
            taken = self.rerouting.step(self.link.session, self.route, self.leg, p, t, cfg.v_max)
            if taken is not None:  # another way from the end of this leg
                self.route = taken.route
                pilot.reroute(taken.route)
                self._event("rerouted", t, p=p, info=taken.info())
        if heard is None:
            heard = pilot.heard(t, p)
        c = pilot.command(t, p, v, heard)
        self.vehicle.command(t, c.v_c)
        self._publish_state(t, p, v, c.xi, c.v_c, self.route[self.leg].id, c.area)
        self._say_detour(t, p)
        return False

    def _say_detour(self, t: float, p: Vec) -> None:
        """A ``rerouted`` event if the pilot took a detour this step (as a host says one:
        the whole new route, the node ending the current leg, the rests before and after)."""
        assert self.pilot is not None
        old = [x.id for x in self.route]
        new = self.pilot.detoured()
        if new is None:
            return
        self.route = new
        leg = self.leg
        info = {
            "route": [x.id for x in new],
            "node": new[leg].to_node,
            "old_rest": old[leg + 1 :],
            "new_rest": [x.id for x in new[leg + 1 :]],
            "expected_old_s": None,
            "expected_new_s": None,
            "detour": True,  # the junction rule's (utm sim's detours), not the manager's
        }
        self._event("rerouted", t, p=p, info=info)

    def _arrival(self, t: float, p: Vec) -> bool:
        """Leg switching on Assumption 4 (one leg per step, as ``utm sim``); True if completed."""
        assert self.pilot is not None
        left, completed = self.pilot.arrives(p)
        if left is None:
            return False
        self._event("arrived", t, p=p, leg=left)
        if completed:
            self._event("completed", t, p=p, info=self.summary())
            self._land(t)
            self.goodbyes.step(t, self._say_landed, self.link.state_heard())
            return True
        self._event("leg", t, p=p)
        return False

    def _ingest(self, t: float) -> None:
        """What the link heard since the last step, into the neighbour table."""
        for kind, uav, present in self.link.tokens.drain():
            self.table.token(kind, uav, present, t)
        for state in self.link.last.take():
            self.table.offer_last(state, t)
        for state, _ in self.link.inbox.take(t):
            self.table.offer(state, t)
        self.silent.step(self.table, self.link.session, self.cfg.uav, t, self.link.bounds)
        for info in self.link.log.drain():  # logged as events (thinned out: RejectionLog)
            self._event("rejected", t, info=info)

    # -- route and bounds --------------------------------------------------------------------

    def _check_route(self) -> None:
        if self.stop.is_set() and not self.route:
            return
        if not self.route:
            raise FleetError("the route is empty")
        mission = self.cfg.mission
        if mission is not None and mission.tubes is not None and self.cfg.route is None:
            served = tuple(t.id for t in self.route)
            if served != mission.tubes:
                raise FleetError(
                    f"the route service served {served}, not the asked {mission.tubes}"
                )
        check_route_against(self.route, self.cfg.airspace)
        for tube in self.route:
            if tube.half_width <= self.cfg.params.r_s:
                raise FleetError(
                    f"tube {tube.id!r} is too narrow: half-width {tube.half_width} m "
                    f"<= r_s = {self.cfg.params.r_s} m"
                )

    def _bounds(self) -> Bounds:
        """Where received states may lie: the known airspace (or route) and the fleet's
        starts, plus a margin of the detection radius (at least 2 (r_a + r_s)): a neighbour
        that matters to this UAV, which flies inside these bounds, is never refused."""
        cfg = self.cfg
        return Bounds.of_fleet(
            cfg.airspace or self.route,
            [cfg.start, *cfg.starts],
            r_a=cfg.params.r_a,
            r_s=cfg.params.r_s,
            r_d=cfg.r_d,
            v_max=max(cfg.fleet_v_max or cfg.v_max, cfg.v_max),
            timeout=cfg.neighbour_timeout,
            period=cfg.period,
        )

    # -- what it says --------------------------------------------------------------------------

    def _subscribe_around(self, p: Vec) -> None:
        region = None if self.pilot is None else self.pilot.listen_region()
        self.link.subscribe_around(p, region)

    def _flush(self, timeout: float) -> None:
        self.link.flush(timeout)

    def _publish_state(
        self, t: float, p: Vec, v: Vec, xi: Vec, v_c: Vec, tube: str, area: str
    ) -> None:
        state = proto.State(
            uav=self.cfg.uav,
            seq=self.seq,
            t=t,
            wall=time.time(),
            p=(float(p[0]), float(p[1])),
            v=(float(v[0]), float(v[1])),
            xi=(float(xi[0]), float(xi[1])),
            v_c=(float(v_c[0]), float(v_c[1])),
            l=self.cfg.l,
            v_max=self.cfg.v_max,
            leg=self.leg,
            tube=tube,
            area=area,
        )
        self.seq += 1
        self.link.publish_state(state, p)

    def _land(self, t: float) -> None:
        """The vehicle lands at t: its goodbyes begin (``agents.goodbye``, so that the
        neighbours stop holding this UAV as a silent obstacle)."""
        assert self.vehicle is not None
        self.vehicle.land(t)
        self.link.declare_done()  # landed for good: neighbours that miss the goodbye know
        self.goodbyes.land(np.zeros(1, dtype=np.intp), time.time())

    def _say_landed(self, t: float, _rows: np.ndarray) -> None:
        """One landed state at t (area ``LANDED``, ``v_c = 0``)."""
        assert self.vehicle is not None
        p, v = self.vehicle.state(t)
        xi = filtered_position(p, v, self.cfg.l)
        tube = self.route[self.leg].id if 0 <= self.leg < len(self.route) else ""
        self._publish_state(t, p, v, xi, np.zeros(2), tube, LANDED)

    def _event(
        self,
        kind: str,
        t: float,
        *,
        p: Vec | None = None,
        info: dict[str, Any] | None = None,
        leg: int | None = None,
    ) -> None:
        """Queue an event (on the current leg, or ``leg``); it is sent at once if a subscriber
        is there, else when one is."""
        where = self._last_p if p is None else p
        leg = self.leg if leg is None else leg
        tubes = [tube.id for tube in self.route]
        self.link.send_event(uav_event(self.cfg.uav, kind, t, leg, tubes, where, info))


def main(argv: list[str] | None = None) -> int:
    """``python -m agents.agent``: ``utm agent`` alone (``utm.cli.agent_commands``)."""
    from utm.cli.agent_commands import run_agent

    return run_agent(argv)


# Where agents/host.py imports them from today (their homes: agents.config, .link, .statistics).
__all__ = [
    "FLUSH_TIMEOUT",
    "GOODBYE_PERIODS",
    "HANDSHAKE_TIMEOUT",
    "LOST_SLACK",
    "PLAIN_ENDPOINT",
    "ROUTE_TIMEOUT",
    "Agent",
    "AgentConfig",
    "LoopStats",
    "check_route_against",
    "main",
]


if __name__ == "__main__":
    sys.exit(main())
