"""Seeded episode generators, each registered in `SCENARIOS` with the config section it owns.

A factory takes `(its config, RobotConfig)` and returns a `Scenario`.
"""

from __future__ import annotations

from crowdnav.sim.registry import ComponentConfig
from crowdnav.sim.robot import RobotConfig
from crowdnav.sim.scenarios.base import SCENARIOS, CrowdConfig, Scenario
from crowdnav.sim.scenarios.circle_crossing import CircleCrossing, CircleCrossingConfig
from crowdnav.sim.scenarios.corridor import Corridor, CorridorConfig
from crowdnav.sim.scenarios.crowd_sizes import CrowdSizes, CrowdSizesConfig
from crowdnav.sim.scenarios.group_crossing import GroupCrossing, GroupCrossingConfig
from crowdnav.sim.scenarios.mixed import Mixed, MixedConfig
from crowdnav.sim.scenarios.recorded import Recorded, RecordedConfig
from crowdnav.sim.scenarios.square_crossing import SquareCrossing, SquareCrossingConfig


def make_scenario(config: ComponentConfig, robot: RobotConfig) -> Scenario:
    """The scenario a config section names, for a robot of `robot`."""
    return SCENARIOS.build(config, robot)


__all__ = ["Scenario", "SCENARIOS", "CrowdConfig", "make_scenario", "CircleCrossing", "CircleCrossingConfig",
           "SquareCrossing", "SquareCrossingConfig", "GroupCrossing", "GroupCrossingConfig", "Mixed", "MixedConfig",
           "Corridor", "CorridorConfig", "CrowdSizes", "CrowdSizesConfig", "Recorded", "RecordedConfig"]
