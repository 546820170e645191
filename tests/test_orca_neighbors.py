"""ORCA's neighbour scan (a distance bound by bisection, then a sort of the few within it)
against RVO2's rule written plainly: insert every observable agent in range into a sorted list
of at most max_neighbors (Agent::insertAgentNeighbor), in index order."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from crowdnav.sim.humans.orca_kernel import _scan_neighbors


@njit
def scan(position, observable, i, range_sq, max_neighbors):
    n = position.shape[1]
    nb_idx = np.full(n + 1, -1, dtype=np.int64)
    count = _scan_neighbors(position, observable, 0, i, position[0, i, 0], position[0, i, 1], range_sq,
                            max_neighbors, np.empty(n), nb_idx)
    return nb_idx[:count].copy()


def insert_agent_neighbors(position, observable, i, range_sq, max_neighbors):
    """RVO2's insertAgentNeighbor over agents 0..n-1, in plain Python."""
    px, py = position[0, i]
    neighbors: list[tuple[float, int]] = []
    for j in range(position.shape[1]):
        if j == i or not observable[0, j]:
            continue
        d_sq = (px - position[0, j, 0]) ** 2 + (py - position[0, j, 1]) ** 2
        if d_sq < range_sq:
            if len(neighbors) < max_neighbors:
                neighbors.append((d_sq, j))
            m = len(neighbors) - 1
            while m > 0 and d_sq < neighbors[m - 1][0]:
                neighbors[m] = neighbors[m - 1]
                m -= 1
            neighbors[m] = (d_sq, j)
            if len(neighbors) == max_neighbors:
                range_sq = neighbors[-1][0]
    return [j for _, j in neighbors]


def crowds():
    rng = np.random.default_rng(0)
    for n in (1, 2, 6, 30, 120):
        yield rng.uniform(-8, 8, (1, n, 2)), rng.random((1, n)) < 0.85  # random, some unobservable
    lattice = np.stack(np.meshgrid(np.arange(-6.0, 7.0), np.arange(-6.0, 7.0)), -1).reshape(1, -1, 2)
    yield lattice, np.ones(lattice.shape[:2], dtype=bool)  # exact distance ties everywhere
    yield np.zeros((1, 40, 2)), np.ones((1, 40), dtype=bool)  # all at one point: the bisection cannot separate


@pytest.mark.parametrize("max_neighbors", [1, 3, 10, 200])
@pytest.mark.parametrize("neighbor_dist", [0.5, 4.0, 10.0, 100.0])
def test_the_scan_returns_rvo2s_neighbours_in_rvo2s_order(max_neighbors, neighbor_dist):
    for position, observable in crowds():
        for i in range(position.shape[1]):
            expected = insert_agent_neighbors(position, observable, i, neighbor_dist**2, max_neighbors)
            assert scan(position, observable, i, neighbor_dist**2, max_neighbors).tolist() == expected
