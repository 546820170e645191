"""CrowdNav's square-crossing scenes for many envs in one numba call: the episodes of
`SquareCrossing.sample` under `sample_episode`, number for number (see crowdnav.sim.pcg64).

Per scene: the robot from (0, -R) to (0, R); each human draws its attributes (v_pref, then
radius, when randomised), then a side, then tries starts (x, y) in that half of the square until
one keeps clear of every placed start and goal, then goals in the other half until one keeps
clear of every placed goal; a human with no free start or goal in `max_attempts` tries redraws
the scene, and the redraws together may make `restart_budget` tries.
"""

from __future__ import annotations

import math

import numpy as np

from crowdnav.sim.jit import kernel
from crowdnav.sim.pcg64 import next_double
from crowdnav.sim.scenarios.scene_kernel import draw_attributes


@kernel
def _try_point(words, side, width, radius, clearance, count, px, py, gx, gy, pr, with_starts, max_attempts,
               restarted, budget):
    """`rejection_sample` of `place_square_crosser`'s draw on `side`: a point clear of the placed
    goals (and starts, if `with_starts`); returns (found, x, y, budget)."""
    for _ in range(max_attempts):
        if restarted:
            if budget <= 0:
                return False, 0.0, 0.0, budget
            budget -= 1
        x = next_double(words) * width * 0.5 * side
        y = (next_double(words) - 0.5) * width
        free = True
        for j in range(count):
            min_dist = radius + pr[j] + clearance
            dx, dy = x - gx[j], y - gy[j]
            if math.sqrt(dx * dx + dy * dy) < min_dist:
                free = False
                break
            if with_starts:
                dx, dy = x - px[j], y - py[j]
                if math.sqrt(dx * dx + dy * dy) < min_dist:
                    free = False
                    break
        if free:
            return True, x, y, budget
    return False, 0.0, 0.0, budget


@kernel
def _try_scene(words, draw, width, restarted, budget, px, py, gx, gy, pr, v_prefs):
    """One draw of a scene into px, py, gx, gy, pr (robot first) and v_prefs; returns (placed, budget)."""
    px[0], py[0], gx[0], gy[0], pr[0] = 0.0, -draw.circle_radius, 0.0, draw.circle_radius, draw.robot_radius
    clearance, max_attempts = draw.clearance, draw.max_attempts
    for i in range(draw.n):
        v_pref, radius = draw_attributes(words, draw)
        side = -1.0 if next_double(words) > 0.5 else 1.0
        found, x, y, budget = _try_point(words, side, width, radius, clearance, i + 1, px, py, gx, gy, pr, True,
                                         max_attempts, restarted, budget)
        if not found:
            return False, budget
        found, goal_x, goal_y, budget = _try_point(words, -side, width, radius, clearance, i + 1, px, py, gx, gy,
                                                   pr, False, max_attempts, restarted, budget)
        if not found:
            return False, budget
        px[i + 1], py[i + 1], gx[i + 1], gy[i + 1], pr[i + 1] = x, y, goal_x, goal_y, radius
        v_prefs[i] = v_pref
    return True, budget


@kernel
def sample_square_crossings(words, draw, width, scenes):
    """Scenes for each generator state words[k] (K, 4), advanced in place, drawn as `draw`
    (CrowdDraw) says in a square of side `width` metres, into `scenes` (Scenes)."""
    n = draw.n
    px, py, gx, gy, pr = np.empty(n + 1), np.empty(n + 1), np.empty(n + 1), np.empty(n + 1), np.empty(n + 1)
    v_prefs = np.empty(n)
    for k in range(words.shape[0]):
        scenes.ok[k], restarted, budget = False, False, draw.restart_budget
        while True:
            placed, budget = _try_scene(words[k], draw, width, restarted, budget, px, py, gx, gy, pr, v_prefs)
            if placed or (restarted and budget <= 0):
                scenes.ok[k] = placed
                break
            restarted = True
        if scenes.ok[k]:
            for i in range(n):
                scenes.position[k, i, 0], scenes.position[k, i, 1] = px[i + 1], py[i + 1]
                scenes.goal[k, i, 0], scenes.goal[k, i, 1] = gx[i + 1], gy[i + 1]
                scenes.radius[k, i], scenes.v_pref[k, i] = pr[i + 1], v_prefs[i]
