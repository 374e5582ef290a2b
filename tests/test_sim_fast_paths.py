"""The simulator's fast paths (issue 10) against what they replace."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from utm.report.metrics import MetricsAccumulator, kd_tree
from utm.sim.departures import clear_to_enter


def _reference_clear(starts: np.ndarray, xi_flying: np.ndarray, r_s: float) -> np.ndarray:
    """clear_to_enter before issue 10: every candidate checked, all candidate pairs formed."""
    ok = np.ones(len(starts), dtype=bool)
    if len(starts) == 0:
        return ok
    if len(xi_flying):
        d, _ = cKDTree(xi_flying).query(starts, k=1)
        ok &= d >= 2.0 * r_s
    if len(starts) > 1:
        pairs = cKDTree(starts).query_pairs(2.0 * r_s, output_type="ndarray")
        ok[np.unique(pairs.max(axis=1))] = False
    return ok


@pytest.mark.parametrize("seed", range(30))
def test_grouped_departure_check_is_the_old_check(seed: int) -> None:
    rng = np.random.default_rng(seed)
    spots = rng.uniform(0, 60, (rng.integers(1, 12), 2))
    k = int(rng.integers(0, 80))
    starts = spots[rng.integers(0, len(spots), k)]  # many queued at the same starts
    xi_flying = rng.uniform(0, 60, (int(rng.integers(0, 40)), 2))
    want = _reference_clear(starts, xi_flying, 2.0)
    np.testing.assert_array_equal(clear_to_enter(starts, xi_flying, 2.0), want)
    if len(xi_flying):
        tree = kd_tree(xi_flying)
        np.testing.assert_array_equal(clear_to_enter(starts, xi_flying, 2.0, tree), want)


def test_an_idle_snapshot_changes_what_an_empty_update_did() -> None:
    """Zero flying rows: the shortcut leaves the accumulator as the full update would."""
    rng = np.random.default_rng(1)
    n = 6
    fast = MetricsAccumulator(n, 2.0, control_period_s=0.05, stall_window_s=1.0)
    p = rng.uniform(0, 10, (n, 2))
    p1, p2 = np.zeros((n, 2)), np.tile([100.0, 0.0], (n, 1))
    r_t, leg = np.full(n, 5.0), np.zeros(n, dtype=np.int64)
    fast.update(0.0, p, p, np.ones(n, bool), p1, p2, r_t, leg)
    fast.update(0.05, p, p, np.zeros(n, bool), p1, p2, r_t, leg)
    assert fast._pairs_in_violation.size == 0 and fast._phys_in_violation.size == 0
    assert not fast.stalled.any()
    assert fast.snapshots == 2
    s = fast.series
    assert s["n_flying"].tolist() == [6.0, 0.0]
    assert np.isinf(s["min_filtered_separation"][1])


@pytest.mark.parametrize("seed", range(20))
def test_bounded_nearest_minima_are_exact(seed: int) -> None:
    from utm.report.metrics import _nearest_minima, nearest_distances

    rng = np.random.default_rng(seed)
    m = int(rng.integers(33, 400))
    points = rng.uniform(0, float(rng.choice([20.0, 500.0, 1e5])), (m, 2))
    tree = kd_tree(points)
    exact = nearest_distances(points, tree)
    mask = rng.random(m) < 0.3
    for bound in (0.5, 8.0, 1e9):
        nn = nearest_distances(points, tree, bound)
        below = exact < bound
        np.testing.assert_array_equal(nn[below], exact[below])
        assert np.all(np.isinf(nn[~below]))
        want = exact[mask].min() if mask.any() else np.inf
        assert _nearest_minima(nn, points, tree, bound, mask) == (exact.min(), want)


@pytest.mark.parametrize("seed", range(20))
def test_grid_nearest_is_the_trees_bit_for_bit(seed: int) -> None:
    from utm.report.nearest import nearest_within

    rng = np.random.default_rng(seed)
    scale = float(rng.choice([5.0, 60.0, 3000.0, 1e6]))
    ref = rng.uniform(-scale, scale, (int(rng.integers(1, 600)), 2))
    ref[rng.random(len(ref)) < 0.05] = ref[0]  # coincident points: distance 0
    query = rng.uniform(-1.2 * scale, 1.2 * scale, (int(rng.integers(1, 300)), 2))
    tree = cKDTree(ref)
    for bound in (0.3, 4.0, 8.0, 50.0):
        d, _ = tree.query(query, k=1)
        want = np.where(d < bound, d, np.inf)
        np.testing.assert_array_equal(nearest_within(ref, query, bound), want)
        if len(ref) > 1:
            d2, _ = tree.query(ref, k=2)
            want = np.where(d2[:, 1] < bound, d2[:, 1], np.inf)
            np.testing.assert_array_equal(nearest_within(ref, None, bound), want)


@pytest.mark.parametrize("seed", range(10))
def test_first_of_each_start_is_numpys_unique(seed: int) -> None:
    from utm.sim.departures import _first_of_each

    rng = np.random.default_rng(seed)
    spots = rng.uniform(-100, 100, (int(rng.integers(1, 30)), 2))
    spots[0] = [0.0, 5.0]
    spots[-1] = [-0.0, 5.0]  # equal to the first as numbers
    points = spots[rng.integers(0, len(spots), int(rng.integers(1, 400)))]
    _, want = np.unique(points, axis=0, return_index=True)
    np.testing.assert_array_equal(_first_of_each(points), np.sort(want))
