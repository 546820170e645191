"""The Scenario protocol, the redraw rule of a scene that cannot be placed, and the Python side of
placement for scenarios drawn in Python (`Placement`; its rules are those of
`crowdnav.sim.scenarios.scene_kernel`, which the batched kernels use)."""

from __future__ import annotations

from collections.abc import Callable
from contextvars import ContextVar
from typing import Protocol, TypeVar

import numpy as np
from pydantic import Field, PositiveFloat

from crowdnav.sim.pcg64 import read_state, write_state
from crowdnav.sim.registry import ComponentConfig, Registry
from crowdnav.sim.robot import RobotConfig
from crowdnav.sim.scenarios.scene_kernel import (
    SINGLE_TRIES,
    CrowdDraw,
    Placed,
    attributes,
    empty_placed,
    put,
    start_is_free,
)
from crowdnav.sim.state import EpisodeStart, EpisodeStarts


class CrowdConfig(ComponentConfig):
    """What every scenario's section holds: the crowd. Sizes in metres, speeds in m/s."""

    num_humans: int = Field(5, ge=0)
    human_radius: PositiveFloat = 0.3
    human_v_pref: PositiveFloat = 1.0
    randomize_attributes: bool = False  # v_pref ~ U(0.5, 1.5), radius ~ U(0.3, 0.5), as CrowdNav
    spawn_clearance: float = Field(0.2, ge=0.0)  # extra gap between sampled starts and goals


class Scenario(Protocol):
    """Draws episodes from a seeded generator.

    A scenario may also offer `sample_batch(rngs) -> EpisodeStarts`, the episodes of many
    generators at once (scenes redrawn where they must be); the simulator then uses it for resets,
    and `sample_episode` for one episode.
    One whose episodes depend on the split (a recording cut into disjoint stretches of time)
    offers `sample_in_split(rng, split)` instead, which the simulator calls with the split of each
    episode's seed. One whose humans walk recorded tracks has `track_duration`, the seconds of
    track each episode carries (`crowdnav.sim.tracks`).
    """

    max_humans: int
    max_walls: int

    def sample(self, rng: np.random.Generator) -> EpisodeStart:
        """Initial state of one episode."""
        ...

    def new_goal(self, rng: np.random.Generator, position: np.ndarray) -> np.ndarray:
        """A fresh goal (2,) for a human at `position` (2,) that reached its goal."""
        ...


SCENARIOS: Registry[Scenario] = Registry("scenario")  # factories take (config, RobotConfig)
MAX_ATTEMPTS = 10_000  # tries for one agent before the scene is drawn again
RESTART_BUDGET = 20 * MAX_ATTEMPTS  # tries for all the redraws of one scene
T = TypeVar("T")


class PlacementError(ValueError):
    """A crowd that does not fit its scenario."""


class _Budget:
    def __init__(self) -> None:
        self.restarted = False  # the first draw is not limited, so that it is what it always was
        self.tries = 0

    def remaining(self) -> int:
        """Tries the redraws may still make (unlimited before the first redraw)."""
        return RESTART_BUDGET - self.tries if self.restarted else MAX_ATTEMPTS

    def spend(self, tries: int) -> None:
        if self.restarted:
            self.tries += tries


_budget: ContextVar[_Budget | None] = ContextVar("placement_budget", default=None)


def sample_episode(scenario: Scenario, rng: np.random.Generator, split: str = "train") -> EpisodeStart:
    """`scenario.sample(rng)` (or `sample_in_split(rng, split)` where it has one), drawn again
    (from the same generator, so still one episode per seed) when one agent cannot be placed; a
    crowd that does not fit fails once the redraws have spent RESTART_BUDGET tries. A scenario
    with `sample_batch` draws (and redraws) its scene there, as a batch of one.

    CrowdNav retries a human forever; restarting the scene instead never leaves a seed without an
    episode where CrowdNav's rule can place one, and scenes that place at the first go draw the
    same numbers as before.
    """
    in_split = getattr(scenario, "sample_in_split", None)
    batched = getattr(scenario, "sample_batch", None)
    if batched is not None and in_split is None:
        return one_episode(batched([rng]))
    budget = _Budget()
    token = _budget.set(budget)
    try:
        while True:
            try:
                return in_split(rng, split) if in_split is not None else scenario.sample(rng)
            except PlacementError:
                if budget.restarted and budget.remaining() <= 0:
                    raise
                budget.restarted = True
    finally:
        _budget.reset(token)


def rejection_sample(draw: Callable[[], T], accept: Callable[[T], bool], what: str) -> T:
    """Draw until `accept` holds; raises PlacementError after MAX_ATTEMPTS tries (or when the
    redraws of `sample_episode` have spent their budget)."""
    budget = _budget.get()
    for _ in range(MAX_ATTEMPTS):
        if budget is not None:
            if budget.remaining() <= 0:
                break
            budget.spend(1)
        value = draw()
        if accept(value):
            return value
    raise _crowded(what, budget)


def crowded_error(what: str, redrawn: bool) -> PlacementError:
    """The error of a crowd that does not fit (`redrawn`: after the scene's redraws)."""
    after = f" in any of the scene's redraws ({RESTART_BUDGET} tries)" if redrawn else ""
    return PlacementError(f"could not place {what}{after}: the scene is too crowded for its size "
                          "(use fewer humans or a larger scenario)")


def _crowded(what: str, budget: _Budget | None) -> PlacementError:
    return crowded_error(what, budget is not None and budget.restarted)


class Placement:
    """Agents placed so far in one episode, for CrowdNav's rejection sampling (the rule is
    `crowdnav.sim.scenarios.scene_kernel.start_is_free`, which the kernels use too)."""

    def __init__(self, robot_position: np.ndarray, robot_goal: np.ndarray, robot_radius: float, clearance: float) -> None:
        self._placed = empty_placed(7)
        self.count = 0
        self.clearance = clearance
        self.add(robot_position, robot_goal, robot_radius)

    @property
    def positions(self) -> np.ndarray:
        """Starts (K, 2) of the agents placed so far."""
        return np.stack([self._placed.x[: self.count], self._placed.y[: self.count]], axis=1)

    @property
    def goals(self) -> np.ndarray:
        """Goals (K, 2) of the agents placed so far."""
        return np.stack([self._placed.goal_x[: self.count], self._placed.goal_y[: self.count]], axis=1)

    @property
    def radii(self) -> np.ndarray:
        """Radii (K,) of the agents placed so far."""
        return self._placed.radius[: self.count].copy()

    def start_is_free(self, position: np.ndarray, radius: float) -> bool:
        """CrowdNav's test: a new start keeps clear of every placed agent's start and goal."""
        return bool(start_is_free(self._placed, self.count, float(position[0]), float(position[1]), float(radius),
                                  float(self.clearance)))

    def _make_room(self) -> None:
        if self.count == len(self._placed.radius):
            self._placed = Placed(*(np.concatenate([a, np.zeros_like(a)]) for a in self._placed))

    def place(self, rng: np.random.Generator, what: str, placer: Callable[..., tuple], *args: float) -> None:
        """Add one agent with a placer of `crowdnav.sim.scenarios.scene_kernel` (called as
        `placer(words, placed, count, *args, clearance, max_attempts, restarted, budget)`), drawing
        from `rng` and, in a redrawn scene, from its budget; raises PlacementError without room."""
        budget = _budget.get()
        restarted = budget is not None and budget.restarted
        left = budget.remaining() if budget is not None and restarted else MAX_ATTEMPTS
        self._make_room()
        words = read_state(rng)
        result = placer(words, self._placed, self.count, *args, float(self.clearance), MAX_ATTEMPTS, restarted, left)
        tries = result[1] if len(result) == 3 else 0  # (a circle walker's tries say whether it advanced)
        write_state(rng, words, empty_buffer=tries > SINGLE_TRIES)
        if budget is not None:
            budget.spend(left - result[-1])
        if not result[0]:
            raise _crowded(what, budget)
        self.count += 1

    def add(self, position: np.ndarray, goal: np.ndarray, radius: float) -> None:
        """Place an agent."""
        self._make_room()
        put(self._placed, self.count, float(position[0]), float(position[1]), float(goal[0]), float(goal[1]),
            float(radius))
        self.count += 1

    def humans(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Starts (N, 2), goals (N, 2) and radii (N,) of the humans (everyone but the robot)."""
        return self.positions[1:], self.goals[1:], self.radii[1:]


def crowd_draw(config: CrowdConfig, robot: RobotConfig, circle_radius: float) -> CrowdDraw:
    """The scenario kernels' parameters of a crowd (see `crowdnav.sim.scenarios.scene_kernel`)."""
    return CrowdDraw(n=config.num_humans, circle_radius=float(circle_radius), randomize=config.randomize_attributes,
                     human_radius=float(config.human_radius), human_v_pref=float(config.human_v_pref),
                     clearance=float(config.spawn_clearance), robot_radius=float(robot.radius),
                     max_attempts=MAX_ATTEMPTS, restart_budget=RESTART_BUDGET)


def human_attributes(rng: np.random.Generator, config: CrowdConfig) -> tuple[float, float]:
    """(radius, v_pref) of a new human (`crowdnav.sim.scenarios.scene_kernel.attributes`, drawn
    from the generator)."""
    if not config.randomize_attributes:
        return config.human_radius, config.human_v_pref
    words = read_state(rng)
    v_pref, radius = attributes(words, True, float(config.human_v_pref), float(config.human_radius))
    write_state(rng, words)
    return float(radius), float(v_pref)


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


def one_episode(starts: EpisodeStarts, row: int = 0, walls: np.ndarray | None = None) -> EpisodeStart:
    """Episode `row` of a batch of starts."""
    def robot(value: np.ndarray) -> np.ndarray:
        return np.array(value[row] if np.ndim(value) == 2 else value, dtype=float)

    n = starts.human_position.shape[1] if starts.human_count is None else int(starts.human_count[row])
    group = np.full(n, -1, dtype=np.int64) if starts.human_group is None else starts.human_group[row, :n].copy()
    return EpisodeStart(
        human_position=starts.human_position[row, :n].copy(), human_goal=starts.human_goal[row, :n].copy(),
        human_velocity=np.zeros((n, 2)), human_radius=starts.human_radius[row, :n].copy(),
        human_v_pref=starts.human_v_pref[row, :n].copy(), human_group=group,
        robot_position=robot(starts.robot_position), robot_goal=robot(starts.robot_goal),
        robot_radius=starts.robot_radius, robot_v_pref=starts.robot_v_pref, robot_heading=starts.robot_heading,
        walls=np.zeros((0, 4)) if walls is None else walls,
        time_limit=None if starts.time_limit is None else float(starts.time_limit[row]))
