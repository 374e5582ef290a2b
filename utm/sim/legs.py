"""Every UAV's route as padded arrays of leg frames, so the current legs are one gather."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from utm.airspace.model import Tube
from utm.scenario import Scenario


@dataclass
class Legs:
    """The legs of N routes, padded to the longest route (L legs).

    A route may be changed in flight (:meth:`set_route`, in-flight re-routing): the arrays
    then grow in place when the new route is longer than L.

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
        legs = cls(
            np.zeros((n, width, 2)),
            np.zeros((n, width, 2)),
            np.zeros((n, width)),
            np.full((n, width), np.inf),
            np.zeros(n, dtype=np.int64),
        )
        for i, u in enumerate(scenario.uavs):
            legs._fill(i, [scenario.airspace.tube(t) for t in u.route])
        return legs

    @property
    def width(self) -> int:
        """L, the padded number of legs."""
        return int(self.r_t.shape[1])

    def set_route(self, i: int, tubes: Sequence[Tube]) -> None:
        """Give UAV ``i`` the route ``tubes`` (its whole route: the legs already flown first)."""
        if len(tubes) > self.width:
            self._grow(len(tubes))
        self._fill(i, list(tubes))

    def _fill(self, i: int, tubes: list[Tube]) -> None:
        padded = tubes + [tubes[-1]] * (self.width - len(tubes))
        self.p_t1[i] = [t.start for t in padded]
        self.p_t2[i] = [t.end for t in padded]
        self.r_t[i] = [t.half_width for t in padded]
        self.speed_limit[i] = [np.inf if t.max_speed is None else t.max_speed for t in padded]
        self.n_legs[i] = len(tubes)

    def _grow(self, width: int) -> None:
        """Pad every route to ``width`` legs by repeating its last leg."""
        extra = width - self.width
        last = self.width - 1
        for name in ("p_t1", "p_t2", "r_t", "speed_limit"):
            a = getattr(self, name)
            tail = np.repeat(a[:, last : last + 1], extra, axis=1)
            setattr(self, name, np.concatenate([a, tail], axis=1))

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
