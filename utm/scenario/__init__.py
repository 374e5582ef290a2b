"""Scenarios: an airspace, the law's parameters and a fleet of UAVs with their missions.

``load_scenario(path)`` reads and validates a YAML file (docs/scenario-format.md) into a
:class:`Scenario`; every random choice in it is drawn from the file's ``seed``.
"""

from utm.scenario.loader import load_scenario
from utm.scenario.model import Scenario, UAVSpec

__all__ = ["Scenario", "UAVSpec", "load_scenario"]
