"""Geometry of the collision check, kinematics, the reward and the action lattice."""

from __future__ import annotations

import math

import numpy as np
import pytest

from crowdnav.envs.actions import holonomic_lattice, lattice_speeds
from crowdnav.sim.kinematics import KINEMATICS, Holonomic, Unicycle
from crowdnav.sim.outcome import COLLISION, RUNNING, SUCCESS, TIMEOUT
from crowdnav.sim.rewards import CrowdNavReward
from crowdnav.sim.step_context import step_context


def context(robot_pos, robot_vel, human_pos, human_vel, dt=0.25, r=0.3, active=True, goal=(0, 5)):
    return step_context(dt, np.array([robot_pos], float), np.array([robot_vel], float), np.array([r]),
                        np.array([goal], float), np.array([[human_pos]], float), np.array([[human_vel]], float),
                        np.array([[r]]), np.array([[active]]), np.array([[-1]]), np.array([dt]), None)


def gaps(robot_pos, robot_vel, human_pos, human_vel, dt=0.25, r=0.3):
    ctx = context(robot_pos, robot_vel, human_pos, human_vel, dt, r)
    assert ctx.min_gap[0] == ctx.human_gap[0, 0]
    return ctx.human_gap[0, 0]


def test_gap_is_the_closest_approach_of_the_relative_motion_minus_radii():
    # Human 2 m ahead walking toward the robot at 1 m/s, robot still: after 0.25 s it is 1.75 m away.
    assert gaps((0, 0), (0, 0), (2, 0), (-1, 0)) == pytest.approx(1.75 - 0.6)
    # Passing by: relative path from (1, -1) to (1, 1) passes at distance 1 from the robot.
    assert gaps((0, 0), (0, -4), (1, -1), (0, 4), dt=0.5) == pytest.approx(1.0 - 0.6)


def test_crossing_paths_collide_even_if_end_points_are_far():
    # Relative motion passes straight through the robot within the step.
    gap = gaps((0, 0), (2, 0), (1, 0.1), (-2, 0), dt=0.5)
    assert gap == pytest.approx(0.1 - 0.6)
    assert gap < 0


def test_inactive_humans_never_collide():
    ctx = context((0, 0), (0, 0), (0, 0), (0, 0), active=False)
    assert ctx.human_gap[0, 0] == np.inf and ctx.min_gap[0] == np.inf


def test_the_step_ends_where_the_velocity_takes_the_robot_and_measures_goal_distances_there():
    ctx = context((1, 2), (0.8, -0.4), (9, 9), (0, 0), dt=0.5, goal=(4, 6))
    np.testing.assert_array_equal(ctx.robot_next_position[0], [1.4, 1.8])
    assert ctx.goal_distance[0] == math.hypot(3, 4)
    assert ctx.next_goal_distance[0] == math.hypot(4 - 1.4, 6 - 1.8)


def test_holonomic_caps_speed_and_keeps_heading_when_stopped():
    velocity, heading = Holonomic().apply(np.array([[3.0, 4.0], [0.0, 0.0]]), np.array([0.0, 1.2]), np.ones(2))
    np.testing.assert_allclose(velocity[0], [0.6, 0.8])
    assert heading[0] == pytest.approx(math.atan2(4, 3))
    assert heading[1] == 1.2


def test_unicycle_turns_then_drives():
    velocity, heading = Unicycle().apply(np.array([[0.5, np.pi / 2]]), np.array([0.0]), np.ones(1))
    assert heading[0] == pytest.approx(np.pi / 2)
    np.testing.assert_allclose(velocity[0], [0.0, 0.5], atol=1e-12)


def test_unknown_kinematics_is_a_clear_error():
    with pytest.raises(ValueError, match="holonomic"):
        KINEMATICS.build("tank")


def context_with_gaps(gap: np.ndarray, dt: float = 0.25):
    """A step context of len(gap) robots standing still, each with one human `gap` m away."""
    b = len(gap)
    human = np.stack([gap + 0.6, np.zeros(b)], axis=1)[:, None]
    return step_context(dt, np.zeros((b, 2)), np.zeros((b, 2)), np.full(b, 0.3), np.full((b, 2), 5.0), human,
                        np.zeros((b, 1, 2)), np.full((b, 1), 0.3), np.ones((b, 1), bool), np.full((b, 1), -1),
                        np.zeros(b), None)


def test_reward_terms():
    reward = CrowdNavReward()
    outcome = np.array([SUCCESS, COLLISION, RUNNING, RUNNING, TIMEOUT])
    ctx = context_with_gaps(np.array([0.05, -0.1, 0.1, 0.5, 0.1]))
    total, terms = reward(ctx, outcome)
    discomfort = (0.1 - 0.2) * 0.5 * 0.25
    np.testing.assert_allclose(total, [1.0, -0.25, discomfort, 0.0, discomfort])
    np.testing.assert_allclose(terms["success"] + terms["collision"] + terms["discomfort"], total)


def test_an_episode_another_rule_ends_pays_the_failure_penalty():
    from crowdnav.sim.termination import INTRUSION

    outcome = np.array([INTRUSION, INTRUSION, COLLISION, TIMEOUT, SUCCESS])
    ctx = context_with_gaps(np.array([0.1, 0.5, -0.1, 0.5, 0.5]))
    discomfort = (0.1 - 0.2) * 0.5 * 0.25
    total, terms = CrowdNavReward(failure=-0.3)(ctx, outcome)
    np.testing.assert_allclose(total, [-0.3 + discomfort, -0.3, -0.25, 0.0, 1.0])  # not the clock's end
    np.testing.assert_allclose(terms["failure"], [-0.3, -0.3, 0.0, 0.0, 0.0])
    crowdnavs, _ = CrowdNavReward()(ctx, outcome)  # CrowdNav's own: an intrusion costs nothing
    np.testing.assert_allclose(crowdnavs, [discomfort, 0.0, -0.25, 0.0, 1.0])


def test_reward_without_humans_is_finite():
    ctx = step_context(0.25, np.zeros((2, 2)), np.zeros((2, 2)), np.full(2, 0.3), np.ones((2, 2)),
                       np.zeros((2, 0, 2)), np.zeros((2, 0, 2)), np.zeros((2, 0)), np.zeros((2, 0), bool),
                       np.zeros((2, 0), int), np.zeros(2), None)
    total, _ = CrowdNavReward()(ctx, np.array([RUNNING, TIMEOUT]))
    np.testing.assert_array_equal(total, [0.0, 0.0])


def test_lattice_is_crowdnavs_81_actions():
    actions = holonomic_lattice(1.0)
    assert actions.shape == (81, 2)
    np.testing.assert_array_equal(actions[0], [0.0, 0.0])
    speeds = np.linalg.norm(actions[1:], axis=1)
    expected = [(math.exp((i + 1) / 5) - 1) / (math.e - 1) for i in range(5)]
    np.testing.assert_allclose(speeds[:5], expected)
    np.testing.assert_allclose(lattice_speeds(2.0), 2 * np.array(expected))
    assert speeds.max() == pytest.approx(1.0)
    headings = np.arctan2(actions[1::5, 1], actions[1::5, 0]) % (2 * np.pi)
    np.testing.assert_allclose(headings, np.arange(16) * 2 * np.pi / 16, atol=1e-12)
