"""Robot policies, built by name with `make_policy`."""

from __future__ import annotations

from pathlib import Path

from crowdnav.policies.base import RobotPolicy
from crowdnav.policies.model_files import ModelFileError, load_model, pretrained_path
from crowdnav.policies.orca_robot import ORCARobot
from crowdnav.policies.social_force_robot import SocialForceRobot
from crowdnav.policies.straight_line import StraightLineRobot
from crowdnav.policies.transition import TransitionName
from crowdnav.policies.value_planner import ValuePlanner
from crowdnav.sim.config import ORCAConfig, SimConfig, SocialForceConfig
from crowdnav.sim.humans import orca_params
from crowdnav.sim.simulator import make_reward

SCRIPTED_POLICIES = ("orca", "social_force", "linear")
LEARNED_POLICIES = ("cadrl", "lstm_rl", "sarl", "lm_sarl")
POLICY_NAMES = SCRIPTED_POLICIES + LEARNED_POLICIES


def make_policy(name: str, config: SimConfig, safety_space: float = 0.0, model: str | Path | None = None,
                lookahead: TransitionName | None = None) -> RobotPolicy:
    """A robot policy for the given setting.

    'orca' uses the humans' ORCA parameters when they walk by ORCA (CrowdNav's defaults otherwise);
    'social_force' likewise; 'linear' goes straight to the goal. The learned policies plan one
    step ahead with the value network in `model` (a model file or training directory; by default
    the one shipped with the package), predicting the humans as `lookahead` says (by default as
    the model was trained; see `crowdnav.policies.transition`).
    """
    if name in LEARNED_POLICIES:
        return load_planner(name, config, model, lookahead)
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


def load_planner(name: str, config: SimConfig, model: str | Path | None = None,
                 lookahead: TransitionName | None = None) -> ValuePlanner:
    if config.robot.kinematics != "holonomic":
        raise ValueError(f"the {name} planner supports holonomic robots only")
    path = Path(model) if model is not None else pretrained_path(name)
    if model is None and not path.exists():
        raise ModelFileError(f"no {name} model ships with this version; train one with "
                             f"`crowdnav train --policy {name} --out runs/{name}` and pass --model runs/{name}")
    network, info = load_model(path, name)
    # Models from before the lookahead option were all trained at constant velocity.
    lookahead = lookahead or info.get("train_config", {}).get("lookahead", "constant_velocity")
    return ValuePlanner(network, config.time_step, config.gamma, make_reward(config), config.robot.v_pref,
                        transition=lookahead)


__all__ = ["RobotPolicy", "ORCARobot", "SocialForceRobot", "StraightLineRobot", "ValuePlanner", "POLICY_NAMES",
           "SCRIPTED_POLICIES", "LEARNED_POLICIES", "make_policy", "load_planner"]
