"""Many independent trials of a scenario flown side by side in one simulation (seed sweeps).

Each trial's airspace and UAVs are translated by a multiple of ``spacing`` (far beyond the
detection radius), so no UAV ever sees another trial's UAVs: the trials stay independent,
and the simulator's arrays serve them all at once, which keeps seed sweeps fast.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

from utm.airspace import Airspace, Node, Tube
from utm.errors import ParameterError
from utm.scenario import Scenario, UAVSpec
from utm.sim.engine import simulate


def side_by_side(trials: list[Scenario], spacing: float) -> tuple[Scenario, list[slice]]:
    """One scenario holding every trial, and the slice of each trial's UAVs in it.

    Parameters
    ----------
    trials : list of Scenario
        Same control parameters and detection radius (e.g. one file loaded with many seeds).
    spacing : float
        Offset in x between consecutive trials, m; it must exceed the extent of a trial's
        airspace and UAVs plus r_d, so that no trial sees another.

    Raises
    ------
    ParameterError
        The trials do not share parameters, period and detection radius.
    """
    nodes: dict[str, Node] = {}
    tubes: dict[str, Tube] = {}
    uavs: list[UAVSpec] = []
    slices = []
    for k, sc in enumerate(trials):
        dx = k * spacing
        for n in sc.airspace.nodes.values():
            nodes[f"{n.id}#{k}"] = Node(f"{n.id}#{k}", n.x + dx, n.y)
        for t in sc.airspace.tubes.values():
            tubes[f"{t.id}#{k}"] = dataclasses.replace(
                t,
                id=f"{t.id}#{k}",
                from_node=f"{t.from_node}#{k}",
                to_node=f"{t.to_node}#{k}",
                start=(t.start[0] + dx, t.start[1]),
                end=(t.end[0] + dx, t.end[1]),
            )
        first = len(uavs)
        for u in sc.uavs:
            uavs.append(
                dataclasses.replace(
                    u,
                    name=f"{u.name}#{k}",
                    start=(u.start[0] + dx, u.start[1]),
                    route=tuple(f"{r}#{k}" for r in u.route),
                )
            )
        slices.append(slice(first, len(uavs)))
    base = trials[0]
    for sc in trials:
        if sc.params != base.params or sc.r_d != base.r_d or sc.period != base.period:
            raise ParameterError("trials flown side by side must share params, r_d and period")
    combined = dataclasses.replace(
        base, name=f"{base.name} x{len(trials)}", airspace=Airspace("batch", nodes, tubes),
        uavs=tuple(uavs),
    )  # fmt: skip
    return combined, slices


def free_flow(sc: Scenario) -> NDArray[np.float64]:
    """Completion time of every UAV of ``sc`` flying alone (s, NaN if it did not finish).

    The same start, route, vehicle and law, nobody else in the air: each UAV's trial is flown
    side by side with the others' in one simulation.
    """
    x0, y0, x1, y1 = sc.airspace.bounds()
    spacing = 4.0 * (x1 - x0 + y1 - y0) + 10.0 * sc.r_d + 1000.0
    trials = [dataclasses.replace(sc, uavs=(u,)) for u in sc.uavs]
    combined, _ = side_by_side(trials, spacing)
    times = simulate(combined).metrics["completion_times_s"]
    return np.array([np.nan if c is None else c for c in times], dtype=float)
