"""Demand: a scenario of N missions between the vertiports of an airspace, seeded.

Each UAV gets an origin and a different destination drawn uniformly among the vertiports
(the nodes whose id starts with ``vp``; if there are none, every node the file lists), starts
at its origin and flies the route ``utm.routing.route`` finds (written in the scenario's
``{origin, destination}`` route form, so the scenario loader plans it), and departs at a
time drawn from a Poisson process of the given rate or from a fixed schedule (one departure
every so many seconds). Entry follows the simulator's own rule: a UAV whose start is not clear
waits until it is.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from utm.airspace.model import Airspace
from utm.errors import NoRouteError, ParameterError
from utm.generate.grid import VERTIPORT_PREFIX
from utm.routing import CapacityModel, Mission, plan_missions, route


@dataclass(frozen=True)
class DemandParams:
    """What a generated demand asks for (SI units).

    Attributes
    ----------
    uavs : int
        Number of missions.
    seed : int
        Every draw comes from ``numpy.random.default_rng(seed)``.
    poisson_rate : float or None
        Departures per second of a Poisson process over the whole network; or
    schedule : float or None
        one departure every ``schedule`` s (0: all at t = 0, entering as their starts clear).
    r_s, r_a : float
        The law's safety and avoidance radii, m.
    v_max, gain : float
        Every UAV's maximum speed (m/s) and autopilot gain (1/s).
    slack : float
        ``time_limit`` = last departure + ``slack`` x the longest route's free-flight time
        + 60 s.
    routing : {"shortest", "capacity"}
        shortest: routes written as ``{origin, destination}`` (the loader plans the shortest);
        capacity: capacity-aware routes (``utm.routing.capacity``), written as tube lists.
    """

    uavs: int
    seed: int = 0
    poisson_rate: float | None = None
    schedule: float | None = None
    r_s: float = 2.0
    r_a: float = 5.0
    v_max: float = 10.0
    gain: float = 5.0
    slack: float = 3.0
    routing: str = "shortest"


def vertiports(airspace: Airspace) -> list[str]:
    """The vertiport node ids (``vp*``), or every node of the file if none is marked."""
    marked = sorted(n for n in airspace.nodes if n.startswith(VERTIPORT_PREFIX))
    if marked:
        return marked
    # The waypoints' implicit nodes end every part of an airway but its last.
    implicit = {airspace.tubes[p].to_node for ps in airspace.airways.values() for p in ps[:-1]}
    return sorted(n for n in airspace.nodes if n not in implicit)


def departures(params: DemandParams, rng: np.random.Generator) -> list[float]:
    """Departure times, s, in order."""
    n = params.uavs
    if params.poisson_rate is not None:
        if params.poisson_rate <= 0:
            raise ParameterError(f"Poisson rate must be > 0, got {params.poisson_rate:g}")
        gaps = rng.exponential(1.0 / params.poisson_rate, size=n)
        return [round(float(t), 3) for t in np.cumsum(gaps)]
    every = params.schedule or 0.0
    if every < 0:
        raise ParameterError(f"schedule interval must be >= 0, got {every:g}")
    return [round(k * every, 3) for k in range(n)]


def demand_document(
    airspace: Airspace, airspace_path: str | Path, scenario_path: str | Path, params: DemandParams
) -> dict[str, Any]:
    """The scenario (plain data in the layout of docs/scenario-format.md).

    Parameters
    ----------
    airspace : Airspace
    airspace_path, scenario_path : path
        Where the airspace is and the scenario will be: the scenario names its airspace
        relative to itself.
    params : DemandParams

    Raises
    ------
    ParameterError
        Fewer than two vertiports, or bad parameters.
    """
    if params.uavs < 1:
        raise ParameterError(f"need at least one UAV, got {params.uavs}")
    ports = vertiports(airspace)
    if len(ports) < 2:
        raise ParameterError(f"need at least two vertiports, found {len(ports)}")
    rng = np.random.default_rng(params.seed)
    times = departures(params, rng)
    uavs = []
    longest = 0.0
    for k, t in enumerate(times, start=1):
        for _ in range(100):
            a, b = (ports[i] for i in rng.choice(len(ports), size=2, replace=False))
            try:
                tubes = route(airspace, a, b)
            except NoRouteError:
                continue
            break
        else:
            raise ParameterError("no two vertiports with a route between them in 100 draws")
        flight = sum(x.length / min(params.v_max, x.max_speed or math.inf) for x in tubes)
        longest = max(longest, flight)
        node = airspace.nodes[a]
        uavs.append(
            {
                "name": f"uav{k}",
                "start": [node.x, node.y],
                "route": {"origin": a, "destination": b},
                "departure": t,
            }
        )
    if params.routing == "capacity":
        longest = max(longest, _plan_capacity(airspace, uavs, params))
    elif params.routing != "shortest":
        raise ParameterError(f"routing must be 'shortest' or 'capacity', got {params.routing!r}")
    time_limit = math.ceil((times[-1] if times else 0.0) + params.slack * longest + 60.0)
    relative = os.path.relpath(Path(airspace_path).resolve(), Path(scenario_path).resolve().parent)
    how = (
        f"Poisson departures at {params.poisson_rate:g}/s"
        if params.poisson_rate is not None
        else f"one departure every {params.schedule or 0:g} s"
    )
    return {
        "name": Path(scenario_path).stem,
        "description": (
            f"{params.uavs} missions between the {len(ports)} vertiports of {airspace.name}, "
            f"{how}, seed {params.seed} (utm generate demand)"
        ),
        "airspace": relative,
        "seed": params.seed,
        "time_limit": time_limit,
        "control": {"r_s": params.r_s, "r_a": params.r_a},
        "vehicle": {"l": params.gain, "v_max": params.v_max},
        "uavs": uavs,
    }


def _plan_capacity(airspace: Airspace, uavs: list[dict[str, Any]], params: DemandParams) -> float:
    """Replace each UAV's origin/destination by its capacity-aware tube list, in place;
    returns the longest free-flight time of the planned routes, s."""
    missions = [
        Mission(u["route"]["origin"], u["route"]["destination"], u["departure"], params.v_max)
        for u in uavs
    ]
    model = CapacityModel(params.r_s, params.r_a)
    longest = 0.0
    for uav, planned in zip(uavs, plan_missions(airspace, missions, model), strict=True):
        uav["route"] = [t.id for t in planned.tubes]
        longest = max(longest, planned.free_time)
    return longest
