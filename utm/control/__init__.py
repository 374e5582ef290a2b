"""The paper's distributed control law, once, vectorised (specification §2-§5).

``fleet_commands`` is the one implementation (simulator with M = N, an agent with M = 1);
``tube_commands`` and ``general_commands`` are reference views of it for holding the law
against the paper; ``vehicle.step`` is the exact vehicle model.
"""

from utm.control.areas import Area, active_tube, classify
from utm.control.law import (
    arrived,
    fleet_commands,
    general_commands,
    lyapunov,
    neighbour_pairs,
    tube_commands,
)
from utm.control.params import ControlParams
from utm.control.remedy import max_period

__all__ = [
    "Area",
    "ControlParams",
    "active_tube",
    "arrived",
    "classify",
    "fleet_commands",
    "general_commands",
    "lyapunov",
    "max_period",
    "neighbour_pairs",
    "tube_commands",
]
