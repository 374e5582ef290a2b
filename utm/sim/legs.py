"""Every UAV's route as padded arrays of leg frames, so the current legs are one gather."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from utm.airspace.model import Tube
from utm.scenario import Scenario
from utm.sim.fleet import Status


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
        return cls.of_routes([[scenario.airspace.tube(t) for t in u.route] for u in scenario.uavs])

    @classmethod
    def of_routes(cls, routes: Sequence[Sequence[Tube]]) -> Legs:
        """The legs of N routes (each of at least one tube): ``utm sim``'s, the fleet's
        pilot's and a record's (``utm.report.trajectories.leg_frames``)."""
        n = len(routes)
        width = max((len(r) for r in routes), default=1)
        legs = cls(
            np.zeros((n, width, 2)),
            np.zeros((n, width, 2)),
            np.zeros((n, width)),
            np.full((n, width), np.inf),
            np.zeros(n, dtype=np.int64),
        )
        for i, route in enumerate(routes):
            legs._fill(i, list(route))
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
        k = self.named(rows, leg)
        return self.p_t1[rows, k], self.p_t2[rows, k], self.r_t[rows, k], self.speed_limit[rows, k]

    def named(self, rows: NDArray[np.intp], leg: NDArray[np.int64]) -> NDArray[np.int64]:
        """The leg UAV ``rows[k]`` is on by its leg index ``leg[k]``: that leg while flying, the
        last once completed (``leg == n_legs``, :meth:`switch`); what its states name."""
        return np.minimum(leg, self.n_legs[rows] - 1)

    def flown(
        self, rows: NDArray[np.intp], leg: NDArray[np.int64], v_max: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """The current legs' frames (:meth:`current`) and each UAV's speed cap on it: its own
        maximum speed ``v_max[k]``, at most the tube's limit. The one per-leg speed cap of
        ``utm sim`` and the fleet's pilot.

        Returns
        -------
        p_t1, p_t2 : (K, 2) float
        r_t, v_cap : (K,) float
        """
        p_t1, p_t2, r_t, limit = self.current(rows, leg)
        return p_t1, p_t2, r_t, np.minimum(v_max, limit)

    def switch(
        self, leg: NDArray[np.int64], rows: NDArray[np.intp], arrived: NDArray[np.bool_]
    ) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """Leg switching on Assumption 4 (``utm.control.arrived``), one leg per step, in place:
        each of ``rows`` that ``arrived`` at the end of its current leg goes to the next; one
        past its last leg has completed its mission and keeps ``leg == n_legs``. The one leg
        switching and end-of-route convention of ``utm sim`` (``FleetState.leg``), the fleet's
        pilot and the trajectories of both (:func:`recorded_legs`).

        Parameters
        ----------
        leg : (N,) int
            Every UAV's current leg index (changed in place).
        rows : (K,) int
            The UAVs tested.
        arrived : (K,) bool
            Which of them are at the end of their current leg.

        Returns
        -------
        switched : (A,) int
            The rows that arrived (each now on its next leg, or completed).
        completed : (C,) int
            Of those, the rows that finished their last leg.
        """
        switched = rows[arrived]
        leg[switched] += 1
        return switched, switched[leg[switched] >= self.n_legs[switched]]


def recorded_legs(
    leg: NDArray[np.integer], status: NDArray[np.integer], n_legs: NDArray[np.integer]
) -> NDArray[np.int64]:
    """The ``leg`` column of a trajectory frame (docs/simulator.md): -1 before departure
    (``Status.WAITING``), the current leg in flight, ``n_legs`` once completed
    (``Status.COMPLETED``, the convention of :meth:`Legs.switch`). ``utm sim``'s recorder
    and a fleet log's frames (``utm.fleet.run.logreport``) both write it.

    Parameters
    ----------
    leg, status : (..., N) int
        Leg indices and ``utm.sim.Status`` values (any leading frame axes).
    n_legs : (N,) int
        Each UAV's number of legs.
    """
    leg = np.asarray(leg, dtype=np.int64)
    status = np.asarray(status)
    done = np.broadcast_to(np.asarray(n_legs, dtype=np.int64), leg.shape)
    return np.where(status == Status.WAITING, -1, np.where(status == Status.COMPLETED, done, leg))
