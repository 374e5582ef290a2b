"""One control step of the flying UAVs: neighbours, the law, the vehicles (no bookkeeping)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import NDArray

from utm.control import ControlParams, fleet_commands
from utm.control.remedy import AgedPairs
from utm.control.vehicle import filtered_position
from utm.control.vehicle import step as vehicle_step
from utm.sim.neighbour_pairs import mutual_pairs

FloatArray = NDArray[np.float64]

Law = Literal["remedied", "printed"]
"""``remedied``: the law with the discrete-time remedy for the control period (specification §6);
``printed``: the paper's law as printed, which is safe only in continuous time."""
LAWS: tuple[Law, ...] = ("remedied", "printed")

HeardPairs = tuple[NDArray[np.intp], FloatArray, AgedPairs]
"""``(pair_i, xi_j, aged)``: one-way neighbour pairs from states heard in messages (a host or
an agent, ``utm.fleet.uav.pilot.heard_pairs``), instead of the mutual pairs among the M rows."""


def commands(
    p: FloatArray,
    v: FloatArray,
    l: FloatArray,  # noqa: E741 (the paper's l_i)
    v_max: FloatArray,
    p_t1: FloatArray,
    p_t2: FloatArray,
    r_t: FloatArray,
    params: ControlParams,
    r_d: float,
    period: float | None,
    walls: tuple[NDArray[np.intp], FloatArray] | None = None,
    heard: HeardPairs | None = None,
) -> tuple[FloatArray, NDArray[np.int_]]:
    """Velocity commands of M flying UAVs, each in the frame of its current leg.

    Parameters
    ----------
    p, v : (M, 2) float
        Positions (m) and velocities (m/s).
    l, v_max : (M,) float
        Autopilot gains (1/s) and maximum speeds on the current leg (m/s).
    p_t1, p_t2 : (M, 2) float
        Current legs' centreline ends, m.
    r_t : (M,) float
        Current legs' half-widths, m.
    params : ControlParams
    r_d : float
        Detection radius, m (inf: no limit).
    period : float or None
        Control period h for the discrete-time remedy; None for the paper's law as printed.
    walls : (pair_i, xi_j), optional
        Extra neighbour pairs: the junction rule's wall points (``utm.sim.junction_rule``),
        each a virtual UAV on a stop line that holds its row's UAV before it.
    heard : (pair_i, xi_j, aged), optional
        The neighbours as heard from messages (:data:`HeardPairs`): a process flying M UAVs
        of a fleet (``agents/host.py``) knows its neighbours only from their states, its own
        UAVs' among them, so the pairs among the M rows are not searched. None (``utm sim``):
        the M rows are the whole fleet, every state exact.

    Returns
    -------
    v_c : (M, 2) float
    area : (M,) int
    """
    xi = filtered_position(p, v, l)
    if heard is not None:
        owner, near, aged = heard
        if walls is not None:  # fixed points, known exactly
            owner = np.concatenate([owner, walls[0]])
            near = np.concatenate([near, walls[1]])
            aged = AgedPairs.concat(aged, AgedPairs.exact(walls[0].size))
        return fleet_commands(
            xi, v_max, p_t1, p_t2, r_t, owner, near, params, period=period, aged=aged
        )
    a, b = mutual_pairs(xi, p, params.r_a + params.r_s, r_d)
    pair_i, xi_j = walls if walls is not None else (np.zeros(0, np.intp), np.zeros((0, 2)))
    return fleet_commands(
        xi, v_max, p_t1, p_t2, r_t, pair_i, xi_j, params, period=period, mutual=(a, b)
    )


def control_step(
    p: FloatArray,
    v: FloatArray,
    l: FloatArray,  # noqa: E741 (the paper's l_i)
    v_max: FloatArray,
    p_t1: FloatArray,
    p_t2: FloatArray,
    r_t: FloatArray,
    params: ControlParams,
    r_d: float,
    h: float,
    *,
    law: Law = "remedied",
    walls: tuple[NDArray[np.intp], FloatArray] | None = None,
) -> tuple[FloatArray, FloatArray, NDArray[np.int_]]:
    """:func:`commands` (with the remedy for period ``h`` unless ``law`` is ``printed``), then
    the exact vehicle step over ``h``.

    Parameters
    ----------
    p, v, l, v_max, p_t1, p_t2, r_t, params, r_d
        As for :func:`commands`.
    h : float
        Control period, s.
    law : {"remedied", "printed"}
        With or without the discrete-time remedy (:data:`Law`).
    walls : (pair_i, xi_j), optional
        The junction rule's wall points, as for :func:`commands`.

    Returns
    -------
    p, v : (M, 2) float
        State after h.
    area : (M,) int
        Area of each UAV when its command was computed.
    """
    period = h if law == "remedied" else None
    v_c, area = commands(p, v, l, v_max, p_t1, p_t2, r_t, params, r_d, period, walls)
    p_new, v_new = vehicle_step(p, v, v_c, l, h)
    return p_new, v_new, area
