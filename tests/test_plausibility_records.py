"""``check_records``: ``check_state`` on a batch's arrays, the same verdict record by record."""

from __future__ import annotations

import math

import numpy as np

from tests.test_plausibility import BOUNDS, TUBE, state
from utm.fleet.wire.plausibility import (
    RECORD_REASONS,
    Bounds,
    SenderBudget,
    check_records,
    check_state,
)
from utm.fleet.wire.protocol import StateRecords


def _verdicts(records: StateRecords, t_now: float) -> tuple[list[str | None], list[str | None]]:
    codes = check_records(records.rec, t_now, BOUNDS)
    vectorised = [None if c < 0 else RECORD_REASONS[c] for c in codes.tolist()]
    one_by_one = [check_state(s, t_now, BOUNDS) for s in records.states()]
    return vectorised, one_by_one


def test_each_lie_gets_check_states_reason() -> None:
    lies = [
        state(),
        state(area="upside_down"),
        state(seq=-1),
        state(leg=10_000),
        state(t=11.0),  # future
        state(t=7.9),  # too old (beyond 40 periods)
        state(p=(50.0, 0.0), xi=(50.1, 0.0)),  # outside
        state(v_max=5.0),
        state(v=(3.0, 0.0), xi=(1.6, 0.0)),
        state(v_c=(0.0, 3.0)),
        state(l=0.0),
        state(l=2000.0),
        state(xi=(1.5, 0.0)),
        # several lies at once: the first check failed is the reason
        state(t=11.0, v_max=5.0, l=0.0),
        state(area="landed", v=(0.0, 0.0), xi=(1.0, 0.0), v_c=(0.0, 0.0)),
    ]
    vectorised, one_by_one = _verdicts(StateRecords.of_states("h", lies), 10.0)
    assert vectorised == one_by_one
    assert one_by_one[0] is None and all(r is not None for r in one_by_one[1:-1])
    assert one_by_one[-1] is None


def test_random_records_match_check_state_one_by_one() -> None:
    rng = np.random.default_rng(7)
    n = 4000
    good = StateRecords.of_states("h", [state()] * n).rec.copy()
    good["t"] = 10.0 + rng.normal(0.0, 0.2, n) - rng.choice([0.0, 0.0, 0.0, 1.9], n)  # some late
    good["p"] = rng.uniform([-4.0, -3.0], [13.0, 3.0], (n, 2))
    good["v"] = rng.normal(0.0, 0.7, (n, 2))
    good["l"] = rng.choice([0.0, 5.0, 5.0, 5.0, 1500.0], n)
    with np.errstate(divide="ignore", invalid="ignore"):
        exact = good["p"] + good["v"] / good["l"][:, None]
    good["xi"] = np.where(np.isfinite(exact), exact, 0.0) + rng.choice([0.0, 0.0, 0.01], (n, 1))
    good["v_c"] = rng.normal(0.0, 0.7, (n, 2))
    good["v_max"] = rng.choice([1.0, 1.0, 1.2], n)
    good["seq"] = rng.integers(-2, 50, n)
    good["leg"] = rng.choice([0, 3, -1, 10_000], n)
    good["area"] = rng.choice([b"tube", b"landed", b"left_ready", b"nowhere"], n)
    records = StateRecords("h", good)
    vectorised, one_by_one = _verdicts(records, 10.0)
    assert vectorised == one_by_one
    assert 0 < one_by_one.count(None) < n  # both kinds were drawn
    assert len(set(one_by_one) - {None}) == len(RECORD_REASONS)  # every reason was drawn


def test_a_batch_budget_spends_as_one_take_per_sender() -> None:
    alone, batched = SenderBudget(20.0, 3.0), SenderBudget(20.0, 3.0)
    senders = ["a", "b", "a", "a", "a", "b", "c"]
    assert batched.take_each(senders, 100.0) == [alone.take(s, 100.0) for s in senders]
    assert batched.take_each(["a"], 100.0) == [False]


def test_a_batch_budget_is_take_after_take_over_time_and_a_full_table() -> None:
    """take_each (its loop written out for speed) decides as take does, record by record:
    refills over time, a clock that steps back, senders repeated in a batch, and the least
    recently seen sender forgotten when the table is full."""
    rng = np.random.default_rng(11)
    alone, batched = SenderBudget(20.0, 3.0, max_senders=6), SenderBudget(20.0, 3.0, 6)
    wall = 100.0
    for _ in range(300):
        wall += float(rng.choice([0.0, 0.01, 0.05, 0.3, -0.02]))
        senders = [f"u{k}" for k in rng.integers(0, 9, int(rng.integers(0, 12)))]
        assert batched.take_each(senders, wall) == [alone.take(s, wall) for s in senders]
        assert batched._buckets == alone._buckets  # the same tokens, times and order


def test_a_fleets_bounds_keep_the_detection_radius_and_twice_r_a_plus_r_s() -> None:
    def fleet(r_d: float) -> Bounds:
        return Bounds.of_fleet([TUBE], [(-2.0, 0.0)], r_a=0.5, r_s=0.25, r_d=r_d, v_max=1.0,
                               timeout=0.25, period=0.05)  # fmt: skip

    def margin(m: float) -> Bounds:
        return Bounds.of_tubes([TUBE], [(-2.0, 0.0)], margin=m, v_max=1.0, timeout=0.25,
                               period=0.05)  # fmt: skip

    assert fleet(4.0) == margin(4.0)
    assert fleet(1.0) == margin(1.5) == fleet(math.inf)  # at least 2 (r_a + r_s)
