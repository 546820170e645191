"""Walking groups crossing a circle, the crowd's size drawn per episode from a ladder of rungs.

A policy trained across densities meets every rung (an empty world included): each episode first
draws its rung uniformly from the episode's generator, then the group crossing of that rung's
humans, groups and circle, with the rung's time limit (a small crowd's short crossing is not given
a large one's time). The state is padded to the largest rung (the other humans inactive),
so that one batch of envs mixes every size.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, PositiveFloat, model_validator

from crowdnav.sim.robot import RobotConfig
from crowdnav.sim.scenarios.base import SCENARIOS, CrowdConfig, sample_episode
from crowdnav.sim.scenarios.group_crossing import GroupCrossing, GroupCrossingConfig
from crowdnav.sim.state import EpisodeStart, EpisodeStarts


class Rung(BaseModel):
    """One crowd size: humans, walking groups among them, the circle's radius in metres, and the
    episode's time limit in seconds (None: the setting's; the shorter of the two holds)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    num_humans: int = Field(ge=0)
    num_groups: int = Field(ge=0)
    circle_radius: PositiveFloat
    time_limit: PositiveFloat | None = None


# The crowd-size study's ladder (its circles and time limits grow with the crowd, as in the presets
# group_strict_5 ... group_strict_50), with an empty world below it.
STUDY_LADDER = (
    Rung(num_humans=0, num_groups=0, circle_radius=5.0, time_limit=30.0),
    Rung(num_humans=5, num_groups=1, circle_radius=5.0, time_limit=30.0),
    Rung(num_humans=10, num_groups=3, circle_radius=5.0, time_limit=30.0),
    Rung(num_humans=20, num_groups=6, circle_radius=7.0, time_limit=40.0),
    Rung(num_humans=30, num_groups=9, circle_radius=9.0, time_limit=50.0),
    Rung(num_humans=50, num_groups=15, circle_radius=14.0, time_limit=70.0))


class CrowdSizesConfig(CrowdConfig):
    """Group crossings whose crowd size is drawn per episode from `rungs` (num_humans: the largest)."""

    type: Literal["crowd_sizes"] = "crowd_sizes"
    rungs: tuple[Rung, ...] = STUDY_LADDER

    @model_validator(mode="before")
    @classmethod
    def _largest(cls, data: object) -> object:
        """num_humans is the largest rung's (the state's size); it may not be set apart from them."""
        if isinstance(data, dict):
            rungs = [r if isinstance(r, Rung) else Rung.model_validate(r) for r in data.get("rungs", STUDY_LADDER)]
            if not rungs:
                raise ValueError("rungs: give at least one crowd size")
            largest = max(r.num_humans for r in rungs)
            if data.get("num_humans", largest) != largest:
                raise ValueError(f"num_humans is the largest rung's ({largest}); change the rungs instead")
            data = {**data, "rungs": rungs, "num_humans": largest}
        return data


class CrowdSizes:
    """See the module docstring."""

    max_walls = 0

    def __init__(self, config: CrowdSizesConfig, robot: RobotConfig) -> None:
        crowd = {k: getattr(config, k) for k in ("human_radius", "human_v_pref", "randomize_attributes",
                                                 "spawn_clearance")}
        self.rungs = [GroupCrossing(GroupCrossingConfig(**crowd, **rung.model_dump(exclude={"time_limit"})), robot)
                      for rung in config.rungs]
        self.time_limits = np.array([np.inf if r.time_limit is None else r.time_limit for r in config.rungs])
        self.config, self.robot = config, robot
        self.max_humans = config.num_humans

    def _rung(self, rng: np.random.Generator) -> int:
        return int(rng.integers(len(self.rungs)))

    def sample(self, rng: np.random.Generator) -> EpisodeStart:
        """Initial state of one episode, its rung drawn first."""
        index = self._rung(rng)
        return replace(sample_episode(self.rungs[index], rng), time_limit=float(self.time_limits[index]))

    def sample_batch(self, rngs: list[np.random.Generator]) -> EpisodeStarts:
        """`sample_episode(self, rng)` for each generator, each rung's scenes in one kernel call,
        padded to the largest rung (`human_count` says how many are real)."""
        k, n = len(rngs), self.max_humans
        chosen = np.array([self._rung(rng) for rng in rngs])
        position, goal = np.zeros((k, n, 2)), np.zeros((k, n, 2))
        radius, v_pref = np.full((k, n), self.config.human_radius), np.full((k, n), self.config.human_v_pref)
        group, count = np.full((k, n), -1, dtype=np.int64), np.zeros(k, dtype=np.int64)
        robot_position, robot_goal = np.zeros((k, 2)), np.zeros((k, 2))
        for index in np.unique(chosen):
            rows = np.flatnonzero(chosen == index)
            rung = self.rungs[index]
            m = rung.max_humans
            starts = rung.sample_batch([rngs[i] for i in rows])
            position[rows, :m], goal[rows, :m] = starts.human_position, starts.human_goal
            radius[rows, :m], v_pref[rows, :m] = starts.human_radius, starts.human_v_pref
            if starts.human_group is not None:
                group[rows, :m] = starts.human_group
            count[rows] = m
            robot_position[rows], robot_goal[rows] = starts.robot_position, starts.robot_goal
        return EpisodeStarts(position, goal, radius, v_pref, robot_position=robot_position, robot_goal=robot_goal,
                             robot_radius=self.robot.radius, robot_v_pref=self.robot.v_pref, robot_heading=np.pi / 2,
                             human_group=group, human_count=count, time_limit=self.time_limits[chosen])

    def new_goal(self, rng: np.random.Generator, position: np.ndarray) -> np.ndarray:
        """The antipode."""
        return -position


SCENARIOS.register(CrowdSizesConfig)(CrowdSizes)
