"""The simulated fleet's state, as arrays (one row per UAV of the scenario)."""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numpy.typing import NDArray

from utm.control.vehicle import filtered_position
from utm.scenario import Scenario


class Status(IntEnum):
    """Where a UAV is in its mission."""

    WAITING = 0
    """Not yet in the air: before its departure time, or its start is not clear."""
    FLYING = 1
    """Flying its route; a neighbour of others."""
    COMPLETED = 2
    """Arrived at the end of its last leg and left the airspace; no one's neighbour."""


@dataclass
class FleetState:
    """Positions, velocities and mission progress of N UAVs.

    Attributes
    ----------
    p, v : (N, 2) float
        Position (m) and velocity (m/s); meaningful while flying.
    l : (N,) float
        Autopilot gains l_i (1/s).
    v_max : (N,) float
        Maximum speeds v_m,i (m/s).
    leg : (N,) int
        Index of the current leg in each route (0 before departure, len(route) once completed).
    status : (N,) int8
        A :class:`Status` per UAV.
    area : (N,) int8
        The area (``utm.control.Area``) of each UAV's last command; -1 if none yet.
    """

    p: NDArray[np.float64]
    v: NDArray[np.float64]
    l: NDArray[np.float64]  # noqa: E741 (the paper's l_i)
    v_max: NDArray[np.float64]
    leg: NDArray[np.int64]
    status: NDArray[np.int8]
    area: NDArray[np.int8]

    @classmethod
    def initial(cls, scenario: Scenario) -> FleetState:
        """The fleet at t = 0: UAVs departing at 0 fly from their starts, the others wait."""
        n = scenario.n_uav
        departure = np.array([u.departure for u in scenario.uavs], dtype=float)
        return cls(
            p=scenario.starts().copy(),
            v=np.array([u.velocity for u in scenario.uavs], dtype=float).reshape(n, 2),
            l=np.array([u.l for u in scenario.uavs], dtype=float),
            v_max=np.array([u.v_max for u in scenario.uavs], dtype=float),
            leg=np.zeros(n, dtype=np.int64),
            status=np.where(departure <= 0.0, Status.FLYING, Status.WAITING).astype(np.int8),
            area=np.full(n, -1, dtype=np.int8),
        )

    @property
    def xi(self) -> NDArray[np.float64]:
        """``(N, 2) float``: filtered positions xi = p + v / l (eq. FilteredPosition)."""
        return filtered_position(self.p, self.v, self.l)

    @property
    def flying(self) -> NDArray[np.bool_]:
        """``(N,) bool``: the UAVs in the air."""
        return self.status == Status.FLYING
