"""Gymnasium adapters over the simulator. Importing this package registers the crowdnav env ids."""

from __future__ import annotations

import gymnasium as gym

from crowdnav.envs.crowd_env import CrowdNavEnv
from crowdnav.envs.observation import OBSERVATIONS, ObservationBuilder
from crowdnav.envs.vector_env import CrowdNavVectorEnv

# Registered ids and the preset each one plays.
ENV_PRESETS = {
    "crowdnav/CrowdNav-v0": "crowdnav",
    "crowdnav/SquareCrossing-v0": "square_crossing",
    "crowdnav/Mixed-v0": "mixed",
    "crowdnav/GroupCrossing-v0": "group_crossing",
    "crowdnav/Corridor-v0": "corridor",
}


def register_envs() -> None:
    for env_id, preset in ENV_PRESETS.items():
        if env_id not in gym.registry:
            gym.register(env_id, entry_point="crowdnav.envs.crowd_env:CrowdNavEnv",
                         vector_entry_point="crowdnav.envs.vector_env:CrowdNavVectorEnv",
                         kwargs={"preset": preset})


register_envs()

__all__ = ["CrowdNavEnv", "CrowdNavVectorEnv", "ENV_PRESETS", "OBSERVATIONS", "ObservationBuilder", "register_envs"]
