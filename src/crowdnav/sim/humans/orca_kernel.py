"""ORCA (optimal reciprocal collision avoidance) as one numba kernel over envs and agents.

A line-by-line port of RVO2's Agent.cc (van den Berg, Guy, Lin, Manocha), with the k-D tree
replaced by an exact k-nearest search (a scan of all agents, plain or bounded, or a uniform grid
for large crowds: see GRID_MIN_AGENTS), which returns the same neighbours in the same (distance)
order. Lines are rows [point_x, point_y, direction_x, direction_y].

Derived from RVO2 (Agent.cc, KdTree.cc), Copyright 2008 University of North Carolina at Chapel
Hill, licensed under the Apache License, Version 2.0.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from crowdnav.sim.env_threads import env_chunks, run_over_envs
from crowdnav.sim.jit import kernel
from crowdnav.sim.obstacles import ObstacleArrays

RVO_EPSILON = 1e-5

# Constants passed to the helpers below are wrapped (np.int64(0), np.bool_(True)): numba would
# otherwise compile one specialisation per literal value, which costs seconds on a first run.


@njit(cache=True, inline="always")
def _det(ax, ay, bx, by):
    return ax * by - ay * bx


@kernel
def _linear_program1(lines, line_no, radius, opt_x, opt_y, direction_opt):
    px, py, dx, dy = lines[line_no, 0], lines[line_no, 1], lines[line_no, 2], lines[line_no, 3]
    dot = px * dx + py * dy
    disc = dot * dot + radius * radius - (px * px + py * py)
    if disc < 0.0:
        return False, 0.0, 0.0
    sq = math.sqrt(disc)
    t_left = -dot - sq
    t_right = -dot + sq
    for i in range(line_no):
        denominator = _det(dx, dy, lines[i, 2], lines[i, 3])
        numerator = _det(lines[i, 2], lines[i, 3], px - lines[i, 0], py - lines[i, 1])
        if abs(denominator) <= RVO_EPSILON:
            if numerator < 0.0:
                return False, 0.0, 0.0
            continue
        t = numerator / denominator
        if denominator >= 0.0:
            t_right = min(t_right, t)
        else:
            t_left = max(t_left, t)
        if t_left > t_right:
            return False, 0.0, 0.0
    if direction_opt:
        if opt_x * dx + opt_y * dy > 0.0:
            return True, px + t_right * dx, py + t_right * dy
        return True, px + t_left * dx, py + t_left * dy
    t = dx * (opt_x - px) + dy * (opt_y - py)
    if t < t_left:
        t = t_left
    elif t > t_right:
        t = t_right
    return True, px + t * dx, py + t * dy


@kernel
def _linear_program2(lines, n_lines, radius, opt_x, opt_y, direction_opt):
    """Returns (index of the first line that failed or n_lines, result x, result y)."""
    if direction_opt:
        rx, ry = opt_x * radius, opt_y * radius
    elif opt_x * opt_x + opt_y * opt_y > radius * radius:
        norm = math.sqrt(opt_x * opt_x + opt_y * opt_y)
        rx, ry = opt_x / norm * radius, opt_y / norm * radius
    else:
        rx, ry = opt_x, opt_y
    for i in range(n_lines):
        if _det(lines[i, 2], lines[i, 3], lines[i, 0] - rx, lines[i, 1] - ry) > 0.0:
            ok, nx, ny = _linear_program1(lines, i, radius, opt_x, opt_y, direction_opt)
            if not ok:
                return i, rx, ry
            rx, ry = nx, ny
    return n_lines, rx, ry


@kernel
def _linear_program3(lines, n_lines, n_obst_lines, begin_line, radius, rx, ry, proj):
    distance = 0.0
    for i in range(begin_line, n_lines):
        ix, iy, idx, idy = lines[i, 0], lines[i, 1], lines[i, 2], lines[i, 3]
        if _det(idx, idy, ix - rx, iy - ry) > distance:
            n_proj = n_obst_lines
            for k in range(n_obst_lines):
                for c in range(4):  # element by element: a slice copy compiles numba's shape-error formatting
                    proj[k, c] = lines[k, c]
            for j in range(n_obst_lines, i):
                jx, jy, jdx, jdy = lines[j, 0], lines[j, 1], lines[j, 2], lines[j, 3]
                determinant = _det(idx, idy, jdx, jdy)
                if abs(determinant) <= RVO_EPSILON:
                    if idx * jdx + idy * jdy > 0.0:
                        continue
                    lpx, lpy = 0.5 * (ix + jx), 0.5 * (iy + jy)
                else:
                    s = _det(jdx, jdy, ix - jx, iy - jy) / determinant
                    lpx, lpy = ix + s * idx, iy + s * idy
                ddx, ddy = jdx - idx, jdy - idy
                norm = math.sqrt(ddx * ddx + ddy * ddy)
                proj[n_proj, 0] = lpx
                proj[n_proj, 1] = lpy
                proj[n_proj, 2] = ddx / norm
                proj[n_proj, 3] = ddy / norm
                n_proj += 1
            fail, nx, ny = _linear_program2(proj, n_proj, radius, -idy, idx, np.bool_(True))
            if fail >= n_proj:
                rx, ry = nx, ny
            # else: floating point error; RVO2 keeps the current result.
            distance = _det(idx, idy, ix - rx, iy - ry)
    return rx, ry


@kernel
def _obstacle_lines(px, py, vx, vy, radius, time_horizon_obst, max_speed, e,
                    o_point, o_dir, o_next, o_prev, o_convex, o_count,
                    obst_dist, obst_idx, lines):
    """Fill `lines` with the obstacle ORCA lines of one agent; returns their count."""
    range_sq = (time_horizon_obst * max_speed + radius) ** 2
    n_obst = 0
    for k in range(o_count[e]):
        k2 = o_next[e, k]
        ax, ay = o_point[e, k, 0], o_point[e, k, 1]
        bx, by = o_point[e, k2, 0], o_point[e, k2, 1]
        left_of_line = _det(ax - px, ay - py, bx - ax, by - ay)
        seg_sq = (bx - ax) ** 2 + (by - ay) ** 2
        if left_of_line >= 0.0 or left_of_line * left_of_line / seg_sq >= range_sq:
            continue  # RVO2 only sees an edge from its right side, within range.
        r = ((px - ax) * (bx - ax) + (py - ay) * (by - ay)) / seg_sq
        if r < 0.0:
            dist_sq = (px - ax) ** 2 + (py - ay) ** 2
        elif r > 1.0:
            dist_sq = (px - bx) ** 2 + (py - by) ** 2
        else:
            dist_sq = (px - ax - r * (bx - ax)) ** 2 + (py - ay - r * (by - ay)) ** 2
        if dist_sq < range_sq:
            m = n_obst
            while m > 0 and dist_sq < obst_dist[m - 1]:
                obst_dist[m] = obst_dist[m - 1]
                obst_idx[m] = obst_idx[m - 1]
                m -= 1
            obst_dist[m] = dist_sq
            obst_idx[m] = k
            n_obst += 1

    inv_th = 1.0 / time_horizon_obst
    radius_sq = radius * radius
    n_lines = 0
    for q in range(n_obst):
        o1 = obst_idx[q]
        o2 = o_next[e, o1]
        rp1x, rp1y = o_point[e, o1, 0] - px, o_point[e, o1, 1] - py
        rp2x, rp2y = o_point[e, o2, 0] - px, o_point[e, o2, 1] - py
        covered = False
        for j in range(n_lines):
            if (_det(inv_th * rp1x - lines[j, 0], inv_th * rp1y - lines[j, 1], lines[j, 2], lines[j, 3])
                    - inv_th * radius >= -RVO_EPSILON
                    and _det(inv_th * rp2x - lines[j, 0], inv_th * rp2y - lines[j, 1], lines[j, 2], lines[j, 3])
                    - inv_th * radius >= -RVO_EPSILON):
                covered = True
                break
        if covered:
            continue
        dist_sq1 = rp1x * rp1x + rp1y * rp1y
        dist_sq2 = rp2x * rp2x + rp2y * rp2y
        ovx, ovy = o_point[e, o2, 0] - o_point[e, o1, 0], o_point[e, o2, 1] - o_point[e, o1, 1]
        s = (-rp1x * ovx - rp1y * ovy) / (ovx * ovx + ovy * ovy)
        dist_sq_line = (-rp1x - s * ovx) ** 2 + (-rp1y - s * ovy) ** 2

        if s < 0.0 and dist_sq1 <= radius_sq:
            if o_convex[e, o1]:
                norm = math.sqrt(dist_sq1)
                lines[n_lines, 0] = 0.0
                lines[n_lines, 1] = 0.0
                lines[n_lines, 2] = -rp1y / norm
                lines[n_lines, 3] = rp1x / norm
                n_lines += 1
            continue
        if s > 1.0 and dist_sq2 <= radius_sq:
            if o_convex[e, o2] and _det(rp2x, rp2y, o_dir[e, o2, 0], o_dir[e, o2, 1]) >= 0.0:
                norm = math.sqrt(dist_sq2)
                lines[n_lines, 0] = 0.0
                lines[n_lines, 1] = 0.0
                lines[n_lines, 2] = -rp2y / norm
                lines[n_lines, 3] = rp2x / norm
                n_lines += 1
            continue
        if 0.0 <= s <= 1.0 and dist_sq_line <= radius_sq:
            lines[n_lines, 0] = 0.0
            lines[n_lines, 1] = 0.0
            lines[n_lines, 2] = -o_dir[e, o1, 0]
            lines[n_lines, 3] = -o_dir[e, o1, 1]
            n_lines += 1
            continue

        if s < 0.0 and dist_sq_line <= radius_sq:
            if not o_convex[e, o1]:
                continue
            o2 = o1
            leg1 = math.sqrt(dist_sq1 - radius_sq)
            llx = (rp1x * leg1 - rp1y * radius) / dist_sq1
            lly = (rp1x * radius + rp1y * leg1) / dist_sq1
            rlx = (rp1x * leg1 + rp1y * radius) / dist_sq1
            rly = (-rp1x * radius + rp1y * leg1) / dist_sq1
        elif s > 1.0 and dist_sq_line <= radius_sq:
            if not o_convex[e, o2]:
                continue
            o1 = o2
            leg2 = math.sqrt(dist_sq2 - radius_sq)
            llx = (rp2x * leg2 - rp2y * radius) / dist_sq2
            lly = (rp2x * radius + rp2y * leg2) / dist_sq2
            rlx = (rp2x * leg2 + rp2y * radius) / dist_sq2
            rly = (-rp2x * radius + rp2y * leg2) / dist_sq2
        else:
            if o_convex[e, o1]:
                leg1 = math.sqrt(dist_sq1 - radius_sq)
                llx = (rp1x * leg1 - rp1y * radius) / dist_sq1
                lly = (rp1x * radius + rp1y * leg1) / dist_sq1
            else:
                llx, lly = -o_dir[e, o1, 0], -o_dir[e, o1, 1]
            if o_convex[e, o2]:
                leg2 = math.sqrt(dist_sq2 - radius_sq)
                rlx = (rp2x * leg2 + rp2y * radius) / dist_sq2
                rly = (-rp2x * radius + rp2y * leg2) / dist_sq2
            else:
                rlx, rly = o_dir[e, o1, 0], o_dir[e, o1, 1]

        left_neighbor = o_prev[e, o1]
        left_foreign = False
        right_foreign = False
        if o_convex[e, o1] and _det(llx, lly, -o_dir[e, left_neighbor, 0], -o_dir[e, left_neighbor, 1]) >= 0.0:
            llx, lly = -o_dir[e, left_neighbor, 0], -o_dir[e, left_neighbor, 1]
            left_foreign = True
        if o_convex[e, o2] and _det(rlx, rly, o_dir[e, o2, 0], o_dir[e, o2, 1]) <= 0.0:
            rlx, rly = o_dir[e, o2, 0], o_dir[e, o2, 1]
            right_foreign = True

        lcx, lcy = inv_th * (o_point[e, o1, 0] - px), inv_th * (o_point[e, o1, 1] - py)
        rcx, rcy = inv_th * (o_point[e, o2, 0] - px), inv_th * (o_point[e, o2, 1] - py)
        cvx, cvy = rcx - lcx, rcy - lcy
        same = o1 == o2
        if same:
            t = 0.5
        else:
            t = ((vx - lcx) * cvx + (vy - lcy) * cvy) / (cvx * cvx + cvy * cvy)
        t_left = (vx - lcx) * llx + (vy - lcy) * lly
        t_right = (vx - rcx) * rlx + (vy - rcy) * rly

        if (t < 0.0 and t_left < 0.0) or (same and t_left < 0.0 and t_right < 0.0):
            wx, wy = vx - lcx, vy - lcy
            norm = math.sqrt(wx * wx + wy * wy)
            ux, uy = wx / norm, wy / norm
            lines[n_lines, 0] = lcx + radius * inv_th * ux
            lines[n_lines, 1] = lcy + radius * inv_th * uy
            lines[n_lines, 2] = uy
            lines[n_lines, 3] = -ux
            n_lines += 1
            continue
        if t > 1.0 and t_right < 0.0:
            wx, wy = vx - rcx, vy - rcy
            norm = math.sqrt(wx * wx + wy * wy)
            ux, uy = wx / norm, wy / norm
            lines[n_lines, 0] = rcx + radius * inv_th * ux
            lines[n_lines, 1] = rcy + radius * inv_th * uy
            lines[n_lines, 2] = uy
            lines[n_lines, 3] = -ux
            n_lines += 1
            continue

        inf = np.inf
        if t < 0.0 or t > 1.0 or same:
            d_cut = inf
        else:
            d_cut = (vx - lcx - t * cvx) ** 2 + (vy - lcy - t * cvy) ** 2
        d_left = inf if t_left < 0.0 else (vx - lcx - t_left * llx) ** 2 + (vy - lcy - t_left * lly) ** 2
        d_right = inf if t_right < 0.0 else (vx - rcx - t_right * rlx) ** 2 + (vy - rcy - t_right * rly) ** 2

        if d_cut <= d_left and d_cut <= d_right:
            ldx, ldy = -o_dir[e, o1, 0], -o_dir[e, o1, 1]
            lines[n_lines, 0] = lcx + radius * inv_th * -ldy
            lines[n_lines, 1] = lcy + radius * inv_th * ldx
            lines[n_lines, 2] = ldx
            lines[n_lines, 3] = ldy
            n_lines += 1
            continue
        if d_left <= d_right:
            if left_foreign:
                continue
            lines[n_lines, 0] = lcx + radius * inv_th * -lly
            lines[n_lines, 1] = lcy + radius * inv_th * llx
            lines[n_lines, 2] = llx
            lines[n_lines, 3] = lly
            n_lines += 1
            continue
        if right_foreign:
            continue
        ldx, ldy = -rlx, -rly
        lines[n_lines, 0] = rcx + radius * inv_th * -ldy
        lines[n_lines, 1] = rcy + radius * inv_th * ldx
        lines[n_lines, 2] = ldx
        lines[n_lines, 3] = ldy
        n_lines += 1
    return n_lines


# Which neighbour search, by agents per env (`python benchmarks/bench_orca_neighbors.py` times the
# three on the same crowds): the bounded scan is the fastest up to 200 humans and the grid from
# about 300. Below BOUNDED_MIN_AGENTS the plain scan is as fast as the bounded one and compiles
# in a fraction of its time (a first run of CrowdNav's 5 humans compiles only the plain scan).
BOUNDED_MIN_AGENTS = 8
GRID_MIN_AGENTS = 300


@kernel
def _build_grid(position, observable, e, cell_start, cell_items):
    """Bucket env e's observable agents into a uniform grid (counting sort).

    Returns (x0, y0, cell size, cells in x, cells in y); cell_start must hold >= 4 * A + 1 ints.
    """
    n_agents = position.shape[1]
    x0, y0, x1, y1 = np.inf, np.inf, -np.inf, -np.inf
    count = 0
    for j in range(n_agents):
        if observable[e, j]:
            x0 = min(x0, position[e, j, 0])
            x1 = max(x1, position[e, j, 0])
            y0 = min(y0, position[e, j, 1])
            y1 = max(y1, position[e, j, 1])
            count += 1
    if count == 0:
        return 0.0, 0.0, 1.0, 0, 0
    # About two agents per cell, and never more cells than the buffer holds.
    cell = max(math.sqrt(max((x1 - x0) * (y1 - y0), 1e-6) * 2.0 / count), 1e-3)
    nx = int((x1 - x0) / cell) + 1
    ny = int((y1 - y0) / cell) + 1
    while nx * ny > cell_start.shape[0] - 1:
        cell *= 1.5
        nx = int((x1 - x0) / cell) + 1
        ny = int((y1 - y0) / cell) + 1
    n_cells = nx * ny
    cell_start[: n_cells + 1] = 0
    for j in range(n_agents):
        if observable[e, j]:
            c = int((position[e, j, 1] - y0) / cell) * nx + int((position[e, j, 0] - x0) / cell)
            cell_start[c + 1] += 1
    for c in range(n_cells):
        cell_start[c + 1] += cell_start[c]
    fill = cell_start[:n_cells].copy()
    for j in range(n_agents):
        if observable[e, j]:
            c = int((position[e, j, 1] - y0) / cell) * nx + int((position[e, j, 0] - x0) / cell)
            cell_items[fill[c]] = j
            fill[c] += 1
    return x0, y0, cell, nx, ny


@kernel
def _insert_neighbor(j, d_sq, n_nb, max_neighbors, range_sq, nb_dist, nb_idx):
    """RVO2's insertAgentNeighbor for d_sq < range_sq: keep the max_neighbors closest, sorted.

    Returns the new (count, range_sq); the caller tests d_sq < range_sq, the common rejection.
    """
    if n_nb < max_neighbors:
        n_nb += 1
    m = n_nb - 1
    while m > 0 and d_sq < nb_dist[m - 1]:
        nb_dist[m] = nb_dist[m - 1]
        nb_idx[m] = nb_idx[m - 1]
        m -= 1
    nb_dist[m] = d_sq
    nb_idx[m] = j
    if n_nb == max_neighbors:
        range_sq = nb_dist[n_nb - 1]
    return n_nb, range_sq


# The scan's distance bound: at least max_neighbors agents closer, and at most this many more.
BOUND_SLACK = 2


@kernel
def _scan_neighbors(position, observable, e, i, px, py, range_sq, max_neighbors, d_row, nb_idx):
    """RVO2's k nearest neighbours of agent i at (px, py) by a scan of all agents: the
    max_neighbors closest observable others within range_sq, into nb_idx (room for every agent)
    sorted by distance, ties in index order (RVO2's sorted insertion keeps them so); returns
    their count.

    Inserting every agent in range into a sorted list costs a mispredicted branch and a shift
    each (about k (1 + ln(n / k)) inserts in random order: 26 of 50), so a distance bound comes
    first: bisection on branch-free counts finds one with at least max_neighbors agents closer
    and at most BOUND_SLACK more, and only those are sorted. Every agent of the result is closer
    than the bound, so the result is the plain scan's, bit for bit (`tests/test_orca_neighbors.py`).
    """
    n_agents = position.shape[1]
    count = 0
    for j in range(n_agents):
        d_sq = (px - position[e, j, 0]) ** 2 + (py - position[e, j, 1]) ** 2
        d_row[j] = d_sq if j != i and observable[e, j] else np.inf
        count += d_row[j] < range_sq
    bound, low = range_sq, 0.0
    for _ in range(64 if count > max_neighbors + BOUND_SLACK else 0):  # (exact ties may not separate)
        mid = 0.5 * (low + bound)
        count = 0
        for j in range(n_agents):
            count += d_row[j] < mid
        if count < max_neighbors:
            low = mid
        else:
            bound = mid
            if count <= max_neighbors + BOUND_SLACK:
                break
    m = 0
    for j in range(n_agents):  # branch-free compaction of the agents within the bound
        nb_idx[m] = j
        m += d_row[j] < bound
    for q in range(1, m):  # stable insertion sort by distance
        j = nb_idx[q]
        p = q
        while p > 0 and d_row[j] < d_row[nb_idx[p - 1]]:
            nb_idx[p] = nb_idx[p - 1]
            p -= 1
        nb_idx[p] = j
    return m if m < max_neighbors else max_neighbors


@kernel
def _grid_neighbors(position, e, i, px, py, range_sq, max_neighbors, grid, cell_start, cell_items,
                    nb_dist, nb_idx):
    """Exact k-nearest search over the grid: rings of cells outward until none can be closer."""
    x0, y0, cell, nx, ny = grid
    cx = int(math.floor((px - x0) / cell))
    cy = int(math.floor((py - y0) / cell))
    reach = max(max(cx, nx - 1 - cx), max(cy, ny - 1 - cy))
    n_nb = np.int64(0)
    ring = 0
    while ring <= reach:
        gap = (ring - 1) * cell  # no point of ring `ring` is closer than this
        if gap > 0.0 and gap * gap >= range_sq:
            break
        for gy in range(max(cy - ring, 0), min(cy + ring, ny - 1) + 1):
            edge_row = gy == cy - ring or gy == cy + ring
            step = 1 if edge_row else 2 * ring
            gx = cx - ring
            while gx <= cx + ring:
                if 0 <= gx < nx:
                    c = gy * nx + gx
                    for k in range(cell_start[c], cell_start[c + 1]):
                        j = cell_items[k]
                        if j != i:
                            d_sq = (px - position[e, j, 0]) ** 2 + (py - position[e, j, 1]) ** 2
                            if d_sq < range_sq:
                                n_nb, range_sq = _insert_neighbor(j, d_sq, n_nb, max_neighbors, range_sq,
                                                                  nb_dist, nb_idx)
                gx += step if step > 0 else 1
        ring += 1
    return n_nb


class ORCAAgents(NamedTuple):
    """The agents of E envs, A each, as ORCA reads them."""

    position: np.ndarray  # (E, A, 2) metres
    velocity: np.ndarray  # (E, A, 2) m/s
    radius: np.ndarray  # (E, A) metres, already inflated
    max_speed: np.ndarray  # (E, A) m/s
    pref_velocity: np.ndarray  # (E, A, 2) m/s
    compute: np.ndarray  # (E, A) bool: agents whose velocity is computed; others keep theirs in `out`
    observable: np.ndarray  # (E, A) bool: agents others react to (not inactive ones nor an invisible robot)


class ORCASettings(NamedTuple):
    """RVO2's parameters shared by every agent, and the step."""

    neighbor_dist: float  # metres
    max_neighbors: int
    time_horizon: float  # seconds
    time_horizon_obst: float  # seconds
    time_step: float  # seconds


def orca_velocities(agents: ORCAAgents, settings: ORCASettings, obstacles: ObstacleArrays, out: np.ndarray,
                    grid_min_agents: int = GRID_MIN_AGENTS, bounded_min_agents: int = BOUNDED_MIN_AGENTS) -> None:
    """New ORCA velocities (E, A, 2) into `out` of every agent with `compute` set, in every env,
    with the walls of `obstacles` (`crowdnav.sim.obstacles.build_obstacles`).

    grid_min_agents: from this many agents per env on, neighbours are found through a uniform grid
    (same neighbours, same order as the brute-force scan, up to exact distance ties);
    bounded_min_agents: from this many agents per env on (below the grid), by the bounded scan
    (`_scan_neighbors`: the same neighbours in the same order as the plain scan).
    """
    walls, search = kernel_options(obstacles, agents.position.shape[1], grid_min_agents, bounded_min_agents)
    orca_kernel(agents, settings, walls, out, *search)


class AgentArrays:
    """The kernel's ORCAAgents for one batch shape, allocated once and refilled by their owner."""

    def __init__(self) -> None:
        self._arrays: ORCAAgents | None = None

    def get(self, num_envs: int, num_agents: int) -> ORCAAgents:
        """The kernel's arrays for this batch shape (allocated again only when it changes)."""
        shape = (num_envs, num_agents)
        if self._arrays is None or self._arrays.position.shape[:2] != shape:
            self._arrays = ORCAAgents(np.empty(shape + (2,)), np.empty(shape + (2,)), np.empty(shape), np.empty(shape),
                                      np.empty(shape + (2,)), np.empty(shape, dtype=np.bool_),
                                      np.empty(shape, dtype=np.bool_))
        return self._arrays


def solve(agents: ORCAAgents, obstacles: ObstacleArrays, settings: ORCASettings, threads: int = 1) -> np.ndarray:
    """New velocities (E, A, 2) of the computed agents among `agents` (from `AgentArrays`), zero
    for the others, with the walls of `obstacles`; on up to `threads` threads for large batches
    (`crowdnav.sim.env_threads`: the same velocities)."""
    out = np.zeros(agents.position.shape)
    num_envs, num_agents = agents.position.shape[0], agents.position.shape[1]
    walls, search = kernel_options(obstacles, num_agents, GRID_MIN_AGENTS, BOUNDED_MIN_AGENTS)
    if threads <= 1 or len(env_chunks(num_envs, num_agents, threads)) == 1:  # (slicing costs as much as a small step)
        orca_kernel(agents, settings, walls, out, *search)
        return out

    def envs(first: int, end: int) -> None:
        chunk = slice(first, end)
        orca_kernel(ORCAAgents(*(a[chunk] for a in agents)), settings,
                    None if walls is None else ObstacleArrays(*(w[chunk] for w in walls)), out[chunk], *search)

    run_over_envs(envs, num_envs, num_agents, threads)
    return out


def kernel_options(walls: ObstacleArrays, n_agents: int, grid_min_agents: int,
                   bounded_min_agents: int) -> tuple[ObstacleArrays | None, tuple[bool | None, bool | None]]:
    """(`walls`, or None where no env has one, (use_grid, bounded_scan)) for `orca_kernel`, each
    flag True or None: None prunes the wall, grid or bounded-scan code from the compiled kernel
    (numba drops `x is None` branches on None arguments), so that a run without walls or large
    crowds compiles far less."""
    any_wall = walls.point.shape[1] > 0 and bool(walls.vertex_count.any())  # (a scene without wall slots skips the .any())
    use_grid = n_agents >= grid_min_agents
    bounded_scan = not use_grid and n_agents >= bounded_min_agents
    return (walls if any_wall else None), (True if use_grid else None, True if bounded_scan else None)


@kernel
def orca_kernel(agents, settings, walls, out, use_grid, bounded_scan):
    """`orca_velocities` of ORCAAgents with ORCASettings, with `walls` (an ObstacleArrays or None),
    use_grid and bounded_scan from `kernel_options`."""
    position, velocity, radius, max_speed, pref_velocity, compute, observable = agents
    neighbor_dist, max_neighbors, time_horizon, time_horizon_obst, time_step = settings
    n_envs, n_agents = position.shape[0], position.shape[1]
    max_obst = 0
    if walls is not None:
        o_point, o_dir, o_next, o_prev, o_convex, o_count = walls
        max_obst = o_point.shape[1]
    lines = np.empty((max_neighbors + max_obst, 4))
    proj = np.empty((max_neighbors + max_obst, 4))
    nb_dist = np.empty(max_neighbors + 1)
    nb_idx = np.empty(max_neighbors + n_agents + 1, dtype=np.int64)  # the scan sorts its candidates here
    # Scratch of the walls, the bounded scan and the grid only where they run (a lone env's step
    # is bound by such calls).
    if walls is not None:
        obst_dist = np.empty(max_obst + 1)
        obst_idx = np.empty(max_obst + 1, dtype=np.int64)
    if bounded_scan is not None:
        d_row = np.empty(n_agents)
    if use_grid is not None:
        cell_start = np.empty(4 * n_agents + 1, dtype=np.int64)  # (np.empty like nb_idx: one allocator compiled)
        cell_items = np.empty(n_agents, dtype=np.int64)
    inv_th = 1.0 / time_horizon
    inv_dt = 1.0 / time_step
    grid = (0.0, 0.0, 1.0, 0, 0)
    for e in range(n_envs):
        if use_grid is not None:
            grid = _build_grid(position, observable, e, cell_start, cell_items)
        for i in range(n_agents):
            if not compute[e, i]:
                continue
            px, py = position[e, i, 0], position[e, i, 1]
            vx, vy = velocity[e, i, 0], velocity[e, i, 1]
            r_i = radius[e, i]
            n_lines = np.int64(0)
            if walls is not None:
                n_lines = _obstacle_lines(px, py, vx, vy, r_i, time_horizon_obst, max_speed[e, i], e,
                                          o_point, o_dir, o_next, o_prev, o_convex, o_count,
                                          obst_dist, obst_idx, lines)
            n_obst_lines = n_lines

            # k nearest observable agents within neighbor_dist, sorted by distance (RVO2 order).
            range_sq = neighbor_dist * neighbor_dist
            n_nb = np.int64(0)
            if max_neighbors > 0:
                if use_grid is not None:
                    n_nb = _grid_neighbors(position, e, i, px, py, range_sq, max_neighbors, grid,
                                           cell_start, cell_items, nb_dist, nb_idx)
                elif bounded_scan is not None:
                    n_nb = _scan_neighbors(position, observable, e, i, px, py, range_sq, max_neighbors, d_row,
                                           nb_idx)
                else:
                    for j in range(n_agents):
                        if j != i and observable[e, j]:
                            d_sq = (px - position[e, j, 0]) ** 2 + (py - position[e, j, 1]) ** 2
                            if d_sq < range_sq:
                                n_nb, range_sq = _insert_neighbor(j, d_sq, n_nb, max_neighbors, range_sq,
                                                                  nb_dist, nb_idx)

            for q in range(n_nb):
                j = nb_idx[q]
                rpx, rpy = position[e, j, 0] - px, position[e, j, 1] - py
                rvx, rvy = vx - velocity[e, j, 0], vy - velocity[e, j, 1]
                dist_sq = rpx * rpx + rpy * rpy
                comb_r = r_i + radius[e, j]
                comb_r_sq = comb_r * comb_r
                if dist_sq > comb_r_sq:
                    wx, wy = rvx - inv_th * rpx, rvy - inv_th * rpy
                    w_len_sq = wx * wx + wy * wy
                    dot = wx * rpx + wy * rpy
                    if dot < 0.0 and dot * dot > comb_r_sq * w_len_sq:
                        w_len = math.sqrt(w_len_sq)
                        ux, uy = wx / w_len, wy / w_len
                        dx, dy = uy, -ux
                        scale = comb_r * inv_th - w_len
                        u_x, u_y = scale * ux, scale * uy
                    else:
                        leg = math.sqrt(dist_sq - comb_r_sq)
                        if _det(rpx, rpy, wx, wy) > 0.0:
                            dx = (rpx * leg - rpy * comb_r) / dist_sq
                            dy = (rpx * comb_r + rpy * leg) / dist_sq
                        else:
                            dx = -(rpx * leg + rpy * comb_r) / dist_sq
                            dy = -(-rpx * comb_r + rpy * leg) / dist_sq
                        proj_len = rvx * dx + rvy * dy
                        u_x, u_y = proj_len * dx - rvx, proj_len * dy - rvy
                else:
                    wx, wy = rvx - inv_dt * rpx, rvy - inv_dt * rpy
                    w_len = math.sqrt(wx * wx + wy * wy)
                    ux, uy = wx / w_len, wy / w_len
                    dx, dy = uy, -ux
                    scale = comb_r * inv_dt - w_len
                    u_x, u_y = scale * ux, scale * uy
                lines[n_lines, 0] = vx + 0.5 * u_x
                lines[n_lines, 1] = vy + 0.5 * u_y
                lines[n_lines, 2] = dx
                lines[n_lines, 3] = dy
                n_lines += 1

            speed = max_speed[e, i]
            fail, rx, ry = _linear_program2(lines, n_lines, speed, pref_velocity[e, i, 0],
                                            pref_velocity[e, i, 1], np.bool_(False))
            if fail < n_lines:
                rx, ry = _linear_program3(lines, n_lines, n_obst_lines, fail, speed, rx, ry, proj)
            out[e, i, 0] = rx
            out[e, i, 1] = ry
