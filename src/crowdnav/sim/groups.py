"""Walking groups as geometry: each group's space and its reduced state.

A group's space is the convex hull of its members' discs (two members: a capsule); a lone walker
(group id -1) or a group of one has none. Columns of the per-group arrays are the groups of an
env with at least two active members, in ascending group id; unused columns hold +inf gaps.

The signed distance of a point p to a convex set K is max over unit u of (u . p - h_K(u)), with
h_K the support function; for a hull of discs h(u) = max_k (u . c_k + r_k). That maximum of a
minimum of sinusoids is reached either where one piece peaks (u along p - c_k) or where two pieces
cross (u . (c_j - c_k) = r_k - r_j), so checking those directions gives the exact distance.
"""

from __future__ import annotations

import math

import numpy as np

from crowdnav.sim.jit import kernel


@kernel
def _support_gap(px, py, ux, uy, cx, cy, r, m):
    """min over members k of u . (p - c_k) - r_k."""
    best = np.inf
    for k in range(m):
        value = ux * (px - cx[k]) + uy * (py - cy[k]) - r[k]
        if value < best:
            best = value
    return best


@kernel
def hull_signed_distance(px, py, cx, cy, r, m):
    """Signed distance (metres, negative inside) from (px, py) to the hull of m discs."""
    best = -np.inf
    for k in range(m):
        dx, dy = px - cx[k], py - cy[k]
        norm = np.hypot(dx, dy)
        if norm > 1e-12:
            best = max(best, _support_gap(px, py, dx / norm, dy / norm, cx, cy, r, m))
    for i in range(m):
        for j in range(i + 1, m):
            dx, dy = cx[j] - cx[i], cy[j] - cy[i]
            norm = np.hypot(dx, dy)
            if norm < 1e-12:
                continue
            along = (r[i] - r[j]) / norm
            if abs(along) > 1.0:
                continue  # one disc holds the other: no crossing
            across = math.sqrt(1.0 - along * along)
            ax, ay = dx / norm, dy / norm
            for sign in (-1.0, 1.0):
                ux, uy = along * ax - sign * across * ay, along * ay + sign * across * ax
                best = max(best, _support_gap(px, py, ux, uy, cx, cy, r, m))
    if best == -np.inf:  # the point is the centre of a lone disc
        best = -r[0]
    return best


@kernel
def _next_group(group, active, last):
    """The smallest group id above `last` among the active humans of one row (-1 when none)."""
    gid = -1
    for i in range(group.shape[0]):
        g = group[i]
        if active[i] and g > last and (gid < 0 or g < gid):
            gid = g
    return gid


@kernel
def group_gaps(robot_position, robot_radius, human_position, human_radius, human_group, human_active, out):
    """Gap (metres) between the robot's disc and each group's space; negative means the disc overlaps it.

    Args:
        robot_position: (B, 2); robot_radius: (B,).
        human_position: (B, N, 2); human_radius, human_group, human_active: (B, N).
        out: (B, G) written in place, +inf where a column holds no group.
    """
    b_rows, n = human_group.shape
    cx, cy, r = np.empty(n), np.empty(n), np.empty(n)
    for b in range(b_rows):
        out[b, :] = np.inf
        column = 0
        last = -1
        while column < out.shape[1]:
            gid = _next_group(human_group[b], human_active[b], last)
            if gid < 0:
                break
            last = gid
            m = 0
            for i in range(n):
                if human_active[b, i] and human_group[b, i] == gid:
                    cx[m], cy[m], r[m] = human_position[b, i, 0], human_position[b, i, 1], human_radius[b, i]
                    m += 1
            if m < 2:
                continue
            out[b, column] = hull_signed_distance(robot_position[b, 0], robot_position[b, 1], cx, cy, r, m) \
                - robot_radius[b]
            column += 1


def max_groups(max_humans: int) -> int:
    """Columns needed for groups of at least two among `max_humans`."""
    return max_humans // 2


@kernel
def reduce_groups(human_position, human_velocity, human_radius, human_group, human_active, out, out_mask):
    """GroupNav's reduced state: one entry per group (lone walkers are groups of one).

    An entry is [cx, cy, vx, vy, radius]: the members' mean position and velocity, and the
    smallest radius around that centroid covering every member's disc (max |p_i - c| + r_i).
    Groups come first in ascending id, then lone walkers in their order.

    Args:
        human_*: (B, N, 2) or (B, N). out: (B, N, 5) and out_mask: (B, N), written in place.
    """
    b_rows, n = human_group.shape
    for b in range(b_rows):
        out[b] = 0.0
        out_mask[b] = False
        entry = 0
        last = -1
        while True:
            gid = _next_group(human_group[b], human_active[b], last)
            if gid < 0:
                break
            last = gid
            m, sx, sy, svx, svy = 0, 0.0, 0.0, 0.0, 0.0
            for i in range(n):
                if human_active[b, i] and human_group[b, i] == gid:
                    m += 1
                    sx += human_position[b, i, 0]
                    sy += human_position[b, i, 1]
                    svx += human_velocity[b, i, 0]
                    svy += human_velocity[b, i, 1]
            cx, cy = sx / m, sy / m
            radius = 0.0
            for i in range(n):
                if human_active[b, i] and human_group[b, i] == gid:
                    radius = max(radius, np.hypot(human_position[b, i, 0] - cx, human_position[b, i, 1] - cy)
                                 + human_radius[b, i])
            out[b, entry, 0], out[b, entry, 1], out[b, entry, 2], out[b, entry, 3] = cx, cy, svx / m, svy / m
            out[b, entry, 4] = radius
            out_mask[b, entry] = True
            entry += 1
        for i in range(n):
            if human_active[b, i] and human_group[b, i] < 0:
                out[b, entry, 0], out[b, entry, 1] = human_position[b, i, 0], human_position[b, i, 1]
                out[b, entry, 2], out[b, entry, 3] = human_velocity[b, i, 0], human_velocity[b, i, 1]
                out[b, entry, 4] = human_radius[b, i]
                out_mask[b, entry] = True
                entry += 1


def reduced_entry(human_group: np.ndarray, human_active: np.ndarray) -> np.ndarray:
    """(B, N) row of `reduce_groups`' output that stands for each human (-1 for padding): its
    group's entry, or its own as a lone walker."""
    out = np.full(human_group.shape, -1, dtype=np.int64)
    for b in range(human_group.shape[0]):
        active = human_active[b].astype(bool)
        ids = np.unique(human_group[b][active & (human_group[b] >= 0)])
        grouped = active & (human_group[b] >= 0)
        out[b, grouped] = np.searchsorted(ids, human_group[b][grouped])
        lone = np.flatnonzero(active & (human_group[b] < 0))
        out[b, lone] = len(ids) + np.arange(len(lone))
    return out


def hull_outline(centres: np.ndarray, radii: np.ndarray, points: int = 72) -> np.ndarray:
    """(points, 2) boundary of the hull of discs (centres (m, 2), radii (m,)), for drawing: in each
    direction u, the support point c_k + r_k u of the disc that reaches farthest."""
    angles = np.linspace(0.0, 2 * np.pi, points, endpoint=False)
    u = np.stack([np.cos(angles), np.sin(angles)], axis=1)  # (P, 2)
    k = np.argmax(u @ centres.T + radii[None], axis=1)
    return centres[k] + radii[k, None] * u


def group_members(human_group: np.ndarray) -> list[np.ndarray]:
    """Indices of the members of each group with at least two members, in ascending group id."""
    ids = [g for g in np.unique(human_group) if g >= 0]
    members = [np.flatnonzero(human_group == g) for g in ids]
    return [m for m in members if len(m) >= 2]
