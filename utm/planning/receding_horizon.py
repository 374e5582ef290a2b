"""An optimisation-based multi-UAV planner: receding-horizon trajectory optimisation with SLSQP.

This is the baseline of the calculation-speed comparison (paper Section VI-A-2, specification §7):
the paper held its law against a Bezier-curve path optimiser; ours is a receding-horizon
optimisation over the same vehicle model (specification §5). At every control step each UAV's
velocity commands over the next H periods are chosen to maximise progress towards the finishing
line at the least control effort, subject to ``|v_c| <= v_max``, filtered separation
``>= 2 r_s`` from every other UAV over the whole horizon, and a lateral offset
``<= r_t - r_s``; only the first command is applied (see :mod:`utm.planning.horizon_problem`
for the formulation, and ``docs/calc-speed.md``).

Two couplings:

- ``"sequential"``: one small problem per UAV, in a fixed priority order; each keeps clear of
  the plans the UAVs before it made in this step and of the others' previous plans (shifted by
  one step). Each UAV's previous plan, shifted and ended with a stop, is feasible against all
  of those, so the problem never loses feasibility; a solve that fails to return a feasible
  point falls back to it.
- ``"centralised"``: one problem over every flying UAV at once.

Pairs and tube constraints that cannot become active within the horizon (too far apart given
the UAVs' maximum speeds) are left out exactly, so nothing is lost by the pruning.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize
from scipy.spatial import cKDTree

from utm.errors import ParameterError
from utm.planning.horizon_problem import (
    FloatArray,
    HorizonProblem,
    IntArray,
    constraints,
    constraints_jac,
    objective,
    objective_grad,
)

Coupling = Literal["sequential", "centralised"]
COUPLINGS: tuple[Coupling, ...] = ("sequential", "centralised")

# A solution whose scaled constraints are all above -FEASIBILITY_TOL is accepted (SLSQP ends
# a few 1e-7 outside active constraints). The margin on 2 r_s and on r_t - r_s is far larger
# than what that tolerance allows (1e-5 of D or of the half-width), so an accepted plan never
# brings a pair below 2 r_s nor a UAV beyond r_t - r_s.
FEASIBILITY_TOL = 1e-5

# A UAV whose first command makes less than this share of v_max progress along the tube is
# held back, and the planner also tries to pass on either side (RecedingHorizonPlanner._detour).
DETOUR_TRIGGER = 0.9
DETOUR_ANGLE = np.radians(30.0)


@dataclass(frozen=True, slots=True)
class PlannerParams:
    """Settings of the receding-horizon planner.

    Attributes
    ----------
    r_s : float
        Safety radius, m; plans keep filtered positions ``2 r_s + margin`` apart.
    period : float
        Control period h, s (the plan's step).
    horizon : int
        H, steps planned ahead (lookahead ``H h`` s).
    effort_weight : float
        rho, weight of the control effort against progress (dimensionless).
    margin : float
        Added to ``2 r_s`` in the separation constraint and taken from ``r_t - r_s`` in the
        tube constraint, m, to absorb the solver's tolerance (FEASIBILITY_TOL); > 0.
    coupling : {"sequential", "centralised"}
        One problem per UAV in priority order, or one over the whole fleet.
    max_iter : int
        SLSQP iteration limit per solve.
    ftol : float
        SLSQP's precision goal on the objective.
    """

    r_s: float
    period: float = 0.1
    horizon: int = 10
    effort_weight: float = 0.1
    margin: float = 0.01
    coupling: Coupling = "sequential"
    max_iter: int = 100
    ftol: float = 1e-6

    def __post_init__(self) -> None:
        problems = []
        for name in ("r_s", "period", "effort_weight", "ftol"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                problems.append(f"{name} must be a positive number, got {value!r}")
        if not (np.isfinite(self.margin) and self.margin > 0):
            problems.append(f"margin must be > 0, got {self.margin!r}")
        if self.horizon < 1:
            problems.append(f"horizon must be at least 1 step, got {self.horizon!r}")
        if self.max_iter < 1:
            problems.append(f"max_iter must be at least 1, got {self.max_iter!r}")
        if self.coupling not in COUPLINGS:
            problems.append(
                f"coupling must be one of {', '.join(COUPLINGS)}, got {self.coupling!r}"
            )
        if problems:
            raise ParameterError("; ".join(problems))


@dataclass(slots=True)
class PlannerStats:
    """What the solver did over a run.

    ``solves`` counts every SLSQP call (detour solves included), ``not_converged`` those that
    stopped without success, ``fallbacks`` the steps that kept the shifted previous plan,
    ``infeasible`` the steps where neither it nor the solution was feasible (never expected).
    """

    solves: int = 0
    iterations: int = 0
    not_converged: int = 0
    fallbacks: int = 0
    infeasible: int = 0
    detour_solves: int = 0

    def as_dict(self) -> dict[str, int]:
        """The counts as a plain dict (for JSON)."""
        return {
            "solves": self.solves,
            "iterations": self.iterations,
            "not_converged": self.not_converged,
            "fallbacks": self.fallbacks,
            "infeasible": self.infeasible,
            "detour_solves": self.detour_solves,
        }


@dataclass
class RecedingHorizonPlanner:
    """Receding-horizon planner for N UAVs in one tube; keeps each UAV's plan between steps.

    Parameters
    ----------
    params : PlannerParams
    n_uav : int
        N, the fleet size (rows of every array passed to :meth:`commands`).
    """

    params: PlannerParams
    n_uav: int
    plans: FloatArray = field(init=False)
    stats: PlannerStats = field(init=False, default_factory=PlannerStats)

    def __post_init__(self) -> None:
        # Zero commands (hover in place) are the first warm start: feasible for any separated
        # fleet inside the tube.
        self.plans = np.zeros((self.n_uav, self.params.horizon, 2))

    def commands(
        self,
        xi: FloatArray,
        v_max: FloatArray,
        flying: NDArray[np.bool_],
        p_t1: FloatArray,
        p_t2: FloatArray,
        r_t: float,
    ) -> FloatArray:
        """Velocity commands for this control step.

        Parameters
        ----------
        xi : (N, 2) float
            Filtered positions, eq. ``FilteredPosition``, m.
        v_max : (N,) float
            Maximum speeds, m/s.
        flying : (N,) bool
            UAVs still in the airspace; the others get zero commands and are ignored.
        p_t1, p_t2 : (2,) float
            Tube centreline start and end (the finishing line passes through p_t2), m.
        r_t : float
            Tube half-width, m.

        Returns
        -------
        v_c : (N, 2) float
            The first command of each flying UAV's new plan, m/s.
        """
        xi = np.asarray(xi, dtype=float)
        v_max = np.asarray(v_max, dtype=float)
        p_t1 = np.asarray(p_t1, dtype=float)
        axis = np.asarray(p_t2, dtype=float) - p_t1
        direction = axis / np.linalg.norm(axis)
        normal = np.array([-direction[1], direction[0]])
        rows = np.flatnonzero(flying)
        v_c = np.zeros_like(xi)
        if len(rows) == 0:
            return v_c
        # Shift each plan by one step and end it with a stop: the recursively feasible warm start.
        warm = np.concatenate([self.plans[:, 1:], np.zeros((self.n_uav, 1, 2))], axis=1)
        frame = _Frame(direction, normal, p_t1, r_t - self.params.r_s - self.params.margin)
        if self.params.coupling == "centralised":
            new = self._solve(xi[rows], v_max[rows], warm[rows], frame, None, None)
            self.plans[rows] = new
        else:
            self._sequential(xi, v_max, rows, warm, frame)
        # Accepted plans may exceed v_max by a relative 1e-5 (FEASIBILITY_TOL): saturate.
        first = self.plans[rows, 0]
        speed = np.linalg.norm(first, axis=1)
        scale = np.minimum(1.0, v_max[rows] / np.maximum(speed, 1e-300))
        v_c[rows] = first * scale[:, None]
        return v_c

    def _sequential(
        self,
        xi: FloatArray,
        v_max: FloatArray,
        rows: IntArray,
        warm: FloatArray,
        frame: _Frame,
    ) -> None:
        h = self.params.period
        paths = xi[:, None, :] + h * np.cumsum(warm, axis=1)
        reach = self._reach(v_max[rows])
        tree = cKDTree(xi[rows])
        near = tree.query_ball_point(xi[rows], r=reach)
        for k, i in enumerate(rows):
            others = rows[[j for j in near[k] if j != k]]
            new = self._solve(
                xi[i : i + 1], v_max[i : i + 1], warm[i : i + 1], frame, others, paths
            )
            self.plans[i] = new[0]
            paths[i] = xi[i] + h * np.cumsum(new[0], axis=0)

    def _reach(self, v_max: FloatArray) -> float:
        """Distance beyond which two UAVs cannot come within D of each other in the horizon."""
        p = self.params
        return 2 * p.r_s + p.margin + 2 * float(np.max(v_max)) * p.horizon * p.period

    def _solve(
        self,
        xi: FloatArray,
        v_max: FloatArray,
        warm: FloatArray,
        frame: _Frame,
        others: IntArray | None,
        paths: FloatArray | None,
    ) -> FloatArray:
        """One SLSQP solve for the M UAVs ``xi``; returns their accepted plans (M, H, 2)."""
        p = self.params
        M, H = len(xi), p.horizon
        if others is None or paths is None:
            pairs = np.array(sorted(cKDTree(xi).query_pairs(self._reach(v_max))), dtype=np.intp)
            own_pairs = pairs.reshape(-1, 2)
            fixed_pairs = np.zeros(0, dtype=np.intp)
            fixed_paths = np.zeros((0, H, 2))
        else:
            own_pairs = np.zeros((0, 2), dtype=np.intp)
            fixed_pairs = np.zeros(len(others), dtype=np.intp)
            fixed_paths = paths[others]
        lateral = np.abs((xi - frame.p_t1) @ frame.normal)
        tube_rows = np.flatnonzero(lateral + v_max * H * p.period >= frame.half_width)
        prob = HorizonProblem(
            xi0=xi,
            v_max=v_max,
            h=p.period,
            direction=frame.direction,
            normal=frame.normal,
            p_t1=frame.p_t1,
            half_width=frame.half_width,
            separation=2 * p.r_s + p.margin,
            own_pairs=own_pairs,
            fixed_pairs=fixed_pairs,
            fixed_paths=fixed_paths,
            tube_rows=tube_rows.astype(np.intp),
            effort_weight=p.effort_weight,
            horizon=H,
        )
        z0 = warm.reshape(-1)
        z, feasible = self._minimise(prob, z0)
        if not feasible:
            if _feasible(z0, prob):
                self.stats.fallbacks += 1
                z = z0
            else:
                self.stats.infeasible += 1
        return self._detour(prob, z.reshape(M, H, 2))

    def _minimise(self, prob: HorizonProblem, z0: FloatArray) -> tuple[FloatArray, bool]:
        """SLSQP from ``z0``; the point it returns and whether every constraint holds there."""
        result = minimize(
            objective,
            z0,
            args=(prob,),
            jac=objective_grad,
            method="SLSQP",
            constraints=[
                {"type": "ineq", "fun": constraints, "jac": constraints_jac, "args": (prob,)}
            ],
            options={"maxiter": self.params.max_iter, "ftol": self.params.ftol},
        )
        self.stats.solves += 1
        self.stats.iterations += int(result.get("nit", 0))
        if not result.success:
            self.stats.not_converged += 1
        z = np.asarray(result.x, dtype=float)
        return z, _feasible(z, prob)

    def _detour(self, prob: HorizonProblem, u: FloatArray) -> FloatArray:
        """Try passing on either side when a UAV is held back (commands ``u`` (M, H, 2)).

        Right behind a slower UAV the straight plan is a stationary point of the problem
        (the constraint's gradient points along the tube), so a local solver warm-started
        from it follows for ever. Two more solves, from full-speed commands turned
        DETOUR_ANGLE to the left and to the right for the held-back UAVs, find the way past;
        the feasible plan with the lowest objective is kept.
        """
        blocked = u[:, 0] @ prob.direction < DETOUR_TRIGGER * prob.v_max
        if not blocked.any():
            return u
        best, best_j = u, objective(u.reshape(-1), prob)
        for sign in (1.0, -1.0):
            angle = sign * DETOUR_ANGLE
            heading = np.cos(angle) * prob.direction + np.sin(angle) * prob.normal
            start = u.copy()
            start[blocked] = prob.v_max[blocked, None, None] * heading
            self.stats.detour_solves += 1
            z, feasible = self._minimise(prob, start.reshape(-1))
            if feasible and (j := objective(z, prob)) < best_j - 1e-12:
                best, best_j = z.reshape(u.shape), j
        return best


def _feasible(z: FloatArray, prob: HorizonProblem) -> bool:
    return bool(np.min(constraints(z, prob)) >= -FEASIBILITY_TOL)


@dataclass(frozen=True, slots=True)
class _Frame:
    """The tube as the optimisation sees it."""

    direction: FloatArray
    normal: FloatArray
    p_t1: FloatArray
    half_width: float
