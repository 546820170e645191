"""Reward functions, one per module, registered by `type` (`reward: {type: crowdnav, ...}`)."""

from __future__ import annotations

from crowdnav.sim.rewards.base import REWARDS, RewardFn
from crowdnav.sim.rewards.crowdnav import CrowdNavReward, CrowdNavRewardConfig

__all__ = ["REWARDS", "RewardFn", "CrowdNavReward", "CrowdNavRewardConfig"]
