"""CrowdNav's circle-crossing scenes for many envs in one numba call: the episodes of
`CircleCrossing.sample` under `sample_episode`, number for number (see crowdnav.sim.pcg64).

Per scene: the robot from (0, -R) to (0, R); each human draws its attributes (v_pref, then
radius, when randomised), then tries starts (angle, noise x, noise y) until one keeps clear of
every placed start and goal; a human with no free start in `max_attempts` tries redraws the
scene, and the redraws together may make `restart_budget` tries.
"""

from __future__ import annotations

import math

import numpy as np

from crowdnav.sim.jit import kernel
from crowdnav.sim.pcg64 import next_double
from crowdnav.sim.scenarios.scene_kernel import draw_attributes


@kernel
def _try_scene(words, draw, restarted, budget, px, py, pr, v_prefs):
    """One draw of a scene into px, py, pr (robot first) and v_prefs; returns (placed, budget)."""
    circle_radius, clearance = draw.circle_radius, draw.clearance
    px[0], py[0], pr[0] = 0.0, -circle_radius, draw.robot_radius
    count = 1
    for i in range(draw.n):
        v_pref, radius = draw_attributes(words, draw)
        placed = False
        for _ in range(draw.max_attempts):
            if restarted:
                if budget <= 0:
                    return False, budget
                budget -= 1
            angle = next_double(words) * 2 * np.pi
            x = circle_radius * math.cos(angle) + (next_double(words) - 0.5) * v_pref
            y = circle_radius * math.sin(angle) + (next_double(words) - 0.5) * v_pref
            free = True
            for j in range(count):
                # Agent j's start is (px, py) and its goal (-px, -py); the robot's goal is (0, R).
                gx, gy = (0.0, circle_radius) if j == 0 else (-px[j], -py[j])
                min_dist = radius + pr[j] + clearance
                dx, dy = x - px[j], y - py[j]
                ex, ey = x - gx, y - gy
                if math.sqrt(dx * dx + dy * dy) < min_dist or math.sqrt(ex * ex + ey * ey) < min_dist:
                    free = False
                    break
            if free:
                px[count], py[count], pr[count] = x, y, radius
                v_prefs[i] = v_pref
                count += 1
                placed = True
                break
        if not placed:
            return False, budget
    return True, budget


@kernel
def sample_circle_crossings(words, draw, scenes):
    """Scenes for each generator state words[k] (K, 4), advanced in place, drawn as `draw`
    (CrowdDraw) says, into `scenes` (Scenes; goals are the starts' antipodes)."""
    n = draw.n
    px, py, pr = np.empty(n + 1), np.empty(n + 1), np.empty(n + 1)
    v_prefs = np.empty(n)
    for k in range(words.shape[0]):
        scenes.ok[k], restarted, budget = False, False, draw.restart_budget
        while True:
            placed, budget = _try_scene(words[k], draw, restarted, budget, px, py, pr, v_prefs)
            if placed:
                scenes.ok[k] = True
                break
            if restarted and budget <= 0:
                break
            restarted = True
        if scenes.ok[k]:
            for i in range(n):
                scenes.position[k, i, 0], scenes.position[k, i, 1] = px[i + 1], py[i + 1]
                scenes.goal[k, i, 0], scenes.goal[k, i, 1] = -px[i + 1], -py[i + 1]
                scenes.radius[k, i], scenes.v_pref[k, i] = pr[i + 1], v_prefs[i]
