"""Optimisation-based planning: the baseline of the paper's calculation-speed comparison."""

from utm.planning.receding_horizon import (
    COUPLINGS,
    PlannerParams,
    PlannerStats,
    RecedingHorizonPlanner,
)

__all__ = ["COUPLINGS", "PlannerParams", "PlannerStats", "RecedingHorizonPlanner"]
