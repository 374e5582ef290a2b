"""Discrete-time safety remedy for a control period h (SPEC section 6, docs/control-law.md).

With the command held over a period, ``xi' = xi + v_c h`` exactly (SPEC section 5). Each UAV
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
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from utm.control.geometry import dot, unit
from utm.control.params import ControlParams
from utm.control.smooth import Array
from utm.control.tube import PairGeometry, lateral, scatter_min
from utm.errors import ParameterError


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
) -> Array:
    """Largest factor in (0, 1] per UAV with which ``factor * v_c`` meets every constraint.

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
    return factor_of(np.asarray(v_c, dtype=float), pairs, e, n_t, width, params, period)


def factor_of(
    v_c: Array,
    pairs: PairGeometry,
    e: Array,
    n_t: Array,
    half_width: Array,
    params: ControlParams,
    period: float,
) -> Array:
    """:func:`remedy_factor` from the step's pair geometry and lateral state (computed once).

    ``e``, ``n_t``: each UAV's lateral offset from its active tube's centreline and its unit
    direction (``tube.TubeTerms``).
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
    bind = safe & (step > limit)
    scatter_min(factor, pairs.owner[bind], limit[bind] / step[bind])
    margin = half_width - params.r_s - e
    out = period * dot(v_c, n_t)
    limit_t = gamma * margin
    bind_t = (margin > 0) & (e > 0) & (out > limit_t)
    factor[bind_t] = np.minimum(factor[bind_t], limit_t[bind_t] / out[bind_t])
    return factor
