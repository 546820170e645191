"""rgb_array frames of one env, drawn with NumPy (the env layer has no plotting library).

Top-down, north up: humans as discs coloured by walking group (grey alone), the robot in orange,
its goal as a green dot, walls in black. For figures and videos of recorded episodes use
`crowdnav.viz`.
"""

from __future__ import annotations

import numpy as np

from crowdnav.sim.state import WorldState

BACKGROUND = (255, 255, 255)
ROBOT = (230, 120, 20)
GOAL = (40, 170, 60)
LONE = (130, 130, 130)
GROUPS = ((31, 119, 180), (148, 103, 189), (214, 39, 40), (23, 190, 207), (140, 86, 75), (227, 119, 194))


def render_frame(state: WorldState, env: int, size: int = 400, extent: float | None = None) -> np.ndarray:
    """(size, size, 3) uint8 picture of env `env`; `extent` metres from the centre to the edge
    (default: enough for everyone, the goal and the walls)."""
    s = state
    active = s.human_active[env]
    points = [s.human_position[env, active], s.robot_position[env][None], s.robot_goal[env][None],
              s.walls[env, s.wall_active[env]].reshape(-1, 2)]
    if extent is None:
        extent = max(1.0, float(np.abs(np.concatenate(points)).max()) + 1.0)
    scale = size / (2 * extent)  # pixels per metre
    ys, xs = np.mgrid[0:size, 0:size]
    world_x, world_y = (xs + 0.5) / scale - extent, extent - (ys + 0.5) / scale
    frame = np.empty((size, size, 3), dtype=np.uint8)
    frame[:] = BACKGROUND

    def disc(centre: np.ndarray, radius: float, color: tuple[int, int, int]) -> None:
        frame[(world_x - centre[0]) ** 2 + (world_y - centre[1]) ** 2 <= radius**2] = color

    for x1, y1, x2, y2 in s.walls[env, s.wall_active[env]]:
        for t in np.linspace(0.0, 1.0, max(2, int(np.hypot(x2 - x1, y2 - y1) * scale))):
            disc(np.array([x1 + t * (x2 - x1), y1 + t * (y2 - y1)]), 1.0 / scale, (0, 0, 0))
    disc(s.robot_goal[env], 0.1, GOAL)
    for i in np.flatnonzero(active):
        group = s.human_group[env, i]
        disc(s.human_position[env, i], s.human_radius[env, i], LONE if group < 0 else GROUPS[group % len(GROUPS)])
    disc(s.robot_position[env], s.robot_radius[env], ROBOT)
    return frame
