"""Groups of 2-4 people walking abreast across the robot's path, plus lone circle crossers."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, PositiveFloat

from crowdnav.sim.pcg64 import read_state, write_state
from crowdnav.sim.robot import RobotConfig
from crowdnav.sim.scenarios.base import (
    SCENARIOS,
    SINGLE_TRIES,
    CrowdConfig,
    Placement,
    crowd_draw,
    episode,
    human_attributes,
    rejection_sample,
    sample_episode,
)
from crowdnav.sim.scenarios.circle_crossing import place_circle_crosser
from crowdnav.sim.scenarios.group_crossing_kernel import sample_group_crossings
from crowdnav.sim.scenarios.scene_kernel import empty_scenes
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
        c = self.config
        r = c.circle_radius
        placement = Placement(np.array([0.0, -r]), np.array([0.0, r]), self.robot.radius, c.spawn_clearance)
        v_prefs: list[float] = []
        groups: list[int] = []
        for gid, size in enumerate(group_sizes(rng, c.num_groups, c.num_humans)):
            radius, v_pref = human_attributes(rng, c)
            offsets = (np.arange(size) - (size - 1) / 2) * (2 * radius + MEMBER_GAP)

            def draw() -> tuple[np.ndarray, np.ndarray]:
                angle = rng.random() * 2 * np.pi
                centre = r * np.array([np.cos(angle), np.sin(angle)]) + (rng.random(2) - 0.5) * v_pref
                across = np.array([-np.sin(angle), np.cos(angle)])
                return centre + offsets[:, None] * across, -centre + offsets[:, None] * across

            starts, goals = rejection_sample(
                draw, lambda sg: all(placement.start_is_free(s, radius) for s in sg[0]), f"group {gid}")
            for start, goal in zip(starts, goals):
                placement.add(start, goal, radius)
                v_prefs.append(v_pref)  # a group walks at one pace
                groups.append(gid)
        for _ in range(c.num_humans - len(groups)):
            radius, v_pref = human_attributes(rng, c)
            place_circle_crosser(rng, placement, radius, v_pref, r)
            v_prefs.append(v_pref)
            groups.append(-1)
        return episode(placement, v_prefs, self.robot, np.pi / 2, groups=groups)

    def sample_batch(self, rngs: list[np.random.Generator]) -> EpisodeStarts:
        """`sample_episode(self, rng)` for each generator: the scenes whose first draw places
        everyone in one kernel call, the others (drawn again, with new group sizes) in Python
        from where their generator started; the same episodes either way."""
        c, n, k = self.config, self.config.num_humans, len(rngs)
        starts = [rng.bit_generator.state for rng in rngs]
        sizes = np.array([group_sizes(rng, c.num_groups, n) for rng in rngs], dtype=np.int64).reshape(k, c.num_groups)
        words = np.stack([read_state(rng) for rng in rngs])
        scenes = empty_scenes(k, n)
        sample_group_crossings(words, sizes, crowd_draw(c, self.robot, c.circle_radius), MEMBER_GAP, SINGLE_TRIES,
                               scenes)
        position, goal, radius, v_pref, group = scenes.position, scenes.goal, scenes.radius, scenes.v_pref, scenes.group
        for env, (rng, start) in enumerate(zip(rngs, starts)):
            if scenes.ok[env]:
                write_state(rng, words[env], empty_buffer=bool(scenes.advanced[env]))
                continue
            rng.bit_generator.state = start
            episode_start = sample_episode(self, rng)
            position[env], goal[env] = episode_start.human_position, episode_start.human_goal
            radius[env], v_pref[env] = episode_start.human_radius, episode_start.human_v_pref
            group[env] = episode_start.human_group
        r = c.circle_radius
        return EpisodeStarts(position, goal, radius, v_pref, robot_position=np.array([0.0, -r]),
                             robot_goal=np.array([0.0, r]), robot_radius=self.robot.radius,
                             robot_v_pref=self.robot.v_pref, robot_heading=np.pi / 2, human_group=group)

    def new_goal(self, rng: np.random.Generator, position: np.ndarray) -> np.ndarray:
        """The antipode."""
        return -position.copy()


SCENARIOS.register(GroupCrossingConfig)(GroupCrossing)
