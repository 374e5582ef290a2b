"""The calculation-speed sweep file (``scenarios/calc_speed.yaml``): read, check, resolve.

The format is documented in ``docs/calc-speed.md``. Every problem is reported at once, with
file, place (``sweep.r_s[2]``) and line, by :mod:`utm.yamlsource`; unknown keys are rejected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

from utm import yamlsource
from utm.control import ControlParams, max_period
from utm.control.params import least_detection_radius
from utm.errors import ScenarioError
from utm.planning.receding_horizon import COUPLINGS, Coupling

T = TypeVar("T")
_COUPLING: dict[str, Coupling] = {c: c for c in COUPLINGS}

TOP_REQUIRED = {"tube", "radii", "vehicle", "sweep", "planner"}
TOP_OPTIONAL = {
    "name",
    "seed",
    "trials",
    "control_period",
    "time_limit",
    "n_uav",
    "initial_clearance",
    "control",
    "quick",
}


@dataclass(frozen=True, slots=True)
class Sweep:
    """Which settings to run: N at a fixed r_s, and r_s at a fixed N.

    Attributes
    ----------
    n_uav : tuple of int
        Fleet sizes, each run at ``at_r_s``.
    r_s : tuple of float
        Safety radii (m), each run at ``at_n_uav``.
    at_n_uav : int
        Fleet size of the r_s sweep (default: the file's baseline ``n_uav``).
    at_r_s : float
        Safety radius of the N sweep, m (default: the baseline ``radii.r_s``).
    trials : int
        Random initial configurations per setting.
    """

    n_uav: tuple[int, ...]
    r_s: tuple[float, ...]
    at_n_uav: int
    at_r_s: float
    trials: int


@dataclass(frozen=True, slots=True)
class PlannerSpec:
    """Settings of the receding-horizon planner (see :class:`~utm.planning.PlannerParams`)."""

    horizon: int
    effort_weight: float
    margin: float
    max_iter: int
    ftol: float
    couplings: tuple[Coupling, ...]


@dataclass(frozen=True, slots=True)
class CalcSpeedConfig:
    """A resolved sweep definition; SI units.

    Attributes
    ----------
    name, file : str
    seed : int
        Every trial's initial configuration is drawn from ``(seed, N, r_s, trial)``.
    period : float
        Control period h of both methods, s.
    time_limit : float
        A trial stops here if UAV 1 has not passed, s.
    p_t1, p_t2 : tuple of float
        Tube centreline start and end, m.
    r_t : float
        Tube half-width, m.
    n_uav : int
        Baseline fleet size (the paper: 10).
    r_s, r_a, r_d : float
        Baseline safety radius, avoidance radius, detection radius, m.
    v_max : float
        Maximum speed of every UAV, m/s.
    l : float
        Autopilot gain of every UAV, 1/s.
    others_velocity : tuple of float
        Initial velocity of UAVs 2..N, m/s (UAV 1 starts at rest at p_t1).
    clearance : float
        Initial positions are more than ``2 r_s + clearance`` apart, m.
    gains : dict of str to float
        Overrides of the law's scale-aware default gains (k1, k2, k3).
    full, quick : Sweep
        The full comparison and the small one for CI (``--quick``).
    planner : PlannerSpec
    """

    name: str
    file: str
    seed: int
    period: float
    time_limit: float
    p_t1: tuple[float, float]
    p_t2: tuple[float, float]
    r_t: float
    n_uav: int
    r_s: float
    r_a: float
    r_d: float
    v_max: float
    l: float  # noqa: E741 (the paper's name)
    others_velocity: tuple[float, float]
    clearance: float
    gains: dict[str, float]
    full: Sweep
    quick: Sweep
    planner: PlannerSpec

    @property
    def r_v(self) -> float:
        """r_v = v_max / l, eq. ``rv``, m."""
        return self.v_max / self.l


def load_calc_speed(path: str | Path) -> CalcSpeedConfig:
    """Read and check a sweep file; raises ScenarioError listing every problem."""
    doc = yamlsource.read(path)
    top = doc.mapping(required=TOP_REQUIRED, optional=TOP_OPTIONAL)
    reader = _Reader(top)
    config = reader.build(str(path))
    doc.raise_if_problems(ScenarioError)
    assert config is not None  # no problems means every field was read
    return config


class _Reader:
    def __init__(self, top: yamlsource.Fields | None) -> None:
        self.top = top
        self.ok = top is not None

    def _float(
        self,
        fields: yamlsource.Fields | None,
        key: str,
        default: float | None = None,
        *,
        positive: bool = True,
        minimum: float | None = None,
    ) -> float | None:
        if fields is None:
            self.ok = False
            return None
        if key not in fields:
            if default is None:
                self.ok = False
            return default
        value = fields[key].as_float(positive=positive, minimum=minimum)
        if value is None:
            self.ok = False
        return value

    def _int(
        self, fields: yamlsource.Fields | None, key: str, default: int | None, minimum: int
    ) -> int | None:
        if fields is None:
            self.ok = False
            return None
        if key not in fields:
            if default is None:
                self.ok = False
            return default
        value = fields[key].as_int(minimum=minimum)
        if value is None:
            self.ok = False
        return value

    def _point(self, fields: yamlsource.Fields | None, key: str) -> tuple[float, float] | None:
        if fields is None or key not in fields:
            self.ok = False
            return None
        item = fields[key]
        values = item.as_list()
        if values is None:
            self.ok = False
            return None
        if len(values) != 2:
            item.problem(f"must be a point [x, y], got {len(values)} values")
            self.ok = False
            return None
        xy = [v.as_float() for v in values]
        if xy[0] is None or xy[1] is None:
            self.ok = False
            return None
        return (xy[0], xy[1])

    def _mapping(
        self, key: str, required: set[str], optional: set[str]
    ) -> yamlsource.Fields | None:
        if self.top is None or key not in self.top:
            self.ok = False
            return None
        fields = self.top[key].as_mapping(required=required, optional=optional)
        if fields is None:
            self.ok = False
        return fields

    def _sweep(
        self,
        fields: yamlsource.Fields | None,
        trials_default: int | None,
        n_default: int | None,
        r_s_default: float | None,
    ) -> Sweep | None:
        if fields is None:
            self.ok = False
            return None
        n_uav = [item.as_int(minimum=1) for item in self._items(fields, "n_uav")]
        r_s = [item.as_float(positive=True) for item in self._items(fields, "r_s")]
        if None in n_uav or None in r_s:
            self.ok = False
        trials = self._int(fields, "trials", trials_default, 1)
        at_n_uav = self._int(fields, "at_n_uav", n_default, 1)
        at_r_s = self._float(fields, "at_r_s", r_s_default)
        if not self.ok or trials is None or at_n_uav is None or at_r_s is None:
            return None
        return Sweep(
            n_uav=tuple(n for n in n_uav if n is not None),
            r_s=tuple(r for r in r_s if r is not None),
            at_n_uav=at_n_uav,
            at_r_s=at_r_s,
            trials=trials,
        )

    def _items(self, fields: yamlsource.Fields, key: str) -> list[yamlsource.Item]:
        items = fields[key].as_list() if key in fields else None
        if items is None:
            self.ok = False
            return []
        if not items:
            fields[key].problem("must list at least one value")
            self.ok = False
        return items

    def build(self, file: str) -> CalcSpeedConfig | None:
        top = self.top
        if top is None:
            return None
        name = top["name"].as_str() if "name" in top else Path(file).stem
        seed = self._int(top, "seed", 0, 0)
        trials = self._int(top, "trials", 10, 1)
        period = self._float(top, "control_period", 0.1)
        time_limit = self._float(top, "time_limit", 120.0)
        n_uav = self._int(top, "n_uav", 10, 1)
        clearance = self._float(top, "initial_clearance", 0.5, positive=False, minimum=0.0)

        tube = self._mapping("tube", {"start", "end", "half_width"}, set())
        p_t1, p_t2 = self._point(tube, "start"), self._point(tube, "end")
        r_t = self._float(tube, "half_width")
        if tube is not None and p_t1 is not None and p_t2 is not None and p_t1 == p_t2:
            tube["end"].problem("must differ from tube.start (the centreline has no direction)")
            self.ok = False

        radii = self._mapping("radii", {"r_s", "r_a", "r_d"}, set())
        r_s = self._float(radii, "r_s")
        r_a = self._float(radii, "r_a")
        r_d = self._float(radii, "r_d")

        vehicle = self._mapping("vehicle", {"v_max", "l"}, {"others_velocity"})
        v_max = self._float(vehicle, "v_max")
        l_gain = self._float(vehicle, "l")
        others_velocity: tuple[float, float] | None = (1.0, 0.0)
        if vehicle is not None and "others_velocity" in vehicle:
            others_velocity = self._point(vehicle, "others_velocity")

        gains: dict[str, float] = {}
        if "control" in top:
            control = top["control"].as_mapping(optional={"k1", "k2", "k3"})
            for key in ("k1", "k2", "k3"):
                if control is not None and key in control:
                    value = self._float(control, key)
                    if value is not None:
                        gains[key] = value

        sweep_keys = {"at_n_uav", "at_r_s"}
        full = self._sweep(self._mapping("sweep", {"n_uav", "r_s"}, sweep_keys), trials, n_uav, r_s)
        quick = full
        if "quick" in top:
            quick = self._sweep(
                self._mapping("quick", {"n_uav", "r_s"}, {*sweep_keys, "trials"}), 1, n_uav, r_s
            )

        planner_fields = self._mapping(
            "planner", {"horizon"}, {"effort_weight", "margin", "max_iter", "ftol", "couplings"}
        )
        horizon = self._int(planner_fields, "horizon", None, 1)
        effort = self._float(planner_fields, "effort_weight", 0.1)
        margin = self._float(planner_fields, "margin", 0.01)
        max_iter = self._int(planner_fields, "max_iter", 100, 1)
        ftol = self._float(planner_fields, "ftol", 1e-6)
        couplings: list[Coupling] = ["centralised", "sequential"]
        if planner_fields is not None and "couplings" in planner_fields:
            couplings = []
            listed = planner_fields["couplings"].as_list()
            if listed == []:
                planner_fields["couplings"].problem("must list at least one coupling")
            for item in listed or []:
                text = item.as_str()
                if text is None:
                    self.ok = False
                elif text not in COUPLINGS:
                    item.problem(
                        f"unknown coupling {text!r}; expected one of {', '.join(COUPLINGS)}"
                    )
                    self.ok = False
                elif text in couplings:
                    item.problem(f"coupling {text!r} is listed twice")
                    self.ok = False
                else:
                    couplings.append(_COUPLING[text])

        if radii is not None and r_a is not None and r_d is not None and v_max and l_gain:
            r_v = v_max / l_gain
            sweep_r_s = []
            for sweep in (full, quick):
                if sweep is not None:
                    sweep_r_s += [*sweep.r_s, sweep.at_r_s]
            for value in sorted({*sweep_r_s, *([r_s] if r_s else [])}):
                if r_a <= value:
                    radii["r_a"].problem(
                        f"must be > every r_s of the sweep, got r_a={r_a:g} <= r_s={value:g}"
                    )
                    self.ok = False
                elif period is not None and period >= max_period(
                    ControlParams.for_scale(r_s=value, r_a=r_a, v_max=v_max), v_max
                ):
                    where = top["control_period"] if "control_period" in top else radii["r_a"]
                    where.problem(
                        f"the control period {period:g} s must be < (r_a - r_s) / (2 v_max) = "
                        f"{(r_a - value) / (2 * v_max):g} s for the law's discrete-time safety "
                        f"(r_s={value:g})"
                    )
                    self.ok = False
                elif r_d < least_detection_radius(value, r_a, r_v):
                    radii["r_d"].problem(
                        "must be at least r_s + r_a + 2 r_v = "
                        f"{least_detection_radius(value, r_a, r_v):g} m "
                        f"(specification §1; r_s={value:g}, r_v = v_max / l = {r_v:g})"
                    )
                    self.ok = False
        if period is not None and time_limit is not None and time_limit < period:
            top["time_limit"].problem(f"must be at least one control period ({period:g} s)")
            self.ok = False
        if r_t is not None and r_s is not None and tube is not None and r_t <= math.sqrt(2) * r_s:
            tube["half_width"].problem(
                f"must leave room for UAVs beside each other (> r_s), got {r_t:g}"
            )
            self.ok = False

        if not self.ok:
            return None
        return CalcSpeedConfig(
            name=name or "calc_speed",
            file=file,
            seed=_got(seed),
            period=_got(period),
            time_limit=_got(time_limit),
            p_t1=_got(p_t1),
            p_t2=_got(p_t2),
            r_t=_got(r_t),
            n_uav=_got(n_uav),
            r_s=_got(r_s),
            r_a=_got(r_a),
            r_d=_got(r_d),
            v_max=_got(v_max),
            l=_got(l_gain),
            others_velocity=_got(others_velocity),
            clearance=_got(clearance),
            gains=gains,
            full=_got(full),
            quick=_got(quick),
            planner=PlannerSpec(
                horizon=_got(horizon),
                effort_weight=_got(effort),
                margin=_got(margin),
                max_iter=_got(max_iter),
                ftol=_got(ftol),
                couplings=tuple(couplings),
            ),
        )


def _got(value: T | None) -> T:
    """A value the checks above have read (they return None only after recording a problem)."""
    assert value is not None
    return value
