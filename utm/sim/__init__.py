"""Fast-time simulation of a whole fleet, every UAV running the one control law.

``simulate(scenario, progress=callback) -> SimResult`` (docs/simulator.md).
"""

from utm.sim.engine import SimResult, simulate
from utm.sim.fleet import FleetState, Status

__all__ = ["FleetState", "SimResult", "Status", "simulate"]
