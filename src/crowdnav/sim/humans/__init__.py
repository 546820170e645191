"""Human motion models, each registered in `HUMAN_MODELS` with the config section it owns."""

from __future__ import annotations

from crowdnav.sim.humans.base import HUMAN_MODELS, HumanModel
from crowdnav.sim.humans.linear import (
           LinearConfig,
           LinearHumans,
           StaticConfig,
           StaticHumans,
)
from crowdnav.sim.humans.orca import ORCAConfig, ORCAHumans, ORCAParams, orca_params
from crowdnav.sim.humans.replay import ReplayConfig, ReplayHumans
from crowdnav.sim.humans.social_force import SocialForceConfig, SocialForceHumans

__all__ = ["HUMAN_MODELS", "HumanModel", "ORCAConfig", "ORCAHumans", "ORCAParams", "orca_params", "SocialForceConfig",
           "SocialForceHumans", "LinearConfig", "LinearHumans", "StaticConfig", "StaticHumans",
           "ReplayConfig", "ReplayHumans"]
