"""An agent's or a host's warm-up (``warm_up(law_only=True)``, before the control loop) makes
every compiled kernel its control step calls ready: none is compiled, or loaded from the
disk cache, inside the loop. In flight 2 of stop 18 (a fresh checkout, so a cold cache) the
departures' clearance kernel was compiled in the hosts' first steps: seconds of skipped
steps at start-up."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[1]

# In a fresh interpreter (this one has every kernel loaded by conftest): load the scenario
# and build the pilot as a host does, warm up as it does, then fly its steps (arrivals,
# departures next to flying UAVs, commands, the vehicles) and list every kernel that gained
# a compiled signature during them.
FLY = textwrap.dedent(
    """
    import json, sys
    import numpy as np
    from utm.scenario import load_scenario
    from utm.fleet.uav.neighbours import Heard
    from utm.fleet.uav.pilot import DONE, LANDING, Pilot, PilotUAV, junctions_of
    from utm.control import vehicle
    from utm.control.kernel import warm_up

    scenario = load_scenario(sys.argv[1])
    n, h = scenario.n_uav, scenario.period
    pilot = Pilot([PilotUAV.of_scenario(scenario, i) for i in range(n)], scenario.params,
                  scenario.r_d, h, 0.0, junctions_of(scenario), 4)
    warm_up(law_only=True)

    def kernels():
        from numba.core.dispatcher import Dispatcher
        found = {}
        for name, module in list(sys.modules.items()):
            if not name.startswith(("utm", "agents")):
                continue
            for attr, value in list(vars(module).items()):
                if isinstance(value, Dispatcher):
                    found[f"{name}.{attr}"] = len(value.signatures)
        return found

    before = kernels()
    p, v = np.full((n, 2), np.nan), np.zeros((n, 2))
    flying = np.zeros(0, np.intp)
    departed = 0
    for k in range(int(sys.argv[2])):
        t = k * h
        xi = p[flying] + v[flying] / pilot.l[flying, None]
        heard = Heard(xi, np.zeros(flying.size), np.full(flying.size, h), p[flying].copy(),
                      [pilot.tube(int(r)) for r in flying], [pilot.names[r] for r in flying])
        go = pilot.departures(t, heard)
        departed += go.size
        p[go], v[go] = pilot.starts[go], pilot.v0[go]
        c = pilot.commands(k, t, p, v, heard)
        rows = c.rows
        p[rows], v[rows] = vehicle.step(p[rows], v[rows], c.v_c, pilot.l[rows, None], h)
        flying = rows
        pilot.arrivals(p)
        pilot.phase[pilot.phase == LANDING] = DONE
    after = kernels()
    grew = sorted(k for k, m in after.items() if m > before.get(k, 0))
    from numba.core.dispatcher import Dispatcher
    compiled = sorted({f"{n}.{a}" for n, mod in list(sys.modules.items())
                       if n.startswith(("utm", "agents"))
                       for a, d in list(vars(mod).items())
                       if isinstance(d, Dispatcher) and d.stats.cache_misses})
    print(json.dumps({"grew": grew, "departed": departed, "compiled": compiled}))
    """
)


def _scenario(tmp_path: Path) -> Path:
    (tmp_path / "line.yaml").write_text(
        "name: line\nnodes:\n  - {id: a, x: 0, y: 0}\n  - {id: b, x: 30, y: 0}\n"
        "tubes:\n  - {id: ab, from: a, to: b, half_width: 2.0}\n"
    )
    # Three UAVs from one start, a second apart: each later one departs next to a flying
    # one (the clearance check), all fly and arrive within the steps flown.
    uavs = "\n".join(
        f"  - {{start: [1, 0], v_max: 2.0, route: [ab], departure: {i}}}" for i in range(3)
    )
    (tmp_path / "s.yaml").write_text(
        "name: s\nairspace: line.yaml\nperiod: 0.05\ntime_limit: 100\n"
        f"control: {{r_s: 0.3, r_a: 0.6}}\nvehicle: {{l: 5}}\nuavs:\n{uavs}\n"
    )
    return tmp_path / "s.yaml"


def _fly(scenario: Path, env: dict[str, str] | None = None) -> dict[str, Any]:
    """FLY in a fresh interpreter: the kernels that grew in the steps, the UAVs departed,
    the kernels compiled (not found in the disk cache) anywhere in the process."""
    out = subprocess.run(
        [sys.executable, "-c", FLY, str(scenario), "400"],
        capture_output=True, text=True, cwd=ROOT, timeout=300, env=env,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    got: dict[str, Any] = json.loads(out.stdout.strip().splitlines()[-1])
    return got


def test_the_host_warm_up_leaves_no_kernel_to_its_control_loop(tmp_path: Path) -> None:
    got = _fly(_scenario(tmp_path))
    assert got["departed"] == 3  # the later two departed while another flew
    assert got["grew"] == [], f"compiled inside the control loop: {got['grew']}"


@pytest.mark.slow
def test_after_the_runners_warm_up_a_host_compiles_nothing(tmp_path: Path) -> None:
    """``utm run`` warms the kernels up (``warm_up()``) before it starts any process: a host
    started after it, even on a cache that was empty, loads every kernel it calls (its
    scenario, pilot, warm-up and steps) from the disk cache and compiles none."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    warm = "from utm.control.kernel import warm_up; warm_up()"  # what FleetRun.run calls
    out = subprocess.run([sys.executable, "-c", warm], capture_output=True, text=True,
                         cwd=ROOT, timeout=600, env=env)  # fmt: skip
    assert out.returncode == 0, out.stderr
    got = _fly(_scenario(tmp_path), env)
    assert got["departed"] == 3
    assert got["compiled"] == [], f"compiled by a host after the run's warm-up: {got['compiled']}"
