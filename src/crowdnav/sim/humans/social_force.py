"""Humans driven by the social force model, walking groups included."""

from __future__ import annotations

import numpy as np

from crowdnav.sim.config import SocialForceConfig
from crowdnav.sim.humans.social_force_kernel import social_force_velocities
from crowdnav.sim.state import WorldState


def run_social_force(config: SocialForceConfig, position: np.ndarray, velocity: np.ndarray, goal: np.ndarray,
                     v_pref: np.ndarray, group: np.ndarray, compute: np.ndarray, observable: np.ndarray,
                     walls: np.ndarray, wall_active: np.ndarray, time_step: float) -> np.ndarray:
    """Social force velocities (E, A, 2) for the `compute` agents; zeros elsewhere."""
    c = config
    out = np.zeros_like(position)
    social_force_velocities(
        position, velocity, goal, v_pref, group, compute, observable, walls, wall_active,
        float(time_step), c.relaxation_time, c.repulsion_strength, c.repulsion_range, c.step_time,
        c.interaction_range, c.wall_strength, c.wall_range, float(np.cos(np.radians(c.fov_half_angle))), c.out_of_view_factor,
        c.max_speed_factor, c.group_gaze, c.group_cohesion, c.group_repulsion, c.group_repulsion_dist,
        float(np.radians(c.group_vision_half_angle)), out)
    return out


class SocialForceHumans:
    """Each human feels the other humans, the walls, its group and, when visible, the robot.

    The robot is agent N in the kernel's arrays and never belongs to a group.
    """

    def __init__(self, config: SocialForceConfig = SocialForceConfig()) -> None:
        self.config = config

    def velocities(self, state: WorldState, time_step: float, running: np.ndarray) -> np.ndarray:
        e = state.num_envs
        position = np.concatenate([state.human_position, state.robot_position[:, None]], axis=1)
        velocity = np.concatenate([state.human_velocity, state.robot_velocity[:, None]], axis=1)
        goal = np.concatenate([state.human_goal, state.robot_goal[:, None]], axis=1)
        v_pref = np.concatenate([state.human_v_pref, state.robot_v_pref[:, None]], axis=1)
        group = np.concatenate([state.human_group, np.full((e, 1), -1, dtype=np.int64)], axis=1)
        compute = np.concatenate([state.human_active & running[:, None], np.zeros((e, 1), dtype=bool)], axis=1)
        observable = np.concatenate([state.human_active, state.robot_visible[:, None]], axis=1)
        out = run_social_force(self.config, position, velocity, goal, v_pref, group, compute, observable,
                               state.walls, state.wall_active, time_step)
        return out[:, :-1]
