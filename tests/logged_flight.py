"""A fleet log's states of one UAV flown as an agent flies it, for the report's tests.

The vehicle is the agents' own ``agents.vehicle.SimulatedVehicle`` with its command time-out
of one period: at each step it runs, the "agent" reads the vehicle, commands, and publishes
one state numbered one after the last; steps not in ``steps`` are skipped (nothing sent), and
states numbered in ``lost`` are published but missing from the log.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

import numpy as np

from agents.vehicle import SimulatedVehicle
from utm.control.vehicle import filtered_position
from utm.fleet.manager.recorder import StateRow

H = 0.05


def flight(
    uav: str,
    steps: Iterable[int],
    command: Callable[[int, np.ndarray], tuple[float, float]],
    *,
    p0: tuple[float, float],
    v0: tuple[float, float] = (0.0, 0.0),
    l: float = 5.0,  # noqa: E741
    v_max: float = 1.0,
    lost: Iterable[int] = (),
    leg: int = 0,
    tube: str = "CA",
) -> list[StateRow]:
    """The logged states of ``uav`` stepping at ``steps`` (step k at t = k H); ``command(k, p)``
    gives its command at step k from its position."""
    steps = list(steps)
    vehicle = SimulatedVehicle(p0, v0, l, steps[0] * H, hold=H)
    missing = set(lost)
    rows = []
    for seq, k in enumerate(steps):
        t = k * H
        p, v = vehicle.state(t)
        v_c = np.asarray(command(k, p), dtype=float)
        vehicle.command(t, v_c)
        xi = filtered_position(p, v, l)
        if seq in missing:
            continue
        row = (uav, seq, t, 0.0, 0.0, *p, *v, *xi, *v_c, l, v_max, leg, tube, "tube")
        rows.append(StateRow(*(float(x) if isinstance(x, np.floating) else x for x in row)))
    return rows
