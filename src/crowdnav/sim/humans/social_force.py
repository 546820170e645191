"""Humans driven by the social force model, walking groups included."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, PositiveFloat

from crowdnav.sim.env_threads import run_over_envs
from crowdnav.sim.humans.base import HUMAN_MODELS
from crowdnav.sim.humans.social_force_kernel import SocialForceAgents, SocialForceParams, social_force_velocities
from crowdnav.sim.registry import ComponentConfig
from crowdnav.sim.state import WorldState


class SocialForceConfig(ComponentConfig):
    """Social force (Helbing & Molnár 1995) with walking groups (Moussaïd et al. 2010).

    Forces in m/s² per unit mass; distances in metres; times in seconds.
    """

    type: Literal["social_force"] = "social_force"
    relaxation_time: PositiveFloat = 0.5  # tau: how fast walkers reach their desired velocity
    repulsion_strength: PositiveFloat = 2.1  # V0 of the elliptical human-human potential
    repulsion_range: PositiveFloat = 0.3  # sigma
    step_time: PositiveFloat = 2.0  # delta t of the elliptical potential's step
    interaction_range: PositiveFloat = 4.0  # pairs farther apart are skipped (force < 1e-3 m/s² at 1 m/s)
    wall_strength: PositiveFloat = 10.0  # U0
    wall_range: PositiveFloat = 0.2  # R
    fov_half_angle: float = Field(100.0, gt=0.0, le=180.0)  # degrees
    out_of_view_factor: float = Field(0.5, ge=0.0, le=1.0)
    max_speed_factor: PositiveFloat = 1.3  # speed cap = factor * v_pref
    group_gaze: float = Field(4.0, ge=0.0)  # beta1
    group_cohesion: float = Field(3.0, ge=0.0)  # beta2
    group_repulsion: float = Field(1.0, ge=0.0)  # beta3
    group_repulsion_dist: PositiveFloat = 0.55
    group_vision_half_angle: float = Field(90.0, gt=0.0, le=180.0)  # degrees


def run_social_force(config: SocialForceConfig, position: np.ndarray, velocity: np.ndarray, goal: np.ndarray,
                     v_pref: np.ndarray, group: np.ndarray, compute: np.ndarray, observable: np.ndarray,
                     walls: np.ndarray, wall_active: np.ndarray, time_step: float, threads: int = 1) -> np.ndarray:
    """Social force velocities (E, A, 2) for the `compute` agents; zeros elsewhere; on up to
    `threads` threads for large batches (`crowdnav.sim.env_threads`: the same velocities)."""
    c = config
    out = np.zeros_like(position)
    agents = SocialForceAgents(position, velocity, goal, v_pref, group, compute, observable, walls, wall_active)
    params = SocialForceParams(
        time_step=float(time_step), tau=c.relaxation_time, v0=c.repulsion_strength, sigma=c.repulsion_range,
        step_time=c.step_time, interaction_range=c.interaction_range, u0=c.wall_strength, wall_range=c.wall_range,
        cos_fov=float(np.cos(np.radians(c.fov_half_angle))), out_of_view=c.out_of_view_factor,
        max_speed_factor=c.max_speed_factor, beta_gaze=c.group_gaze, beta_cohesion=c.group_cohesion,
        beta_repulsion=c.group_repulsion, group_repulsion_dist=c.group_repulsion_dist,
        group_vision=float(np.radians(c.group_vision_half_angle)))
    params = SocialForceParams(*(float(v) for v in params))  # one compiled signature, whatever the config held

    def envs(first: int, end: int) -> None:
        chunk = SocialForceAgents(*(a[first:end] for a in agents))
        social_force_velocities(chunk, params, out[first:end])

    run_over_envs(envs, out.shape[0], out.shape[1], threads)
    return out


class SocialForceHumans:
    """Each human feels the other humans, the walls, its group and, when visible, the robot.

    The robot is agent N in the kernel's arrays and never belongs to a group. `threads`: how
    many threads a large batch's kernel may use (the same velocities for any).
    """

    def __init__(self, config: SocialForceConfig = SocialForceConfig(), threads: int = 1) -> None:
        self.config = config
        self.threads = threads

    def velocities(self, state: WorldState, time_step: float, running: np.ndarray) -> np.ndarray:
        """Social force's new velocities of the running envs' humans."""
        e = state.num_envs
        position = np.concatenate([state.human_position, state.robot_position[:, None]], axis=1)
        velocity = np.concatenate([state.human_velocity, state.robot_velocity[:, None]], axis=1)
        goal = np.concatenate([state.human_goal, state.robot_goal[:, None]], axis=1)
        v_pref = np.concatenate([state.human_v_pref, state.robot_v_pref[:, None]], axis=1)
        group = np.concatenate([state.human_group, np.full((e, 1), -1, dtype=np.int64)], axis=1)
        compute = np.concatenate([state.human_active & running[:, None], np.zeros((e, 1), dtype=bool)], axis=1)
        observable = np.concatenate([state.human_active, state.robot_visible[:, None]], axis=1)
        out = run_social_force(self.config, position, velocity, goal, v_pref, group, compute, observable,
                               state.walls, state.wall_active, time_step, self.threads)
        return out[:, :-1]


HUMAN_MODELS.register(SocialForceConfig)(SocialForceHumans)
