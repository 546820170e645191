"""Group crossing scenes for many envs in one numba call: one draw of each scene, after its group
sizes were drawn in Python (see crowdnav.sim.scenarios.scene_kernel for the rules and
crowdnav.sim.pcg64 for the generators).

Per scene: the robot from (0, -R) to (0, R); each group draws its pace and radius (when
randomised), then tries centres (angle, noise x, noise y) until every member, abreast across
the heading, keeps clear of every placed start and goal; then the lone walkers, as circle
crossers. A scene that leaves someone without a free start is reported, for
`GroupCrossing.sample_batch` to draw again (its redraws draw new group sizes).
"""

from __future__ import annotations

import math

import numpy as np

from crowdnav.sim.jit import kernel
from crowdnav.sim.pcg64 import next_double
from crowdnav.sim.scenarios.scene_kernel import (
    SINGLE_TRIES,
    draw_attributes,
    place_circle_walker,
    put,
    spend_try,
    start_is_free,
    write_scene,
)


@kernel
def _place_group(words, placed, count, size, radius, v_pref, member_gap, draw, restarted, budget):
    """A group of `size` abreast as agents count, count + 1, ...: tries centres near the circle
    until every member's start is free (goals: the centre's antipode, members as abreast);
    returns (placed, budget left)."""
    r, spacing = draw.circle_radius, 2 * radius + member_gap
    for _ in range(draw.max_attempts):
        allowed, budget = spend_try(restarted, budget)
        if not allowed:
            return False, budget
        angle = next_double(words) * 2 * np.pi
        cx = r * math.cos(angle) + (next_double(words) - 0.5) * v_pref
        cy = r * math.sin(angle) + (next_double(words) - 0.5) * v_pref
        ax, ay = -math.sin(angle), math.cos(angle)
        free = True
        for m in range(size):
            offset = (m - (size - 1) / 2) * spacing
            if not start_is_free(placed, count, cx + offset * ax, cy + offset * ay, radius, draw.clearance):
                free = False
                break
        if free:
            for m in range(size):
                offset = (m - (size - 1) / 2) * spacing
                put(placed, count + m, cx + offset * ax, cy + offset * ay, -cx + offset * ax, -cy + offset * ay,
                    radius)
            return True, budget
    return False, budget


@kernel
def _try_group_scene(words, sizes, draw, member_gap, restarted, budget, placed, v_prefs, groups):
    """One draw of a scene into `placed` (robot first), v_prefs and groups; returns (whether
    everyone was placed, whether a lone walker took more than SINGLE_TRIES tries, budget left)."""
    n, r = draw.n, draw.circle_radius
    put(placed, 0, 0.0, -r, 0.0, r, draw.robot_radius)
    count = np.int64(1)  # (a literal 1 would compile the placers once more, for Literal[int](1))
    for gid in range(sizes.shape[0]):
        size = sizes[gid]
        v_pref, radius = draw_attributes(words, draw)
        found, budget = _place_group(words, placed, count, size, radius, v_pref, member_gap, draw, restarted, budget)
        if not found:
            return False, False, budget
        for m in range(size):
            v_prefs[count - 1 + m], groups[count - 1 + m] = v_pref, gid
        count += size
    advanced = False
    while count <= n:  # the lone walkers
        v_pref, radius = draw_attributes(words, draw)
        found, tries, budget = place_circle_walker(words, placed, count, radius, v_pref, r, draw.clearance,
                                                   draw.max_attempts, restarted, budget)
        if not found:
            return False, advanced, budget
        advanced = advanced or tries > SINGLE_TRIES
        v_prefs[count - 1], groups[count - 1] = v_pref, -1
        count += 1
    return True, advanced, budget


@kernel
def sample_group_crossings(words, sizes, rows, draw, member_gap, restarted, budget, placed, scenes):
    """One draw of scene rows[j] for each generator state words[j] (J, 4), advanced in place, and
    its group sizes sizes[j] (J, G), drawn as `draw` (CrowdDraw) says, into `scenes` (Scenes): ok
    is false where the draw did not place everyone (that row is undefined), advanced true where a
    lone walker took more than SINGLE_TRIES tries. restarted (K,) says which scenes are redraws,
    whose tries come from budget (K,), updated in place; `placed` is room for one scene's agents."""
    n = draw.n
    v_prefs, groups = np.empty(n), np.empty(n, dtype=np.int64)
    for j in range(words.shape[0]):
        k = rows[j]
        scenes.ok[k], scenes.advanced[k], budget[k] = _try_group_scene(words[j], sizes[j], draw, member_gap,
                                                                       restarted[k], budget[k], placed, v_prefs,
                                                                       groups)
        if scenes.ok[k]:
            write_scene(scenes, k, placed, v_prefs, groups, n)
