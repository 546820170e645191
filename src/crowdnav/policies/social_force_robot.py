"""The robot steered by the social force model, feeling the observed humans and walls."""

from __future__ import annotations

import numpy as np

from crowdnav.envs.observation import HUMAN
from crowdnav.policies.base import robot_fields, velocity_to_action
from crowdnav.sim.humans import SocialForceConfig
from crowdnav.sim.humans.social_force import run_social_force


class SocialForceRobot:
    """One social force step for the robot (agent 0); humans are plain, group-less neighbours.

    Args:
        time_step: seconds. config: model parameters; the speed cap is forced to v_pref.
        kinematics: 'holonomic' or 'unicycle'.
    """

    def __init__(self, time_step: float, config: SocialForceConfig = SocialForceConfig(),
                 kinematics: str = "holonomic") -> None:
        self.time_step = time_step
        self.config = config.model_copy(update={"max_speed_factor": 1.0})
        self.kinematics = kinematics

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """The robot's social-force velocity toward its goal among the observed humans."""
        robot = robot_fields(obs)
        humans, mask = obs["humans"], obs["human_mask"].astype(bool)
        e, n = mask.shape
        position = np.concatenate([robot["position"][:, None], humans[..., HUMAN.position]], axis=1)
        velocity = np.concatenate([robot["velocity"][:, None], humans[..., HUMAN.velocity]], axis=1)
        goal = position.copy()
        goal[:, 0] = robot["goal"]
        v_pref = np.concatenate([robot["v_pref"][:, None], np.ones((e, n))], axis=1)
        group = np.full((e, n + 1), -1, dtype=np.int64)
        compute = np.zeros((e, n + 1), dtype=bool)
        compute[:, 0] = True
        observable = np.concatenate([np.zeros((e, 1), dtype=bool), mask], axis=1)
        walls = obs.get("walls", np.zeros((e, 0, 4)))
        wall_mask = obs.get("wall_mask", np.zeros((e, 0))).astype(bool)
        out = run_social_force(self.config, position, velocity, goal, v_pref, group, compute, observable,
                               walls, wall_mask, self.time_step)
        return velocity_to_action(out[:, 0], robot["heading"], self.kinematics)
