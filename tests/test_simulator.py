"""Episode semantics of the batched simulator and determinism across batch sizes."""

from __future__ import annotations

import numpy as np
import pytest

from crowdnav.envs.observation import DefaultObservation
from crowdnav.envs.rollout import rollout_env, run_batch
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset
from crowdnav.sim.outcome import COLLISION, SUCCESS, TIMEOUT
from crowdnav.sim.scene_file import FixedScenario
from crowdnav.sim.simulator import Components, CrowdSimulator
from crowdnav.sim.state import EpisodeStart


def start(humans, robot=((0.0, -4.0), (0.0, 4.0)), velocities=None, walls=None):
    humans = np.array(humans, float).reshape(-1, 2, 2)
    n = len(humans)
    return EpisodeStart(
        human_position=humans[:, 0], human_goal=humans[:, 1],
        human_velocity=np.zeros((n, 2)) if velocities is None else np.array(velocities, float),
        human_radius=np.full(n, 0.3), human_v_pref=np.ones(n), human_group=np.full(n, -1),
        robot_position=np.array(robot[0]), robot_goal=np.array(robot[1]), robot_radius=0.3, robot_v_pref=1.0,
        robot_heading=np.pi / 2, walls=np.zeros((0, 4)) if walls is None else np.array(walls, float))


def fixed_sim(episode, **overrides):
    config = load_preset("crowdnav", overrides)
    sim = CrowdSimulator(config, 1, components=Components(scenario=FixedScenario(episode)))
    sim.reset([0])
    return sim


def test_time_limit_is_exact():
    sim = fixed_sim(start([((5.0, 5.0), (5.0, 5.0))]))
    for step in range(1, 200):  # noqa: B007  (the step the loop ends on is checked)
        result = sim.step(np.zeros((1, 2)))
        if result.truncated[0]:
            break
    assert step * 0.25 == pytest.approx(24.0)
    assert result.outcome[0] == TIMEOUT and not result.terminated[0]


def test_success_when_the_step_ends_within_one_radius_of_the_goal():
    sim = fixed_sim(start([((5.0, 5.0), (5.0, 5.0))], robot=((0.0, 0.0), (0.0, 0.5))))
    result = sim.step(np.array([[0.0, 1.0]]))  # ends at 0.25, 0.25 m from the goal < 0.3
    assert result.outcome[0] == SUCCESS and result.terminated[0]
    assert result.reward[0] == pytest.approx(1.0)
    np.testing.assert_allclose(sim.state.robot_position[0], [0.0, 0.25])  # it still moves


def test_collision_uses_the_humans_velocity_from_before_the_step():
    # A human 0.7 m ahead, standing still (its ORCA velocity would now move it away, but the
    # check uses its pre-step velocity 0): the robot stepping 0.25 m toward it collides.
    episode = start([((0.0, 0.7), (0.0, 10.0))], robot=((0.0, 0.0), (0.0, 8.0)))
    sim = fixed_sim(episode)
    result = sim.step(np.array([[0.0, 1.0]]))
    assert result.min_gap[0] == pytest.approx(0.7 - 0.25 - 0.6)
    assert result.outcome[0] == COLLISION
    assert result.reward[0] == pytest.approx(-0.25)
    assert sim.state.human_position[0, 0, 1] > 0.7  # every agent moved on the ending step


def test_discomfort_penalty():
    episode = start([((0.0, 1.0), (0.0, 1.0))], robot=((0.0, 0.0), (0.0, -8.0)))
    sim = fixed_sim(episode)
    result = sim.step(np.zeros((1, 2)))
    assert result.reward[0] == 0.0  # gap 1.0 - 0.6 = 0.4 m > 0.2 m
    sim = fixed_sim(start([((0.0, 0.7), (0.0, 0.7))], robot=((0.0, 0.0), (0.0, -8.0))))
    result = sim.step(np.zeros((1, 2)))
    gap = 0.7 - 0.6
    assert result.reward[0] == pytest.approx((gap - 0.2) * 0.5 * 0.25)


def test_invisible_robot_is_ignored_by_humans_and_visible_one_is_not():
    # A human walking down at the robot's position; the robot stands in its way.
    episode = start([((0.1, 2.0), (0.1, -6.0))], robot=((0.0, 0.0), (0.0, -8.0)))
    invisible, visible = fixed_sim(episode), fixed_sim(episode, **{"robot.visible": True})
    for _ in range(3):
        invisible.step(np.zeros((1, 2)))
        visible.step(np.zeros((1, 2)))
    np.testing.assert_allclose(invisible.state.human_position[0, 0], [0.1, 2.0 - 0.75])  # straight on
    assert visible.state.human_position[0, 0, 0] > 0.15  # swerves around the robot


def test_same_seed_same_episode_alone_or_in_a_batch_of_64():
    config = load_preset("crowdnav")
    seeds = list(range(100, 164))
    policy = make_policy("orca", config)
    batch = run_batch(rollout_env(config, 64, policy), policy, seeds, 96)
    for k in (0, 17, 63):
        alone = run_batch(rollout_env(config, 1, policy), policy, [seeds[k]], 96)[0]
        assert alone.outcome == batch[k].outcome
        np.testing.assert_array_equal(alone.robot_position, batch[k].robot_position)
        np.testing.assert_array_equal(alone.human_position, batch[k].human_position)


def test_regoal_gives_arrived_humans_a_new_goal():
    config = load_preset("crowdnav", {"humans_regoal": True})
    episode = start([((0.0, 3.0), (0.0, 3.1))], robot=((-3.0, 0.0), (-3.0, -1.0)))
    sim = CrowdSimulator(config, 1, components=Components(scenario=FixedScenario(episode)))
    sim.reset([0])
    sim.step(np.zeros((1, 2)))
    assert not np.allclose(sim.state.human_goal[0, 0], [0.0, 3.1])


def test_finished_envs_stay_frozen():
    config = load_preset("crowdnav")
    sim = CrowdSimulator(config, 2)
    sim.reset([1, 2])
    before = sim.state.copy()
    result = sim.step(make_policy("orca", config).act(DefaultObservation().observe(sim.state)), running=np.array([True, False]))
    np.testing.assert_array_equal(sim.state.human_position[1], before.human_position[1])
    np.testing.assert_array_equal(sim.state.robot_position[1], before.robot_position[1])
    assert result.reward[1] == 0.0
    assert not np.array_equal(sim.state.robot_position[0], before.robot_position[0])


def test_nan_actions_are_refused():
    sim = fixed_sim(start([((5.0, 5.0), (5.0, 5.0))]))
    with pytest.raises(ValueError, match="NaN"):
        sim.step(np.array([[np.nan, 0.0]]))
