"""The vehicle behind an agent: velocity command in, position and velocity out.

:class:`Vehicle` is the interface a real autopilot adapter implements (docs/agents.md,
"Vehicle interface"); :class:`SimulatedVehicle` is the one shipped, which integrates the model
of SPEC section 5 (eq. ``positionmodel_ab_con_i``) exactly with ``utm.control.vehicle.step``,
in scenario time.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from utm.control.vehicle import step
from utm.errors import ParameterError

Vec = NDArray[np.float64]


class Vehicle(Protocol):
    """What an agent needs from the vehicle it flies.

    Times are scenario time, s (the agent's clock); positions m in the airspace frame,
    velocities m/s. ``l`` is the gain of the vehicle's velocity loop (1/s), from which the agent
    forms the filtered position ``xi = p + v / l`` (eq. ``FilteredPosition``).
    """

    l: float  # noqa: E741 (the paper's l_i)

    def state(self, t: float) -> tuple[Vec, Vec]:
        """Position ``(2,)`` and velocity ``(2,)`` at time ``t`` (the latest measurement)."""
        ...

    def command(self, t: float, v_c: Vec) -> None:
        """Hold velocity command ``v_c`` ``(2,)`` from time ``t`` until the next command."""
        ...

    def land(self, t: float) -> None:
        """Stop where it is (command zero velocity, then land); called once, at the end."""
        ...


class SimulatedVehicle:
    """SPEC section 5: ``dp/dt = v, dv/dt = -l (v - v_c)``, v_c held between commands.

    The state is advanced exactly (zero-order hold) to whatever time it is asked about, so a
    late or missed control step is simulated as what it is: the previous command held longer.

    Parameters
    ----------
    p, v : (2,) float
        Position (m) and velocity (m/s) at time ``t0``.
    l : float
        Autopilot gain l (1/s), > 0.
    t0 : float
        Scenario time of ``p`` and ``v``, s.
    """

    def __init__(self, p: ArrayLike, v: ArrayLike, l: float, t0: float) -> None:  # noqa: E741
        if not (np.isfinite(l) and l > 0):
            raise ParameterError(f"l must be finite and > 0, got {l!r}")
        self.l = float(l)
        self._p = np.asarray(p, dtype=float).reshape(1, 2).copy()
        self._v = np.asarray(v, dtype=float).reshape(1, 2).copy()
        self._v_c = np.zeros((1, 2))
        self._t = float(t0)

    def _advance(self, t: float) -> None:
        if t > self._t:
            self._p, self._v = step(self._p, self._v, self._v_c, self.l, t - self._t)
            self._t = t

    def state(self, t: float) -> tuple[Vec, Vec]:
        """Position and velocity at ``t`` (never before the last time asked)."""
        self._advance(t)
        return self._p[0].copy(), self._v[0].copy()

    def command(self, t: float, v_c: Vec) -> None:
        """Hold ``v_c`` from ``t`` on."""
        self._advance(t)
        self._v_c = np.asarray(v_c, dtype=float).reshape(1, 2).copy()

    def land(self, t: float) -> None:
        """Command zero velocity from ``t``: the simulated UAV brakes and hovers."""
        self.command(t, np.zeros(2))
