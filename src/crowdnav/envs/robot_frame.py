"""CrowdNav's robot-centric frame: origin at the robot, x axis toward its goal."""

from __future__ import annotations

import numpy as np


def to_robot_frame(robot: np.ndarray, humans: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotate a batch of observations into the robot-centric frame, as CrowdNav's `rotate`.

    Args:
        robot: (E, 9) [px, py, vx, vy, radius, gx, gy, v_pref, heading].
        humans: (E, N, 5) [px, py, vx, vy, radius].

    Returns:
        robot (E, 6): [distance to goal, v_pref, vx', vy', radius, heading - goal angle in [-pi, pi)];
        humans (E, N, 7): [px', py', vx', vy', radius, distance to robot, radius + robot radius].
    """
    px, py, vx, vy, radius, gx, gy, v_pref, heading = (robot[:, k] for k in range(9))
    angle = np.arctan2(gy - py, gx - px)
    cos, sin = np.cos(angle)[:, None], np.sin(angle)[:, None]

    def rotate(x, y):
        return x * cos + y * sin, -x * sin + y * cos

    rvx, rvy = rotate(vx[:, None], vy[:, None])
    goal_dist = np.hypot(gx - px, gy - py)
    relative_heading = np.mod(heading - angle + np.pi, 2 * np.pi) - np.pi
    robot_out = np.stack([goal_dist, v_pref, rvx[:, 0], rvy[:, 0], radius, relative_heading], axis=1)
    hx, hy = rotate(humans[..., 0] - px[:, None], humans[..., 1] - py[:, None])
    hvx, hvy = rotate(humans[..., 2], humans[..., 3])
    dist = np.hypot(humans[..., 0] - px[:, None], humans[..., 1] - py[:, None])
    humans_out = np.stack([hx, hy, hvx, hvy, humans[..., 4], dist, humans[..., 4] + radius[:, None]], axis=-1)
    return robot_out, humans_out
