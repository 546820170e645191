"""CrowdNav's placement rules, written once in numba: how a scene's crowd is drawn, each human's
attributes, which starts and goals are free, and one human of each kind placed by rejection
sampling. The scenarios' kernels compose them for many scenes at once; a scenario drawn in
Python calls them through the generator's state words (`crowdnav.sim.pcg64`), so that every path
draws the same numbers from the same generator.

A try of a redrawn scene spends one from the scene's budget (`restarted`): the first draw of a
scene is limited only by `max_attempts` tries per human, its redraws together by
`restart_budget` (`crowdnav.sim.scenarios.base.sample_episode`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from crowdnav.sim.jit import kernel
from crowdnav.sim.pcg64 import next_double, uniform


class CrowdDraw(NamedTuple):
    """One scene's crowd: n humans around a circle of circle_radius metres (the robot from (0, -R)
    to (0, R)); attributes drawn when `randomize` (else human_radius, human_v_pref); starts kept
    clearance metres apart; max_attempts tries per human, restart_budget for all redraws."""

    n: int
    circle_radius: float
    randomize: bool
    human_radius: float
    human_v_pref: float
    clearance: float
    robot_radius: float
    max_attempts: int
    restart_budget: int


class Scenes(NamedTuple):
    """K scenes as a kernel writes them: human starts and goals (K, n, 2), radius and v_pref
    (K, n), group ids (K, n; -1 alone), ok (K,) placed, advanced (K,) a generator whose buffered
    32-bit half the draw empties (see SINGLE_TRIES)."""

    position: np.ndarray
    goal: np.ndarray
    radius: np.ndarray
    v_pref: np.ndarray
    group: np.ndarray
    ok: np.ndarray
    advanced: np.ndarray


class Placed(NamedTuple):
    """The agents of one scene placed so far, the robot first: starts (x, y), goals and radii,
    (n + 1,) each; a scene's placement fills them in order."""

    x: np.ndarray
    y: np.ndarray
    goal_x: np.ndarray
    goal_y: np.ndarray
    radius: np.ndarray


# A circle walker that takes more than SINGLE_TRIES tries empties its generator's buffered 32-bit
# half, as an earlier sampler (which jumped over tries it screened in blocks with PCG64's
# `advance`) did: kept so that every episode, the group sizes drawn after a redraw included, stays
# the one the published results were computed on.
SINGLE_TRIES = 8


def empty_scenes(k: int, n: int) -> Scenes:
    """Scenes for k scenes of n humans, to be written by a kernel (groups -1, nothing placed)."""
    return Scenes(np.zeros((k, n, 2)), np.zeros((k, n, 2)), np.zeros((k, n)), np.zeros((k, n)),
                  np.full((k, n), -1, dtype=np.int64), np.zeros(k, dtype=bool), np.zeros(k, dtype=bool))


def empty_placed(n: int) -> Placed:
    """Room for the robot and n humans."""
    return Placed(np.zeros(n + 1), np.zeros(n + 1), np.zeros(n + 1), np.zeros(n + 1), np.zeros(n + 1))


@njit(cache=True, inline="always")
def attributes(words, randomize, v_pref, radius):
    """A human's (v_pref, radius): CrowdNav's random draws (v_pref ~ U(0.5, 1.5) first, then radius
    ~ U(0.3, 0.5)) when `randomize`, else the given ones."""
    if randomize:
        drawn = uniform(words, 0.5, 1.5)
        return drawn, uniform(words, 0.3, 0.5)
    return v_pref, radius


@njit(cache=True, inline="always")
def draw_attributes(words, draw):
    """`attributes` as a CrowdDraw says."""
    return attributes(words, draw.randomize, draw.human_v_pref, draw.human_radius)


@kernel
def start_is_free(placed, count, x, y, radius, clearance):
    """CrowdNav's test: a new start (x, y) keeps clear of the `count` placed starts and goals."""
    for j in range(count):
        min_dist = radius + placed.radius[j] + clearance
        dx, dy = placed.x[j] - x, placed.y[j] - y
        ex, ey = placed.goal_x[j] - x, placed.goal_y[j] - y
        if math.sqrt(dx * dx + dy * dy) < min_dist or math.sqrt(ex * ex + ey * ey) < min_dist:
            return False
    return True


@kernel
def goal_is_free(placed, count, x, y, radius, clearance):
    """A new goal (x, y) keeps clear of the `count` placed goals."""
    for j in range(count):
        ex, ey = placed.goal_x[j] - x, placed.goal_y[j] - y
        if math.sqrt(ex * ex + ey * ey) < radius + placed.radius[j] + clearance:
            return False
    return True


@njit(cache=True, inline="always")
def spend_try(restarted, budget):
    """(whether a try may be made, the budget left): a redrawn scene's tries come from its budget."""
    if not restarted:
        return True, budget
    if budget <= 0:
        return False, budget
    return True, budget - 1


@njit(cache=True, inline="always")
def put(placed, count, x, y, goal_x, goal_y, radius):
    """Place an agent as number `count`."""
    placed.x[count], placed.y[count], placed.goal_x[count], placed.goal_y[count] = x, y, goal_x, goal_y
    placed.radius[count] = radius


@kernel
def place_circle_walker(words, placed, count, radius, v_pref, circle_radius, clearance, max_attempts, restarted,
                        budget):
    """A circle crosser as agent `count`: tries (angle, noise x, noise y: three draws, as CrowdNav's
    loop) a start near the circle, ±v_pref/2, until it is free; its goal is the antipode.
    Returns (placed, tries made, budget left); the caller empties the generator's buffered
    32-bit half after more than SINGLE_TRIES tries (see there)."""
    for attempt in range(max_attempts):
        allowed, budget = spend_try(restarted, budget)
        if not allowed:
            return False, attempt, budget
        angle = next_double(words) * 2 * np.pi
        x = circle_radius * math.cos(angle) + (next_double(words) - 0.5) * v_pref
        y = circle_radius * math.sin(angle) + (next_double(words) - 0.5) * v_pref
        if start_is_free(placed, count, x, y, radius, clearance):
            put(placed, count, x, y, -x, -y, radius)
            return True, attempt + 1, budget
    return False, max_attempts, budget


@kernel
def _square_point(words, placed, count, side, width, radius, clearance, is_start, max_attempts, restarted, budget):
    """A free start (`is_start`) or goal in the `side` half of the square; (found, x, y, budget)."""
    for _ in range(max_attempts):
        allowed, budget = spend_try(restarted, budget)
        if not allowed:
            return False, 0.0, 0.0, budget
        x = next_double(words) * width * 0.5 * side
        y = (next_double(words) - 0.5) * width
        free = (start_is_free(placed, count, x, y, radius, clearance) if is_start else
                goal_is_free(placed, count, x, y, radius, clearance))
        if free:
            return True, x, y, budget
    return False, 0.0, 0.0, budget


@kernel
def place_square_walker(words, placed, count, radius, width, clearance, max_attempts, restarted, budget):
    """A square crosser as agent `count`: a random half of the square (one draw), a free start
    there, then a free goal in the other half; returns (placed, budget left)."""
    side = -1.0 if next_double(words) > 0.5 else 1.0
    found, x, y, budget = _square_point(words, placed, count, side, width, radius, clearance, True, max_attempts,
                                        restarted, budget)
    if not found:
        return False, budget
    found, goal_x, goal_y, budget = _square_point(words, placed, count, -side, width, radius, clearance, False,
                                                  max_attempts, restarted, budget)
    if not found:
        return False, budget
    put(placed, count, x, y, goal_x, goal_y, radius)
    return True, budget


@kernel
def place_standing(words, placed, count, radius, width, height, clearance, max_attempts, restarted, budget):
    """A standing human as agent `count`: a random half of a width x height area (one draw), then
    a free spot there (its goal); returns (placed, budget left)."""
    sign = -1.0 if next_double(words) > 0.5 else 1.0
    for _ in range(max_attempts):
        allowed, budget = spend_try(restarted, budget)
        if not allowed:
            return False, budget
        x = next_double(words) * width * 0.5 * sign
        y = (next_double(words) - 0.5) * height
        if start_is_free(placed, count, x, y, radius, clearance):
            put(placed, count, x, y, x, y, radius)
            return True, budget
    return False, budget


@kernel
def write_scene(scenes, k, placed, v_prefs, groups, n):
    """Scene k of `scenes` from a finished placement of n humans (after the robot)."""
    for i in range(n):
        scenes.position[k, i, 0], scenes.position[k, i, 1] = placed.x[i + 1], placed.y[i + 1]
        scenes.goal[k, i, 0], scenes.goal[k, i, 1] = placed.goal_x[i + 1], placed.goal_y[i + 1]
        scenes.radius[k, i], scenes.v_pref[k, i], scenes.group[k, i] = placed.radius[i + 1], v_prefs[i], groups[i]
