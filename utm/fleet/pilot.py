"""The law's neighbours for M UAVs of one process, from the states it heard (vectorised).

A process of a fleet (a host flying M UAVs, ``agents/host.py``; M = 1 is an agent) knows
the others only from their state messages, its own UAVs' among them: it hears them back from
Zenoh like anyone else's. :func:`heard_pairs` picks, for each of its M UAVs, the neighbours
the law must see: xi within r_a + r_s once their reach is counted, position within r_d, never
its own state. :class:`OwnHistory` and :func:`aged_pairs` give the remedy what it may assume of
each aged neighbour (``utm.control.remedy.floor_from``). A one-UAV agent (``agents/agent.py``)
calls the same functions with M = 1. The commands are then
``utm.sim.step.commands(..., heard=...)``, the simulator's own step.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from utm.control import ControlParams
from utm.control.remedy import AgedPairs, floor_from

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


def heard_pairs(
    xi: FloatArray,
    p: FloatArray,
    xi_heard: FloatArray,
    reach: FloatArray,
    p_heard: FloatArray,
    self_row: IntArray,
    r_avoid: float,
    r_d: float,
) -> tuple[IntArray, IntArray]:
    """One-way pairs ``(owner, j)``: heard state j is a neighbour of own UAV ``owner``.

    Parameters
    ----------
    xi, p : (M, 2) float
        Own UAVs' filtered positions and positions now.
    xi_heard, reach, p_heard : (P, 2), (P,), (P, 2) float
        The states heard (``utm.fleet.neighbours.Heard``: xi moved on by the held command,
        how far the truth may be from it, the published position).
    self_row : (P,) int
        Own row each heard state is of (a UAV of this process heard back), -1 for others':
        no UAV is its own neighbour.
    r_avoid : float
        r_a + r_s, m.
    r_d : float
        Detection radius, m (inf: no limit).

    Returns
    -------
    owner, j : (E,) int
    """
    none = np.zeros(0, np.intp)
    if len(xi) == 0 or len(xi_heard) == 0:
        return none, none
    radius = r_avoid + float(np.max(reach))
    near = cKDTree(xi).sparse_distance_matrix(cKDTree(xi_heard), radius, output_type="ndarray")
    owner = near["i"].astype(np.intp)
    j = near["j"].astype(np.intp)
    r = r_avoid + reach[j]
    keep = (near["v"] <= r) & (self_row[j] != owner)
    if math.isfinite(r_d):
        keep &= np.sum((p_heard[j] - p[owner]) ** 2, axis=1) <= r_d * r_d
    return owner[keep], j[keep]


class OwnHistory:
    """Own UAVs' filtered positions at the last steps (for the gap floors of aged pairs).

    Parameters
    ----------
    m : int
        Own UAVs (rows).
    steps : int
        Steps kept (at least the neighbour time-out in periods, plus 2).
    """

    def __init__(self, m: int, steps: int) -> None:
        self._xi = np.zeros((steps, m, 2))
        self._k = np.full(steps, -1, dtype=np.int64)

    def keep(self, k: int, rows: IntArray, xi: FloatArray) -> None:
        """The filtered positions of own ``rows`` at step k."""
        slot = k % self._k.size
        if self._k[slot] != k:
            self._k[slot] = k
            self._xi[slot] = np.nan
        self._xi[slot, rows] = xi

    def at(self, k: IntArray, rows: IntArray) -> FloatArray:
        """``(E, 2)``: own ``rows[e]``'s xi at step ``k[e]`` (NaN where not kept)."""
        slot = k % self._k.size
        out = self._xi[slot, rows]
        out[self._k[slot] != k] = np.nan
        return out


def aged_pairs(
    k_now: int,
    period: float,
    xi_owner: FloatArray,
    owner: IntArray,
    xi_j: FloatArray,
    age: FloatArray,
    reach: FloatArray,
    history: OwnHistory,
    params: ControlParams,
) -> AgedPairs:
    """What the remedy may assume of each pair's neighbour (``remedy.AgedPairs``): its reach,
    and the gap floor from the owner's xi at the step the neighbour's state was last exact.

    Parameters
    ----------
    k_now : int
        This step.
    period : float
        Control period h, s.
    xi_owner : (E, 2) float
        Each pair's owner's xi now.
    owner : (E,) int
        Own row of each pair's owner.
    xi_j, age, reach : (E, 2), (E,), (E,) float
        The neighbour's xi as heard, the age of its state (s) and its reach (m).
    history : OwnHistory
    params : ControlParams
    """
    steps = np.rint(age / period).astype(np.int64)  # states are stamped on the step grid
    own = np.where((steps <= 1)[:, None], xi_owner, history.at(k_now - steps + 1, owner))
    return AgedPairs(reach, floor_from(own, xi_j, np.maximum(steps - 1, 0), params))
