"""The neighbour filter of agents and hosts (``utm.fleet.uav.pilot.heard_pairs``), a unit test
outside the fleet marker: the law's neighbours of M own UAVs among the states heard are those
with xi within r_a + r_s plus the state's reach, position within r_d, never a UAV's own state
heard back (issue 11: the agent's filter had no test; deleting it passed the suite)."""

from __future__ import annotations

import numpy as np
import pytest

from utm.fleet.uav.pilot import heard_pairs


def _brute_force(xi, p, xi_h, p_h, reach, self_row, r_avoid, r_d) -> set[tuple[int, int]]:
    return {
        (i, k)
        for i in range(len(xi))
        for k in range(len(xi_h))
        if np.linalg.norm(xi_h[k] - xi[i]) <= r_avoid + reach[k]
        and np.linalg.norm(p_h[k] - p[i]) <= r_d
        and self_row[k] != i
    }


@pytest.mark.parametrize("seed", [3, 4, 5])
def test_heard_pairs_match_a_brute_force(seed: int) -> None:
    rng = np.random.default_rng(seed)
    xi, p = rng.uniform(0, 20, (7, 2)), rng.uniform(0, 20, (7, 2))
    xi_h, p_h = rng.uniform(0, 20, (30, 2)), rng.uniform(0, 20, (30, 2))
    reach = rng.uniform(0, 2, 30) * (rng.uniform(size=30) < 0.3)
    self_row = np.full(30, -1, dtype=np.intp)
    self_row[[0, 5, 9]] = [0, 3, 6]
    xi_h[[0, 5, 9]] = xi[[0, 3, 6]]  # own states heard back: never one's own neighbour
    owner, j = heard_pairs(xi, p, xi_h, reach, p_h, self_row, 4.0, 9.0)
    want = _brute_force(xi, p, xi_h, p_h, reach, self_row, 4.0, 9.0)
    assert set(zip(owner.tolist(), j.tolist(), strict=True)) == want
    assert (0, 0) not in want and (3, 5) not in want
    # Each of the three conditions removes pairs here: none of them is idle in this test.
    assert want != _brute_force(xi, p, xi_h, p_h, np.zeros(30), self_row, 4.0, 9.0)
    assert want != _brute_force(xi, p, xi_h, p_h, reach, self_row, 4.0, np.inf)
    assert want != _brute_force(xi, p, xi_h, p_h, reach, np.full(30, -1), 4.0, 9.0)


def test_an_agent_hears_its_neighbour_and_not_itself() -> None:
    # M = 1 (an agent): its own state heard back, a neighbour at 3.9 m (r_a + r_s = 4), one
    # at 4.1 m whose reach of 0.2 m brings it in, one at 4.1 m without, one beyond r_d.
    xi = p = np.array([[0.0, 0.0]])
    xi_h = np.array([[0.0, 0.0], [3.9, 0.0], [0.0, 4.1], [-4.1, 0.0], [0.0, -3.0]])
    p_h = xi_h.copy()
    p_h[4] = (0.0, -9.5)  # its xi is near, its position beyond r_d = 9
    reach = np.array([0.0, 0.0, 0.2, 0.0, 0.0])
    self_row = np.array([0, -1, -1, -1, -1], dtype=np.intp)
    owner, j = heard_pairs(xi, p, xi_h, reach, p_h, self_row, 4.0, 9.0)
    assert owner.tolist() == [0, 0] and sorted(j.tolist()) == [1, 2]
    nobody = heard_pairs(xi, p, xi_h[:0], reach[:0], p_h[:0], self_row[:0], 4.0, 9.0)
    assert nobody[0].size == nobody[1].size == 0
