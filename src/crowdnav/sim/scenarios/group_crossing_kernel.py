"""Group crossing scenes for many envs in one numba call: the first draw of `GroupCrossing.sample`,
number for number (see crowdnav.sim.pcg64), after the group sizes were drawn in Python.

Per scene: the robot from (0, -R) to (0, R); each group draws its pace and radius (when
randomised), then tries centres (angle, noise x, noise y) until every member, abreast across
the heading, keeps clear of every placed start and goal; then the lone walkers, as circle
crossers. A scene whose first draw leaves someone without a free start in `max_attempts` tries
is reported, for `GroupCrossing.sample_batch` to draw again in Python (its redraws draw new
group sizes). So is a lone walker placed after `single_tries` tries: `rejection_sample_blocks`
then moved the generator with PCG64's `advance`, which also empties its buffered 32-bit half.
"""

from __future__ import annotations

import math

import numpy as np

from crowdnav.sim.jit import kernel
from crowdnav.sim.pcg64 import next_double
from crowdnav.sim.scenarios.scene_kernel import draw_attributes


@kernel
def _is_free(x, y, radius, count, px, py, gx, gy, pr, clearance):
    """`Placement.start_is_free`: (x, y) keeps clear of the `count` placed starts and goals."""
    for j in range(count):
        min_dist = radius + pr[j] + clearance
        dx, dy = px[j] - x, py[j] - y
        ex, ey = gx[j] - x, gy[j] - y
        if math.sqrt(dx * dx + dy * dy) < min_dist or math.sqrt(ex * ex + ey * ey) < min_dist:
            return False
    return True


@kernel
def _try_group_scene(words, sizes, draw, member_gap, single_tries, px, py, gx, gy, pr, v_prefs, groups):
    """One draw of a scene into px, py, gx, gy, pr (robot first), v_prefs and groups; returns
    (whether everyone was placed, whether a lone walker took more than single_tries tries)."""
    n, circle_radius, clearance, max_attempts = draw.n, draw.circle_radius, draw.clearance, draw.max_attempts
    robot_radius = draw.robot_radius
    px[0], py[0], gx[0], gy[0], pr[0] = 0.0, -circle_radius, 0.0, circle_radius, robot_radius
    count = np.int64(1)  # (a literal 1 would compile _is_free once more, for Literal[int](1))
    for gid in range(sizes.shape[0]):
        size = sizes[gid]
        v_pref, radius = draw_attributes(words, draw)
        spacing = 2 * radius + member_gap
        placed = False
        for _ in range(max_attempts):
            angle = next_double(words) * 2 * np.pi
            cx = circle_radius * math.cos(angle) + (next_double(words) - 0.5) * v_pref
            cy = circle_radius * math.sin(angle) + (next_double(words) - 0.5) * v_pref
            ax, ay = -math.sin(angle), math.cos(angle)
            free = True
            for m in range(size):
                offset = (m - (size - 1) / 2) * spacing
                if not _is_free(cx + offset * ax, cy + offset * ay, radius, count, px, py, gx, gy, pr, clearance):
                    free = False
                    break
            if free:
                for m in range(size):
                    offset = (m - (size - 1) / 2) * spacing
                    px[count], py[count] = cx + offset * ax, cy + offset * ay
                    gx[count], gy[count] = -cx + offset * ax, -cy + offset * ay
                    pr[count], v_prefs[count - 1], groups[count - 1] = radius, v_pref, gid
                    count += 1
                placed = True
                break
        if not placed:
            return False, False
    advanced = False
    while count <= n:  # the lone walkers
        v_pref, radius = draw_attributes(words, draw)
        placed = False
        for attempt in range(max_attempts):
            angle = next_double(words) * 2 * np.pi
            x = circle_radius * math.cos(angle) + (next_double(words) - 0.5) * v_pref
            y = circle_radius * math.sin(angle) + (next_double(words) - 0.5) * v_pref
            if _is_free(x, y, radius, count, px, py, gx, gy, pr, clearance):
                px[count], py[count], gx[count], gy[count] = x, y, -x, -y
                pr[count], v_prefs[count - 1], groups[count - 1] = radius, v_pref, -1
                count += 1
                placed = True
                advanced = advanced or attempt >= single_tries
                break
        if not placed:
            return False, advanced
    return True, advanced


@kernel
def sample_group_crossings(words, sizes, draw, member_gap, single_tries, scenes):
    """Scenes for each generator state words[k] (K, 4), advanced in place, and its group sizes
    sizes[k] (K, G), drawn as `draw` (CrowdDraw) says, into `scenes` (Scenes): ok is false where
    the first draw did not place everyone (those rows are undefined), advanced true where a lone
    walker took more than single_tries tries."""
    n = draw.n
    px, py, gx, gy, pr = np.empty(n + 1), np.empty(n + 1), np.empty(n + 1), np.empty(n + 1), np.empty(n + 1)
    v_prefs, groups = np.empty(n), np.empty(n, dtype=np.int64)
    for k in range(words.shape[0]):
        scenes.ok[k], scenes.advanced[k] = _try_group_scene(words[k], sizes[k], draw, member_gap, single_tries, px, py,
                                                            gx, gy, pr, v_prefs, groups)
        if scenes.ok[k]:
            for i in range(n):
                scenes.position[k, i, 0], scenes.position[k, i, 1] = px[i + 1], py[i + 1]
                scenes.goal[k, i, 0], scenes.goal[k, i, 1] = gx[i + 1], gy[i + 1]
                scenes.radius[k, i], scenes.v_pref[k, i], scenes.group[k, i] = pr[i + 1], v_prefs[i], groups[i]
