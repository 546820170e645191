"""The crowd-size ladder: each episode's crowd drawn from the rungs (an empty world included),
padded to the largest; the batched resets give the episodes of the per-env path; the ladder's
presets and the freezing metric."""

from __future__ import annotations

import numpy as np
import pytest

from crowdnav.presets import ConfigError, load_preset
from crowdnav.sim.metrics import FREEZE_SECONDS, longest_stand
from crowdnav.sim.record import EpisodeRecord
from crowdnav.sim.scenarios import make_scenario
from crowdnav.sim.simulator import CrowdSimulator


def test_each_episode_draws_its_rung_and_the_batch_plays_the_per_env_episodes():
    config = load_preset("group_strict_ladder")
    sizes = {r.num_humans: r for r in config.scenario.rungs}
    batched = CrowdSimulator(config, num_envs=60)
    batched.reset(list(range(1000, 1060)))
    per_env = CrowdSimulator(config, num_envs=60)
    per_env.scenario.sample_batch = None  # (the Python path, one episode at a time)
    per_env.reset(list(range(1000, 1060)))
    seen = set()
    for env in range(60):
        a, b = batched.state, per_env.state
        count = int(a.human_active[env].sum())
        seen.add(count)
        rung = sizes[count]
        np.testing.assert_array_equal(a.human_active[env], b.human_active[env])
        active = a.human_active[env]
        np.testing.assert_array_equal(a.human_position[env][active], b.human_position[env][active])
        np.testing.assert_array_equal(a.human_group[env][active], b.human_group[env][active])
        assert len(set(a.human_group[env][active]) - {-1}) == rung.num_groups
        np.testing.assert_array_equal(a.robot_position[env], [0.0, -rung.circle_radius])
        np.testing.assert_array_equal(a.robot_goal[env], b.robot_goal[env])
    assert seen == set(sizes)  # every rung, 0 humans included, in 60 episodes


def test_an_empty_world_steps_and_the_robot_reaches_its_goal():
    config = load_preset("group_strict_ladder", {"scenario.rungs": [{"num_humans": 0, "num_groups": 0,
                                                                      "circle_radius": 5.0}]})
    sim = CrowdSimulator(config, num_envs=2)
    sim.reset([0, 1])
    for _ in range(60):
        to_goal = sim.state.robot_goal - sim.state.robot_position
        result = sim.step(to_goal / np.maximum(np.linalg.norm(to_goal, axis=1, keepdims=True), 1.0))
        if result.terminated.all():
            break
    assert list(result.outcome) == [1, 1]  # success


def test_num_humans_is_the_largest_rungs_and_a_bad_ladder_is_refused():
    config = load_preset("group_strict_ladder")
    assert config.scenario.num_humans == 50 and make_scenario(config.scenario, config.robot).max_humans == 50
    with pytest.raises(ConfigError, match="num_humans is the largest rung's"):
        load_preset("group_strict_ladder", {"scenario.num_humans": 10})
    with pytest.raises(ValueError, match="too few for scenario.num_groups"):
        make_scenario(load_preset("group_strict_ladder", {"scenario.rungs": [
            {"num_humans": 3, "num_groups": 2, "circle_radius": 5.0}]}).scenario, config.robot)


@pytest.mark.parametrize("preset, humans, groups, radius, limit", [
    ("group_strict_5", 5, 1, 5.0, 30.0), ("group_strict", 10, 3, 5.0, 30.0), ("group_strict_20", 20, 6, 7.0, 40.0),
    ("group_strict_30", 30, 9, 9.0, 50.0), ("group_strict_50", 50, 15, 14.0, 70.0)])
def test_the_crowd_size_presets_are_the_ladders_rungs(preset, humans, groups, radius, limit):
    c = load_preset(preset)
    assert (c.scenario.num_humans, c.scenario.num_groups, c.scenario.circle_radius, c.time_limit) == (
        humans, groups, radius, limit)
    assert c.termination.type == "groups" and c.termination.intrusion == "end" and c.robot.visible
    rung = next(r for r in load_preset("group_strict_ladder").scenario.rungs if r.num_humans == humans)
    assert (rung.num_groups, rung.circle_radius, rung.time_limit) == (groups, radius, limit)


def test_each_episode_times_out_at_its_rungs_limit_or_the_settings_if_shorter():
    # Three empty rungs: 2 s, 5 s (above the setting's 3 s) and none; a robot that stands still.
    rungs = [{"num_humans": 0, "num_groups": 0, "circle_radius": 5.0, "time_limit": t} for t in (2.0, 5.0, None)]
    config = load_preset("group_strict_ladder", {"scenario.rungs": rungs, "time_limit": 3.0})
    for batched in (True, False):
        sim = CrowdSimulator(config, num_envs=30)
        if not batched:
            sim.scenario.sample_batch = None
        sim.reset(list(range(30)))
        limits = sim.state.time_limit.copy()
        assert set(limits) == {2.0, 3.0}
        ended_at = np.full(30, np.nan)
        for step in range(1, 13):
            result = sim.step(np.zeros((30, 2)), np.isnan(ended_at))
            ended_at[np.isnan(ended_at) & result.truncated] = step * config.time_step
        np.testing.assert_array_equal(ended_at, limits)


def record(speeds: list[float], goal_distance: float = 5.0, time_step: float = 0.25) -> EpisodeRecord:
    t = len(speeds)
    velocity = np.zeros((t + 1, 2))
    velocity[1:, 0] = speeds
    position = np.zeros((t + 1, 2))
    position[1:, 0] = np.cumsum(np.array(speeds) * time_step)
    return EpisodeRecord(seed=0, time_step=time_step, outcome="timeout", robot_position=position,
                         robot_velocity=velocity, robot_heading=np.zeros(t + 1), robot_goal=np.array([0.0, goal_distance]),
                         robot_radius=0.3, robot_v_pref=1.0, human_position=np.zeros((t + 1, 0, 2)),
                         human_velocity=np.zeros((t + 1, 0, 2)), human_radius=np.zeros(0),
                         human_group=np.zeros(0, dtype=np.int64), walls=np.zeros((0, 4)), reward=np.zeros(t),
                         min_gap=np.full(t, np.inf), step_outcome=np.zeros(t, dtype=np.int8))


def test_the_longest_stand_counts_consecutive_slow_steps_away_from_the_goal():
    assert longest_stand(record([1.0] * 10)) == 0.0
    assert longest_stand(record([1.0, 0.0, 0.05, 0.0, 1.0, 0.0, 1.0])) == 0.75  # three slow steps in a row
    twelve = record([0.0] * 12)  # 3 s standing: freezing
    assert longest_stand(twelve) == 3.0 >= FREEZE_SECONDS
    assert longest_stand(record([0.0] * 12, goal_distance=0.1)) == 0.0  # standing on its goal is arriving
    assert longest_stand(record([])) == 0.0
