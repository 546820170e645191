"""The geometry of one step: robot-human gaps along it, as CrowdNav measures them, and goal distances."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from crowdnav.sim.jit import kernel


class StepMotion(NamedTuple):
    """One step of straight motion of B rows (envs, or envs x candidate actions)."""

    robot_position: np.ndarray  # (B, 2) metres, before the step
    robot_velocity: np.ndarray  # (B, 2) m/s during it
    robot_radius: np.ndarray  # (B,)
    robot_goal: np.ndarray  # (B, 2)
    human_position: np.ndarray  # (B, N, 2)
    human_velocity: np.ndarray  # (B, N, 2), during the step
    human_radius: np.ndarray  # (B, N)
    human_active: np.ndarray  # (B, N) bool


class StepGeometry(NamedTuple):
    """What `step_geometry` writes for the B rows of a StepMotion."""

    human_gap: np.ndarray  # (B, N) closest surface gap along the step, +inf for inactive humans
    min_gap: np.ndarray  # (B,) the smallest, +inf without humans
    robot_next_position: np.ndarray  # (B, 2) where the robot ends
    goal_distance: np.ndarray  # (B,) robot centre to goal, before
    next_goal_distance: np.ndarray  # (B,) after


def empty_geometry(rows: int, humans: int) -> StepGeometry:
    """Arrays for `step_geometry` to write."""
    return StepGeometry(np.empty((rows, humans)), np.empty(rows), np.empty((rows, 2)), np.empty(rows), np.empty(rows))


@kernel
def step_geometry(motion, time_step, out):
    """One step of straight motion (StepMotion) over `time_step` seconds, in one call, into `out`
    (StepGeometry): each human's closest surface gap to the robot and the smallest, where the
    robot ends, and its goal distance before and after.

    A gap: the relative motion of the human w.r.t. the robot over `time_step`, the closest point
    of that segment to the robot, minus both radii. Negative means collision.
    """
    m = motion
    n_envs, n_humans = m.human_position.shape[0], m.human_position.shape[1]
    for e in range(n_envs):
        smallest = np.inf
        for i in range(n_humans):
            if not m.human_active[e, i]:
                out.human_gap[e, i] = np.inf
                continue
            px = m.human_position[e, i, 0] - m.robot_position[e, 0]
            py = m.human_position[e, i, 1] - m.robot_position[e, 1]
            ex = px + (m.human_velocity[e, i, 0] - m.robot_velocity[e, 0]) * time_step
            ey = py + (m.human_velocity[e, i, 1] - m.robot_velocity[e, 1]) * time_step
            # Distance from the robot (the origin) to the segment (px, py)-(ex, ey). Written out
            # here rather than as a separate function: each one adds ~0.1 s to a first compile.
            sx, sy = ex - px, ey - py
            norm_sq = sx * sx + sy * sy
            if norm_sq == 0.0:
                distance = np.hypot(px, py)
            else:
                u = min(max((-px * sx - py * sy) / norm_sq, 0.0), 1.0)
                distance = np.hypot(px + u * sx, py + u * sy)
            gap = distance - m.human_radius[e, i] - m.robot_radius[e]
            out.human_gap[e, i] = gap
            smallest = min(smallest, gap)
        out.min_gap[e] = smallest
        for k in range(2):
            out.robot_next_position[e, k] = m.robot_position[e, k] + m.robot_velocity[e, k] * time_step
        out.goal_distance[e] = np.hypot(m.robot_position[e, 0] - m.robot_goal[e, 0],
                                        m.robot_position[e, 1] - m.robot_goal[e, 1])
        out.next_goal_distance[e] = np.hypot(out.robot_next_position[e, 0] - m.robot_goal[e, 0],
                                             out.robot_next_position[e, 1] - m.robot_goal[e, 1])
