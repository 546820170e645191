"""Group geometry on hand-built cases: the hull of the members' discs and the reduced group state."""

from __future__ import annotations

import math

import numpy as np
import pytest

from crowdnav.sim.groups import group_gaps, hull_signed_distance, reduce_groups, reduced_entry


def gaps(robot, members, radius=0.3, robot_radius=0.3, groups=None):
    members = np.array(members, float)
    n = len(members)
    out = np.zeros((1, max(1, n // 2)))
    group = np.zeros((1, n), np.int64) if groups is None else np.array([groups])
    group_gaps(np.array([robot], float), np.array([robot_radius]), members[None], np.full((1, n), radius), group,
               np.ones((1, n), bool), out)
    return out[0]


def test_two_members_make_a_capsule():
    members = [(0.0, 0.0), (2.0, 0.0)]
    assert gaps((1.0, 1.0), members)[0] == pytest.approx(1.0 - 0.3 - 0.3)  # beside the middle
    assert gaps((3.0, 0.0), members)[0] == pytest.approx(1.0 - 0.6)  # beyond one end: distance to that disc
    assert gaps((1.0, 0.0), members)[0] == pytest.approx(-0.3 - 0.3)  # on the axis: depth 0.3 inside
    assert gaps((1.0, 0.6), members)[0] == pytest.approx(0.0, abs=1e-12)  # touching: not an overlap


def test_triangle_hull_inside_and_outside():
    members = [(0.0, 0.0), (4.0, 0.0), (2.0, 3.0)]
    # Inside the triangle of centres, at its incentre: depth = inradius + member radius.
    a, b, c = math.hypot(2, 3), math.hypot(2, 3), 4.0  # the triangle's sides
    s = (a + b + c) / 2
    inradius = math.sqrt((s - a) * (s - b) * (s - c) / s)
    incentre = (2.0, inradius)
    assert gaps(incentre, members, robot_radius=0.0)[0] == pytest.approx(-inradius - 0.3)
    # Below the base edge, 1 m away from it.
    assert gaps((2.0, -1.0), members, robot_radius=0.0)[0] == pytest.approx(1.0 - 0.3)


def test_unequal_radii_follow_the_outer_tangent():
    # Discs of radius 1 at x=0 and 0.5 at x=4: the hull's upper edge is their outer tangent.
    cx, cy, r = np.array([0.0, 4.0]), np.array([0.0, 0.0]), np.array([1.0, 0.5])
    sin = (1.0 - 0.5) / 4.0
    normal = np.array([sin, math.sqrt(1 - sin**2)])  # outward normal of the upper tangent
    tangent_point = np.array([0.0, 0.0]) + 1.0 * normal
    p = tangent_point + 2.0 * normal + 1.5 * np.array([normal[1], -normal[0]])  # off the edge, over it
    assert hull_signed_distance(p[0], p[1], cx, cy, r, 2) == pytest.approx(2.0)


def test_lone_walkers_and_groups_of_one_have_no_space():
    assert np.isinf(gaps((0.0, 0.0), [(0.0, 0.5), (3.0, 0.0)], groups=[-1, -1])).all()
    assert np.isinf(gaps((0.0, 0.0), [(0.0, 0.5), (3.0, 0.0)], groups=[0, 1])).all()
    # Two groups are two columns, in ascending id.
    g = gaps((0.0, 0.0), [(5.0, 0.0), (5.0, 1.0), (-2.0, 0.0), (-2.0, 1.0)], groups=[7, 7, 3, 3])
    np.testing.assert_allclose(g, [2.0 - 0.6, 5.0 - 0.6])


def test_reduced_state_of_hand_built_groups():
    position = np.array([[[0.0, 0.0], [2.0, 0.0], [5.0, 5.0], [9.0, 9.0]]])
    velocity = np.array([[[1.0, 0.0], [1.0, 1.0], [0.0, -1.0], [0.0, 0.0]]])
    radius = np.array([[0.3, 0.5, 0.4, 0.3]])
    group = np.array([[2, 2, -1, 0]])
    active = np.array([[True, True, True, False]])
    out, mask = np.zeros((1, 4, 5)), np.zeros((1, 4), bool)
    reduce_groups(position, velocity, radius, group, active, out, mask)
    np.testing.assert_allclose(out[0, 0], [1.0, 0.0, 1.0, 0.5, 1.0 + 0.5])  # centroid, mean velocity, cover
    np.testing.assert_allclose(out[0, 1], [5.0, 5.0, 0.0, -1.0, 0.4])  # the lone walker as itself
    np.testing.assert_array_equal(mask[0], [True, True, False, False])  # the inactive human is gone


def test_each_human_maps_to_its_row_of_the_reduced_state():
    rng = np.random.default_rng(0)
    for _ in range(50):
        n = int(rng.integers(1, 9))
        position, velocity = rng.normal(size=(1, n, 2)), rng.normal(size=(1, n, 2))
        radius = rng.uniform(0.2, 0.5, (1, n))
        group = rng.integers(-1, 3, (1, n))
        active = rng.random((1, n)) < 0.8
        out, mask = np.zeros((1, n, 5)), np.zeros((1, n), bool)
        reduce_groups(position, velocity, radius, group, active, out, mask)
        entry = reduced_entry(group, active)
        for i in range(n):
            if not active[0, i]:
                assert entry[0, i] == -1
                continue
            members = active[0] & (group[0] == group[0, i]) if group[0, i] >= 0 else np.eye(n, dtype=bool)[i]
            np.testing.assert_allclose(out[0, entry[0, i], 0:2], position[0, members].mean(axis=0))
            assert mask[0, entry[0, i]]


def test_group_observation_through_the_env():
    from gymnasium.utils.env_checker import check_env

    from crowdnav.envs import CrowdNavEnv

    env = CrowdNavEnv(preset="group_strict", observation="groups")
    check_env(env, skip_render_check=True)
    obs, _ = env.reset(seed=4)
    s = env.sim.state
    groups = [g for g in np.unique(s.human_group[0]) if g >= 0]
    lone = int((s.human_group[0] < 0).sum())
    assert obs["group_mask"].sum() == len(groups) + lone
    first = s.human_group[0] == groups[0]
    np.testing.assert_allclose(obs["groups"][0, 0:2], s.human_position[0, first].mean(axis=0))


def test_drawn_outline_lies_on_the_hull():
    from crowdnav.sim.groups import hull_outline

    centres, radii = np.array([[0.0, 0.0], [3.0, 1.0], [1.0, 2.5]]), np.array([0.3, 0.5, 0.4])
    for x, y in hull_outline(centres, radii, points=90):
        assert hull_signed_distance(x, y, centres[:, 0].copy(), centres[:, 1].copy(), radii, 3) == pytest.approx(0.0, abs=1e-9)
