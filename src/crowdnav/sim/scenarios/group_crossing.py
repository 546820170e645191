"""Groups of 2-4 people walking abreast across the robot's path, plus lone circle crossers."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, PositiveFloat

from crowdnav.sim.pcg64 import read_state, write_state
from crowdnav.sim.robot import RobotConfig
from crowdnav.sim.scenarios.base import RESTART_BUDGET, SCENARIOS, CrowdConfig, crowd_draw, crowded_error, one_episode
from crowdnav.sim.scenarios.group_crossing_kernel import sample_group_crossings
from crowdnav.sim.scenarios.scene_kernel import empty_placed, empty_scenes
from crowdnav.sim.state import EpisodeStart, EpisodeStarts

MEMBER_GAP = 0.3  # metres between neighbouring members' surfaces when walking abreast


def group_sizes(rng: np.random.Generator, num_groups: int, num_humans: int) -> list[int]:
    """Sizes 2-4 for each group, shrunk (never below 2) until they fit in num_humans."""
    sizes = [int(s) for s in rng.integers(2, 5, num_groups)]
    while sum(sizes) > num_humans:
        sizes[int(np.argmax(sizes))] -= 1
    return sizes


class GroupCrossingConfig(CrowdConfig):
    """Walking groups of 2-4 abreast and lone walkers crossing a circle."""

    type: Literal["group_crossing"] = "group_crossing"
    circle_radius: PositiveFloat = 4.0
    num_groups: int = Field(2, ge=0)  # groups of 2-4 among num_humans


class GroupCrossing:
    """Each group's centre starts near the circle and heads for the antipode, members side by side."""

    max_walls = 0

    def __init__(self, config: GroupCrossingConfig, robot: RobotConfig) -> None:
        if config.num_humans < 2 * config.num_groups:
            raise ValueError(
                f"scenario.num_humans={config.num_humans} is too few for scenario.num_groups="
                f"{config.num_groups} groups of at least 2")
        self.config, self.robot = config, robot
        self.max_humans = config.num_humans

    def sample(self, rng: np.random.Generator) -> EpisodeStart:
        """Initial state of one episode."""
        return one_episode(self.sample_batch([rng]))

    def sample_batch(self, rngs: list[np.random.Generator]) -> EpisodeStarts:
        """One episode for each generator: every scene's group sizes drawn (in Python, as CrowdNav's
        generator draws integers), then its placement in one kernel call for all scenes; scenes
        that did not place everyone draw new sizes and are placed again, from where their
        generator got to, until their redraws have spent RESTART_BUDGET tries."""
        c, n, k = self.config, self.config.num_humans, len(rngs)
        starts = [rng.bit_generator.state for rng in rngs]
        draw = crowd_draw(c, self.robot, c.circle_radius)
        scenes, placed = empty_scenes(k, n), empty_placed(n)
        restarted, budget = np.zeros(k, dtype=bool), np.full(k, RESTART_BUDGET, dtype=np.int64)
        rows = np.arange(k)
        while rows.size:
            sizes = np.array([group_sizes(rngs[row], c.num_groups, n) for row in rows], dtype=np.int64)
            words = np.stack([read_state(rngs[row]) for row in rows])
            sample_group_crossings(words, sizes.reshape(len(rows), c.num_groups), rows, draw, MEMBER_GAP, restarted,
                                   budget, placed, scenes)
            for row, w in zip(rows, words):
                write_state(rngs[row], w, empty_buffer=bool(scenes.advanced[row]))
            failed = rows[~scenes.ok[rows]]
            if (restarted[failed] & (budget[failed] <= 0)).any():
                for rng, state in zip(rngs, starts):
                    rng.bit_generator.state = state
                raise crowded_error(f"the {c.num_groups} groups and {n} humans", redrawn=True)
            restarted[failed] = True
            rows = failed
        r = c.circle_radius
        return EpisodeStarts(scenes.position, scenes.goal, scenes.radius, scenes.v_pref,
                             robot_position=np.array([0.0, -r]), robot_goal=np.array([0.0, r]),
                             robot_radius=self.robot.radius, robot_v_pref=self.robot.v_pref, robot_heading=np.pi / 2,
                             human_group=scenes.group)

    def new_goal(self, rng: np.random.Generator, position: np.ndarray) -> np.ndarray:
        """The antipode."""
        return -position.copy()


SCENARIOS.register(GroupCrossingConfig)(GroupCrossing)
