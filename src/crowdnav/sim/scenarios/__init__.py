"""Seeded episode generators, registered by the name in `ScenarioConfig.name` (`SCENARIOS`).

A factory takes `(ScenarioConfig, RobotConfig)` and returns a `Scenario`.
"""

from __future__ import annotations

from crowdnav.sim.config import RobotConfig, ScenarioConfig
from crowdnav.sim.scenarios.base import SCENARIOS, Scenario
from crowdnav.sim.scenarios.circle_crossing import CircleCrossing
from crowdnav.sim.scenarios.corridor import Corridor
from crowdnav.sim.scenarios.group_crossing import GroupCrossing
from crowdnav.sim.scenarios.mixed import Mixed
from crowdnav.sim.scenarios.square_crossing import SquareCrossing

for _name, _scenario in {"circle_crossing": CircleCrossing, "square_crossing": SquareCrossing, "mixed": Mixed,
                         "group_crossing": GroupCrossing, "corridor": Corridor}.items():
    SCENARIOS.register(_name)(_scenario)


def make_scenario(config: ScenarioConfig, robot: RobotConfig) -> Scenario:
    return SCENARIOS.build(config.name, config, robot)


__all__ = ["Scenario", "SCENARIOS", "make_scenario"]
