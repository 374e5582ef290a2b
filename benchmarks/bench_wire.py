"""Wire encodings of a UAV state: JSON as today (docs/protocol.md) against compact binary ones.

Run: ``.venv/bin/python benchmarks/bench_wire.py [--repeats 20000] [--seconds 3] [--insecure]``

1. **Encode + decode cost of one state**, in this process, side by side:
   - ``json checked``: ``json.dumps`` and ``State.decode_checked`` (``json.loads`` and a check
     per field: types, finite numbers, sizes), what every receiver ran before msgspec;
   - ``json (utm)``: ``protocol.encode`` and ``State.decode`` as agents and the manager run
     them now: the same JSON on the wire, by msgspec, with the same checks;
   - ``json (bare)``: ``json.dumps`` / ``json.loads`` of the same object, no checks;
   - ``msgspec json`` and ``msgspec msgpack``: a bare typed ``msgspec.Struct`` (types checked
     on decode, not ranges; msgpack is binary, not readable by a stock JSON client);
   - ``struct``: a fixed little-endian record (``struct.Struct``) of the 11 numbers plus the
     three strings, length-prefixed;
   - ``records x100``: 100 states in one message as a NumPy structured array (fixed-size
     strings), cost per state;
   - ``batch (utm) x100``: ``protocol.StateRecords``, the hosts' batch as sent now (records
     and a header; decode checks every field on arrays), and ``+ State objects``: decoded
     and made into :class:`State` objects, as a receiver does with the states it keeps.
2. **Messages through a router**: a router process (``python -m utm.fleet.run.router``), a
   publisher process putting states as fast as it can (congestion control BLOCK: nothing is
   dropped, the pipeline sets the pace), and a subscriber session here that decodes each one;
   states per second received, for JSON checked, JSON (utm), struct and records x100.

Ratios are against ``json checked`` in the same run. Sessions use the fleet's mutual TLS and
ACL as ``utm run`` does (``--insecure``: plain TCP).
"""

from __future__ import annotations

import argparse
import json
import os
import struct
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from pathlib import Path

import msgspec
import numpy as np
import zenoh

from utm.fleet.run import processes
from utm.fleet.wire import credentials
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.zenoh_config import Security, session_config

STATE = proto.State(
    uav="uav0123", seq=123456, t=1234.55, wall=1797450000.123456,
    p=(1234.5678, -987.6543), v=(1.2345, -0.5432), xi=(1234.8147, -987.7629),
    v_c=(1.2, -0.5), l=5.0, v_max=2.0, leg=3, tube="t0042-0043", area="tube",
)  # fmt: skip
BATCH = 100

# --- struct: 11 numbers, then three length-prefixed strings
_FIXED = struct.Struct("<qdd8dd d i BBB")  # seq, t, wall, p v xi v_c, l, v_max, leg, 3 lengths


def struct_encode(s: proto.State) -> bytes:
    uav, tube, area = s.uav.encode(), s.tube.encode(), s.area.encode()
    head = _FIXED.pack(s.seq, s.t, s.wall, *s.p, *s.v, *s.xi, *s.v_c, s.l, s.v_max, s.leg,
                       len(uav), len(tube), len(area))  # fmt: skip
    return head + uav + tube + area


def struct_decode(data: bytes) -> proto.State:
    f = _FIXED.unpack_from(data)
    n_uav, n_tube, n_area = f[14], f[15], f[16]
    at = _FIXED.size
    uav = data[at : at + n_uav].decode()
    tube = data[at + n_uav : at + n_uav + n_tube].decode()
    area = data[at + n_uav + n_tube : at + n_uav + n_tube + n_area].decode()
    return proto.State(uav, f[0], f[1], f[2], (f[3], f[4]), (f[5], f[6]), (f[7], f[8]),
                       (f[9], f[10]), f[11], f[12], f[13], tube, area)  # fmt: skip


class MState(msgspec.Struct):
    """A bare typed state, for msgspec's own JSON and MessagePack."""

    uav: str
    seq: int
    t: float
    wall: float
    p: tuple[float, float]
    v: tuple[float, float]
    xi: tuple[float, float]
    v_c: tuple[float, float]
    l: float  # noqa: E741
    v_max: float
    leg: int
    tube: str
    area: str


# --- records: a NumPy structured array, one row per state
RECORD = np.dtype([
    ("uav", "S32"), ("seq", "<i8"), ("t", "<f8"), ("wall", "<f8"), ("p", "<f8", 2),
    ("v", "<f8", 2), ("xi", "<f8", 2), ("v_c", "<f8", 2), ("l", "<f8"), ("v_max", "<f8"),
    ("leg", "<i4"), ("tube", "S32"), ("area", "S16"),
])  # fmt: skip


def records_of(states: list[proto.State]) -> np.ndarray:
    rows = np.zeros(len(states), RECORD)
    for i, s in enumerate(states):
        rows[i] = (s.uav, s.seq, s.t, s.wall, s.p, s.v, s.xi, s.v_c, s.l, s.v_max, s.leg,
                   s.tube, s.area)  # fmt: skip
    return rows


def records_decode(data: bytes) -> np.ndarray:
    rows = np.frombuffer(data, RECORD)
    if not np.isfinite(rows["xi"]).all():  # the one check a receiver's law cannot do without
        raise ValueError("non-finite xi")
    return rows


def json_checked_encode(s: proto.State) -> bytes:
    """What ``protocol.encode`` did before msgspec."""
    return json.dumps(s.to_dict(), separators=(",", ":"), allow_nan=False).encode()


def per_call(fn: Callable[[], object], repeats: int) -> float:
    """Seconds per call, best of three rounds."""
    best = float("inf")
    for _ in range(3):
        begin = time.perf_counter()
        for _ in range(repeats):
            fn()
        best = min(best, (time.perf_counter() - begin) / repeats)
    return best


def costs(repeats: int) -> list[tuple[str, float, float, int]]:
    """(encoding, encode s/state, decode s/state, bytes/state)."""
    rows = []
    data = proto.encode(STATE)
    rows.append(
        (
            "json checked",
            per_call(lambda: json_checked_encode(STATE), repeats),
            per_call(lambda: proto.State.decode_checked(data), repeats),
            len(data),
        )
    )
    rows.append(
        (
            "json (utm)",
            per_call(lambda: proto.encode(STATE), repeats),
            per_call(lambda: proto.State.decode(data), repeats),
            len(data),
        )
    )
    obj = STATE.to_dict()
    bare = json.dumps(obj).encode()
    rows.append(("json (bare)", per_call(lambda: json.dumps(obj), repeats),
                 per_call(lambda: json.loads(bare), repeats), len(bare)))  # fmt: skip
    m = MState(**obj)
    for name, module in (("msgspec json", msgspec.json), ("msgspec msgpack", msgspec.msgpack)):
        enc, dec = module.Encoder(), module.Decoder(MState)
        blob = enc.encode(m)
        rows.append((name, per_call(lambda enc=enc: enc.encode(m), repeats),
                     per_call(lambda dec=dec, blob=blob: dec.decode(blob), repeats),
                     len(blob)))  # fmt: skip
    packed = struct_encode(STATE)
    assert struct_decode(packed) == STATE
    rows.append(("struct", per_call(lambda: struct_encode(STATE), repeats),
                 per_call(lambda: struct_decode(packed), repeats), len(packed)))  # fmt: skip
    batch = [STATE] * BATCH
    arr = records_of(batch)
    blob = arr.tobytes()
    n = max(1, repeats // BATCH)
    rows.append(
        (
            f"records x{BATCH}",
            per_call(lambda: records_of(batch).tobytes(), n) / BATCH,
            per_call(lambda: records_decode(blob), n) / BATCH,
            len(blob) // BATCH,
        )
    )
    # What hosts send now: protocol.StateRecords (the records plus a header, and the checks
    # of every field on arrays); a receiver then makes State objects of those it keeps.
    utm_batch = proto.StateRecords.of_states("host-0", batch)
    wire = utm_batch.encode()
    assert proto.StateRecords.decode(wire).states()[0] == STATE
    rows.append((f"batch (utm) x{BATCH}", per_call(utm_batch.encode, n) / BATCH,
                 per_call(lambda: proto.StateRecords.decode(wire), n) / BATCH,
                 len(wire) // BATCH))  # fmt: skip
    rows.append((f"batch (utm) x{BATCH} + State objects", per_call(utm_batch.encode, n) / BATCH,
                 per_call(lambda: proto.StateRecords.decode(wire).states(), n) / BATCH,
                 len(wire) // BATCH))  # fmt: skip
    return rows


# ------------------------------------------------------------------ through a router
KEY = "utm/bench/state/0/0/uav0123"


def publisher(endpoint: str, creds: str, encoding: str, seconds: float) -> None:
    """Child role: put states on KEY as fast as possible for ``seconds``."""
    security = Security.load(Path(creds), "uav0123", "bench") if creds else None
    conf = session_config("client", connect=[endpoint], security=security)
    with zenoh.open(conf) as session:
        pub = session.declare_publisher(KEY, congestion_control=zenoh.CongestionControl.BLOCK)
        deadline = time.monotonic() + 2.0  # wait for the subscriber to be matched
        while not pub.matching_status.matching and time.monotonic() < deadline:
            time.sleep(0.01)
        batch = [STATE] * BATCH
        make: Callable[[], bytes] = {
            "checked": lambda: json_checked_encode(STATE),
            "json": lambda: proto.encode(STATE),
            "struct": lambda: struct_encode(STATE),
            "records": lambda: records_of(batch).tobytes(),
        }[encoding]
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            pub.put(make())
        time.sleep(0.5)


def through_router(encoding: str, seconds: float, secure: bool, tmp: Path) -> float:
    """States per second received and decoded here, through a router process."""
    creds = ""
    security = None
    if secure:
        creds = str(tmp)
        if not (tmp / "fleet.json").exists():
            credentials.create_fleet(tmp, "bench", ["uav0123"], routers={"router-0": []})
        security = Security.load(tmp, credentials.OBSERVER, "bench")
    with __import__("socket").socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    endpoint = f"{'tls' if secure else 'tcp'}/127.0.0.1:{port}"
    args = ["--name", "router-0", "--listen", endpoint, "--fleet", "bench"]
    router = processes.spawn(
        "router",
        "utm.fleet.run.router",
        args + (["--credentials", creds] if creds else []),
        ready=True,
    )
    pub = None
    try:
        processes.wait_ready(router, 20.0)
        decode: Callable[[bytes], int] = {
            "checked": lambda b: (proto.State.decode_checked(b), 1)[1],
            "json": lambda b: (proto.State.decode(b), 1)[1],
            "struct": lambda b: (struct_decode(b), 1)[1],
            "records": lambda b: len(records_decode(b)),
        }[encoding]
        count = [0, 0.0, 0.0]  # states, first and last receipt
        lock = threading.Lock()

        def on_sample(sample: zenoh.Sample) -> None:
            n = decode(sample.payload.to_bytes())
            now = time.perf_counter()
            with lock:
                if count[0] == 0:
                    count[1] = now
                count[0] += n
                count[2] = now

        conf = session_config("client", connect=[endpoint], security=security)
        with zenoh.open(conf) as session:
            session.declare_subscriber(KEY, on_sample)
            pub = subprocess.Popen(
                [sys.executable, __file__, "--publish", endpoint, creds, encoding, str(seconds)]
            )
            pub.wait(timeout=seconds + 30)
        span = count[2] - count[1]
        return count[0] / span if span > 0 else float("nan")
    finally:
        if pub is not None and pub.poll() is None:
            pub.kill()
            pub.wait()
        processes.stop([router])


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "--publish":
        publisher(sys.argv[2], sys.argv[3], sys.argv[4], float(sys.argv[5]))
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=20000)
    ap.add_argument("--seconds", type=float, default=3.0, help="publishing time per encoding")
    ap.add_argument("--insecure", action="store_true", help="plain TCP instead of mutual TLS")
    args = ap.parse_args()
    print(f"cores: {os.cpu_count()}; load average before: {os.getloadavg()[0]:.2f}")
    rows = costs(args.repeats)
    base = rows[0][1] + rows[0][2]
    print(f"{'encoding':>16} {'encode us':>10} {'decode us':>10} {'both us':>8} {'bytes':>6} "
          f"{'x chkd':>7}")  # fmt: skip
    for name, enc, dec, size in rows:
        both = enc + dec
        print(f"{name:>16} {enc * 1e6:>10.2f} {dec * 1e6:>10.2f} {both * 1e6:>8.2f} {size:>6} "
              f"{base / both:>7.1f}")  # fmt: skip
    print(
        f"through a router ({'plain TCP' if args.insecure else 'mutual TLS + ACL'}), "
        f"decoded by the subscriber, {args.seconds:g} s each:"
    )
    with tempfile.TemporaryDirectory(prefix="bench-wire-") as tmp:
        rates = {
            e: through_router(e, args.seconds, not args.insecure, Path(tmp))
            for e in ("checked", "json", "struct", "records")
        }
    labels = {"checked": "json checked", "json": "json (utm)", "records": f"records x{BATCH}"}
    for e, rate in rates.items():
        label = labels.get(e, e)
        print(f"{label:>16} {rate:>12,.0f} states/s  x checked {rate / rates['checked']:>6.1f}")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
