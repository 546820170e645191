"""What the scenario kernels share: how a scene's crowd is drawn, the scenes they write, and each
human's attributes (numba, number for number the Python samplers' draws; see crowdnav.sim.pcg64)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from crowdnav.sim.pcg64 import uniform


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
    (K, n), group ids (K, n; -1 alone), ok (K,) placed, advanced (K,) a generator that PCG64's
    `advance` moved (its buffered 32-bit half emptied)."""

    position: np.ndarray
    goal: np.ndarray
    radius: np.ndarray
    v_pref: np.ndarray
    group: np.ndarray
    ok: np.ndarray
    advanced: np.ndarray


def empty_scenes(k: int, n: int) -> Scenes:
    """Scenes for k scenes of n humans, to be written by a kernel (groups -1, nothing placed)."""
    return Scenes(np.zeros((k, n, 2)), np.zeros((k, n, 2)), np.zeros((k, n)), np.zeros((k, n)),
                  np.full((k, n), -1, dtype=np.int64), np.zeros(k, dtype=bool), np.zeros(k, dtype=bool))


@njit(cache=True, inline="always")
def draw_attributes(words, draw):
    """`human_attributes`: (v_pref, radius), CrowdNav's random draws (v_pref first) when enabled."""
    if draw.randomize:
        v_pref = uniform(words, 0.5, 1.5)
        return v_pref, uniform(words, 0.3, 0.5)
    return draw.human_v_pref, draw.human_radius
