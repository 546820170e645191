"""Robot-human gaps along one step, as CrowdNav measures them."""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _point_to_segment_distance(x1, y1, x2, y2, x3, y3):
    """Distance from (x3, y3) to the segment (x1, y1)-(x2, y2)."""
    px, py = x2 - x1, y2 - y1
    norm_sq = px * px + py * py
    if norm_sq == 0.0:
        return math.hypot(x3 - x1, y3 - y1)
    u = ((x3 - x1) * px + (y3 - y1) * py) / norm_sq
    u = min(max(u, 0.0), 1.0)
    return math.hypot(x1 + u * px - x3, y1 + u * py - y3)


@njit(cache=True)
def step_gaps(robot_position, robot_velocity, robot_radius, human_position, human_velocity,
              human_radius, human_active, time_step, out):
    """Closest surface gap between the robot and each human over one step of straight motion.

    Relative motion of each human w.r.t. the robot over `time_step`; the closest point of that
    segment to the robot, minus both radii. Negative means collision. Inactive humans get +inf.

    Args:
        robot_position, robot_velocity: (E, 2); robot_radius: (E,).
        human_position, human_velocity: (E, N, 2); human_radius: (E, N); human_active: (E, N).
        time_step: seconds. out: (E, N) written in place.
    """
    n_envs, n_humans = human_position.shape[0], human_position.shape[1]
    for e in range(n_envs):
        for i in range(n_humans):
            if not human_active[e, i]:
                out[e, i] = np.inf
                continue
            px = human_position[e, i, 0] - robot_position[e, 0]
            py = human_position[e, i, 1] - robot_position[e, 1]
            ex = px + (human_velocity[e, i, 0] - robot_velocity[e, 0]) * time_step
            ey = py + (human_velocity[e, i, 1] - robot_velocity[e, 1]) * time_step
            out[e, i] = _point_to_segment_distance(px, py, ex, ey, 0.0, 0.0) - human_radius[e, i] - robot_radius[e]

