"""The receive path of a host on arrays: ``Inbox.put_many`` (one lock and one queue item per
batch) and ``NeighbourTable.expire`` deciding on all its silent neighbours at once. Both must
decide exactly as the per-state code they replace (written out here as the reference)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from utm.fleet.uav.neighbours import Inbox, NeighbourTable
from utm.fleet.wire.protocol import State

PERIOD = 0.05
TIMEOUT = 5 * PERIOD
R_D = 11.0

BASE = State(
    uav="u", seq=0, t=0.0, wall=0.0, p=(0.0, 0.0), v=(0.0, 0.0), xi=(0.0, 0.0),
    v_c=(0.0, 0.0), l=5.0, v_max=10.0, leg=0, tube="t", area="tube",
)  # fmt: skip


def _states(n: int, t: float) -> list[State]:
    return [replace(BASE, uav=f"u{k}", seq=k, t=t) for k in range(n)]


@pytest.mark.parametrize(("drop", "delay"), [(0.0, 0.0), (0.3, 0.0), (0.5, 0.12)])
def test_put_many_is_put_of_each_in_turn(drop: float, delay: float) -> None:
    one, many = Inbox(drop, delay, seed=7), Inbox(drop, delay, seed=7)
    arrivals = [(0.00, 5), (0.01, 3), (0.05, 0), (0.06, 8), (0.20, 4)]
    for n, (t, size) in enumerate(arrivals):
        batch = [replace(s, uav=f"{s.uav}-{n}") for s in _states(size, t)]
        kept = [one.put(s, t, 100.0 + t) for s in batch]
        assert many.put_many(batch, t, 100.0 + t) == sum(kept)
    assert one.counts == many.counts
    for t_now in (0.0, 0.06, 0.1, 0.3, 1.0):  # due in the same order, with their wall times
        assert [(s.uav, w) for s, w in many.take(t_now)] == [(s.uav, w) for s, w in one.take(t_now)]
    if drop:
        assert many.counts.dropped > 0


def _reference_let_go(
    table: NeighbourTable, held: list[State], here: np.ndarray, regions: tuple | None
) -> set[str]:
    """The per-state rule expire applied before it worked on arrays."""
    out = set()
    for s in held:
        far = float(np.hypot(s.p[0] - here[:, 0], s.p[1] - here[:, 1]).min())
        speed = max(s.v_max, math.hypot(*s.v_c))
        cap = speed * (TIMEOUT - PERIOD)
        inside = False
        if regions is not None:
            c, r = np.asarray(regions[0]), np.asarray(regions[1])
            inside = bool(np.any(np.hypot(s.p[0] - c[:, 0], s.p[1] - c[:, 1]) - r <= cap))
        if far - cap > R_D and not inside:
            out.add(s.uav)
    return out


@pytest.mark.parametrize("listeners", [3, 400])  # a few: pairwise distances; many: the tree
@pytest.mark.parametrize("with_regions", [False, True])
def test_expire_lets_go_exactly_the_silent_ones_out_of_every_disk(
    listeners: int, with_regions: bool
) -> None:
    rng = np.random.default_rng(3)
    table = NeighbourTable(TIMEOUT, 2000, period=PERIOD, hold_silent=True)
    silent = [
        replace(BASE, uav=f"s{k}", t=10.0, p=tuple(rng.uniform(0, 400, 2)),
                v_c=tuple(rng.uniform(-12, 12, 2)))
        for k in range(300)
    ]  # fmt: skip
    fresh = [replace(BASE, uav=f"f{k}", t=10.3, p=tuple(rng.uniform(0, 400, 2))) for k in range(50)]
    for s in silent + fresh:
        assert table.offer(s, s.t)  # each heard when sent: the silent ones then fell silent
    table.token("alive", "s0", False, 10.3)  # ended unannounced: held wherever it is
    here = rng.uniform(0, 400, (listeners, 2))
    regions = ([(100.0, 100.0), (300.0, 250.0)], [40.0, 25.0]) if with_regions else None
    table.listen(here, R_D, regions)
    expected = _reference_let_go(table, silent[1:], here, regions)
    assert 0 < len(expected) < 299  # the case decides both ways
    table.expire(10.3)
    kept = {s.uav for s in table.states(10.3)}
    assert kept == {s.uav for s in silent + fresh} - expected
    assert (
        table.left == len(expected) and table.expired == 300 and table.silent == 300 - len(expected)
    )
