"""The Gymnasium ids of crowdnav's environments, registered when `crowdnav` is imported.

Only entry-point strings are stored: `gym.make` imports the environments when first asked for one.
"""

from __future__ import annotations

import gymnasium as gym

# Registered ids and the preset each one plays.
ENV_PRESETS = {
    "crowdnav/CrowdNav-v0": "crowdnav",
    "crowdnav/SquareCrossing-v0": "square_crossing",
    "crowdnav/Mixed-v0": "mixed",
    "crowdnav/GroupCrossing-v0": "group_crossing",
    "crowdnav/Corridor-v0": "corridor",
}


def register_envs() -> None:
    """Register crowdnav's Gymnasium ids (entry-point strings: nothing heavy is imported)."""
    for env_id, preset in ENV_PRESETS.items():
        if env_id not in gym.registry:
            gym.register(env_id, entry_point="crowdnav.envs.crowd_env:CrowdNavEnv",
                         vector_entry_point="crowdnav.envs.vector_env:CrowdNavVectorEnv",
                         kwargs={"preset": preset})
