"""Wall segments as RVO2 obstacle vertices, batched over envs.

RVO2 stores each obstacle as a cyclic list of vertices; a wall segment is a two-vertex obstacle
whose two edges (A->B and B->A) face opposite sides. Building RVO2's obstacle k-D tree splits
edges that cross the supporting line of another edge; the split changes which ORCA lines an
agent receives, so we replay the same splits here once per wall set (walls are static).

Derived from RVO2 (KdTree.cc, RVOSimulator.cc), Copyright 2008 University of North Carolina at
Chapel Hill, Apache License 2.0.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

RVO_EPSILON = 1e-5


class ObstacleArrays(NamedTuple):
    """RVO2 obstacle vertices of E envs, padded to M vertices.

    point: (E, M, 2) vertex positions; direction: (E, M, 2) unit vector to the next vertex;
    next_index, prev_index: (E, M) neighbouring vertices; convex: (E, M); vertex_count: (E,) vertices used.
    """

    point: np.ndarray
    direction: np.ndarray
    next_index: np.ndarray
    prev_index: np.ndarray
    convex: np.ndarray
    vertex_count: np.ndarray


def _left_of(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    return float((a[0] - c[0]) * (b[1] - a[1]) - (a[1] - c[1]) * (b[0] - a[0]))


def _det(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


class _Vertex:
    __slots__ = ("point", "direction", "next", "prev", "convex", "index")

    def __init__(self, point: np.ndarray, index: int) -> None:
        self.point = point
        self.direction = np.zeros(2)
        self.next: _Vertex = self
        self.prev: _Vertex = self
        self.convex = True
        self.index = index


def _split_recursive(edges: list[_Vertex], vertices: list[_Vertex]) -> None:
    """Replay RVO2's buildObstacleTreeRecursive for its side effect: splitting edges."""
    if not edges:
        return
    best, min_left, min_right = 0, len(edges), len(edges)
    for i, ei in enumerate(edges):
        left = right = 0
        for j, ej in enumerate(edges):
            if i == j:
                continue
            j1 = _left_of(ei.point, ei.next.point, ej.point)
            j2 = _left_of(ei.point, ei.next.point, ej.next.point)
            if j1 >= -RVO_EPSILON and j2 >= -RVO_EPSILON:
                left += 1
            elif j1 <= RVO_EPSILON and j2 <= RVO_EPSILON:
                right += 1
            else:
                left += 1
                right += 1
            if (max(left, right), min(left, right)) >= (max(min_left, min_right), min(min_left, min_right)):
                break
        if (max(left, right), min(left, right)) < (max(min_left, min_right), min(min_left, min_right)):
            min_left, min_right, best = left, right, i
    ei = edges[best]
    i1, i2 = ei.point, ei.next.point
    left_edges: list[_Vertex] = []
    right_edges: list[_Vertex] = []
    for j, ej in enumerate(edges):
        if j == best:
            continue
        j_next = ej.next
        j1 = _left_of(i1, i2, ej.point)
        j2 = _left_of(i1, i2, j_next.point)
        if j1 >= -RVO_EPSILON and j2 >= -RVO_EPSILON:
            left_edges.append(ej)
        elif j1 <= RVO_EPSILON and j2 <= RVO_EPSILON:
            right_edges.append(ej)
        else:
            t = _det(i2 - i1, ej.point - i1) / _det(i2 - i1, ej.point - j_next.point)
            split = _Vertex(ej.point + t * (j_next.point - ej.point), len(vertices))
            split.direction = ej.direction
            split.next, split.prev = j_next, ej
            ej.next = split
            j_next.prev = split
            vertices.append(split)
            if j1 > 0.0:
                left_edges.append(ej)
                right_edges.append(split)
            else:
                right_edges.append(ej)
                left_edges.append(split)
    _split_recursive(left_edges, vertices)
    _split_recursive(right_edges, vertices)


def _segment_vertices(walls: np.ndarray) -> list[_Vertex]:
    vertices: list[_Vertex] = []
    for x1, y1, x2, y2 in walls:
        a = _Vertex(np.array([x1, y1], dtype=np.float64), len(vertices))
        b = _Vertex(np.array([x2, y2], dtype=np.float64), len(vertices) + 1)
        length = np.hypot(x2 - x1, y2 - y1)
        if length <= 0.0:
            raise ValueError(f"wall segment {[x1, y1, x2, y2]} has zero length")
        a.direction = (b.point - a.point) / length
        b.direction = -a.direction
        a.next = a.prev = b
        b.next = b.prev = a
        vertices += [a, b]
    return vertices


def build_obstacles(walls: np.ndarray, active: np.ndarray | None = None) -> ObstacleArrays:
    """Turn wall segments into RVO2 obstacle vertices, with RVO2's k-D tree splits applied.

    Args:
        walls: (E, W, 4) segments [x1, y1, x2, y2] in metres.
        active: (E, W) which segments exist; all when None.
    """
    walls = np.asarray(walls, dtype=np.float64)
    n_envs = walls.shape[0]
    if active is None:
        active = np.ones(walls.shape[:2], dtype=bool)
    per_env = []
    for e in range(n_envs):
        vertices = _segment_vertices(walls[e][active[e]])
        _split_recursive(list(vertices), vertices)
        per_env.append(vertices)
    size = max([len(v) for v in per_env] + [0])
    point = np.zeros((n_envs, size, 2))
    direction = np.zeros((n_envs, size, 2))
    next_index = np.zeros((n_envs, size), dtype=np.int64)
    prev_index = np.zeros((n_envs, size), dtype=np.int64)
    convex = np.ones((n_envs, size), dtype=np.bool_)
    count = np.array([len(v) for v in per_env], dtype=np.int64)
    for e, vertices in enumerate(per_env):
        for v in vertices:
            point[e, v.index] = v.point
            direction[e, v.index] = v.direction
            next_index[e, v.index] = v.next.index
            prev_index[e, v.index] = v.prev.index
            convex[e, v.index] = v.convex
    return ObstacleArrays(point, direction, next_index, prev_index, convex, count)


def no_obstacles(n_envs: int) -> ObstacleArrays:
    """Obstacle arrays for E envs without walls."""
    return build_obstacles(np.zeros((n_envs, 0, 4)))
