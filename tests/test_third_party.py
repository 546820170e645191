"""Extending crowdnav as a third-party package would: only crowdnav's public API, no crowdnav file edited.

Registers a human model, a reward, a termination rule with its own outcome, and an observation
builder, then uses them through gym.make, the VectorEnv, the evaluation API and a training run;
and passes a component instance from Python through the same paths.
"""

from __future__ import annotations

from typing import Literal

import gymnasium as gym
import numpy as np
from pydantic import PositiveFloat

import crowdnav.envs  # noqa: F401  (registers the env ids)
from crowdnav.envs import OBSERVATIONS, CrowdNavVectorEnv
from crowdnav.envs.observation import DefaultObservation
from crowdnav.envs.rollout import run_episodes
from crowdnav.evaluation.summary import summarize
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset
from crowdnav.sim.humans import HUMAN_MODELS
from crowdnav.sim.humans.base import preferred_velocity
from crowdnav.sim.metrics import episode_metrics
from crowdnav.sim.outcome import SUCCESS, outcome_kind, register_outcome
from crowdnav.sim.registry import ComponentConfig, plain_config
from crowdnav.sim.rewards import REWARDS
from crowdnav.sim.simulator import Components
from crowdnav.sim.termination import TERMINATIONS, CrowdNavTermination
from crowdnav.training.config import load_train_config
from crowdnav.training.td_value import train

# --- the third party's components -------------------------------------------------------------


class SlowWalkersConfig(ComponentConfig):
    type: Literal["slow_walkers"] = "slow_walkers"
    speed_factor: PositiveFloat = 0.5


class SlowWalkers:
    """Straight to the goal at a fraction of the preferred speed."""

    def __init__(self, config: SlowWalkersConfig) -> None:
        self.factor = config.speed_factor

    def velocities(self, state, time_step, running):
        v = preferred_velocity(state.human_position, state.human_goal, state.human_v_pref * self.factor)
        return np.where(state.human_active[..., None], v, 0.0)


class ProgressRewardConfig(ComponentConfig):
    type: Literal["progress_bonus"] = "progress_bonus"
    per_metre: float = 0.1


class ProgressReward:
    def __init__(self, config: ProgressRewardConfig) -> None:
        self.per_metre = config.per_metre

    def __call__(self, ctx, outcome):
        progress = self.per_metre * (ctx.goal_distance - ctx.next_goal_distance)
        goal = (outcome == SUCCESS) * 1.0
        return progress + goal, {"progress": progress, "goal": goal}


TOO_CLOSE = register_outcome("too_close", ends_episode=True, success=False)


class KeepAwayConfig(ComponentConfig):
    type: Literal["keep_away"] = "keep_away"
    min_gap: float = 0.1


class KeepAway:
    """CrowdNav's rules, and a step that passes closer than `min_gap` to anyone ends as too_close."""

    def __init__(self, config: KeepAwayConfig) -> None:
        self.min_gap, self.base = config.min_gap, CrowdNavTermination()

    def __call__(self, ctx):
        outcome = self.base(ctx)
        return np.where((outcome != SUCCESS) & (ctx.min_gap >= 0) & (ctx.min_gap < self.min_gap),
                        TOO_CLOSE, outcome).astype(np.int8)


class WithGoalDistance(DefaultObservation):
    def space(self, max_humans, max_walls):
        space = super().space(max_humans, max_walls)
        return gym.spaces.Dict({**space.spaces, "goal_distance": gym.spaces.Box(0, 1e4, (1,), np.float64)})

    def observe(self, state):
        obs = super().observe(state)
        obs["goal_distance"] = np.hypot(*(state.robot_goal - state.robot_position).T)[:, None]
        return obs


HUMAN_MODELS.register(SlowWalkersConfig)(SlowWalkers)
REWARDS.register(ProgressRewardConfig)(ProgressReward)
TERMINATIONS.register(KeepAwayConfig)(KeepAway)
OBSERVATIONS.register(plain_config("with_goal_distance", "The default observation and the goal's distance."))(
    lambda config: WithGoalDistance())

SETTING = {"human_model": {"type": "slow_walkers", "speed_factor": 0.4},
           "reward": {"type": "progress_bonus", "per_metre": 0.2},
           "termination": {"type": "keep_away", "min_gap": 0.15}}

# --- using them -------------------------------------------------------------------------------


def test_registered_components_through_gym_make():
    env = gym.make("crowdnav/CrowdNav-v0", overrides=SETTING, observation="with_goal_distance",
                   action_type="continuous")
    obs, _ = env.reset(seed=0)
    assert obs["goal_distance"][0] == np.hypot(*(obs["robot"][5:7] - obs["robot"][0:2]))
    before = obs["goal_distance"][0]
    obs, reward, *_, info = env.step(np.array([0.0, 1.0]))
    assert reward == info["reward_progress"] + info["reward_goal"]
    assert info["reward_progress"] == 0.2 * (before - obs["goal_distance"][0])
    speeds = np.hypot(*obs["humans"][:, 2:4].T)
    np.testing.assert_allclose(speeds, 0.4)  # the slow walkers, not ORCA


def test_registered_components_through_the_vector_env_and_evaluation():
    config = load_preset("crowdnav", SETTING)
    vec = CrowdNavVectorEnv(4, config=config, observation="with_goal_distance")
    obs, _ = vec.reset(seed=1)
    assert obs["goal_distance"].shape == (4, 1)
    # The straight-line robot walks into the slow crowd: some episodes end by the new rule.
    records = run_episodes(config, lambda: make_policy("linear", config), range(40), batch_size=20,
                           progress=False, observation="with_goal_distance")
    outcomes = {r.outcome for r in records}
    assert "too_close" in outcomes and not outcome_kind("too_close").success
    summary = summarize([episode_metrics(r, config.gamma, config.discomfort_dist) for r in records])
    assert summary["too_close_rate"].value == sum(r.outcome == "too_close" for r in records) / 40
    for r in records:
        if r.outcome == "too_close":
            assert 0 <= r.min_gap[-1] < 0.15
        progress = 0.2 * -np.diff(np.hypot(*(r.robot_goal - r.robot_position).T))
        np.testing.assert_allclose(r.reward, progress + (r.step_outcome == SUCCESS), atol=1e-12)


def test_a_component_instance_reaches_the_env_the_evaluation_and_training(tmp_path):
    standing = SlowWalkers(SlowWalkersConfig(speed_factor=1e-9))  # passed in, never registered
    config = load_preset("crowdnav")
    components = Components(human_model=standing)
    vec = CrowdNavVectorEnv(2, config=config, components=components)
    obs, _ = vec.reset(seed=0)
    obs2, *_ = vec.step(np.zeros(2, int))
    np.testing.assert_allclose(obs2["humans"][..., 0:2], obs["humans"][..., 0:2], atol=1e-8)
    records = run_episodes(config, lambda: make_policy("orca", config), range(100, 104), progress=False,
                           components=components)
    for r in records:
        np.testing.assert_allclose(r.human_position[-1], r.human_position[0], atol=1e-6)
    train_config = load_train_config("smoke", "sarl", {"il_episodes": 10, "rl_episodes": 10, "env_overrides": SETTING})
    model = train(train_config, tmp_path / "run", progress=False, components=components)
    assert model.exists()
    rows = (tmp_path / "run" / "metrics.csv").read_text().splitlines()
    assert len(rows) == 3  # header, imitation, one RL validation
