"""A re-routed pilot row reads the junction rule's codes of its new route, as a fresh pilot.

``Pilot`` keeps each row's legs' tube codes and the exit its route takes after each leg on
arrays (the walls are decided on them every step); a re-route must renew them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from utm.airspace import load_airspace
from utm.airspace.junctions import compile_junctions
from utm.control import ControlParams
from utm.fleet.uav.pilot import FLYING, Pilot, PilotUAV

PLUS = Path(__file__).resolve().parent.parent / "airspaces" / "junctions" / "plus.yaml"


def _pilot(route: list[str]) -> Pilot:
    airspace = load_airspace(PLUS)
    g = compile_junctions(airspace, 1.0, 2.0, v_ref=5.0, period=0.05)
    legs = [airspace.tube(t) for t in route]
    uav = PilotUAV("u0", legs, (-50.0, 0.0), (0.0, 0.0), 5.0, 5.0, 0.0)
    params = ControlParams.for_scale(r_s=1.0, r_a=2.0, v_max=5.0)
    pilot = Pilot([uav], params, 20.0, 0.05, 0.0, g, 10)
    pilot.phase[0] = FLYING
    return pilot


def test_a_reroute_renews_the_rows_exit_and_tube_codes() -> None:
    airspace = load_airspace(PLUS)
    pilot = _pilot(["WC", "CE"])
    rows = np.array([0])
    east = pilot._exits_after(rows)
    assert pilot.geometry is not None and east[0] == pilot.geometry.exit_of_tube["CE"]
    pilot.reroute(0, [airspace.tube("CN")])  # north instead, from the end of WC
    fresh = _pilot(["WC", "CN"])
    assert pilot._exits_after(rows)[0] == fresh._exits_after(rows)[0] != east[0]
    # A longer route than any so far grows the row's arrays; the flown leg stays.
    pilot.reroute(0, [airspace.tube(t) for t in ("CN", "CE", "CN")])
    longer = _pilot(["WC", "CN", "CE", "CN"])
    for leg in range(4):
        pilot.leg[0] = longer.leg[0] = leg
        assert pilot._exits_after(rows)[0] == longer._exits_after(rows)[0]
        here = pilot._leg_tube[0, leg]
        assert np.array_equal(pilot._codes[here], longer._codes[longer._leg_tube[0, leg]])
    assert pilot.tube_ids[0] == ["WC", "CN", "CE", "CN"]
