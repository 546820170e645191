"""The geometry of one step: robot-human gaps along it, as CrowdNav measures them, and goal distances."""

from __future__ import annotations

import numpy as np

from crowdnav.sim.jit import kernel


@kernel
def step_geometry(robot_position, robot_velocity, robot_radius, robot_goal, human_position, human_velocity,
                  human_radius, human_active, time_step, gaps, min_gap, next_position, goal_distance,
                  next_goal_distance):
    """One step of straight motion, in one call: each human's closest surface gap to the robot
    and the smallest, where the robot ends, and its goal distance before and after.

    A gap: the relative motion of the human w.r.t. the robot over `time_step`, the closest point
    of that segment to the robot, minus both radii. Negative means collision. Inactive humans get
    +inf, and so does the smallest gap without humans.

    Args:
        robot_position, robot_velocity, robot_goal: (E, 2); robot_radius: (E,).
        human_position, human_velocity: (E, N, 2); human_radius: (E, N); human_active: (E, N).
        time_step: seconds. Written in place: gaps (E, N); min_gap, goal_distance and
        next_goal_distance (E,); next_position (E, 2).
    """
    n_envs, n_humans = human_position.shape[0], human_position.shape[1]
    for e in range(n_envs):
        smallest = np.inf
        for i in range(n_humans):
            if not human_active[e, i]:
                gaps[e, i] = np.inf
                continue
            px = human_position[e, i, 0] - robot_position[e, 0]
            py = human_position[e, i, 1] - robot_position[e, 1]
            ex = px + (human_velocity[e, i, 0] - robot_velocity[e, 0]) * time_step
            ey = py + (human_velocity[e, i, 1] - robot_velocity[e, 1]) * time_step
            # Distance from the robot (the origin) to the segment (px, py)-(ex, ey). Written out
            # here rather than as a separate function: each one adds ~0.1 s to a first compile.
            sx, sy = ex - px, ey - py
            norm_sq = sx * sx + sy * sy
            if norm_sq == 0.0:
                distance = np.hypot(px, py)
            else:
                u = min(max((-px * sx - py * sy) / norm_sq, 0.0), 1.0)
                distance = np.hypot(px + u * sx, py + u * sy)
            gap = distance - human_radius[e, i] - robot_radius[e]
            gaps[e, i] = gap
            smallest = min(smallest, gap)
        min_gap[e] = smallest
        for k in range(2):
            next_position[e, k] = robot_position[e, k] + robot_velocity[e, k] * time_step
        goal_distance[e] = np.hypot(robot_position[e, 0] - robot_goal[e, 0], robot_position[e, 1] - robot_goal[e, 1])
        next_goal_distance[e] = np.hypot(next_position[e, 0] - robot_goal[e, 0], next_position[e, 1] - robot_goal[e, 1])
