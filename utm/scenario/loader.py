"""Read and validate a scenario YAML file (format: docs/scenario-format.md).

Every problem is collected with its file, place and line and raised at once as a
:class:`~utm.errors.ScenarioError`; the airspace's own problems are passed on as they are.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import yaml
from numpy.typing import NDArray

from utm import yamlsource
from utm.airspace import Airspace, Tube, load_airspace
from utm.airspace.loader import MAX_COORDINATE, bounded_number
from utm.control import ControlParams, max_period
from utm.control.params import DEFAULT_MARGIN_SHARE, least_detection_radius
from utm.errors import AirspaceError, NoRouteError, ParameterError, ScenarioError, UnknownNameError
from utm.routing import route as find_route
from utm.scenario.model import MIN_PERIOD, Scenario, UAVSpec
from utm.scenario.placement import (
    MAX_ROUNDS,
    Reject,
    StartRegion,
    arrival_zone,
    arrives_at_start,
    capacity,
    draw_starts,
    loop_first,
    loop_route,
)
from utm.yamlsource import Document, Fields, Item

TOP_REQUIRED = {"airspace", "control", "vehicle", "uavs", "time_limit"}
TOP_OPTIONAL = {
    "name", "description", "seed", "period", "r_d", "record_rate_hz", "record_every",
    "recovery_deadline", "stall_window",
}  # fmt: skip
CONTROL_KEYS = {f.name for f in dataclasses.fields(ControlParams)}
UAV_KEYS = {"name", "count", "start", "velocity", "v_max", "l", "route", "departure"}
REGION_KEYS = {"x", "y", "around_tubes", "min_spacing", "edge_clearance"}
DEFAULT_RECORD_RATE_HZ = 10.0
CONTROL_LENGTHS = {"r_s", "r_a", "r_b", "r_sr", "r_rt", "eps_t", "eps_0"}
MAX_GAIN = 1.0e100
"""Largest magnitude of a control parameter that is not a length (k1, k2, k3, eps_m...)."""
MAX_COUNT = 10_000_000
"""Largest ``count`` of a group (more would not fit in memory long before any region)."""
MIN_SPACING = 1.0e-3
"""Smallest ``min_spacing`` of a region, m (below it the packing bound underflows)."""


def load_scenario(path: str | Path, *, seed: int | None = None) -> Scenario:
    """Load the scenario file at ``path``.

    Parameters
    ----------
    path : str or Path
    seed : int, optional
        Use this seed instead of the file's ``seed`` (another fair trial of the same file).

    Raises
    ------
    ScenarioError
        Every problem of the file, each with file, place and line.
    AirspaceError
        Problems of the airspace file it names.
    """
    doc = yamlsource.read(path)
    top = doc.mapping(required=TOP_REQUIRED, optional=TOP_OPTIONAL)
    if top is None:
        doc.raise_if_problems(ScenarioError)
        raise AssertionError("unreachable: a missing mapping is always a problem")
    reader = _Reader(doc, top, Path(path), seed)
    scenario = reader.scenario()
    doc.raise_if_problems(ScenarioError)
    assert scenario is not None
    return scenario


@dataclasses.dataclass(frozen=True)
class _FirstTubes:
    """The first tube of a UAV entry's route, as a function of where the UAV starts."""

    tubes: Callable[[NDArray[np.float64]], Tube | list[Tube]]
    fixed: Tube | None  # the same for every start (a route that is not a loop)


class _Reader:
    """One pass over a scenario document, recording problems in ``doc``."""

    def __init__(self, doc: Document, top: Fields, path: Path, seed: int | None) -> None:
        self.doc = doc
        self.top = top
        self.path = path
        self.seed_override = seed
        self.bad_defaults: set[str] = set()
        self.eps_0: float | None = None  # the arrival tolerance, known before the UAVs
        self.derived: frozenset[str] = frozenset()  # parameters for_scale gave, not the file
        # Each origin-destination route found once per file (weight too): every UAV's is read
        # twice (its first tube places its start), and a city's UAVs share pairs; a file of
        # 1,000 took 2,000 Dijkstra searches, seconds in every process of a fleet run.
        self._od_routes: dict[tuple[str, str, str], tuple[str, ...] | Exception] = {}

    def scenario(self) -> Scenario | None:
        top = self.top
        name = top["name"].as_str() if "name" in top else self.path.stem
        if "description" in top:
            top["description"].as_str()
        seed = self.seed_override
        if seed is None:
            seed = top["seed"].as_int(minimum=0) if "seed" in top else 0
        period = top["period"].as_float(minimum=MIN_PERIOD) if "period" in top else 0.05
        if not set(top) >= TOP_REQUIRED:
            return None  # each missing key is already a problem; the rest depends on them
        time_limit = top["time_limit"].as_float(positive=True)
        recovery_deadline, stall_window = (
            top[key].as_float(positive=True) if key in top else None
            for key in ("recovery_deadline", "stall_window")
        )
        airspace, airspace_file = self._airspace(top["airspace"])
        vehicle = self._vehicle(top["vehicle"])
        self.eps_0 = self._arrival_tolerance(top["control"])
        rng = np.random.default_rng(seed if seed is not None else 0)
        uavs = self._uavs(top["uavs"], airspace, vehicle, rng)
        params = self._params(top["control"], uavs, period)
        if params is not None and uavs and airspace is not None:
            params = self._wide_enough(top["control"], params, uavs, airspace)
        record_period = self._record_period(period)
        r_d = self._r_d(params, uavs)
        if params is not None and uavs and period is not None:
            limit = max_period(params, max(u.v_max for u in uavs))
            if period >= limit:
                top.get("period", top.item).problem(
                    f"control period {period:g} s is too long: UAVs at up to "
                    f"{max(u.v_max for u in uavs):g} m/s could close r_a - r_s in one step; "
                    f"need period < {limit:g} s"
                )
                return None
        if None in (name, seed, period, time_limit, airspace, params, record_period, r_d):
            return None
        if uavs is None or self.doc.problems:
            return None
        assert airspace is not None and params is not None
        return Scenario(
            name=str(name),
            file=str(self.path),
            airspace=airspace,
            airspace_file=airspace_file,
            params=params,
            uavs=tuple(uavs),
            seed=int(seed),  # type: ignore[arg-type]
            period=float(period),  # type: ignore[arg-type]
            time_limit=float(time_limit),  # type: ignore[arg-type]
            r_d=float(r_d),  # type: ignore[arg-type]
            record_period=float(record_period),  # type: ignore[arg-type]
            recovery_deadline=recovery_deadline,
            stall_window=stall_window,
            derived_params=self.derived,
        )

    # ------------------------------------------------------------------ sections
    def _airspace(self, item: Item) -> tuple[Airspace | None, str]:
        rel = item.as_str()
        if rel is None:
            return None, ""
        file = self.path.parent / rel
        if not file.is_file():
            item.problem(f"airspace file {rel!r} not found (looked for {file})")
            return None, str(file)
        try:
            return load_airspace(file), str(file)
        except AirspaceError as e:
            # The airspace's problems keep their own file and lines; the scenario says where
            # the airspace was named.
            self.doc.problems.extend(e.problems)
            item.problem(f"the airspace {rel!r} has {len(e.problems)} problem(s), listed above")
            return None, str(file)

    def _vehicle(self, item: Item) -> dict[str, float | None]:
        m = item.as_mapping(optional={"l", "v_max"})
        out: dict[str, float | None] = {"l": None, "v_max": None}
        if m is not None:
            for key in ("l", "v_max"):
                if key in m:
                    out[key] = m[key].as_float(positive=True)
                    if out[key] is None:
                        self.bad_defaults.add(key)  # reported once, there
        return out

    def _params(
        self, item: Item, uavs: list[UAVSpec] | None, period: float | None
    ) -> ControlParams | None:
        """The file's parameters, the rest from ``for_scale`` at the fleet's scale and period."""
        m = item.as_mapping(required={"r_s", "r_a"}, optional=CONTROL_KEYS)
        if m is None:
            return None
        given: dict[str, float] = {}
        for key, value in m.items():
            number = value.as_float()
            # Lengths within the airspace's bound; a gain so large that the law's products
            # overflow (k1 = 1e300) is no gain anyone means.
            limit = MAX_COORDINATE if key in CONTROL_LENGTHS else MAX_GAIN
            if number is not None and abs(number) > limit:
                value.problem(
                    f"must be between -{limit:g} and {limit:g} (a larger value would overflow "
                    f"the law's arithmetic), got {number:g}"
                )
                number = None
            if number is not None:
                given[key] = number
        if len(given) != len(m) or "r_s" not in given or "r_a" not in given or not uavs:
            return None
        v_max = max(u.v_max for u in uavs)
        try:
            defaults = ControlParams.for_scale(
                given["r_s"],
                given["r_a"],
                v_max,
                period=period,
                margin_share=given.get("margin_share", DEFAULT_MARGIN_SHARE),
            )
            params = dataclasses.replace(defaults, **given)
            self.derived = frozenset(f.name for f in dataclasses.fields(params)) - set(given)
            return params
        except ParameterError as e:
            item.problem(str(e))
            return None

    def _arrival_tolerance(self, item: Item) -> float | None:
        """eps_0 as the law will have it, read before the UAVs (whose starts it checks).

        Its default does not depend on the fleet's speed, so ``for_scale`` gives it with any
        v_max; problems of these keys are recorded (once) by :meth:`_params`.
        """
        if not isinstance(item.node, yaml.MappingNode):
            return None
        m = item.as_mapping(required={"r_s", "r_a"}, optional=CONTROL_KEYS)
        if m is None or "r_s" not in m or "r_a" not in m:
            return None
        r_s, r_a = m["r_s"].as_float(), m["r_a"].as_float()
        eps_0 = m["eps_0"].as_float() if "eps_0" in m else None
        if r_s is None or r_a is None or ("eps_0" in m and eps_0 is None):
            return None
        if max(abs(r_s), abs(r_a), abs(eps_0 or 0.0)) > MAX_COORDINATE:
            return None  # refused by _params
        try:
            return ControlParams.for_scale(r_s, r_a, 1.0, eps_0=eps_0).eps_0
        except ParameterError:
            return None

    def _wide_enough(
        self, item: Item, params: ControlParams, uavs: list[UAVSpec], airspace: Airspace
    ) -> ControlParams | None:
        """``params``, or None (and a problem at ``control.r_s``) if a tube flown is too narrow.

        The law needs r_t > r_s in every tube (a UAV's safety disc fits across it).
        """
        flown = sorted({t for u in uavs for t in u.route})
        narrow = [airspace.tube(t) for t in flown if airspace.tube(t).half_width <= params.r_s]
        if not narrow:
            return params
        m = item.as_mapping(required={"r_s", "r_a"}, optional=CONTROL_KEYS)
        where = m["r_s"] if m is not None and "r_s" in m else item
        listed = ", ".join(f"{t.id!r} (r_t = {t.half_width:g} m)" for t in narrow[:5])
        more = f" and {len(narrow) - 5} more" if len(narrow) > 5 else ""
        where.problem(
            f"r_s = {params.r_s:g} m must be below the half-width r_t of every tube a UAV "
            f"flies (a UAV's safety disc must fit in the tube), but {len(narrow)} tube(s) of "
            f"airspace {airspace.name!r} are not wider: {listed}{more}"
        )
        return None

    def _record_period(self, period: float | None) -> float | None:
        top = self.top
        if "record_rate_hz" in top and "record_every" in top:
            top["record_every"].problem("give record_rate_hz or record_every, not both")
            return None
        if period is None:
            return None
        if "record_every" in top:
            every = top["record_every"].as_int(minimum=1)
            return None if every is None else every * period
        rate = DEFAULT_RECORD_RATE_HZ
        if "record_rate_hz" in top:
            given = top["record_rate_hz"].as_float(positive=True)
            if given is None:
                return None
            rate = given
        return max(1, round(1.0 / (rate * period))) * period

    def _r_d(self, params: ControlParams | None, uavs: list[UAVSpec] | None) -> float | None:
        if params is None or not uavs:
            return None
        r_v = max(u.v_max / u.l for u in uavs)
        needed = least_detection_radius(params.r_s, params.r_a, r_v)
        if "r_d" not in self.top:
            return needed
        item = self.top["r_d"]
        r_d = item.as_float(positive=True)
        if r_d is not None and r_d < needed:
            item.problem(
                f"detection radius {r_d:g} m is below r_s + r_a + 2 r_v = {needed:g} m, so a "
                "UAV could miss a neighbour inside its avoidance area (specification §1)"
            )
            return None
        return r_d

    # ------------------------------------------------------------------ UAVs
    def _uavs(
        self,
        item: Item,
        airspace: Airspace | None,
        vehicle: dict[str, float | None],
        rng: np.random.Generator,
    ) -> list[UAVSpec] | None:
        entries = item.as_list()
        if entries is None:
            return None
        if not entries:
            item.problem("must list at least one UAV")
            return None
        uavs: list[UAVSpec] = []
        ok = True
        for entry in entries:
            group = self._uav_entry(entry, airspace, vehicle, rng, uavs)
            if group is None:
                ok = False
            else:
                uavs.extend(group)
        names = [u.name for u in uavs]
        if ok and len(set(names)) != len(names):
            dup = sorted({n for n in names if names.count(n) > 1})
            item.problem(f"UAV names must be unique; repeated: {', '.join(dup)}")
            ok = False
        return uavs if ok else None

    def _uav_entry(
        self,
        entry: Item,
        airspace: Airspace | None,
        vehicle: dict[str, float | None],
        rng: np.random.Generator,
        before: list[UAVSpec],
    ) -> list[UAVSpec] | None:
        m = entry.as_mapping(required={"start", "route"}, optional=UAV_KEYS)
        if m is None:
            return None
        count = 1
        group = "count" in m
        if group:
            c = m["count"].as_int(minimum=1)
            if c is None:
                return None
            if c > MAX_COUNT:
                m["count"].problem(f"must be at most {MAX_COUNT:,} UAVs, got {c:,}")
                return None
            count = c
        n0 = len(before)
        v_max = self._per_uav(m, "v_max", count, vehicle["v_max"], positive=True)
        gain = self._per_uav(m, "l", count, vehicle["l"], positive=True)
        departure = self._per_uav(m, "departure", count, 0.0, positive=False)
        velocity = self._point(m["velocity"]) if "velocity" in m else (0.0, 0.0)
        if "velocity" in m and velocity is not None and v_max is not None:
            velocity = self._attainable(m["velocity"], velocity, v_max)
        first_tubes = None if airspace is None else self._first_tubes(m["route"], airspace)
        starts = self._starts(m["start"], group, count, airspace, rng, before, first_tubes)
        # Without starts there is no UAV to name: a refused count of 10^6 makes no 10^6 names.
        names = self._names(m, count if starts is not None else 1, n0)
        if None in (v_max, gain, departure, velocity, names) or starts is None or airspace is None:
            return None
        # Checked (and its problems reported) once; a loop is then rotated to each start.
        first = self._route(m["route"], airspace, starts[0])
        if first is None:
            return None
        routes = [first] * len(starts)
        if self._is_loop(m["route"]):
            for k, s in enumerate(starts[1:], start=1):
                rotated = self._route(m["route"], airspace, s)
                if rotated is None:
                    return None
                routes[k] = rotated
        if not group and self.eps_0 is not None:
            self._not_arrived(m["start"], starts[0], airspace.tube(routes[0][0]))
        od = None
        if isinstance(m["route"].node, yaml.MappingNode) and not self._is_loop(m["route"]):
            od = (airspace.tube(first[0]).from_node, airspace.tube(first[-1]).to_node)
        assert v_max is not None and gain is not None and departure is not None
        assert names is not None and velocity is not None
        return [
            UAVSpec(
                name=names[k],
                start=(float(starts[k][0]), float(starts[k][1])),
                velocity=velocity,
                v_max=v_max[k],
                l=gain[k],
                route=routes[k],
                departure=departure[k],
                od=od,
            )
            for k in range(count)
        ]

    def _attainable(
        self, item: Item, velocity: tuple[float, float], v_max: list[float]
    ) -> tuple[float, float] | None:
        """``velocity``, or None (and a problem) if a UAV given it could not fly that fast."""
        speed = math.hypot(*velocity)
        over = [v for v in v_max if speed > v]
        if not over:
            return velocity
        who = "its v_max" if len(v_max) == 1 else f"the v_max of {len(over)} UAV(s) of the group"
        item.problem(
            f"initial speed {speed:g} m/s is above {who} ({min(over):g} m/s): a UAV cannot "
            "start faster than it can fly"
        )
        return None

    def _not_arrived(self, item: Item, start: tuple[float, float], tube: Tube) -> None:
        """Record a problem if ``start`` already counts as arrived on its first tube."""
        assert self.eps_0 is not None
        if not bool(arrives_at_start(np.asarray([start], dtype=float), tube, self.eps_0)[0]):
            return
        x, y = (float(v) for v in tube.frame(start))
        item.problem(
            f"start ({start[0]:g}, {start[1]:g}) is in the band of its first tube {tube.id!r} "
            f"at or past its finishing line (x = {x:g} m along it, L = {tube.length:g} m, "
            f"|y| = {abs(y):g} <= r_t = {tube.half_width:g} m, arrival tolerance eps_0 = "
            f"{self.eps_0:g} m): it would count as arrived before it has flown, against the "
            "paper's Assumption 2'; start it before the finishing line or outside the band"
        )

    def _first_tubes(self, item: Item, airspace: Airspace) -> _FirstTubes | None:
        """The first tube the route ``item`` would fly from each candidate start; None if the
        route cannot be read (its problems are recorded where the route is read)."""
        if self._is_loop(item):
            m = item.as_mapping(required={"loop"}, optional={"laps"})
            entries = m["loop"].as_list() if m is not None and "loop" in m else None
            ids = None if entries is None else self._tube_ids(entries, airspace)
            if not ids:
                return None
            loop = list(ids)
            return _FirstTubes(
                lambda pts: [
                    airspace.tube(loop[k]) for k in loop_first(airspace, loop, pts, self.eps_0)
                ],
                None,
            )
        route = self._route(item, airspace, (0.0, 0.0))
        if not route:
            return None
        first = airspace.tube(route[0])
        return _FirstTubes(lambda pts: first, first)

    def _per_uav(
        self, m: Fields, key: str, count: int, default: float | None, *, positive: bool
    ) -> list[float] | None:
        """A value for each of ``count`` UAVs: one number for all, or a list of ``count``."""
        if key not in m:
            if default is None:
                if key in self.bad_defaults:
                    return None
                m.item.problem(f"missing {key!r} (give it here or under 'vehicle')")
                return None
            return [default] * count
        item = m[key]
        minimum = None if positive else 0.0
        if count > 1 and isinstance(item.node, yaml.SequenceNode):
            values = item.as_list() or []
            if len(values) != count:
                item.problem(
                    f"must list {count} values (one per UAV of the group), got {len(values)}"
                )
                return None
            got = [v.as_float(positive=positive, minimum=minimum) for v in values]
            return None if None in got else [float(g) for g in got]  # type: ignore[arg-type]
        value = item.as_float(positive=positive, minimum=minimum)
        return None if value is None else [value] * count

    def _names(self, m: Fields, count: int, n0: int) -> list[str] | None:
        if "name" not in m:
            return [f"uav{n0 + k + 1}" for k in range(count)]
        name = m["name"].as_str()
        if name is None:
            return None
        return [name] if count == 1 else [f"{name}{k + 1}" for k in range(count)]

    def _point(self, item: Item) -> tuple[float, float] | None:
        values = item.as_list()
        if values is None:
            return None
        if len(values) != 2:
            item.problem(f"must be [x, y] (2 numbers), got {len(values)} values")
            return None
        x, y = bounded_number(values[0]), bounded_number(values[1])
        return None if x is None or y is None else (x, y)

    def _starts(
        self,
        item: Item,
        group: bool,
        count: int,
        airspace: Airspace | None,
        rng: np.random.Generator,
        before: list[UAVSpec],
        first_tubes: _FirstTubes | None,
    ) -> list[tuple[float, float]] | None:
        if not group:
            if isinstance(item.node, yaml.MappingNode):
                item.problem("a region of starts needs 'count' (how many UAVs to draw)")
                return None
            point = self._point(item)
            return None if point is None else [point]
        region = self._region(item)
        if region is None or airspace is None:
            return None
        reject: Reject | None = None
        forbidden = None
        eps_0 = self.eps_0
        if first_tubes is not None and eps_0 is not None:
            tubes_of = first_tubes.tubes

            def reject(pts: NDArray[np.float64]) -> NDArray[np.bool_]:
                return arrives_at_start(pts, tubes_of(pts), eps_0)

            if first_tubes.fixed is not None:
                # A loop's first tube depends on the start: its zone is left to dart throwing.
                forbidden = arrival_zone(first_tubes.fixed, eps_0, 4 * MAX_COORDINATE)
        s = region.min_spacing
        most = capacity(region, airspace, forbidden)
        if count > most:
            item.problem(
                f"cannot place {count} starts {s:g} m apart in this region: at most {most} fit "
                f"(each needs a disc of diameter {s:g} m; area bound of the region less its "
                "edge strips and the first tube's arrival zone); make it larger, or lower "
                "min_spacing or count"
            )
            return None
        taken = np.array([u.start for u in before], dtype=float).reshape(-1, 2)
        drawn = draw_starts(rng, count, region, airspace, taken, reject)
        if drawn is None:
            item.problem(
                f"cannot place {count} starts {s:g} m apart in this region "
                f"(dart throwing found fewer after {MAX_ROUNDS} batches; make it larger, or "
                "lower min_spacing or count)"
            )
            return None
        return [(float(x), float(y)) for x, y in drawn]

    def _region(self, item: Item) -> StartRegion | None:
        m = item.as_mapping(required={"min_spacing"}, optional=REGION_KEYS)
        if m is None:
            return None
        spacing = None
        if "min_spacing" in m:
            spacing = bounded_number(m["min_spacing"], minimum=MIN_SPACING)
        clearance, around = (
            bounded_number(m[key], minimum=0.0) if key in m else default
            for key, default in (("edge_clearance", 0.0), ("around_tubes", None))
        )
        box = None
        if ("x" in m) != ("y" in m):
            m.item.problem("give both 'x' and 'y' ranges for a box, or neither")
            return None
        if "x" in m:
            xr, yr = self._range(m["x"]), self._range(m["y"])
            if xr is None or yr is None:
                return None
            box = (xr[0], yr[0], xr[1], yr[1])
        elif "around_tubes" not in m:
            m.item.problem("a region needs 'x' and 'y' ranges, 'around_tubes', or both")
            return None
        if spacing is None or clearance is None or ("around_tubes" in m and around is None):
            return None
        return StartRegion(box, around, spacing, clearance)

    def _range(self, item: Item) -> tuple[float, float] | None:
        pair = self._point(item)
        if pair is None:
            return None
        if pair[1] <= pair[0]:
            item.problem(f"must be [low, high] with low < high, got [{pair[0]:g}, {pair[1]:g}]")
            return None
        return pair

    @staticmethod
    def _is_loop(item: Item) -> bool:
        return isinstance(item.node, yaml.MappingNode) and any(
            isinstance(k, yaml.ScalarNode) and k.value == "loop" for k, _ in item.node.value
        )

    def _route(
        self, item: Item, airspace: Airspace, start: tuple[float, float]
    ) -> tuple[str, ...] | None:
        if self._is_loop(item):
            return self._loop(item, airspace, start)
        if isinstance(item.node, yaml.MappingNode):
            return self._od_route(item, airspace)
        entries = item.as_list()
        if entries is None:
            return None
        if not entries:
            item.problem("a route needs at least one tube")
            return None
        ids = self._tube_ids(entries, airspace)
        if ids is None:
            return None
        return self._connected(item, airspace, ids)

    def _tube_ids(self, entries: list[Item], airspace: Airspace) -> list[str] | None:
        ids: list[str] = []
        ok = True
        for e in entries:
            tid = e.as_str()
            if tid is None:
                ok = False
            elif tid in airspace.airways:
                ids.extend(airspace.airways[tid])
            elif tid in airspace.tubes:
                ids.append(tid)
            else:
                e.problem(str(UnknownNameError("tube", tid, list(airspace.airways))))
                ok = False
        return ids if ok else None

    def _connected(self, item: Item, airspace: Airspace, ids: list[str]) -> tuple[str, ...] | None:
        for a, b in itertools.pairwise(ids):
            ta, tb = airspace.tube(a), airspace.tube(b)
            if ta.to_node != tb.from_node:
                item.problem(
                    f"route is not connected: tube {a!r} ends at node {ta.to_node!r} but the "
                    f"next tube {b!r} starts at node {tb.from_node!r}"
                )
                return None
        return tuple(ids)

    def _od_route(self, item: Item, airspace: Airspace) -> tuple[str, ...] | None:
        m = item.as_mapping(required={"origin", "destination"}, optional={"weight"})
        if m is None or "origin" not in m or "destination" not in m:
            return None
        origin, destination = m["origin"].as_str(), m["destination"].as_str()
        weight = m["weight"].as_str() if "weight" in m else "length"
        if origin is None or destination is None or weight is None:
            return None
        if weight not in ("length", "time"):
            m["weight"].problem(f"weight must be 'length' or 'time', got {weight!r}")
            return None
        key = (origin, destination, weight)
        found = self._od_routes.get(key)
        if found is None:
            try:
                found = tuple(t.id for t in find_route(airspace, origin, destination, weight))
            except (NoRouteError, UnknownNameError) as e:
                found = e
            self._od_routes[key] = found
        if isinstance(found, Exception):
            item.problem(str(found))
            return None
        return found

    def _loop(
        self, item: Item, airspace: Airspace, start: tuple[float, float]
    ) -> tuple[str, ...] | None:
        m = item.as_mapping(required={"loop"}, optional={"laps"})
        if m is None:
            return None
        laps = m["laps"].as_int(minimum=1) if "laps" in m else 1
        entries = m["loop"].as_list()
        if entries is None or laps is None:
            return None
        ids = self._tube_ids(entries, airspace)
        if ids is None:
            return None
        if not ids:
            m["loop"].problem("a loop needs at least one tube")
            return None
        if self._connected(m["loop"], airspace, [*ids, ids[0]]) is None:
            return None
        return loop_route(airspace, ids, laps, np.asarray(start, dtype=float), self.eps_0)
