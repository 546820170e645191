"""The privileged ceiling planner on hand-built scenes: it plays each lattice action forward in
copies of the true world and so steps around what a straight line walks into."""

from __future__ import annotations

import numpy as np

from crowdnav.envs.rollout import run_episodes
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset
from crowdnav.sim.scene_file import FixedScenario
from crowdnav.sim.simulator import Components
from crowdnav.sim.state import EpisodeStart


def standing_in_the_way(distance: float) -> Components:
    """One human standing on the robot's straight path to its goal, `distance` m ahead."""
    start = EpisodeStart(
        human_position=np.array([[0.0, -4.0 + distance]]), human_goal=np.array([[0.0, -4.0 + distance]]),
        human_velocity=np.zeros((1, 2)), human_radius=np.array([0.3]), human_v_pref=np.array([1.0]),
        human_group=np.array([-1]), robot_position=np.array([0.0, -4.0]), robot_goal=np.array([0.0, 4.0]),
        robot_radius=0.3, robot_v_pref=1.0, robot_heading=np.pi / 2, walls=np.zeros((0, 4)))
    return Components(scenario=FixedScenario(start))


def play(policy_name: str, components: Components):
    config = load_preset("crowdnav", {"human_model": "static", "scenario.num_humans": 1})
    return run_episodes(config, lambda: make_policy(policy_name, config, components=components), [0, 1],
                        progress=False, components=components)


def test_it_steps_around_a_standing_human_that_the_straight_line_walks_into():
    components = standing_in_the_way(2.0)
    assert {r.outcome for r in play("linear", components)} == {"collision"}
    records = play("privileged_rollout", components)
    assert {r.outcome for r in records} == {"success"}
    for r in records:
        assert r.min_gap.min() >= 0.0
        assert r.duration < 12.0  # around it, not a long detour


def test_in_an_empty_world_it_walks_straight_to_the_goal():
    config = load_preset("crowdnav", {"scenario.num_humans": 0})
    records = run_episodes(config, lambda: make_policy("privileged_rollout", config), [100, 101], progress=False)
    assert {r.outcome for r in records} == {"success"}
    assert all(r.duration <= 8.0 + 1e-9 for r in records)  # 8 m at 1 m/s


def test_its_copies_never_touch_the_envs_world():
    config = load_preset("group_strict")
    planner = make_policy("privileged_rollout", config)
    from crowdnav.envs.rollout import rollout_env

    env = rollout_env(config, 3, planner)
    obs, _ = env.reset(options={"split": "test", "cases": [0, 1, 2]})
    before = {k: v.copy() for k, v in obs.items()}
    state = env.state.copy()
    actions = planner.act(obs)
    assert actions.shape == (3, 2) and np.isfinite(actions).all()
    for k, v in obs.items():
        np.testing.assert_array_equal(v, before[k], err_msg=k)
    np.testing.assert_array_equal(env.state.human_position, state.human_position)
    np.testing.assert_array_equal(env.state.robot_position, state.robot_position)
