"""An outside observer watches a running ``utm run`` with plain eclipse-zenoh calls.

Nothing of utm is imported for the watching: the session configuration, the key expressions
and the decoding below are written from docs/protocol.md alone.
"""

from __future__ import annotations

import json
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import zenoh

from tests.fleet_support import free_port, wait_no_descendants, write_scenario

UTM = str(Path(sys.executable).with_name("utm"))


def test_a_plain_zenoh_client_decodes_live_states(tmp_path: Path) -> None:
    scenario = write_scenario(tmp_path, uavs=(0, 2))
    port = free_port()
    run = subprocess.Popen(
        [UTM, "run", str(scenario), "--out", str(tmp_path / "out"), "--speedup", "4",
         "--listen", f"tls/127.0.0.1:{port}", "--no-figures"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    states: list[tuple[str, dict]] = []
    statuses: list[dict] = []
    lock = threading.Lock()

    def on_state(sample: zenoh.Sample) -> None:
        with lock:
            states.append((str(sample.key_expr), json.loads(sample.payload.to_bytes())))

    def on_status(sample: zenoh.Sample) -> None:
        with lock:
            statuses.append(json.loads(sample.payload.to_bytes()))

    try:
        # The observer's certificate that utm run writes beside its report (docs/protocol.md).
        run_dir = tmp_path / "out"
        deadline = time.monotonic() + 30
        while not (run_dir / "credentials" / "observer.key").exists():
            assert run.poll() is None and time.monotonic() < deadline, "no credentials written"
            time.sleep(0.1)
        conf = zenoh.Config.from_json5(
            json.dumps(
                {"mode": "client", "connect": {"endpoints": [f"tls/127.0.0.1:{port}"]},
                 "scouting": {"multicast": {"enabled": False}, "delay": 0},
                 "transport": {"link": {"tls": {
                     "root_ca_certificate": f"{run_dir}/credentials/ca.pem",
                     "connect_certificate": f"{run_dir}/credentials/observer.pem",
                     "connect_private_key": f"{run_dir}/credentials/observer.key",
                     "enable_mtls": True}}}}
            )
        )  # fmt: skip
        session = None
        deadline = time.monotonic() + 30
        while session is None:  # the manager's router may not be listening yet
            assert run.poll() is None, run.stderr.read() if run.stderr else ""
            try:
                session = zenoh.open(conf)
            except zenoh.ZError:
                assert time.monotonic() < deadline, "could not reach the manager's router"
                time.sleep(0.2)
        with session:
            # Without the observer's certificate nothing of the fleet is reachable.
            for endpoint, tls in (
                (f"tcp/127.0.0.1:{port}", {}),
                (f"tls/127.0.0.1:{port}", {"root_ca_certificate": f"{run_dir}/credentials/ca.pem"}),
            ):
                rogue = json.dumps(
                    {
                        "mode": "client",
                        "connect": {"endpoints": [endpoint]},
                        "scouting": {"multicast": {"enabled": False}, "delay": 0},
                        "transport": {"link": {"tls": tls}},
                    }
                )
                with pytest.raises(zenoh.ZError):
                    zenoh.open(zenoh.Config.from_json5(rogue))
            session.declare_subscriber("utm/utm/state/**", on_state)
            session.declare_subscriber("utm/utm/status", on_status)
            deadline = time.monotonic() + 60
            while len(states) < 50 and time.monotonic() < deadline:
                time.sleep(0.1)
            code = run.wait(timeout=90)
    finally:
        if run.poll() is None:
            run.kill()
            run.wait()
    assert code == 0, run.stderr.read() if run.stderr else ""
    assert wait_no_descendants() == []
    assert len(states) >= 50
    with lock:
        seen = {body["uav"] for _, body in states}
        key, body = states[-1]
    assert seen == {"uav1", "uav2"}
    # The key names the cell of the position (docs/protocol.md, "Cells").
    parts = key.split("/")
    assert parts[:3] == ["utm", "utm", "state"] and len(parts) == 6
    assert parts[5] == body["uav"]  # the key names its sender (docs/protocol.md, "Security")
    cx, cy = int(parts[3]), int(parts[4])
    side = 3.0  # the scenario's r_d, the default cell side
    assert (cx, cy) == (int(body["p"][0] // side), int(body["p"][1] // side))
    for name in ("t", "wall", "l", "v_max"):
        assert isinstance(body[name], float | int)
    for name in ("p", "v", "xi"):
        assert len(body[name]) == 2
    # xi = p + v / l (eq. FilteredPosition).
    for i in range(2):
        assert abs(body["xi"][i] - (body["p"][i] + body["v"][i] / body["l"])) < 1e-6
    assert body["tube"] in ("ab", "bc") and isinstance(body["leg"], int)
    assert statuses and statuses[-1]["n_uav"] == 2
