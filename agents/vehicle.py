"""The vehicle behind an agent: velocity command in, position and velocity out.

:class:`Vehicle` is the interface a real autopilot adapter implements (docs/agents.md,
"Vehicle interface"); :class:`SimulatedVehicle` is the one shipped, which integrates the model
of specification §5 (eq. ``positionmodel_ab_con_i``) exactly with ``utm.control.vehicle.step``,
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
        """Hold velocity command ``v_c`` ``(2,)`` from time ``t`` until the next command, or
        until the vehicle's command time-out, after which it must brake (command zero).

        The time-out is what makes a missed control step safe: with v_c = 0 the filtered
        position stops (d(xi)/dt = v_c), instead of running on for several periods on a
        command the law computed for one.
        """
        ...

    def land(self, t: float) -> None:
        """Stop where it is (command zero velocity, then land); called once, at the end."""
        ...


class SimulatedVehicle:
    """specification §5: ``dp/dt = v, dv/dt = -l (v - v_c)``, v_c held between commands.

    The state is advanced exactly (zero-order hold) to whatever time it is asked about. A
    command is held for at most ``hold`` s, then replaced by zero (an autopilot's off-board
    command time-out), so a skipped control step freezes the filtered position instead of
    letting it run on.

    Parameters
    ----------
    p, v : (2,) float
        Position (m) and velocity (m/s) at time ``t0``.
    l : float
        Autopilot gain l (1/s), > 0.
    t0 : float
        Scenario time of ``p`` and ``v``, s.
    hold : float
        Command time-out, s (inf: hold a command until the next one). The agent sets it to
        its control period h.
    """

    def __init__(
        self,
        p: ArrayLike,
        v: ArrayLike,
        l: float,  # noqa: E741
        t0: float,
        hold: float = np.inf,
    ) -> None:
        if not (np.isfinite(l) and l > 0):
            raise ParameterError(f"l must be finite and > 0, got {l!r}")
        if not hold > 0:
            raise ParameterError(f"the command time-out must be > 0 s, got {hold!r}")
        self.l = float(l)
        self.hold = float(hold)
        self._t_command = float(t0)
        self._p = np.asarray(p, dtype=float).reshape(1, 2).copy()
        self._v = np.asarray(v, dtype=float).reshape(1, 2).copy()
        self._v_c = np.zeros((1, 2))
        self._t = float(t0)

    def _advance(self, t: float) -> None:
        expiry = self._t_command + self.hold
        if expiry < t - 1e-9 and np.any(self._v_c):
            if self._t < expiry:
                self._p, self._v = step(self._p, self._v, self._v_c, self.l, expiry - self._t)
                self._t = expiry
            # Also when last asked exactly at the time-out: the command is over from then on.
            self._v_c = np.zeros((1, 2))
        if t > self._t:
            self._p, self._v = step(self._p, self._v, self._v_c, self.l, t - self._t)
            self._t = t

    def state(self, t: float) -> tuple[Vec, Vec]:
        """Position and velocity at ``t`` (never before the last time asked)."""
        self._advance(t)
        return self._p[0].copy(), self._v[0].copy()

    def command(self, t: float, v_c: Vec) -> None:
        """Hold ``v_c`` from ``t`` on (for at most ``hold`` s)."""
        self._advance(t)
        self._v_c = np.asarray(v_c, dtype=float).reshape(1, 2).copy()
        self._t_command = max(t, self._t)

    def land(self, t: float) -> None:
        """Command zero velocity from ``t``: the simulated UAV brakes and hovers."""
        self.command(t, np.zeros(2))
