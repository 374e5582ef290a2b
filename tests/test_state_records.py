"""``StateRecords.states``: a batch's records as :class:`State` objects, made through the
slots' descriptors (twice as fast as the frozen dataclass's ``__init__``), must be exactly
the States ``State(...)`` makes: same values and types, equal, hashable, frozen."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from utm.fleet.wire.protocol import RECORD, State, StateRecords


def _records(n: int) -> np.ndarray:
    rng = np.random.default_rng(5)
    rec = np.zeros(n, RECORD)
    rec["uav"] = [f"uav{k}".encode() for k in rng.integers(0, 1000, n)]
    rec["tube"] = [f"vp-{k}_n-{k % 7}".encode() for k in rng.integers(0, 90, n)]
    rec["area"] = rng.choice([b"tube", b"extension", b"landed"], n)
    for f in ("p", "v", "xi", "v_c"):
        rec[f] = rng.normal(0.0, 300.0, (n, 2))
    rec["seq"], rec["leg"] = rng.integers(0, 10**6, n), rng.integers(-1, 40, n)
    rec["t"], rec["wall"] = rng.uniform(0, 1000, n), rng.uniform(1.7e9, 1.8e9, n)
    rec["l"], rec["v_max"] = rng.uniform(1, 10, n), rng.uniform(1, 20, n)
    return rec


def _pair(x: np.ndarray) -> tuple[float, float]:
    return float(x[0]), float(x[1])


def test_states_are_the_states_the_constructor_makes() -> None:
    rec = _records(150)
    rows = np.array([0, 3, 3, 149, 77])
    batch = StateRecords("h", rec)
    for got, r in ((batch.states(), rec), (batch.states(rows), rec[rows])):
        want = [
            State(x["uav"].decode(), int(x["seq"]), float(x["t"]), float(x["wall"]),
                  _pair(x["p"]), _pair(x["v"]), _pair(x["xi"]), _pair(x["v_c"]), float(x["l"]),
                  float(x["v_max"]), int(x["leg"]), x["tube"].decode(), x["area"].decode())
            for x in r
        ]  # fmt: skip
        assert got == want
        for a, b in zip(got, want, strict=True):
            assert hash(a) == hash(b)
            for f in dataclasses.fields(State):
                assert type(getattr(a, f.name)) is type(getattr(b, f.name)), f.name
    assert StateRecords("h", rec[:0]).states() == []


def test_states_stay_frozen() -> None:
    state = StateRecords("h", _records(1)).states()[0]
    with pytest.raises(dataclasses.FrozenInstanceError):
        state.seq = 3  # type: ignore[misc]
