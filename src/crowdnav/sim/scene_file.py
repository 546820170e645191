"""One episode described exactly in a YAML or JSON file, for replay without code."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PositiveFloat,
    SerializeAsAny,
    field_validator,
    model_validator,
)

from crowdnav.sim.config import SimConfig, check_time_step_fits
from crowdnav.sim.config_file import read_config_file
from crowdnav.sim.humans import HUMAN_MODELS, ORCAConfig
from crowdnav.sim.registry import ComponentConfig
from crowdnav.sim.robot import RobotConfig
from crowdnav.sim.scenarios import CircleCrossingConfig
from crowdnav.sim.state import EpisodeStart

Vec2 = tuple[float, float]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)  # NaN or inf is never a position


class HumanSpec(_Strict):
    """One human of a scenario file."""

    position: Vec2
    goal: Vec2
    velocity: Vec2 = (0.0, 0.0)
    radius: PositiveFloat = 0.3
    v_pref: PositiveFloat = 1.0
    group: int = Field(-1, ge=-1)


class RobotSpec(_Strict):
    """The robot of a scenario file and the policy that drives it."""

    position: Vec2
    goal: Vec2
    radius: PositiveFloat = 0.3
    v_pref: PositiveFloat = 1.0
    visible: bool = False
    policy: Literal["orca", "social_force", "linear"] = "orca"


class ScenarioFile(_Strict):
    """Times in seconds, lengths in metres. Without `time_limit` the replay runs exactly --steps."""

    time_step: PositiveFloat = 0.25
    time_limit: PositiveFloat | None = None
    human_model: SerializeAsAny[ComponentConfig] = ORCAConfig()
    humans: list[HumanSpec] = []
    robot: RobotSpec | None = None
    obstacles: list[tuple[float, float, float, float]] = []

    @field_validator("human_model", mode="before")
    @classmethod
    def _human_model(cls, value: Any) -> ComponentConfig:
        return HUMAN_MODELS.parse(value)

    @model_validator(mode="after")
    def _time_step_fits(self) -> ScenarioFile:
        check_time_step_fits(self.time_step, self.time_limit)
        return self

    def sim_config(self) -> SimConfig:
        """The simulation setting this file implies (its scenario is replaced by `FixedScenario`)."""
        robot = self.robot or RobotSpec(position=(0.0, 0.0), goal=(0.0, 0.0))
        return SimConfig(
            time_step=self.time_step, time_limit=self.time_limit, human_model=self.human_model,
            scenario=CircleCrossingConfig(num_humans=len(self.humans)),  # (replaced by FixedScenario)
            robot=RobotConfig(radius=robot.radius, v_pref=robot.v_pref, visible=robot.visible),
        )

    def episode_start(self) -> EpisodeStart:
        """The scene as an episode's initial state."""
        h = self.humans
        robot = self.robot or RobotSpec(position=(0.0, 0.0), goal=(0.0, 0.0))
        return EpisodeStart(
            human_position=np.array([x.position for x in h], dtype=float).reshape(-1, 2),
            human_goal=np.array([x.goal for x in h], dtype=float).reshape(-1, 2),
            human_velocity=np.array([x.velocity for x in h], dtype=float).reshape(-1, 2),
            human_radius=np.array([x.radius for x in h], dtype=float),
            human_v_pref=np.array([x.v_pref for x in h], dtype=float),
            human_group=np.array([x.group for x in h], dtype=np.int64),
            robot_position=np.array(robot.position, dtype=float),
            robot_goal=np.array(robot.goal, dtype=float),
            robot_radius=robot.radius,
            robot_v_pref=robot.v_pref,
            robot_heading=float(np.arctan2(robot.goal[1] - robot.position[1], robot.goal[0] - robot.position[0])),
            walls=np.array(self.obstacles, dtype=float).reshape(-1, 4),
        )


class ScenarioFileError(ValueError):
    """A scenario file that cannot be read or does not describe an episode."""


def load_scenario_file(path: str | Path) -> ScenarioFile:
    """Parse and validate a scenario file (.yaml, .yml or .json)."""
    path = Path(path)
    spec = read_config_file(path, ScenarioFile, ScenarioFileError, "scenario file")
    if not spec.humans and spec.robot is None:
        raise ScenarioFileError(f"{path}: no humans and no robot: nothing to simulate")
    starts = [(f"humans.{k}", h.position) for k, h in enumerate(spec.humans)]
    if spec.robot is not None:
        starts.append(("robot", spec.robot.position))
    for i, (name, p) in enumerate(starts):  # ORCA has no direction to push agents at one point apart
        for other, q in starts[:i]:
            if abs(p[0] - q[0]) < 1e-9 and abs(p[1] - q[1]) < 1e-9:
                raise ScenarioFileError(f"{path}: {name}.position: starts at the same point as {other}")
    for k, (x1, y1, x2, y2) in enumerate(spec.obstacles):
        if x1 == x2 and y1 == y2:
            raise ScenarioFileError(f"{path}: obstacles.{k}: wall segment has zero length")
    return spec


class FixedScenario:
    """A Scenario that always returns the same episode (e.g. one read from a file)."""

    def __init__(self, start: EpisodeStart) -> None:
        self.start = start
        self.max_humans = start.num_humans
        self.max_walls = int(start.walls.shape[0])

    def sample(self, rng: np.random.Generator) -> EpisodeStart:
        """The scene file's episode (the same for every seed)."""
        return self.start

    def new_goal(self, rng: np.random.Generator, position: np.ndarray) -> np.ndarray:
        """The current position: a scene file's humans stay at their goals."""
        return position.copy()
