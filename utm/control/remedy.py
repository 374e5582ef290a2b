"""Discrete-time safety remedy for a control period h (specification §6, docs/control-law.md).

With the command held over a period, ``xi' = xi + v_c h`` exactly (specification §5). Each UAV
scales its own command down, keeping its direction, until

- towards every neighbour j with ``d_ij > 2 r_s``:
  ``h (v_c,i . u_ij)_+ <= gamma (d_ij - 2 r_s) / 2`` (u_ij the unit vector from xi_i to xi_j);
- outwards in its active tube while ``e_i < r - r_s``:
  ``h (v_c,i . n_i)_+ <= gamma (r - r_s - e_i)`` (n_i the unit lateral offset direction),

with gamma = ``params.margin_share`` < 1. If both UAVs of a pair obey their share, the pair's
filtered distance after the step is at least ``2 r_s + (1 - gamma)(d - 2 r_s) > 2 r_s``. A pair
or an edge already in conflict is not constrained, so the paper's escape (Remarks 3 and 4) is
untouched. Scaling by a positive factor keeps the law's direction, its equilibria and the sign
of dV/dt; for a safe configuration the factor is 1 once h is small enough, so the remedy
vanishes as h -> 0.

Aged neighbour states (loss, delay, a silent agent; docs/control-law.md, "Aged neighbour
states"). A one-way neighbour may come as :class:`AgedPairs`: its true filtered position lies
within ``reach`` rho_j of the xi_j given, and the true gap is at least ``floor`` (what the
remedy itself guarantees since the pair's last exactly known gap). The constraint towards it
becomes

  ``h |v_c,i| cos(max(0, phi_ij - theta_ij))_+ <= gamma max(d_ij - 2 r_s - rho_j, floor_j) / 2``,

phi_ij the angle between v_c,i and u_ij and ``theta_ij = arcsin(rho_j / d_ij)`` (pi if
rho_j >= d_ij), which implies the exact-state constraint on the true pair whatever the
neighbour did unseen: the true gap is at least the right-hand bracket, and the true direction
lies within theta_ij of u_ij, so the left side is the largest true approach. With rho = 0 and
floor <= the gap it is the constraint above.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from utm.control.geometry import dot, norm, unit
from utm.control.params import ControlParams
from utm.control.smooth import Array
from utm.control.tube import PairGeometry, lateral, scatter_min
from utm.control.vehicle import along_held_command
from utm.errors import ParameterError

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


def max_period(params: ControlParams, v_max: float) -> float:
    """Longest control period (s) for which UAVs that are not yet neighbours cannot conflict.

    Two UAVs farther apart than r_a + r_s close at most ``2 v_max h`` in one period, so they
    cannot reach 2 r_s before becoming neighbours if ``2 v_max h < r_a - r_s``.
    """
    return (params.r_a - params.r_s) / (2.0 * v_max)


def check_period(period: float, v_max: Array, half_width: Array, params: ControlParams) -> None:
    """Raise ParameterError unless the remedy's assumptions on h hold for these UAVs."""
    if not (np.isfinite(period) and period > 0):
        raise ParameterError(f"period must be a finite number > 0 s, got {period!r}")
    if v_max.size == 0:
        return
    fastest = float(np.max(v_max))
    if period >= max_period(params, fastest):
        raise ParameterError(
            f"period={period!r} s is too long for this airspace: UAVs at up to {fastest:g} m/s "
            f"could close r_a - r_s = {params.r_a - params.r_s:g} m in one step; "
            f"need period < {max_period(params, fastest):g} s"
        )
    if np.any(period * v_max >= half_width - params.r_s):
        raise ParameterError(
            f"period={period!r} s is too long: one step at v_max crosses a tube's safe half-width "
            f"r_t - r_s"
        )


@dataclass(frozen=True)
class AgedPairs:
    """What is known of each one-way pair's neighbour when its state is aged.

    Attributes
    ----------
    reach : (E,) float
        How far its true filtered position may be from the xi_j given, m (:func:`reach_of`).
    floor : (E,) float
        A lower bound of the true gap ``d - 2 r_s``, m (:func:`gap_floor`; 0: none).
    """

    reach: Array
    floor: Array

    @classmethod
    def exact(cls, n: int) -> AgedPairs:
        """n neighbours known exactly (junction wall points, fresh states)."""
        return cls(np.zeros(n), np.zeros(n))

    @classmethod
    def concat(cls, *parts: AgedPairs) -> AgedPairs:
        return cls(
            np.concatenate([p.reach for p in parts]), np.concatenate([p.floor for p in parts])
        )


def gap_floor(gap_then: ArrayLike, unseen_steps: ArrayLike, params: ControlParams) -> Array:
    """Lower bound of a pair's true gap ``unseen_steps`` periods after it was ``gap_then``.

    Each step the remedy lets each UAV of a pair close at most gamma / 2 of the true gap
    (both run it, and by induction both had valid bounds), so the gap shrinks by at most a
    factor (1 - gamma) per step. ``gap_then``: the exact gap when the neighbour's state was
    last exact (its xi moved on by its held command, and our own xi then), m; <= 0: no bound.
    """
    shrink = (1.0 - params.margin_share) ** np.asarray(unseen_steps, dtype=float)
    return np.maximum(np.asarray(gap_then, dtype=float), 0.0) * shrink


def floor_from(
    own_then: ArrayLike, xi_j: ArrayLike, unseen_steps: ArrayLike, params: ControlParams
) -> Array:
    """:func:`gap_floor` of each pair from our own xi at the step its neighbour's state was last
    exact (``own_then``, (E, 2), NaN rows where we no longer know it: no bound) and that
    neighbour's xi then (``xi_j``: its state moved on by its held command), m. Agents and hosts
    (``utm.fleet.uav.pilot.aged_pairs``) and ``utm sim`` with link faults (``utm.sim.link_faults``)
    all call it.
    """
    own = np.asarray(own_then, dtype=float).reshape(-1, 2)
    gap_then = np.linalg.norm(own - np.asarray(xi_j, dtype=float).reshape(-1, 2), axis=1)
    gap_then -= 2.0 * params.r_s
    return gap_floor(np.where(np.isfinite(gap_then), gap_then, 0.0), unseen_steps, params)


def reach_of(age: ArrayLike, v_max: ArrayLike, period: float) -> Array:
    """How far (m) a neighbour's filtered position may be from its last state moved on by its
    held command for ``min(age, h)``: it may have flown ``age - h`` s on commands we have not
    seen, at most v_max each (d(xi)/dt = v_c, |v_c| <= v_max; specification §5).

    Parameters
    ----------
    age : (E,) float
        Scenario time since each neighbour state's time stamp, s.
    v_max : (E,) float
        Each neighbour's maximum speed (its state's ``v_max``), m/s.
    period : float
        The neighbour's control period h, s: its command is held for h after the stamp.
    """
    unseen = np.maximum(np.asarray(age, dtype=float) - period, 0.0)
    return np.asarray(v_max, dtype=float) * unseen


def heard_now(
    xi: ArrayLike,
    v_c: ArrayLike,
    v_max: ArrayLike,
    age: ArrayLike,
    period: float,
    timeout: ArrayLike = np.inf,
) -> tuple[Array, Array]:
    """What a neighbour's state, ``age`` s old, says of where its filtered position is now:
    its xi moved on along its held command for one period (exact,
    ``utm.control.vehicle.along_held_command``) and how far the truth may be from that
    (:func:`reach_of`, at the larger of its ``v_max`` and its command's speed, growing until
    the neighbour time-out: a sender silent longer is hung and braked by its command time-out).

    The one prediction of late neighbours: ``NeighbourTable.heard`` (agents and hosts) and
    ``utm sim``'s aged links (``utm.sim.link_faults``).

    Parameters
    ----------
    xi, v_c : (E, 2) float
        The states' filtered positions (m) and commands (m/s).
    v_max, age : (E,) float
        The states' maximum speeds (m/s) and ages (s).
    period : float
        Control period h, s (inf: no period, reach 0).
    timeout : float or (E,) float
        Neighbour time-out, s: the age at which each sender is taken to be hung (a fleet's
        table gives each its own, the time-out after its last state arrived).

    Returns
    -------
    centre : (E, 2) float
    reach : (E,) float
    """
    v_c = np.asarray(v_c, dtype=float).reshape(-1, 2)
    centre = along_held_command(xi, v_c, np.asarray(age, dtype=float), period)
    return centre, heard_reach(v_c, v_max, age, period, timeout)


def heard_reach(
    v_c: ArrayLike, v_max: ArrayLike, age: ArrayLike, period: float, timeout: ArrayLike = np.inf
) -> Array:
    """The reach of :func:`heard_now` (same arguments): :func:`reach_of` at the larger of each
    state's ``v_max`` and its command's speed, for its age up to the time-out. At
    ``age = timeout`` it is the most a held state is given, which a fleet's table uses to let
    a silent neighbour go (``NeighbourTable``: where it may be once it turned silent).
    """
    v_c = np.asarray(v_c, dtype=float).reshape(-1, 2)
    fastest = np.maximum(np.asarray(v_max, dtype=float), norm(v_c))
    return reach_of(np.minimum(np.asarray(age, dtype=float), timeout), fastest, period)


def remedy_factor(
    v_c: ArrayLike,
    xi: ArrayLike,
    q1: ArrayLike,
    q2: ArrayLike,
    half_width: ArrayLike,
    pair_i: ArrayLike,
    xi_j: ArrayLike,
    params: ControlParams,
    period: float,
    aged: AgedPairs | None = None,
) -> Array:
    """Largest factor in [0, 1] per UAV with which ``factor * v_c`` meets every constraint.

    Parameters
    ----------
    v_c : (M, 2) float
        The law's commands.
    xi : (M, 2) float
    q1, q2 : (M, 2) float
        Each UAV's active tube (``areas.active_tube``).
    half_width : (M,) float
    pair_i : (P,) int
    xi_j : (P, 2) float
    period : float
        Control period h (s).
    aged : AgedPairs, optional
        (P,) each: what is known of each neighbour whose state is aged; None: every xi_j is
        exact.

    Returns
    -------
    (M,) float
    """
    xi = np.asarray(xi, dtype=float)
    none = np.zeros(0, dtype=np.intp)
    pairs = PairGeometry.of(
        xi, none, none, np.asarray(pair_i, dtype=np.intp), np.asarray(xi_j, float).reshape(-1, 2)
    )
    xi_t, e = lateral(xi, q1, q2)
    n_t = unit(xi_t)
    width = np.asarray(half_width, dtype=float)
    return factor_of(np.asarray(v_c, dtype=float), pairs, e, n_t, width, params, period, aged)


def factor_of(
    v_c: Array,
    pairs: PairGeometry,
    e: Array,
    n_t: Array,
    half_width: Array,
    params: ControlParams,
    period: float,
    aged: AgedPairs | None = None,
) -> Array:
    """:func:`remedy_factor` from the step's pair geometry and lateral state (computed once).

    ``e``, ``n_t``: each UAV's lateral offset from its active tube's centreline and its unit
    direction (``tube.TubeTerms``). ``aged``: one row per one-way pair (the pairs after the 2H
    mutual directions), or None.
    """
    gamma = params.margin_share
    factor = np.ones(v_c.shape[0])
    d = pairs.directed(pairs.d)
    gap = d - 2.0 * params.r_s
    safe = (gap > 0) & (d > 0)
    # h (v_c,i . u_ij), u_ij the unit vector from xi_i towards xi_j: minus the stored
    # neighbour-to-owner vector of each directed pair.
    step = period * -dot(v_c[pairs.owner], pairs.directed(pairs.u, -1.0))
    limit = 0.5 * gamma * gap
    if aged is not None:
        step, limit = _aged(v_c, pairs, step, limit, aged, params, period)
    # A limit <= 0 (an aged neighbour within its reach of 2 r_s) stops any approach: factor 0.
    bind = safe & (step > limit) & (step > 0)
    scatter_min(factor, pairs.owner[bind], np.maximum(limit[bind], 0.0) / step[bind])
    margin = half_width - params.r_s - e
    out = period * dot(v_c, n_t)
    limit_t = gamma * margin
    bind_t = (margin > 0) & (e > 0) & (out > limit_t)
    factor[bind_t] = np.minimum(factor[bind_t], limit_t[bind_t] / out[bind_t])
    return factor


def _aged(
    v_c: Array,
    pairs: PairGeometry,
    step: Array,
    limit: Array,
    aged: AgedPairs,
    params: ControlParams,
    period: float,
) -> tuple[Array, Array]:
    """The one-way pairs' ``step`` and ``limit`` for neighbours known only within their
    reach (module docstring): the gap is the larger of its two lower bounds, and the approach
    is the largest ``h v_c,i . u`` over every direction u to a point within reach of the one
    seen: those lie within ``theta = arcsin(rho / d)`` of it (pi if rho >= d), so it is
    ``h |v_c,i| cos(max(0, phi - theta))``, phi the angle between the command and the
    direction seen. A fresh state (rho = 0) keeps the exact constraint's step bit for bit."""
    first = 2 * pairs.n_mutual
    n = step.size - first
    reach = np.asarray(aged.reach, dtype=float)
    floor = np.asarray(aged.floor, dtype=float)
    if reach.shape != (n,) or floor.shape != (n,):
        raise ParameterError(
            f"aged pairs need one reach and floor per one-way pair ({n}), "
            f"got {reach.shape} and {floor.shape}"
        )
    if not np.all(np.isfinite(reach) & (reach >= 0) & np.isfinite(floor)):
        raise ParameterError("reach must be finite and >= 0, floor finite")
    step, limit = step.copy(), limit.copy()
    owner = pairs.owner[first:]
    d = pairs.d[pairs.n_mutual :]
    speed = np.sqrt(np.sum(v_c[owner] ** 2, axis=-1))
    seen = step[first:]
    cos_phi = np.divide(seen, period * speed, out=np.ones_like(seen), where=speed > 0)
    phi = np.arccos(np.clip(cos_phi, -1.0, 1.0))
    ratio = np.divide(reach, d, out=np.full_like(reach, np.inf), where=d > 0)
    theta = np.where(ratio < 1.0, np.arcsin(np.minimum(ratio, 1.0)), np.pi)
    cone = period * speed * np.cos(np.maximum(phi - theta, 0.0))
    step[first:] = np.where(reach > 0, np.maximum(cone, seen), seen)
    gap = d - 2.0 * params.r_s
    limit[first:] = 0.5 * params.margin_share * np.maximum(gap - reach, floor)
    return step, limit


class OwnHistory:
    """Own UAVs' filtered positions at the last steps (for the gap floors of aged pairs): a
    fleet process's rows (``utm.fleet.uav.pilot``) or ``utm sim``'s whole fleet with aged links
    (``utm.sim.link_faults``). A row not kept at a step (not flying then) is not known there.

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
    """What the remedy may assume of each pair's neighbour (:class:`AgedPairs`): its reach,
    and the gap floor (:func:`floor_from`) from the owner's xi at the step the neighbour's
    state was last exact (none where the owner's xi then is not known). The one rule of the
    fleet's pilot and of ``utm sim``'s aged links.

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
