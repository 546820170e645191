"""CrowdNav's robot-centric frame: origin at the robot, x axis toward its goal."""

from __future__ import annotations

import math

import numpy as np

from crowdnav.sim.jit import kernel


def to_robot_frame(robot: np.ndarray, humans: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotate a batch of observations into the robot-centric frame, as CrowdNav's `rotate`.

    Args:
        robot: (E, 9) [px, py, vx, vy, radius, gx, gy, v_pref, heading].
        humans: (E, N, 5) [px, py, vx, vy, radius].

    Returns:
        robot (E, 6): [distance to goal, v_pref, vx', vy', radius, heading - goal angle in [-pi, pi)];
        humans (E, N, 7): [px', py', vx', vy', radius, distance to robot, radius + robot radius].
    """
    robot = np.ascontiguousarray(robot, dtype=np.float64)
    humans = np.ascontiguousarray(humans, dtype=np.float64)
    robot_out = np.empty((robot.shape[0], 6))
    humans_out = np.empty(humans.shape[:2] + (7,))
    _rotate_rows(robot, humans, robot_out, humans_out)
    return robot_out, humans_out


@kernel
def _rotate_rows(robot, humans, robot_out, humans_out):
    # One compiled loop: the planner rotates 81 candidate states per decision, where NumPy's
    # thirty-odd small array operations cost about a tenth of the decision.
    for e in range(robot.shape[0]):
        px, py, vx, vy, radius, gx, gy, v_pref, heading = robot[e]
        angle = math.atan2(gy - py, gx - px)
        cos, sin = math.cos(angle), math.sin(angle)
        robot_out[e, 0] = np.hypot(gx - px, gy - py)
        robot_out[e, 1] = v_pref
        robot_out[e, 2] = vx * cos + vy * sin
        robot_out[e, 3] = -vx * sin + vy * cos
        robot_out[e, 4] = radius
        robot_out[e, 5] = (heading - angle + math.pi) % (2 * math.pi) - math.pi
        for i in range(humans.shape[1]):
            dx, dy = humans[e, i, 0] - px, humans[e, i, 1] - py
            hvx, hvy = humans[e, i, 2], humans[e, i, 3]
            humans_out[e, i, 0] = dx * cos + dy * sin
            humans_out[e, i, 1] = -dx * sin + dy * cos
            humans_out[e, i, 2] = hvx * cos + hvy * sin
            humans_out[e, i, 3] = -hvx * sin + hvy * cos
            humans_out[e, i, 4] = humans[e, i, 4]
            humans_out[e, i, 5] = np.hypot(dx, dy)
            humans_out[e, i, 6] = humans[e, i, 4] + radius
