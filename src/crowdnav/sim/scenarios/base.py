"""The Scenario protocol and the sampling helpers that CrowdNav's generators share."""

from __future__ import annotations

from typing import Callable, Protocol, TypeVar

import numpy as np

from crowdnav.sim.config import RobotConfig, ScenarioConfig
from crowdnav.sim.registry import Registry
from crowdnav.sim.state import EpisodeStart


class Scenario(Protocol):
    """Draws episodes from a seeded generator."""

    max_humans: int
    max_walls: int

    def sample(self, rng: np.random.Generator) -> EpisodeStart:
        """Initial state of one episode."""
        ...

    def new_goal(self, rng: np.random.Generator, position: np.ndarray) -> np.ndarray:
        """A fresh goal (2,) for a human at `position` (2,) that reached its goal."""
        ...


SCENARIOS: Registry[Scenario] = Registry("scenario")
MAX_ATTEMPTS = 10_000
T = TypeVar("T")


def rejection_sample(draw: Callable[[], T], accept: Callable[[T], bool], what: str) -> T:
    """Draw until `accept` holds; a crowd that cannot fit raises instead of looping forever."""
    for _ in range(MAX_ATTEMPTS):
        value = draw()
        if accept(value):
            return value
    raise ValueError(f"could not place {what} after {MAX_ATTEMPTS} tries: the scene is too crowded "
                     "for its size (use fewer humans or a larger scenario)")


class Placement:
    """Agents placed so far in one episode, for CrowdNav's rejection sampling."""

    def __init__(self, robot_position: np.ndarray, robot_goal: np.ndarray, robot_radius: float, clearance: float) -> None:
        self.positions = [np.asarray(robot_position, dtype=float)]
        self.goals = [np.asarray(robot_goal, dtype=float)]
        self.radii = [robot_radius]
        self.clearance = clearance

    def start_is_free(self, position: np.ndarray, radius: float) -> bool:
        """CrowdNav's test: a new start keeps clear of every placed agent's start and goal."""
        for p, g, r in zip(self.positions, self.goals, self.radii):
            min_dist = radius + r + self.clearance
            if np.linalg.norm(position - p) < min_dist or np.linalg.norm(position - g) < min_dist:
                return False
        return True

    def goal_is_free(self, goal: np.ndarray, radius: float) -> bool:
        return all(np.linalg.norm(goal - g) >= radius + r + self.clearance for g, r in zip(self.goals, self.radii))

    def add(self, position: np.ndarray, goal: np.ndarray, radius: float) -> None:
        self.positions.append(np.asarray(position, dtype=float))
        self.goals.append(np.asarray(goal, dtype=float))
        self.radii.append(radius)

    def humans(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Starts (N, 2), goals (N, 2) and radii (N,) of the humans (everyone but the robot)."""
        pos = np.array(self.positions[1:]).reshape(-1, 2)
        goal = np.array(self.goals[1:]).reshape(-1, 2)
        return pos, goal, np.array(self.radii[1:], dtype=float)


def human_attributes(rng: np.random.Generator, config: ScenarioConfig) -> tuple[float, float]:
    """(radius, v_pref) of a new human; CrowdNav's random attributes when enabled."""
    if config.randomize_attributes:
        v_pref = rng.uniform(0.5, 1.5)
        radius = rng.uniform(0.3, 0.5)
        return float(radius), float(v_pref)
    return config.human_radius, config.human_v_pref


def episode(placement: Placement, v_pref: list[float], robot: RobotConfig, robot_heading: float,
            groups: list[int] | None = None, walls: np.ndarray | None = None) -> EpisodeStart:
    """Assemble an EpisodeStart from a finished placement."""
    pos, goal, radius = placement.humans()
    n = len(radius)
    return EpisodeStart(
        human_position=pos,
        human_goal=goal,
        human_velocity=np.zeros((n, 2)),
        human_radius=radius,
        human_v_pref=np.array(v_pref, dtype=float),
        human_group=np.array(groups if groups is not None else [-1] * n, dtype=np.int64),
        robot_position=placement.positions[0].copy(),
        robot_goal=placement.goals[0].copy(),
        robot_radius=robot.radius,
        robot_v_pref=robot.v_pref,
        robot_heading=robot_heading,
        walls=np.zeros((0, 4)) if walls is None else np.asarray(walls, dtype=float),
    )
