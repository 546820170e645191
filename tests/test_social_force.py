"""Social force against values computed by hand from the model's equations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from crowdnav.sim.humans import SocialForceConfig
from crowdnav.sim.humans.social_force import run_social_force

DT = 0.25


def step(position, velocity, goal, group=None, walls=None, config=SocialForceConfig(), v_pref=None):
    position = np.array([position], float)
    n = position.shape[1]
    group = np.array([group if group is not None else [-1] * n], dtype=np.int64)
    walls = np.zeros((1, 0, 4)) if walls is None else np.array([walls], float)
    v_pref = np.ones((1, n)) if v_pref is None else np.array([v_pref], float)
    return run_social_force(config, position, np.array([velocity], float), np.array([goal], float), v_pref,
                            group, np.ones((1, n), bool), np.ones((1, n), bool), walls,
                            np.ones(walls.shape[:2], bool), DT)[0]


def test_driving_force_relaxes_toward_the_desired_velocity():
    c = SocialForceConfig()
    new = step([[0.0, 0.0]], [[0.0, 0.0]], [[10.0, 0.0]])
    # (v_des - v) / tau * dt with v_des = 1 m/s toward the goal.
    np.testing.assert_allclose(new[0], [1.0 / c.relaxation_time * DT, 0.0])


def test_repulsion_of_a_standing_neighbour_behind_is_v0_over_sigma_exp_minus_d_over_sigma():
    c = SocialForceConfig()
    d = 1.0
    # Agent 0 walks toward +y at its desired speed; agent 1 stands 1 m behind it (b = d when still).
    new = step([[0.0, 0.0], [0.0, -d]], [[0.0, 1.0], [0.0, 0.0]], [[0.0, 100.0], [0.0, -d]])
    force = c.repulsion_strength / c.repulsion_range * math.exp(-d / c.repulsion_range)
    # Behind lies outside the 100 degree half field of view: the out-of-view weight applies.
    np.testing.assert_allclose(new[0], [0.0, 1.0 + c.out_of_view_factor * force * DT])


def test_neighbour_in_view_gets_full_weight_and_moving_neighbour_uses_the_ellipse():
    c = SocialForceConfig()
    # Agent 0 walks toward +x (goal far away) at its desired speed; agent 1 ahead walks toward it.
    p1, v1 = np.array([3.0, 0.5]), np.array([-1.0, 0.0])
    new = step([[0.0, 0.0], p1], [[1.0, 0.0], v1], [[100.0, 0.0], [-100.0, 0.0]])
    r = -p1
    s = v1 * c.step_time
    r2 = r - s
    n1, n2 = np.linalg.norm(r), np.linalg.norm(r2)
    b = 0.5 * math.sqrt((n1 + n2) ** 2 - s @ s)
    force = c.repulsion_strength / c.repulsion_range * math.exp(-b / c.repulsion_range) * (n1 + n2) / (4 * b) * (
        r / n1 + r2 / n2)
    expected = np.array([1.0, 0.0]) + force * DT  # driving force is zero at the desired velocity
    np.testing.assert_allclose(new[0], expected)


def test_wall_repulsion():
    c = SocialForceConfig()
    new = step([[0.0, 0.5]], [[0.0, 0.0]], [[0.0, 0.5]], walls=[[-5.0, 0.0, 5.0, 0.0]])
    np.testing.assert_allclose(new[0], [0.0, c.wall_strength / c.wall_range * math.exp(-0.5 / c.wall_range) * DT])


def test_group_cohesion_pulls_a_straggler_toward_the_group_centre():
    c = SocialForceConfig(repulsion_strength=1e-9, group_gaze=0.0)
    # Three standing members; member 0 is 3 m from the centre of all three (> (3 - 1) / 2 m).
    pos = [[-4.5, 0.0], [2.0, 0.0], [2.5, 0.0]]
    new = step(pos, np.zeros((3, 2)), pos, group=[0, 0, 0], config=c)
    centre = np.mean(pos, axis=0)
    direction = (centre - pos[0]) / np.linalg.norm(centre - pos[0])
    np.testing.assert_allclose(new[0], c.group_cohesion * direction * DT, atol=1e-8)


def test_speed_is_capped():
    c = SocialForceConfig()
    new = step([[0.0, 0.0]], [[5.0, 0.0]], [[100.0, 0.0]])
    assert np.linalg.norm(new[0]) == pytest.approx(c.max_speed_factor * 1.0)
