"""Gymnasium adapters over the simulator (the env ids are registered by `import crowdnav`)."""

from __future__ import annotations

from crowdnav.envs.crowd_env import CrowdNavEnv
from crowdnav.envs.observation import OBSERVATIONS, ObservationBuilder
from crowdnav.envs.vector_env import CrowdNavVectorEnv
from crowdnav.registration import ENV_PRESETS, register_envs

__all__ = ["CrowdNavEnv", "CrowdNavVectorEnv", "ENV_PRESETS", "OBSERVATIONS", "ObservationBuilder", "register_envs"]
