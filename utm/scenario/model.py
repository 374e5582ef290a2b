"""A loaded scenario: the airspace, the control parameters and every UAV, fully resolved.

Everything random in a scenario file (drawn starts) is drawn once, at load time, from the
file's ``seed``; a :class:`Scenario` is plain data and a run of it is reproducible.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from utm.airspace import Airspace
from utm.control import ControlParams, max_period
from utm.errors import ParameterError

MIN_PERIOD = 1.0e-4
"""Shortest control period, s: a shorter one (1e-9) makes a run of any length last for ever."""


@dataclass(frozen=True, slots=True)
class UAVSpec:
    """One UAV of a scenario.

    Attributes
    ----------
    name : str
        Label in reports (``uav1``... by default, 1-based as in the paper).
    start : tuple of float
        Position (x, y) where it enters the airspace, m.
    velocity : tuple of float
        Velocity at entry, m/s (at rest by default).
    v_max : float
        v_m,i, its maximum speed, m/s.
    l : float
        l_i, the autopilot gain of eq. positionmodel_ab_con_i, 1/s.
    route : tuple of str
        Ids of the straight tubes of its mission, in order (its legs).
    departure : float
        Time it enters, s. 0: in the air at the start of the run, as in the paper (initial
        conflicts included); later: it enters at the first control step at or after this
        time at which its start is clear of every flying UAV's safety area.
    od : tuple of str or None
        (origin, destination) node ids when the file gave the route in that form (planned by
        ``utm.routing``, so it may be re-planned, e.g. capacity-aware); None for a route
        given as tubes or as a loop.
    """

    name: str
    start: tuple[float, float]
    velocity: tuple[float, float]
    v_max: float
    l: float  # noqa: E741 (the paper's l_i)
    route: tuple[str, ...]
    departure: float = 0.0
    od: tuple[str, str] | None = None


@dataclass(frozen=True)
class Scenario:
    """A scenario ready to simulate.

    Attributes
    ----------
    name : str
    file : str
        Where it was read from ("" if built in code).
    airspace : Airspace
    airspace_file : str
        The airspace's path, as resolved (relative to the scenario file).
    params : ControlParams
        The law's parameters (r_s, r_a, gains...), defaults filled by ``ControlParams.for_scale``.
    uavs : tuple of UAVSpec
    seed : int
        The seed every random choice of the file was drawn from.
    period : float
        Control period h, s.
    time_limit : float
        Simulated time after which the run stops, s.
    r_d : float
        Detection radius, m: a UAV sees neighbours whose positions are within r_d.
    record_period : float
        Simulated time between recorded trajectory frames, s (a multiple of ``period``).
    recovery_deadline : float or None
        The file's ``recovery_deadline``, s: how long after its entry (and, for tube keeping,
        after the start of each leg) a UAV may take to become conflict-free before the
        metrics count it as a violation. None: the documented default (docs/simulator.md).
    stall_window : float or None
        The file's ``stall_window``, s: a flying UAV that makes no progress along its route for
        this long is stalled (gridlock detection). None: the documented default.
    derived_params : frozenset of str
        The ``params`` fields the file left out, which ``ControlParams.for_scale`` filled in at
        the file's period; another period (:meth:`with_overrides`) derives them again, so a
        default gain always fits the period flown. Empty: every parameter is kept as given.
    """

    name: str
    file: str
    airspace: Airspace
    airspace_file: str
    params: ControlParams
    uavs: tuple[UAVSpec, ...]
    seed: int
    period: float = 0.05
    time_limit: float = 600.0
    r_d: float = float("inf")
    record_period: float = 0.1
    recovery_deadline: float | None = None
    stall_window: float | None = None
    derived_params: frozenset[str] = frozenset()

    @property
    def n_uav(self) -> int:
        """Number of UAVs N."""
        return len(self.uavs)

    @property
    def r_v(self) -> float:
        """r_v = max_i v_m,i / l_i, m (eq. rv)."""
        return max((u.v_max / u.l for u in self.uavs), default=0.0)

    def starts(self) -> NDArray[np.float64]:
        """``(N, 2) float``: every UAV's start, m."""
        return np.array([u.start for u in self.uavs], dtype=float).reshape(-1, 2)

    def _params_at(self, period: float) -> ControlParams:
        """``params`` with the derived parameters derived again for control period ``period``."""
        if not self.derived_params or not self.uavs:
            return self.params
        p = self.params
        fresh = ControlParams.for_scale(
            p.r_s,
            p.r_a,
            max(u.v_max for u in self.uavs),
            period=period,
            margin_share=p.margin_share,
        )
        return replace(p, **{name: getattr(fresh, name) for name in self.derived_params})

    def with_overrides(
        self,
        *,
        period: float | None = None,
        time_limit: float | None = None,
    ) -> Scenario:
        """A copy with another control period and/or time limit (the CLI's options).

        The record period is kept in simulated time, rounded to a whole number of periods.
        Parameters the file left to ``ControlParams.for_scale`` are derived again at the new
        period (the UAV barrier's default gain k2 depends on it); those it set are kept.

        Raises
        ------
        ParameterError
            A period or time limit that is not a finite number > 0, a period below
            ``MIN_PERIOD``, or a period too long for the discrete-time remedy
            (``utm.control.max_period``).
        """
        for name, value in (("period", period), ("time limit", time_limit)):
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ParameterError(f"the {name} must be a finite number > 0 s, got {value!r}")
        if period is not None and period < MIN_PERIOD:
            raise ParameterError(f"the period must be at least {MIN_PERIOD:g} s, got {period!r}")
        if period is not None:
            fastest = max(u.v_max for u in self.uavs)
            limit = max_period(self.params, fastest)
            if period >= limit:
                raise ParameterError(
                    f"control period {period:g} s is too long: UAVs at up to {fastest:g} m/s "
                    f"could close r_a - r_s in one step; need period < {limit:g} s"
                )
        new = self
        if period is not None:
            new = replace(new, period=float(period), params=self._params_at(float(period)))
        if time_limit is not None:
            new = replace(new, time_limit=float(time_limit))
        return new
