"""Helpers of the fleet tests: free ports, small scenarios, and checks that nothing is left."""

from __future__ import annotations

import socket
import time
from pathlib import Path
from typing import Any

from utm.fleet.run.processes import descendants

AIRSPACE = """\
name: line
nodes:
  - {id: a, x: 0, y: 0}
  - {id: b, x: 8, y: 0}
  - {id: c, x: 16, y: 0}
tubes:
  - {id: ab, from: a, to: b, half_width: 1.5}
  - {id: bc, from: b, to: c, half_width: 1.5}
"""

# Three UAVs on two 8 m legs, one slow one to be overtaken: about 35 s of scenario time.
SCENARIO = """\
name: small
airspace: line.yaml
seed: 1
period: 0.05
time_limit: {time_limit}
r_d: 3
control: {{r_s: 0.3, r_a: 0.6}}
vehicle: {{l: 5}}
uavs:
{uavs}
"""

UAVS = [
    "  - {start: [-1, 0.6], v_max: 1.0, route: [ab, bc]}",
    "  - {start: [-1, -0.6], v_max: 0.5, route: [ab, bc]}",
    "  - {start: [-2.5, 0], v_max: 1.0, route: [ab, bc]}",
    "  - {start: [-4, 0.6], v_max: 0.8, route: [ab, bc]}",
]


def write_scenario(
    directory: Path, uavs: tuple[int, ...] = (0, 1, 2), time_limit: float = 120.0
) -> Path:
    """Write the small two-leg scenario with the UAVS picked by index (and its airspace)
    into ``directory``; its path. The default three take about 52 s of scenario time."""
    (directory / "line.yaml").write_text(AIRSPACE)
    path = directory / "small.yaml"
    chosen = "\n".join(UAVS[i] for i in uavs)
    path.write_text(SCENARIO.format(time_limit=time_limit, uavs=chosen))
    return path


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nobody listens on right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_no_descendants(timeout: float = 5.0) -> list[int]:
    """Wait until this process has no living child processes; those left after ``timeout``."""
    deadline = time.monotonic() + timeout
    left = descendants()
    while left and time.monotonic() < deadline:
        time.sleep(0.05)
        left = descendants()
    return left


def plain_client_config(port: int) -> str:
    """JSON5 of a plain Zenoh client session to 127.0.0.1:port, multicast scouting off."""
    return (
        f'{{mode: "client", connect: {{endpoints: ["tcp/127.0.0.1:{port}"]}},'
        " scouting: {multicast: {enabled: false}, delay: 0}}"
    )


STATES_LOST_AT_MOST = 0.005
"""States are sent best-effort (docs/protocol.md): on a machine starved of CPU the manager's
log may miss a few. More than this fraction of those logged, outside outages, is a fault."""


def assert_states_kept(metrics: dict[str, Any]) -> None:
    """The run's log lost (almost) no state outside outages: see :data:`STATES_LOST_AT_MOST`."""
    logged, missing = metrics["states_logged"], metrics["states_missing_outside_outages"]
    assert logged > 0
    assert missing <= STATES_LOST_AT_MOST * logged, f"{missing} of {logged} states missing"
