"""Vehicle model, eq. ``positionmodel_ab_con_i``, stepped exactly (specification §5)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from utm.control.smooth import Array
from utm.errors import ParameterError


def filtered_position(p: ArrayLike, v: ArrayLike, l: ArrayLike) -> Array:  # noqa: E741
    """The filtered position ``xi = p + v / l`` (eq. ``FilteredPosition``), the point the law
    steers and every state carries.

    Parameters
    ----------
    p, v : (2,) or (M, 2) float
        Positions (m) and velocities (m/s).
    l : float or (M,) float
        Autopilot gains l_i (1/s), one per row of ``p``.
    """
    p = np.asarray(p, dtype=float)
    gain = np.asarray(l, dtype=float)
    return p + np.asarray(v, dtype=float) / (gain[:, None] if gain.ndim == 1 else gain)


def along_held_command(
    xi: ArrayLike, v_c: ArrayLike, age: ArrayLike, held_for: ArrayLike = math.inf
) -> Array:
    """A state's filtered position ``age`` s after its stamp, moved on along the command it
    carries: ``xi + v_c min(max(age, 0), held_for)`` (d(xi)/dt = v_c exactly while v_c is held,
    eq. ``positionmodel_ab_con_i``).

    The one prediction of xi along a held command: the neighbour table and ``utm sim``'s
    aged links (held one period, ``held_for = h``: after it the sender flies commands not
    seen, ``utm.control.remedy.heard_now``), the manager's conflict check and the fleet log's
    frames all call it.

    Parameters
    ----------
    xi, v_c : (2,) or (M, 2) float
        The state's filtered position (m) and command (m/s).
    age : float or (M,) float
        Time since the state's stamp, s (negative: none yet).
    held_for : float or (M,) float
        How long the command is known to be held, s (inf: flown on for the whole age).
    """
    held = np.minimum(np.maximum(np.asarray(age, dtype=float), 0.0), held_for)
    v_c = np.asarray(v_c, dtype=float)
    return np.asarray(xi, dtype=float) + v_c * (held[..., None] if held.ndim else held)


def step(
    p: ArrayLike,
    v: ArrayLike,
    v_c: ArrayLike,
    l: ArrayLike,  # noqa: E741 (the paper's l_i)
    h: ArrayLike,
) -> tuple[Array, Array]:
    """Advance ``dp/dt = v, dv/dt = -l (v - v_c)`` by h with v_c held (zero-order hold).

    With ``a = exp(-l h)``: ``v' = v_c + (v - v_c) a`` and
    ``p' = p + v_c h + (v - v_c)(1 - a) / l``, so the filtered position ``xi = p + v / l``
    moves by exactly ``v_c h``.

    Parameters
    ----------
    p, v, v_c : (M, 2) float
        Positions (m), velocities and commands (m/s).
    l : float or (M,) float
        Autopilot gains l_i (1/s), > 0.
    h : float or (M,) float
        Step (s), > 0: one for all rows, or one per row (the fleet report replays each
        UAV's frames between two logged states, each at its own age).

    Returns
    -------
    p, v : (M, 2) float
    """
    dt = np.asarray(h, dtype=float)
    if not np.all(np.isfinite(dt) & (dt > 0)):
        raise ParameterError(f"h must be a finite number > 0 s, got {h!r}")
    if dt.ndim == 1:
        dt = dt[:, None]
    p = np.asarray(p, dtype=float)
    v = np.asarray(v, dtype=float)
    v_c = np.asarray(v_c, dtype=float)
    gain = np.asarray(l, dtype=float)
    if not np.all(np.isfinite(gain) & (gain > 0)):
        raise ParameterError(f"l must be finite and > 0, got {gain}")
    if gain.ndim == 1:
        gain = gain[:, None]
    decay = np.exp(-gain * dt)
    lag = v - v_c
    # -expm1 keeps (1 - a) / l accurate when l h is small.
    return p + v_c * dt + lag * (-np.expm1(-gain * dt)) / gain, v_c + lag * decay
