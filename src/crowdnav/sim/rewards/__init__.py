"""Reward functions, one per module, registered by `type` (`reward: {type: crowdnav, ...}`)."""

from __future__ import annotations

from crowdnav.sim.rewards.base import REWARDS, RewardFn
from crowdnav.sim.rewards.crowdnav import CrowdNavReward, CrowdNavRewardConfig
from crowdnav.sim.rewards.shaped import (
                                         ProgressReward,
                                         ProgressRewardConfig,
                                         SmoothAvoidReward,
                                         SmoothAvoidRewardConfig,
)

__all__ = ["REWARDS", "RewardFn", "CrowdNavReward", "CrowdNavRewardConfig", "ProgressReward", "ProgressRewardConfig",
           "SmoothAvoidReward", "SmoothAvoidRewardConfig"]
