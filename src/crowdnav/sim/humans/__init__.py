"""Human motion models, registered by the `type` of their config section (`HUMAN_MODELS`)."""

from __future__ import annotations

from crowdnav.sim.config import LinearConfig, ORCAConfig, SocialForceConfig, StaticConfig
from crowdnav.sim.humans.base import HUMAN_MODELS, HumanModel
from crowdnav.sim.humans.linear import LinearHumans, StaticHumans
from crowdnav.sim.humans.orca import ORCAHumans, ORCAParams
from crowdnav.sim.humans.social_force import SocialForceHumans


def orca_params(config: ORCAConfig) -> ORCAParams:
    return ORCAParams(config.neighbor_dist, config.max_neighbors, config.time_horizon,
                      config.time_horizon_obst, config.radius_margin)


HUMAN_MODELS.register("orca", ORCAConfig)(lambda config: ORCAHumans(orca_params(config)))
HUMAN_MODELS.register("social_force", SocialForceConfig)(SocialForceHumans)
HUMAN_MODELS.register("linear", LinearConfig)(lambda config: LinearHumans())
HUMAN_MODELS.register("static", StaticConfig)(lambda config: StaticHumans())

__all__ = ["HUMAN_MODELS", "HumanModel", "orca_params", "ORCAHumans", "SocialForceHumans", "LinearHumans",
           "StaticHumans"]
