"""Seeded episode generators, looked up by the name in `ScenarioConfig.name`."""

from __future__ import annotations

from crowdnav.sim.config import RobotConfig, ScenarioConfig
from crowdnav.sim.scenarios.base import Scenario
from crowdnav.sim.scenarios.circle_crossing import CircleCrossing
from crowdnav.sim.scenarios.corridor import Corridor
from crowdnav.sim.scenarios.group_crossing import GroupCrossing
from crowdnav.sim.scenarios.mixed import Mixed
from crowdnav.sim.scenarios.square_crossing import SquareCrossing

SCENARIOS = {
    "circle_crossing": CircleCrossing,
    "square_crossing": SquareCrossing,
    "mixed": Mixed,
    "group_crossing": GroupCrossing,
    "corridor": Corridor,
}


def make_scenario(config: ScenarioConfig, robot: RobotConfig) -> Scenario:
    return SCENARIOS[config.name](config, robot)


__all__ = ["Scenario", "SCENARIOS", "make_scenario"]
