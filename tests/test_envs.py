"""Gymnasium conformance of the registered environments and the batched VectorEnv."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import crowdnav  # noqa: F401  (registers the ids)
from crowdnav.envs import ENV_PRESETS, CrowdNavEnv, CrowdNavVectorEnv
from crowdnav.envs.robot_frame import to_robot_frame


@pytest.mark.parametrize("env_id", sorted(ENV_PRESETS))
def test_check_env_passes(env_id):
    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)


def test_continuous_actions():
    env = CrowdNavEnv(action_type="continuous")
    check_env(env, skip_render_check=True)
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([0.0, 1.0]))
    np.testing.assert_allclose(env.sim.state.robot_velocity[0], [0.0, 1.0])
    assert set(info) >= {"outcome", "min_gap", "reward_success", "reward_collision", "reward_discomfort"}


def test_test_case_option_plays_the_split_seed():
    env = CrowdNavEnv()
    a, _ = env.reset(options={"split": "test", "case": 3})
    b, _ = env.reset(seed=100 + 3)
    np.testing.assert_array_equal(a["humans"], b["humans"])


def test_bad_action_and_bad_action_type():
    env = CrowdNavEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="not in Discrete"):
        env.step(81)
    with pytest.raises(ValueError, match="discrete"):
        CrowdNavEnv(action_type="joystick")


@pytest.mark.parametrize("preset", ["crowdnav", "corridor"])
def test_vector_env_matches_single_envs_and_autoresets(preset):
    vec = CrowdNavVectorEnv(num_envs=4, preset=preset)
    singles = [CrowdNavEnv(preset=preset) for _ in range(4)]
    obs, _ = vec.reset(seed=10)
    for i, env in enumerate(singles):
        single, _ = env.reset(seed=10 + i)
        np.testing.assert_array_equal(obs["humans"][i], single["humans"])
    rng = np.random.default_rng(0)
    done_seen = np.zeros(4, bool)
    for _ in range(200):
        actions = rng.integers(0, 81, 4)
        obs, reward, terminated, truncated, info = vec.step(actions)
        live = ~done_seen
        for i in np.flatnonzero(live):
            s_obs, s_rew, s_term, s_trunc, _ = singles[i].step(actions[i])
            np.testing.assert_allclose(obs["robot"][i], s_obs["robot"])
            assert reward[i] == pytest.approx(s_rew)
            assert (terminated[i], truncated[i]) == (s_term, s_trunc)
        done_seen |= terminated | truncated
        if done_seen.all():
            break
    assert done_seen.all()
    # Envs that just finished restart on their next step in a fresh episode, which plays like a single env.
    just_done = np.flatnonzero(terminated | truncated)
    obs, reward, terminated, truncated, info = vec.step(np.zeros(4, int))
    assert vec.observation_space.contains(obs)
    assert (reward[just_done] == 0).all() and not (terminated | truncated)[just_done].any()
    for i in just_done[:1]:
        single = CrowdNavEnv(preset=preset)
        s_obs, _ = single.reset(seed=int(info["episode_seed"][i]))
        np.testing.assert_allclose(obs["humans"][i], s_obs["humans"])
        actions = np.zeros(4, int)
        for _ in range(5):
            obs, *_ = vec.step(actions)
            s_obs, *_ = single.step(0)
        np.testing.assert_allclose(obs["humans"][i], s_obs["humans"])


def test_robot_frame_puts_the_goal_on_the_x_axis():
    robot = np.array([[1.0, 1.0, 0.0, 1.0, 0.3, 1.0, 5.0, 1.0, np.pi / 2]])
    humans = np.array([[[1.0, 3.0, -1.0, 0.0, 0.3]]])
    r, h = to_robot_frame(robot, humans)
    np.testing.assert_allclose(r[0], [4.0, 1.0, 1.0, 0.0, 0.3, 0.0], atol=1e-12)
    np.testing.assert_allclose(h[0, 0], [2.0, 0.0, 0.0, 1.0, 0.3, 2.0, 0.6], atol=1e-12)
