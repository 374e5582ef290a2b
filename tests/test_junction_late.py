"""The junction rule decided on late states (docs/junctions.md, "Decided on late states").

In a fleet each process decides on the states it has heard, and a starved or lossy sender's
are late. The 1,000-UAV fleet's gridlock (Dec 2026) came from two hosts releasing the two
head-on arms of one junction half a second apart, each on a view without the other's
candidate: both arms committed and met in the core. Here: a late candidate of another arm
keeps every candidate of its cluster waiting, and an arm that has just gained the turn waits
``settle`` before it goes, so that views one step apart never both put their own arm on top.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from utm.airspace.junctions import JunctionGeometry
from utm.scenario import load_scenario
from utm.sim.junction_rule import TRUSTED_PERIODS, JunctionRule, cluster_regions, junction_walls

ROOT = Path(__file__).resolve().parent.parent


def _head_on() -> tuple[JunctionGeometry, int, int, float]:
    sc = load_scenario(ROOT / "scenarios/junctions/t_head_on.yaml")
    rule = JunctionRule.for_scenario(sc)
    g = rule.geometry
    assert rule.settle == pytest.approx(TRUSTED_PERIODS * sc.period)
    return g, g.arm_of_tube["WJ"], g.arm_of_tube["EJ"], sc.period


def _at(g: JunctionGeometry, arm: int, s: float) -> np.ndarray:
    return g.arm_end[arm] - s * g.arm_u[arm]


def _candidates(g: JunctionGeometry, west: int, east: int) -> tuple[np.ndarray, np.ndarray]:
    lim = g.arm_wall[west] + 2 * g.r_s
    xi = np.array([_at(g, west, lim + 1.0), _at(g, east, g.arm_wall[east] + 2 * g.r_s + 1.0)])
    return xi, np.array([west, east])


def test_a_late_candidate_of_the_other_arm_keeps_the_cluster_waiting() -> None:
    g, west, east, h = _head_on()
    xi, arm = _candidates(g, west, east)
    none = np.full(2, -1)
    regions = cluster_regions(g)
    assert regions[0].shape == (g.n_clusters, 2) and (regions[1] > 0).all()
    # Fresh views: exactly one arm goes, whichever ranks top now.
    t = 0.5 * float(g.cluster_turn[0])
    fresh = junction_walls(g, t, xi, arm, none, regions=regions)
    assert fresh.hold.sum() == 1
    goes = int(np.flatnonzero(~fresh.hold)[0])
    # The arm that would go hears the other's candidate only from a late state: it waits.
    reach = np.full(2, np.nan)
    reach[1 - goes] = 3 * h * 10.0
    late = junction_walls(g, t, xi, arm, none, late_reach=reach, regions=regions)
    assert late.hold.all()
    # A late state far from every cluster changes nothing.
    far = np.vstack([xi, [[1e6, 1e6]]])
    far_reach = np.array([np.nan, np.nan, 5.0])
    away = junction_walls(g, t, far, np.array([*arm, -1]), np.full(3, -1),
                          late_reach=far_reach, regions=regions)  # fmt: skip
    assert away.hold[:2].tolist() == fresh.hold.tolist()


def test_an_arm_that_just_gained_the_turn_waits_before_it_goes() -> None:
    g, west, east, h = _head_on()
    xi, arm = _candidates(g, west, east)
    none = np.full(2, -1)
    turn = float(g.cluster_turn[0])
    settle = TRUSTED_PERIODS * h
    before = junction_walls(g, turn - h, xi, arm, none, settle=settle)
    assert before.hold.sum() == 1
    top_before = int(np.flatnonzero(~before.hold)[0])
    # Just after the boundary the other arm ranks top, but not yet for ``settle``: nobody
    # goes, so a process still one step behind (which lets top_before go) is never joined.
    just = junction_walls(g, turn + 0.5 * h, xi, arm, none, settle=settle)
    assert just.hold.all()
    assert junction_walls(g, turn + 0.5 * h, xi, arm, none).hold.sum() == 1  # without settle
    after = junction_walls(g, turn + settle + 0.5 * h, xi, arm, none, settle=settle)
    assert after.hold.tolist() == [top_before == 0, top_before == 1]
