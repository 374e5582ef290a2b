"""Every UAV's route as padded arrays of leg frames, so the current legs are one gather."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from utm.scenario import Scenario


@dataclass(frozen=True)
class Legs:
    """The legs of N routes, padded to the longest route (L legs).

    Attributes
    ----------
    p_t1, p_t2 : (N, L, 2) float
        Centreline start and end of each leg, m (padding repeats the last leg).
    r_t : (N, L) float
        Half-widths, m.
    speed_limit : (N, L) float
        The tube's speed limit, m/s (inf where the airspace sets none).
    n_legs : (N,) int
        Number of legs of each route.
    """

    p_t1: NDArray[np.float64]
    p_t2: NDArray[np.float64]
    r_t: NDArray[np.float64]
    speed_limit: NDArray[np.float64]
    n_legs: NDArray[np.int64]

    @classmethod
    def of(cls, scenario: Scenario) -> Legs:
        """The legs of every UAV of ``scenario``."""
        n = scenario.n_uav
        width = max(len(u.route) for u in scenario.uavs)
        p_t1 = np.zeros((n, width, 2))
        p_t2 = np.zeros((n, width, 2))
        r_t = np.zeros((n, width))
        limit = np.full((n, width), np.inf)
        for i, u in enumerate(scenario.uavs):
            tubes = [scenario.airspace.tube(t) for t in u.route]
            tubes += [tubes[-1]] * (width - len(tubes))
            p_t1[i] = [t.start for t in tubes]
            p_t2[i] = [t.end for t in tubes]
            r_t[i] = [t.half_width for t in tubes]
            limit[i] = [np.inf if t.max_speed is None else t.max_speed for t in tubes]
        n_legs = np.array([len(u.route) for u in scenario.uavs], dtype=np.int64)
        return cls(p_t1, p_t2, r_t, limit, n_legs)

    def current(
        self, rows: NDArray[np.intp], leg: NDArray[np.int64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Frames of leg ``leg[k]`` of UAV ``rows[k]`` (legs past the end clip to the last).

        Returns
        -------
        p_t1, p_t2 : (K, 2) float
        r_t, speed_limit : (K,) float
        """
        k = np.minimum(leg, self.n_legs[rows] - 1)
        return self.p_t1[rows, k], self.p_t2[rows, k], self.r_t[rows, k], self.speed_limit[rows, k]
