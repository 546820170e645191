"""The Scenario protocol and the sampling helpers that CrowdNav's generators share."""

from __future__ import annotations

from collections.abc import Callable
from contextvars import ContextVar
from typing import Protocol, TypeVar

import numpy as np
from pydantic import Field, PositiveFloat

from crowdnav.sim.registry import ComponentConfig, Registry
from crowdnav.sim.robot import RobotConfig
from crowdnav.sim.scenarios.scene_kernel import CrowdDraw
from crowdnav.sim.state import EpisodeStart


class CrowdConfig(ComponentConfig):
    """What every scenario's section holds: the crowd. Sizes in metres, speeds in m/s."""

    num_humans: int = Field(5, ge=0)
    human_radius: PositiveFloat = 0.3
    human_v_pref: PositiveFloat = 1.0
    randomize_attributes: bool = False  # v_pref ~ U(0.5, 1.5), radius ~ U(0.3, 0.5), as CrowdNav
    spawn_clearance: float = Field(0.2, ge=0.0)  # extra gap between sampled starts and goals


class Scenario(Protocol):
    """Draws episodes from a seeded generator.

    A scenario may also offer `sample_batch(rngs) -> EpisodeStarts`, the episodes of
    `sample_episode(self, rng)` for many generators at once; the simulator then uses it for resets.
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
    """`scenario.sample(rng)` (or `sample_in_split(rng, split)` where it has one), drawn again (from the same generator, so still one episode per seed)
    when one agent cannot be placed; a crowd that does not fit fails once the redraws have spent
    RESTART_BUDGET tries.

    CrowdNav retries a human forever; restarting the scene instead never leaves a seed without an
    episode where CrowdNav's rule can place one, and scenes that place at the first go draw the
    same numbers as before.
    """
    budget = _Budget()
    token = _budget.set(budget)
    try:
        in_split = getattr(scenario, "sample_in_split", None)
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


SINGLE_TRIES = 8  # `rejection_sample_blocks` tries one at a time first (sparse scenes need few),
FIRST_BLOCK, LAST_BLOCK = 8, 256  # then draws blocks of doubling size


def rejection_sample_blocks(rng: np.random.Generator, width: int, screen: Callable[[np.ndarray], np.ndarray],
                            build: Callable[[np.ndarray], T], accept: Callable[[T], bool], what: str) -> T:
    """`rejection_sample` of `build(rng.random(width))`: after SINGLE_TRIES tries one at a time,
    blocks of tries (8, 16, ... 256) are drawn and screened at once.

    `screen` maps the draws (K, width) to the tries (K,) that may pass; each one that does is built
    and checked with `accept` like a single try, and the generator is then put where one try at
    a time would have left it (PCG64 `advance`), so the episodes are exactly those of
    `rejection_sample`, only faster in dense crowds.
    """
    if not hasattr(rng.bit_generator, "advance"):
        return rejection_sample(lambda: build(rng.random(width)), accept, what)
    budget = _budget.get()

    def allowed(tries: int) -> int:
        return tries if budget is None else min(tries, budget.remaining())

    def spend(tries: int) -> None:
        if budget is not None:
            budget.spend(tries)

    tried = 0
    while tried < SINGLE_TRIES and allowed(1):
        tried += 1
        spend(1)
        value = build(rng.random(width))
        if accept(value):
            return value
    block = FIRST_BLOCK
    while (size := allowed(min(block, MAX_ATTEMPTS - tried))) > 0:
        state = rng.bit_generator.state
        draws = rng.random((size, width))
        for k in np.flatnonzero(screen(draws)):
            value = build(draws[k])
            if accept(value):
                rng.bit_generator.state = state
                rng.bit_generator.advance(int(k + 1) * width)
                spend(int(k + 1))
                return value
        spend(size)
        tried += size
        block = min(2 * block, LAST_BLOCK)
    raise _crowded(what, budget)


class Placement:
    """Agents placed so far in one episode, for CrowdNav's rejection sampling."""

    def __init__(self, robot_position: np.ndarray, robot_goal: np.ndarray, robot_radius: float, clearance: float) -> None:
        self._positions = np.zeros((8, 2))
        self._goals = np.zeros((8, 2))
        self._radii = np.zeros(8)
        self.count = 0
        self.clearance = clearance
        self.add(robot_position, robot_goal, robot_radius)

    @property
    def positions(self) -> np.ndarray:
        """Starts (K, 2) of the agents placed so far."""
        return self._positions[: self.count]

    @property
    def goals(self) -> np.ndarray:
        """Goals (K, 2) of the agents placed so far."""
        return self._goals[: self.count]

    @property
    def radii(self) -> np.ndarray:
        """Radii (K,) of the agents placed so far."""
        return self._radii[: self.count]

    def start_is_free(self, position: np.ndarray, radius: float) -> bool:
        """CrowdNav's test: a new start keeps clear of every placed agent's start and goal."""
        min_dist = radius + self.radii + self.clearance
        return not ((_distance(self.positions, position) < min_dist) | (_distance(self.goals, position) < min_dist)).any()

    def starts_are_free(self, points: np.ndarray, radius: float) -> np.ndarray:
        """`start_is_free` of each of `points` (K, 2) at once."""
        min_dist = radius + self.radii + self.clearance
        clear = np.ones(len(points), dtype=bool)
        for placed in (self.positions, self.goals):
            d = points[:, None, :] - placed[None]
            clear &= (np.sqrt(d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1]) >= min_dist).all(axis=1)
        return clear

    def goal_is_free(self, goal: np.ndarray, radius: float) -> bool:
        """A new goal keeps clear of every placed agent's goal."""
        return not (_distance(self.goals, goal) < radius + self.radii + self.clearance).any()

    def add(self, position: np.ndarray, goal: np.ndarray, radius: float) -> None:
        """Place an agent."""
        if self.count == len(self._radii):
            self._positions, self._goals = (np.concatenate([a, np.zeros_like(a)]) for a in (self._positions, self._goals))
            self._radii = np.concatenate([self._radii, np.zeros_like(self._radii)])
        self._positions[self.count], self._goals[self.count], self._radii[self.count] = position, goal, radius
        self.count += 1

    def humans(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Starts (N, 2), goals (N, 2) and radii (N,) of the humans (everyone but the robot)."""
        return self.positions[1:].copy(), self.goals[1:].copy(), self.radii[1:].copy()


def _distance(points: np.ndarray, point: np.ndarray) -> np.ndarray:
    d = points - point
    return np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1])


def crowd_draw(config: CrowdConfig, robot: RobotConfig, circle_radius: float) -> CrowdDraw:
    """The scenario kernels' parameters of a crowd (see `crowdnav.sim.scenarios.scene_kernel`)."""
    return CrowdDraw(n=config.num_humans, circle_radius=float(circle_radius), randomize=config.randomize_attributes,
                     human_radius=float(config.human_radius), human_v_pref=float(config.human_v_pref),
                     clearance=float(config.spawn_clearance), robot_radius=float(robot.radius),
                     max_attempts=MAX_ATTEMPTS, restart_budget=RESTART_BUDGET)


def human_attributes(rng: np.random.Generator, config: CrowdConfig) -> tuple[float, float]:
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
