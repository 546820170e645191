"""Gymnasium conformance of the registered environments and the batched VectorEnv."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

from crowdnav.envs import (  # registers the ids
    ENV_PRESETS,
    CrowdNavEnv,
    CrowdNavVectorEnv,
)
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
    a, info = env.reset(options={"split": "test", "case": 3})
    b, _ = env.reset(options={"episode_seed": 100 + 3})
    assert info["episode_seed"] == 103
    np.testing.assert_array_equal(a["humans"], b["humans"])


def test_plain_seeds_never_play_validation_or_test_cases():
    env, vec = CrowdNavEnv(), CrowdNavVectorEnv(num_envs=8)
    held_out = env.config.splits.val + env.config.splits.test  # seeds below this are val and test cases
    for seed in range(300):
        _, info = env.reset(seed=seed)
        assert info["episode_seed"] >= held_out
        _, infos = vec.reset(seed=seed)
        assert (infos["episode_seed"] >= held_out).all()
    a, _ = env.reset(seed=7)
    b, _ = env.reset(seed=7)
    np.testing.assert_array_equal(a["humans"], b["humans"])  # still reproducible


def test_bad_action_and_bad_action_type():
    env = CrowdNavEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"must lie in \[0, 81\)"):
        env.step(81)
    with pytest.raises(ValueError, match="discrete"):
        CrowdNavEnv(action_type="joystick")


@pytest.mark.parametrize("preset", ["crowdnav", "corridor"])
def test_vector_env_matches_single_envs_and_autoresets(preset):
    vec = CrowdNavVectorEnv(num_envs=4, preset=preset)
    singles = [CrowdNavEnv(preset=preset) for _ in range(4)]
    obs, _ = vec.reset(options={"episode_seeds": [10, 11, 12, 13]})
    for i, env in enumerate(singles):
        single, _ = env.reset(options={"episode_seed": 10 + i})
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
        s_obs, _ = single.reset(options={"episode_seed": int(info["episode_seed"][i])})
        np.testing.assert_allclose(obs["humans"][i], s_obs["humans"])
        actions = np.zeros(4, int)
        for _ in range(5):
            obs, *_ = vec.step(actions)
            s_obs, *_ = single.step(0)
        np.testing.assert_allclose(obs["humans"][i], s_obs["humans"])


def test_same_step_autoreset_returns_the_final_observation():
    kwargs = {"num_envs": 6, "action_type": "continuous"}
    same = CrowdNavVectorEnv(autoreset_mode=AutoresetMode.SAME_STEP, **kwargs)
    disabled = CrowdNavVectorEnv(autoreset_mode=AutoresetMode.DISABLED, **kwargs)
    seeds = {"episode_seeds": [200, 201, 202, 203, 204, 205]}
    same.reset(seed=1, options=seeds)
    disabled.reset(options=seeds)
    toward_goal = np.tile([0.0, 1.0], (6, 1))
    for _ in range(40):
        obs, reward, terminated, truncated, infos = same.step(toward_goal)
        d_obs, d_reward, d_term, d_trunc, _ = disabled.step(toward_goal)
        done = terminated | truncated
        if done.any():
            break
    assert done.any()
    np.testing.assert_array_equal(infos["_final_obs"], done)
    for i in np.flatnonzero(done):
        # The final observation is the one the episode ended in; the returned one starts a new episode.
        np.testing.assert_array_equal(infos["final_obs"][i]["robot"], d_obs["robot"][i])
        assert infos["final_info"][i]["outcome"] == infos["outcome"][i]
        assert infos["episode_seed"][i] not in seeds["episode_seeds"]
        np.testing.assert_array_equal(obs["robot"][i, 0:2], same.state.robot_position[i])
        assert same.state.time[i] == 0.0
    np.testing.assert_array_equal(reward, d_reward)


def test_disabled_autoreset_freezes_finished_envs_until_a_masked_reset():
    vec = CrowdNavVectorEnv(num_envs=2, action_type="continuous", autoreset_mode="Disabled")
    vec.reset(options={"episode_seeds": [300, 301]})
    for _ in range(200):
        obs, reward, terminated, truncated, _ = vec.step(np.tile([0.0, 1.0], (2, 1)))
        if (terminated | truncated).any():
            break
    ended = np.flatnonzero(terminated | truncated)[0]
    frozen = obs["robot"][ended].copy()
    obs, reward, terminated, truncated, infos = vec.step(np.tile([0.0, 1.0], (2, 1)))
    np.testing.assert_array_equal(obs["robot"][ended], frozen)
    assert reward[ended] == 0.0 and infos["outcome"][ended] == "running"
    mask = np.zeros(2, bool)
    mask[ended] = True
    obs, infos = vec.reset(options={"reset_mask": mask, "split": "test", "cases": [0]})
    assert infos["episode_seed"][ended] == 100
    assert vec.state.time[ended] == 0.0


def crowdnav_rotate(joint: np.ndarray) -> np.ndarray:
    """CrowdNav's MultiHumanRL.rotate (unicycle branch for theta), transcribed from torch to NumPy.

    joint: (B, 14) [px, py, vx, vy, radius, gx, gy, v_pref, theta, px1, py1, vx1, vy1, radius1].
    """
    s = joint.T
    rot = np.arctan2(s[6] - s[1], s[5] - s[0])
    dg = np.linalg.norm(np.stack([s[5] - s[0], s[6] - s[1]]), axis=0)
    vx = s[2] * np.cos(rot) + s[3] * np.sin(rot)
    vy = s[3] * np.cos(rot) - s[2] * np.sin(rot)
    theta = s[8] - rot
    vx1 = s[11] * np.cos(rot) + s[12] * np.sin(rot)
    vy1 = s[12] * np.cos(rot) - s[11] * np.sin(rot)
    px1 = (s[9] - s[0]) * np.cos(rot) + (s[10] - s[1]) * np.sin(rot)
    py1 = (s[10] - s[1]) * np.cos(rot) - (s[9] - s[0]) * np.sin(rot)
    da = np.linalg.norm(np.stack([s[0] - s[9], s[1] - s[10]]), axis=0)
    return np.stack([dg, s[7], theta, s[4], vx, vy, px1, py1, vx1, vy1, s[13], da, s[4] + s[13]], axis=1)


def test_robot_frame_matches_crowdnav_rotate_on_random_states():
    rng = np.random.default_rng(3)
    robot = rng.uniform(-6, 6, size=(50, 9))
    robot[:, 4], robot[:, 7] = rng.uniform(0.1, 0.5, 50), rng.uniform(0.5, 1.5, 50)
    humans = rng.uniform(-6, 6, size=(50, 4, 5))
    humans[..., 4] = rng.uniform(0.1, 0.5, (50, 4))
    r, h = to_robot_frame(robot, humans)
    for i in range(4):
        ref = crowdnav_rotate(np.concatenate([robot, humans[:, i]], axis=1))
        # ours: [dg, v_pref, vx, vy, radius, theta]; CrowdNav: [dg, v_pref, theta, radius, vx, vy]
        np.testing.assert_allclose(r[:, [0, 1, 4, 2, 3]], ref[:, [0, 1, 3, 4, 5]], atol=1e-12)
        np.testing.assert_allclose(np.cos(r[:, 5]), np.cos(ref[:, 2]), atol=1e-12)
        np.testing.assert_allclose(np.sin(r[:, 5]), np.sin(ref[:, 2]), atol=1e-12)
        np.testing.assert_allclose(h[:, i], ref[:, 6:], atol=1e-12)
    assert np.all((r[:, 5] >= -np.pi) & (r[:, 5] < np.pi))


def test_robot_frame_puts_the_goal_on_the_x_axis():
    robot = np.array([[1.0, 1.0, 0.0, 1.0, 0.3, 1.0, 5.0, 1.0, np.pi / 2]])
    humans = np.array([[[1.0, 3.0, -1.0, 0.0, 0.3]]])
    r, h = to_robot_frame(robot, humans)
    np.testing.assert_allclose(r[0], [4.0, 1.0, 1.0, 0.0, 0.3, 0.0], atol=1e-12)
    np.testing.assert_allclose(h[0, 0], [2.0, 0.0, 0.0, 1.0, 0.3, 2.0, 0.6], atol=1e-12)


def test_mistyped_or_fractional_reset_options_are_refused():
    env = CrowdNavEnv()
    with pytest.raises(ValueError, match="unknown reset options \\['spilt'\\]"):
        env.reset(options={"spilt": "test", "case": 3})
    with pytest.raises(ValueError, match="takes integers"):
        env.reset(options={"split": "test", "case": 2.5})
    env.reset(options={"split": "test", "case": np.int64(2)})  # NumPy integers are integers


def test_an_env_without_humans_works(tmp_path):
    env = gym.make("crowdnav/CrowdNav-v0", overrides={"scenario.num_humans": 0})
    check_env(env.unwrapped, skip_render_check=True)
    obs, _ = env.reset(seed=0)
    assert obs["humans"].shape == (0, 5)
    _, reward, *_ = env.step(0)
    assert reward == 0.0


def test_padding_slots_are_zero_in_a_fresh_observation_the_state_never_sees():
    vec = CrowdNavVectorEnv(num_envs=2, overrides={"scenario.num_humans": 3}, max_humans=5)
    vec.reset(seed=0)
    state = vec.state
    state.human_position[:, 3:] = 9.0  # whatever the padding slots hold, the observation shows zeros
    state.human_group[:, 3:] = 4
    obs = vec.observe()
    np.testing.assert_array_equal(obs["human_mask"], [[1, 1, 1, 0, 0]] * 2)
    np.testing.assert_array_equal(obs["humans"][:, 3:], 0.0)
    np.testing.assert_array_equal(obs["human_group"][:, 3:], -1)
    np.testing.assert_array_equal(obs["humans"][:, :3, :2], state.human_position[:, :3])
    before = state.human_group.copy()
    obs["human_group"][:] = 7
    obs["humans"][:] = 7.0
    np.testing.assert_array_equal(state.human_group, before)
    assert (state.human_position != 7.0).all()


@pytest.mark.parametrize("preset, action_type", [("crowdnav", "discrete"), ("mixed", "discrete"),
                                                 ("corridor", "discrete"), ("crowdnav", "continuous"),
                                                 ("group_crossing", "discrete")])
def test_the_single_env_plays_what_a_one_env_vector_env_plays(preset, action_type):
    # The single env is a one-env VectorEnv, unbatched: the same numbers as Python scalars, each
    # step's observation arrays of its own, also in the steps after an episode ended (the
    # corridor's humans regoal after a step).
    env = CrowdNavEnv(preset=preset, action_type=action_type)
    vec = CrowdNavVectorEnv(num_envs=1, preset=preset, action_type=action_type, autoreset_mode=AutoresetMode.DISABLED)
    rng = np.random.default_rng(3)
    endings, goals_changed = set(), False
    for seed in range(500, 504):
        single, _ = env.reset(options={"episode_seed": seed})
        batch, _ = vec.reset(options={"episode_seeds": [seed]})
        goals = env.sim.state.human_goal.copy()
        after_end = 0
        for _ in range(300):
            assert single.keys() == batch.keys()
            for key in single:
                assert single[key].dtype == batch[key].dtype, key
                np.testing.assert_array_equal(single[key], batch[key][0], err_msg=key)
            previous = {key: value.copy() for key, value in single.items()}
            action = int(rng.integers(81)) if action_type == "discrete" else rng.uniform(-1.2, 1.2, 2)
            before = single
            single, reward, terminated, truncated, info = env.step(action)
            batch, rewards, terminateds, truncateds, infos = vec.step(np.array([action]))
            assert (reward, terminated, truncated) == (rewards[0], terminateds[0], truncateds[0])
            assert (type(reward), type(terminated), type(truncated)) == (float, bool, bool)
            assert {k: v for k, v in info.items() if k != "time"} == {k: v[0] for k, v in infos.items()}
            assert info["time"] == vec.state.time[0] == env.sim.state.time[0]
            for key in before:  # each step's observation is arrays of its own
                np.testing.assert_array_equal(before[key], previous[key], err_msg=key)
            goals_changed |= (env.sim.state.human_goal != goals).any()
            np.testing.assert_array_equal(env.sim.state.human_goal, vec.state.human_goal)
            if after_end:
                assert (reward, info["outcome"]) == (0.0, "running")
                after_end += 1
            elif terminated or truncated:
                endings.add(info["outcome"])
                after_end = 1
            if after_end > 3:
                break
        assert after_end > 3  # the episode ended within its steps, and was frozen after
    assert endings
    assert goals_changed == (preset == "corridor")  # only the corridor's humans take new goals


def test_a_privileged_single_env_observes_the_humans_next_velocities_as_the_vector_env_does():
    env = CrowdNavEnv(privileged=True)
    vec = CrowdNavVectorEnv(num_envs=1, privileged=True, autoreset_mode=AutoresetMode.DISABLED)
    single, _ = env.reset(options={"episode_seed": 7})
    batch, _ = vec.reset(options={"episode_seeds": [7]})
    assert "human_next_velocity" in single
    for action in [5, 20, 40, 60] * 3:
        single, reward, terminated, truncated, info = env.step(action)
        batch, rewards, terminateds, truncateds, infos = vec.step(np.array([action]))
        for key in single:
            np.testing.assert_array_equal(single[key], batch[key][0], err_msg=key)
        assert (reward, terminated, truncated, info["outcome"]) == (rewards[0], terminateds[0], truncateds[0],
                                                                   infos["outcome"][0])


def test_import_crowdnav_registers_the_ids_without_loading_the_envs():
    import subprocess
    import sys

    code = ("import sys, gymnasium as gym, crowdnav; loaded = 'crowdnav.envs.crowd_env' in sys.modules; "
            "env = gym.make('crowdnav/CrowdNav-v0'); print(loaded, env.unwrapped.config.scenario.num_humans)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["False", "5"]


def test_a_snapshot_restores_the_episodes_in_flight_and_an_incomplete_one_is_refused():
    from crowdnav.presets import load_preset

    rungs = [{"num_humans": 5, "num_groups": 1, "circle_radius": 5.0, "time_limit": 2.0},
             {"num_humans": 10, "num_groups": 3, "circle_radius": 5.0, "time_limit": 4.0}]
    env = CrowdNavVectorEnv(4, config=load_preset("group_strict_ladder", {"scenario.rungs": rungs}))
    env.reset(seed=3)
    actions = np.array([0, 20, 40, 60])  # four lattice actions
    for _ in range(5):
        env.step(actions)
    saved = env.snapshot()
    later = [env.step(actions)[0]["robot"].copy() for _ in range(30)]
    env.restore(saved)
    again = [env.step(actions)[0]["robot"].copy() for _ in range(30)]
    np.testing.assert_array_equal(np.stack(later), np.stack(again))  # the episodes end when they ended
    del saved["world"]["time_limit"]
    with pytest.raises(ValueError, match="lacks the world's time_limit"):
        env.restore(saved)
