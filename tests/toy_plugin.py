"""A tiny third-party plugin package, written to a folder as an installed package would lie
there (its module and a `*.dist-info` with the `crowdnav.plugins` entry point): a human model
(`toy_statues`), a reward (`toy_goal_only`) and a scenario (`toy_line`)."""

from __future__ import annotations

import os
from pathlib import Path

PLUGIN = '''
from typing import Literal

import numpy as np

from crowdnav.sim.humans import HUMAN_MODELS
from crowdnav.sim.registry import ComponentConfig
from crowdnav.sim.rewards import REWARDS
from crowdnav.sim.scenarios import SCENARIOS, CrowdConfig
from crowdnav.sim.scenarios.base import Placement, episode


class StatuesConfig(ComponentConfig):
    """Humans frozen where they stand."""
    type: Literal["toy_statues"] = "toy_statues"
    pose: str = "still"


@HUMAN_MODELS.register(StatuesConfig)
class Statues:
    def __init__(self, config):
        self.config = config

    def velocities(self, state, time_step, running):
        return np.zeros_like(state.human_position)


class GoalOnlyConfig(ComponentConfig):
    """A bonus on reaching the goal, nothing else."""
    type: Literal["toy_goal_only"] = "toy_goal_only"
    bonus: float = 2.0


@REWARDS.register(GoalOnlyConfig)
class GoalOnly:
    def __init__(self, config):
        self.bonus = config.bonus

    def __call__(self, ctx, outcome):
        goal = (outcome == 1) * self.bonus
        return goal, {"goal": goal}


class LineConfig(CrowdConfig):
    """Humans standing on the line y = 0, `spacing` apart, left of the robot's path."""
    type: Literal["toy_line"] = "toy_line"
    spacing: float = 1.0


@SCENARIOS.register(LineConfig)
class Line:
    max_walls = 0

    def __init__(self, config, robot):
        self.config, self.robot = config, robot
        self.max_humans = config.num_humans

    def sample(self, rng):
        placement = Placement(np.array([0.0, -4.0]), np.array([0.0, 4.0]), self.robot.radius, 0.0)
        for i in range(self.config.num_humans):
            point = np.array([-(i + 1) * self.config.spacing, 0.0])
            placement.add(point, point, self.config.human_radius)
        return episode(placement, [1.0] * self.config.num_humans, self.robot, np.pi / 2)

    def new_goal(self, rng, position):
        return position.copy()
'''

ENTRY_POINTS = "[crowdnav.plugins]\ntoy = crowdnav_toy_plugin\n"


def install_toy_plugin(root: Path) -> Path:
    """Write the plugin package into `root` (put it on PYTHONPATH to install it); returns `root`."""
    (root / "crowdnav_toy_plugin.py").write_text(PLUGIN)
    info = root / "crowdnav_toy_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: crowdnav-toy-plugin\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(ENTRY_POINTS)
    return root


def with_plugin_path(env: dict[str, str], root: Path) -> dict[str, str]:
    """`env` with `root` first on PYTHONPATH."""
    return {**env, "PYTHONPATH": os.pathsep.join(filter(None, [str(root), env.get("PYTHONPATH")]))}
