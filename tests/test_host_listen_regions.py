"""The junction regions a host's table listens to, found again only when its live rows or
their legs change (cached: the host rebuilt them from every live row's tube every step)."""

from __future__ import annotations

import threading
from pathlib import Path

import numpy as np

from agents.host import Host, build_parser, config_from_args
from utm.fleet.uav.pilot import FLYING
from utm.scenario import load_scenario
from utm.sim.junction_rule import listen_region

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios" / "junctions" / "plus.yaml"


def _fresh(host: Host, live: np.ndarray) -> set[tuple[float, float, float]]:
    """The regions computed from scratch: each live row's current tube's listen region."""
    assert host.pilot.geometry is not None
    out = set()
    for tube in host.pilot.tubes(live):
        region = listen_region(host.pilot.geometry, tube)
        if region is not None:
            out.add((float(region[0][0]), float(region[0][1]), float(region[1])))
    return out


def _as_set(regions: tuple[np.ndarray, np.ndarray] | None) -> set[tuple[float, float, float]]:
    if regions is None:
        return set()
    return {(float(c[0]), float(c[1]), float(r)) for c, r in zip(*regions, strict=True)}


def test_the_regions_follow_the_rows_and_their_legs() -> None:
    args = build_parser().parse_args(["h0", "--scenario", str(SCENARIO), "--indices", "0,1,2,3"])
    host = Host(config_from_args(args), load_scenario(SCENARIO), threading.Event())
    host.phase[:] = FLYING
    live = np.arange(4, dtype=np.intp)
    first = host._listen_regions(live)
    assert _as_set(first) == _fresh(host, live) != set()
    assert host._listen_regions(live) is first  # nothing changed: not found again
    for k in range(4):  # each row on to its last leg
        host.leg[k] = len(host.pilot.tube_ids[k]) - 1
    assert _as_set(host._listen_regions(live)) == _fresh(host, live)
    fewer = live[:1]
    assert _as_set(host._listen_regions(fewer)) == _fresh(host, fewer)
