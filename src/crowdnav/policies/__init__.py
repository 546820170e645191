"""Robot policies, registered by name in `POLICIES` and built with `make_policy`."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from crowdnav.policies.base import RobotPolicy
from crowdnav.policies.model_files import ModelFileError, pretrained_path
from crowdnav.policies.orca_robot import ORCARobot
from crowdnav.policies.social_force_robot import SocialForceRobot
from crowdnav.policies.straight_line import StraightLineRobot
from crowdnav.policies.transition import make_transition
from crowdnav.sim.config import SimConfig
from crowdnav.sim.humans import ORCAConfig, SocialForceConfig, orca_params
from crowdnav.sim.registry import ComponentConfig, Registry, plain_config
from crowdnav.sim.rewards import REWARDS
from crowdnav.sim.simulator import Components, make_reward, make_termination

if TYPE_CHECKING:
    from crowdnav.policies.value_planner import ValuePlanner

# A factory takes its (fieldless) section, the setting and the keyword options of `make_policy`.
POLICIES: Registry[RobotPolicy] = Registry("policy")
SCRIPTED_POLICIES = ("orca", "social_force", "linear", "privileged_rollout")  # no model, no torch
LEARNED_POLICIES = ("cadrl", "lstm_rl", "sarl", "lm_sarl")


@POLICIES.register(plain_config("orca", "The ORCA robot (CrowdNav's baseline)."))
def _orca(_: ComponentConfig, config: SimConfig, safety_space: float = 0.0, **__: Any) -> ORCARobot:
    """ORCA with the humans' parameters when they walk by ORCA, CrowdNav's defaults otherwise."""
    human = config.human_model
    orca = human if human.type == "orca" and isinstance(human, ORCAConfig) else ORCAConfig()
    return ORCARobot(config.time_step, orca_params(orca), safety_space, config.robot.kinematics.type)


@POLICIES.register(plain_config("social_force", "A robot moved by the social force model."))
def _social_force(_: ComponentConfig, config: SimConfig, **__: Any) -> SocialForceRobot:
    human = config.human_model
    sf = human if human.type == "social_force" and isinstance(human, SocialForceConfig) else SocialForceConfig()
    return SocialForceRobot(config.time_step, sf, config.robot.kinematics.type)


@POLICIES.register(plain_config("linear", "Straight to the goal at v_pref, ignoring everyone."))
def _linear(_: ComponentConfig, config: SimConfig, **__: Any) -> StraightLineRobot:
    return StraightLineRobot(config.robot.kinematics.type)


def _learned(name: str) -> Callable[..., ValuePlanner]:
    def build(_: ComponentConfig, config: SimConfig, model: str | Path | None = None,
              lookahead: str | dict[str, Any] | None = None, components: Components | None = None, **__: Any) -> ValuePlanner:
        return load_planner(name, config, model, lookahead, components)

    return build


for _name in LEARNED_POLICIES:
    POLICIES.register(plain_config(_name, f"{_name.upper()}'s value network, planning one step ahead."))(_learned(_name))

PPO_NAMES = ("ppo", "ppo_group")


def _ppo(name: str) -> Callable[..., RobotPolicy]:
    def build(_: ComponentConfig, config: SimConfig, model: str | Path | None = None, **__: Any) -> RobotPolicy:
        from crowdnav.policies.ppo_policy import (
            load_ppo,  # Stable-Baselines3 only when asked for
        )

        path = Path(model) if model is not None else pretrained_path(name)
        if model is None and not path.exists():
            raise ModelFileError(f"no {name} model ships with this version; train one with "
                                 f"`crowdnav train --policy {name} --out runs/{name}` and pass --model runs/{name}")
        return load_ppo(name, path, config.robot.v_pref)

    return build


@POLICIES.register(plain_config("privileged_rollout", "The ceiling: each lattice action played forward in copies of "
                                "the true world (privileged, not deployable)."))
def _privileged_rollout(_: ComponentConfig, config: SimConfig, components: Components | None = None,
                        **__: Any) -> RobotPolicy:
    from crowdnav.policies.privileged_rollout import PrivilegedRollout

    return PrivilegedRollout(config, components=components)


for _name in PPO_NAMES:
    POLICIES.register(plain_config(_name, f"A PPO actor-critic ({_name})."))(_ppo(_name))


def make_policy(name: str, config: SimConfig, safety_space: float = 0.0, model: str | Path | None = None,
                lookahead: str | dict[str, Any] | None = None, components: Components | None = None) -> RobotPolicy:
    """A robot policy for the given setting.

    'orca' and 'social_force' use the humans' parameters when the humans walk by that model;
    'linear' goes straight to the goal. The learned policies plan one step ahead with the value
    network in `model` (a model file or training directory; by default the one shipped with the
    package), predicting the humans as `lookahead` says (by default as the model was trained; see
    `crowdnav.policies.transition`), and scoring actions with the reward and termination of
    `components` or the config.
    """
    return POLICIES.build(name, config, safety_space=safety_space, model=model, lookahead=lookahead,
                          components=components)


def load_planner(name: str, config: SimConfig, model: str | Path | None = None,
                 lookahead: str | dict[str, Any] | None = None, components: Components | None = None) -> ValuePlanner:
    """A value-network planner for `config`: the model at `model` (default: the shipped one), predicting the
    humans by `lookahead` (default: as it was trained) and scoring each step by the reward its values
    were learned with where the model records one (else the setting's)."""
    from crowdnav.policies.model_files import (
        load_model,  # torch only for the learned robots
    )
    from crowdnav.policies.value_planner import ValuePlanner

    if config.robot.kinematics.type != "holonomic":
        raise ValueError(f"the {name} planner supports holonomic robots only")
    path = Path(model) if model is not None else pretrained_path(name)
    if model is None and not path.exists():
        raise ModelFileError(f"no {name} model ships with this version; train one with "
                             f"`crowdnav train --policy {name} --out runs/{name}` and pass --model runs/{name}")
    network, info = load_model(path, name)
    # Models from before the lookahead option were all trained at constant velocity.
    lookahead = lookahead or info.get("train_config", {}).get("lookahead", "constant_velocity")
    c = components or Components()
    trained_reward = info.get("planner_reward")
    reward = c.reward or (REWARDS.build(trained_reward) if trained_reward is not None else make_reward(config))
    planner = ValuePlanner(network, config.time_step, config.gamma, reward,
                           c.termination or make_termination(config), config.robot.v_pref,
                           transition=make_transition(lookahead, config))
    planner.model_sha256 = info["sha256"]  # which weights it plays (a training run may replace model.pt)
    return planner


__all__ = ["RobotPolicy", "ORCARobot", "SocialForceRobot", "StraightLineRobot", "POLICIES",
           "SCRIPTED_POLICIES", "LEARNED_POLICIES", "PPO_NAMES", "make_policy", "load_planner"]
