"""CrowdNav's square-crossing scenes for many envs in one numba call (see
crowdnav.sim.scenarios.scene_kernel for the rules and crowdnav.sim.pcg64 for the generators).

Per scene: the robot from (0, -R) to (0, R); each human draws its attributes (v_pref, then
radius, when randomised), then a side, then tries starts in that half of the square until one
keeps clear of every placed start and goal, then goals in the other half until one keeps clear
of every placed goal; a human with no free start or goal in `max_attempts` tries redraws the
scene, and the redraws together may make `restart_budget` tries.
"""

from __future__ import annotations

import numpy as np

from crowdnav.sim.jit import kernel
from crowdnav.sim.scenarios.scene_kernel import draw_attributes, place_square_walker, put, write_scene


@kernel
def _try_scene(words, draw, width, restarted, budget, placed, v_prefs):
    """One draw of a scene into `placed` (robot first) and v_prefs; returns (placed, budget)."""
    put(placed, 0, 0.0, -draw.circle_radius, 0.0, draw.circle_radius, draw.robot_radius)
    for i in range(draw.n):
        v_pref, radius = draw_attributes(words, draw)
        found, budget = place_square_walker(words, placed, i + 1, radius, width, draw.clearance, draw.max_attempts,
                                            restarted, budget)
        if not found:
            return False, budget
        v_prefs[i] = v_pref
    return True, budget


@kernel
def sample_square_crossings(words, draw, width, placed, scenes):
    """Scenes for each generator state words[k] (K, 4), advanced in place, drawn as `draw`
    (CrowdDraw) says in a square of side `width` metres, into `scenes` (Scenes); `placed` is room
    for one scene's agents."""
    n = draw.n
    v_prefs, groups = np.empty(n), np.full(n, -1, dtype=np.int64)
    for k in range(words.shape[0]):
        scenes.ok[k], restarted, budget = False, False, draw.restart_budget
        while True:
            found, budget = _try_scene(words[k], draw, width, restarted, budget, placed, v_prefs)
            if found or (restarted and budget <= 0):
                scenes.ok[k] = found
                break
            restarted = True
        if scenes.ok[k]:
            write_scene(scenes, k, placed, v_prefs, groups, n)
