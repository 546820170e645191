"""Social force (Helbing & Molnár 1995) with walking groups (Moussaïd et al. 2010), one numba kernel.

Every force is per unit mass (m/s²). Human-human repulsion uses the elliptical potential
V(b) = V0 exp(-b / sigma), whose semi-minor axis b grows with the other walker's step v_j * dt_step;
its gradient is taken analytically. Walls repel with U(d) = U0 exp(-d / R) from the closest point.
Group members turn toward their group (gaze), stay near its centre (cohesion) and keep apart
(repulsion).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from crowdnav.sim.jit import kernel


class SocialForceAgents(NamedTuple):
    """The walkers of E envs. position, velocity, goal: (E, A, 2) metres, m/s; v_pref (E, A) m/s;
    group (E, A) id, -1 for a lone walker; compute, observable (E, A) bool (whose velocity is
    computed, who is seen); walls (E, W, 4) segments and wall_active (E, W)."""

    position: np.ndarray
    velocity: np.ndarray
    goal: np.ndarray
    v_pref: np.ndarray
    group: np.ndarray
    compute: np.ndarray
    observable: np.ndarray
    walls: np.ndarray
    wall_active: np.ndarray


class SocialForceParams(NamedTuple):
    """The model's constants. time_step, tau (relaxation), step_time: seconds; v0, u0: m²/s²; sigma,
    wall_range: metres; interaction_range: metres beyond which human-human repulsion is skipped;
    cos_fov: cosine of the half field of view, out_of_view: the weight behind it; group_vision:
    half vision angle (radians) of the gaze force; group_repulsion_dist: metres."""

    time_step: float
    tau: float
    v0: float
    sigma: float
    step_time: float
    interaction_range: float
    u0: float
    wall_range: float
    cos_fov: float
    out_of_view: float
    max_speed_factor: float
    beta_gaze: float
    beta_cohesion: float
    beta_repulsion: float
    group_repulsion_dist: float
    group_vision: float


@kernel
def social_force_velocities(agents, params, out):
    """New velocities after one explicit Euler step of the social force model, written into out
    (E, A, 2) for the computed agents of `agents` (SocialForceAgents), with `params` (SocialForceParams)."""
    position, velocity, goal, v_pref, group, compute, observable, walls, wall_active = agents
    (time_step, tau, v0, sigma, step_time, interaction_range, u0, wall_range, cos_fov, out_of_view,
     max_speed_factor, beta_gaze, beta_cohesion, beta_repulsion, group_repulsion_dist, group_vision) = params
    n_envs, n_agents = position.shape[0], position.shape[1]
    range_sq = interaction_range * interaction_range
    for e in range(n_envs):
        for i in range(n_agents):
            if not compute[e, i]:
                continue
            px, py = position[e, i, 0], position[e, i, 1]
            vx, vy = velocity[e, i, 0], velocity[e, i, 1]
            dx, dy = goal[e, i, 0] - px, goal[e, i, 1] - py
            dist = np.hypot(dx, dy)
            scale = v_pref[e, i] / dist if dist > v_pref[e, i] else 1.0
            des_x, des_y = dx * scale, dy * scale
            if dist > 1e-9:
                ex, ey = dx / dist, dy / dist
            else:
                speed = np.hypot(vx, vy)
                ex, ey = (vx / speed, vy / speed) if speed > 1e-9 else (0.0, 0.0)
            fx = (des_x - vx) / tau
            fy = (des_y - vy) / tau

            for j in range(n_agents):
                if j == i or not observable[e, j]:
                    continue
                rx, ry = px - position[e, j, 0], py - position[e, j, 1]
                if rx * rx + ry * ry > range_sq:
                    continue
                sx, sy = velocity[e, j, 0] * step_time, velocity[e, j, 1] * step_time
                r2x, r2y = rx - sx, ry - sy
                n1, n2 = np.hypot(rx, ry), np.hypot(r2x, r2y)
                if n1 < 1e-9 or n2 < 1e-9:
                    continue
                q = (n1 + n2) ** 2 - (sx * sx + sy * sy)
                if q <= 1e-12:
                    continue
                b = 0.5 * math.sqrt(q)
                mag = v0 / sigma * math.exp(-b / sigma) * (n1 + n2) / (4.0 * b)
                gx = mag * (rx / n1 + r2x / n2)
                gy = mag * (ry / n1 + r2y / n2)
                # Full weight when the other walker (direction -force) is within the field of view.
                g_norm = np.hypot(gx, gy)
                w = 1.0 if -(ex * gx + ey * gy) >= g_norm * cos_fov else out_of_view
                fx += w * gx
                fy += w * gy

            for k in range(walls.shape[1]):
                if not wall_active[e, k]:
                    continue
                ax, ay, bx, by = walls[e, k, 0], walls[e, k, 1], walls[e, k, 2], walls[e, k, 3]
                abx, aby = bx - ax, by - ay
                t = ((px - ax) * abx + (py - ay) * aby) / (abx * abx + aby * aby)
                t = min(max(t, 0.0), 1.0)
                wx, wy = px - (ax + t * abx), py - (ay + t * aby)
                d = np.hypot(wx, wy)
                if d < 1e-9:
                    continue
                mag = u0 / wall_range * math.exp(-d / wall_range)
                fx += mag * wx / d
                fy += mag * wy / d

            gid = group[e, i]
            if gid >= 0:
                cx, cy, others = 0.0, 0.0, 0
                for j in range(n_agents):
                    if j != i and observable[e, j] and group[e, j] == gid:
                        cx += position[e, j, 0]
                        cy += position[e, j, 1]
                        others += 1
                if others > 0:
                    # Gaze: turning the head beyond the vision field to see the others costs speed.
                    ox, oy = cx / others - px, cy / others - py
                    o_norm = np.hypot(ox, oy)
                    if o_norm > 1e-9 and (ex != 0.0 or ey != 0.0):
                        cos_a = min(max((ex * ox + ey * oy) / o_norm, -1.0), 1.0)
                        alpha = max(0.0, math.acos(cos_a) - group_vision)
                        fx -= beta_gaze * alpha * vx
                        fy -= beta_gaze * alpha * vy
                    # Cohesion toward the centre of all members, beyond (size - 1) / 2 metres.
                    size = others + 1
                    mx, my = (cx + px) / size - px, (cy + py) / size - py
                    m_norm = np.hypot(mx, my)
                    if m_norm > (size - 1) / 2.0:
                        fx += beta_cohesion * mx / m_norm
                        fy += beta_cohesion * my / m_norm
                    for j in range(n_agents):
                        if j != i and observable[e, j] and group[e, j] == gid:
                            rx, ry = px - position[e, j, 0], py - position[e, j, 1]
                            d = np.hypot(rx, ry)
                            if 1e-9 < d < group_repulsion_dist:
                                fx += beta_repulsion * rx / d
                                fy += beta_repulsion * ry / d

            nvx, nvy = vx + fx * time_step, vy + fy * time_step
            cap = max_speed_factor * v_pref[e, i]
            speed = np.hypot(nvx, nvy)
            if speed > cap:
                nvx, nvy = nvx * cap / speed, nvy * cap / speed
            out[e, i, 0] = nvx
            out[e, i, 1] = nvy
