"""Human motion models, built from their config by `make_human_model`."""

from __future__ import annotations

from crowdnav.sim.config import HumanModelConfig, LinearConfig, ORCAConfig, SocialForceConfig, StaticConfig
from crowdnav.sim.humans.base import HumanModel
from crowdnav.sim.humans.linear import LinearHumans, StaticHumans
from crowdnav.sim.humans.orca import ORCAHumans, ORCAParams
from crowdnav.sim.humans.social_force import SocialForceHumans


def orca_params(config: ORCAConfig) -> ORCAParams:
    return ORCAParams(config.neighbor_dist, config.max_neighbors, config.time_horizon,
                      config.time_horizon_obst, config.radius_margin)


def make_human_model(config: HumanModelConfig) -> HumanModel:
    if isinstance(config, ORCAConfig):
        return ORCAHumans(orca_params(config))
    if isinstance(config, SocialForceConfig):
        return SocialForceHumans(config)
    if isinstance(config, LinearConfig):
        return LinearHumans()
    if isinstance(config, StaticConfig):
        return StaticHumans()
    raise TypeError(f"no human model for {config!r}")


__all__ = ["HumanModel", "make_human_model", "orca_params", "ORCAHumans", "SocialForceHumans",
           "LinearHumans", "StaticHumans"]
