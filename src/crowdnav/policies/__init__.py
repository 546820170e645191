"""Robot policies, built by name with `make_policy`."""

from __future__ import annotations

from crowdnav.policies.base import RobotPolicy
from crowdnav.policies.orca_robot import ORCARobot
from crowdnav.policies.social_force_robot import SocialForceRobot
from crowdnav.policies.straight_line import StraightLineRobot
from crowdnav.sim.config import ORCAConfig, SimConfig, SocialForceConfig
from crowdnav.sim.humans import orca_params

POLICY_NAMES = ("orca", "social_force", "linear")


def make_policy(name: str, config: SimConfig, safety_space: float = 0.0) -> RobotPolicy:
    """A scripted robot policy for the given setting.

    'orca' uses the humans' ORCA parameters when they walk by ORCA (CrowdNav's defaults otherwise);
    'social_force' likewise; 'linear' goes straight to the goal.
    """
    kinematics = config.robot.kinematics
    if name == "orca":
        orca = config.human_model if isinstance(config.human_model, ORCAConfig) else ORCAConfig()
        return ORCARobot(config.time_step, orca_params(orca), safety_space, kinematics)
    if name == "social_force":
        sf = config.human_model if isinstance(config.human_model, SocialForceConfig) else SocialForceConfig()
        return SocialForceRobot(config.time_step, sf, kinematics)
    if name == "linear":
        return StraightLineRobot(kinematics)
    raise ValueError(f"unknown policy {name!r}; choose one of {list(POLICY_NAMES)}")


__all__ = ["RobotPolicy", "ORCARobot", "SocialForceRobot", "StraightLineRobot", "POLICY_NAMES", "make_policy"]
