"""One receding-horizon trajectory optimisation: objective, constraints and their Jacobians.

The decision variables are the velocity commands ``u`` of M "own" UAVs over a horizon of H
control periods h. Because the filtered position integrates the command exactly under a
zero-order hold (specification §5, ``xi' = xi + v_c h``), the predicted filtered positions are
linear in ``u``::

    X[i, k] = xi0[i] + h * sum_{m <= k} u[i, m]          k = 0 .. H-1 (times t + h .. t + H h)

so every constraint below is exact for the vehicle model, with no linearisation of dynamics.

Objective (to minimise), normalised by M H::

    J(u) = sum_{i, m} [ -w_m (d . u[i, m]) / v_i  +  rho |u[i, m]|^2 / v_i^2 ],  w_m = (H - m) / H

The first term is minus the progress of the predicted positions towards the finishing line
(``sum_k d . X[i, k]`` counts ``u[i, m]`` H - m times), the second the control effort.

Constraints (SLSQP's convention ``g(u) >= 0``), each scaled to be dimensionless:

- speed: ``1 - |u[i, m]|^2 / v_i^2 >= 0``;
- separation on filtered positions, for each listed pair and step:
  ``(|X[a, k] - X[b, k]|^2 - D^2) / D^2 >= 0`` with ``D = 2 r_s + margin``, where b is another
  own UAV or a fixed (already planned) trajectory ``Y[f, k]``;
- tube keeping: ``w -/+ n . (X[i, k] - p_t1) >= 0`` (scaled by w) for the listed UAVs, n the
  tube's unit normal, w the allowed lateral offset (the planner uses ``r_t - r_s - margin``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


@dataclass(frozen=True, slots=True)
class HorizonProblem:
    """The data of one optimisation over the horizon.

    Attributes
    ----------
    xi0 : (M, 2) float
        Current filtered positions of the own UAVs, m.
    v_max : (M,) float
        Their maximum speeds, m/s.
    h : float
        Control period, s.
    direction, normal : (2,) float
        Unit vectors along the tube centreline (towards the finishing line) and to its left.
    p_t1 : (2,) float
        Centreline start, m.
    half_width : float
        Allowed lateral offset w of the filtered position, m.
    separation : float
        Required filtered separation ``D = 2 r_s + margin``, m.
    own_pairs : (P, 2) int
        Pairs (a, b), a < b, of own UAVs to keep apart.
    fixed_pairs : (Q,) int
        Own UAV of each own-versus-fixed pair.
    fixed_paths : (Q, H, 2) float
        The fixed trajectory each of those pairs keeps apart from, m.
    tube_rows : (T,) int
        Own UAVs whose tube constraints are listed.
    effort_weight : float
        rho, the weight of the control effort.
    horizon : int
        H, the number of steps planned.
    """

    xi0: FloatArray
    v_max: FloatArray
    h: float
    direction: FloatArray
    normal: FloatArray
    p_t1: FloatArray
    half_width: float
    separation: float
    own_pairs: IntArray
    fixed_pairs: IntArray
    fixed_paths: FloatArray
    tube_rows: IntArray
    effort_weight: float
    horizon: int

    @property
    def n_uav(self) -> int:
        """M, the number of own UAVs."""
        return int(self.xi0.shape[0])

    def unpack(self, z: FloatArray) -> FloatArray:
        """The flat variable vector ``z`` (2 M H,) as commands ``u`` (M, H, 2)."""
        return z.reshape(self.n_uav, self.horizon, 2)

    def positions(self, u: FloatArray) -> FloatArray:
        """Predicted filtered positions ``X`` (M, H, 2) for commands ``u`` (M, H, 2)."""
        return self.xi0[:, None, :] + self.h * np.cumsum(u, axis=1)


def _weights(horizon: int) -> FloatArray:
    return (horizon - np.arange(horizon, dtype=float)) / horizon


def objective(z: FloatArray, prob: HorizonProblem) -> float:
    """J(u), progress plus effort, normalised by M H (see the module docstring)."""
    u = prob.unpack(z)
    horizon = prob.horizon
    v = prob.v_max[:, None]
    progress = (u @ prob.direction) * _weights(horizon)[None, :] / v
    effort = np.einsum("imc,imc->im", u, u) / v**2
    return float(np.sum(-progress + prob.effort_weight * effort) / (prob.n_uav * horizon))


def objective_grad(z: FloatArray, prob: HorizonProblem) -> FloatArray:
    """dJ/dz, (2 M H,)."""
    u = prob.unpack(z)
    horizon = prob.horizon
    v = prob.v_max[:, None, None]
    g = (
        -_weights(horizon)[None, :, None] * prob.direction[None, None, :] / v
        + 2.0 * prob.effort_weight * u / v**2
    )
    return g.reshape(-1) / (prob.n_uav * horizon)


def constraints(z: FloatArray, prob: HorizonProblem) -> FloatArray:
    """Every inequality constraint value g(z) >= 0, stacked: speed, own pairs, fixed pairs, tube."""
    u = prob.unpack(z)
    X = prob.positions(u)
    D2 = prob.separation**2
    speed = 1.0 - np.einsum("imc,imc->im", u, u) / prob.v_max[:, None] ** 2
    parts = [speed.reshape(-1)]
    if len(prob.own_pairs):
        delta = X[prob.own_pairs[:, 0]] - X[prob.own_pairs[:, 1]]
        parts.append((np.einsum("pkc,pkc->pk", delta, delta) / D2 - 1.0).reshape(-1))
    if len(prob.fixed_pairs):
        delta = X[prob.fixed_pairs] - prob.fixed_paths
        parts.append((np.einsum("pkc,pkc->pk", delta, delta) / D2 - 1.0).reshape(-1))
    if len(prob.tube_rows):
        e = (X[prob.tube_rows] - prob.p_t1) @ prob.normal / prob.half_width
        parts.append(np.concatenate([1.0 - e, 1.0 + e], axis=1).reshape(-1))
    return np.concatenate(parts)


def constraints_jac(z: FloatArray, prob: HorizonProblem) -> FloatArray:
    """dg/dz, (n_constraints, 2 M H), dense as SLSQP wants it, rows in the order of g."""
    M, H = prob.n_uav, prob.horizon
    u = prob.unpack(z)
    X = prob.positions(u)
    D2 = prob.separation**2
    # dX[k]/du[m] = h I for m <= k: a lower-triangular step mask.
    tri = np.tri(H, dtype=float)
    blocks: list[FloatArray] = []

    speed = np.zeros((M, H, M, H, 2))
    i, m = np.meshgrid(np.arange(M), np.arange(H), indexing="ij")
    speed[i, m, i, m, :] = -2.0 * u / prob.v_max[:, None, None] ** 2
    blocks.append(speed.reshape(M * H, M * H * 2))

    if len(prob.own_pairs):
        a, b = prob.own_pairs[:, 0], prob.own_pairs[:, 1]
        P = len(a)
        delta = X[a] - X[b]
        grad = (2.0 * prob.h / D2) * delta[:, :, None, :] * tri[None, :, :, None]
        block = np.zeros((P, H, M, H, 2))
        rows = np.arange(P)
        block[rows, :, a] = grad
        block[rows, :, b] = -grad
        blocks.append(block.reshape(P * H, M * H * 2))

    if len(prob.fixed_pairs):
        a = prob.fixed_pairs
        Q = len(a)
        delta = X[a] - prob.fixed_paths
        block = np.zeros((Q, H, M, H, 2))
        block[np.arange(Q), :, a] = (
            (2.0 * prob.h / D2) * delta[:, :, None, :] * tri[None, :, :, None]
        )
        blocks.append(block.reshape(Q * H, M * H * 2))

    if len(prob.tube_rows):
        rows_t = prob.tube_rows
        T = len(rows_t)
        de = (prob.h / prob.half_width) * tri[None, :, :, None] * prob.normal[None, None, None, :]
        block = np.zeros((T, 2, H, M, H, 2))
        block[np.arange(T), 0, :, rows_t] = -de
        block[np.arange(T), 1, :, rows_t] = de
        blocks.append(block.reshape(T * 2 * H, M * H * 2))

    return np.concatenate(blocks, axis=0)
