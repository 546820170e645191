"""A batch's humans (ORCA, social force) on several threads play the same episodes as on one."""

from __future__ import annotations

import multiprocessing

import numpy as np
import pytest
from rvo_reference import PARAMS, random_scene

from crowdnav.envs import CrowdNavVectorEnv
from crowdnav.sim import env_threads
from crowdnav.sim.env_threads import default_threads, env_chunks, resolve_threads, run_over_envs
from crowdnav.sim.humans import SocialForceConfig
from crowdnav.sim.humans import orca_kernel as orca_module
from crowdnav.sim.humans import social_force as social_force_module
from crowdnav.sim.humans.base import preferred_velocity
from crowdnav.sim.obstacles import build_obstacles


def play(preset: str, overrides: dict, threads: int, steps: int) -> tuple[list[np.ndarray], dict[str, np.ndarray]]:
    vec = CrowdNavVectorEnv(num_envs=12, preset=preset, overrides=overrides, threads=threads)
    vec.reset(seed=3)
    rng = np.random.default_rng(5)
    rewards = []
    for _ in range(steps):  # long enough for some episodes to end and restart (autoreset)
        _, reward, _, _, _ = vec.step(rng.integers(0, 81, vec.num_envs))
        rewards.append(reward)
    s = vec.sim.state
    return rewards, {name: getattr(s, name).copy() for name in ("human_position", "human_velocity", "robot_position",
                                                                "time")}


SOCIAL_FORCE = {"human_model": {"type": "social_force"}}


@pytest.mark.parametrize("preset, overrides, module, kernel_name", [
    ("crowdnav", {"scenario.num_humans": 10}, orca_module, "orca_kernel"),
    ("corridor", {}, orca_module, "orca_kernel"),  # walls
    ("group_crossing", {}, social_force_module, "social_force_velocities"),  # walking groups
    ("corridor", SOCIAL_FORCE, social_force_module, "social_force_velocities"),
])
def test_humans_on_three_threads_play_the_episodes_of_one_bit_for_bit(monkeypatch, preset, overrides, module,
                                                                        kernel_name):
    batches = []
    kernel = getattr(module, kernel_name)

    def counted(first, *args):  # (ORCA's first argument is its ORCAAgents, social force's the positions)
        batches.append((first.position if isinstance(first, tuple) else first).shape[0])
        return kernel(first, *args)

    monkeypatch.setattr(module, kernel_name, counted)
    one_rewards, one_state = play(preset, overrides, 1, 60)
    assert set(batches) == {12}
    batches.clear()
    monkeypatch.setattr(env_threads, "MIN_ITEMS_PER_CHUNK", 10)  # chunks of one to two envs
    monkeypatch.setattr(env_threads, "_pools", {})
    many_rewards, many_state = play(preset, overrides, 3, 60)
    assert max(batches) < 12 and 2 in env_threads._pools  # chunks, and two helper threads
    np.testing.assert_array_equal(np.array(one_rewards), np.array(many_rewards))
    for name in one_state:
        np.testing.assert_array_equal(one_state[name], many_state[name], err_msg=name)
    assert np.abs(one_state["human_velocity"]).max() > 0  # (the humans walk)


def scene_batch(seeds: range) -> tuple[tuple[np.ndarray, ...], np.ndarray, np.ndarray, np.ndarray]:
    """RVO2 parity scenes, each in its own env with its own walls, padded to the largest: ORCA's
    agent arrays, the walls, their mask, the goals."""
    scenes = [random_scene(np.random.default_rng(seed), with_walls=True) for seed in seeds]
    envs, agents, walls = len(scenes), max(len(s["radius"]) for s in scenes), max(len(s["walls"]) for s in scenes)
    position, velocity, pref = np.zeros((envs, agents, 2)), np.zeros((envs, agents, 2)), np.zeros((envs, agents, 2))
    radius, speed, present = np.full((envs, agents), 0.3), np.ones((envs, agents)), np.zeros((envs, agents), bool)
    segments, active, goal = np.zeros((envs, walls, 4)), np.zeros((envs, walls), bool), np.zeros((envs, agents, 2))
    for e, s in enumerate(scenes):
        n, w = len(s["radius"]), len(s["walls"])
        position[e, :n], velocity[e, :n], radius[e, :n], speed[e, :n] = s["position"], s["velocity"], s["radius"], \
            s["max_speed"]
        goal[e, :n] = s["goal"]
        pref[e, :n] = preferred_velocity(s["position"], s["goal"], s["max_speed"])
        position[e, n:] = 100.0 + np.arange(agents - n)[:, None]  # padding: far away, never computed nor seen
        present[e, :n], segments[e, :w], active[e, :w] = True, s["walls"], True
    return orca_module.ORCAAgents(position, velocity, radius, speed, pref, present, present.copy()), segments, active, goal


def test_orca_in_chunks_of_envs_gives_each_env_the_velocities_of_its_own_scene(monkeypatch):
    agents, segments, active, _ = scene_batch(range(1, 40, 2))
    params = orca_module.ORCASettings(PARAMS["neighbor_dist"], PARAMS["max_neighbors"], PARAMS["time_horizon"],
                                      PARAMS["time_horizon_obst"], 0.25)
    whole = orca_module.solve(agents, build_obstacles(segments, active), params, threads=1)
    alone = [orca_module.solve(orca_module.ORCAAgents(*(a[e:e + 1] for a in agents)),
                               build_obstacles(segments[e:e + 1], active[e:e + 1]), params)[0]
             for e in range(len(segments))]
    monkeypatch.setattr(env_threads, "MIN_ITEMS_PER_CHUNK", 1)
    chunked = orca_module.solve(agents, build_obstacles(segments, active), params, threads=3)
    np.testing.assert_array_equal(chunked, whole)
    np.testing.assert_array_equal(whole, np.array(alone))
    assert np.abs(whole[agents[5]]).max() > 0  # (the scenes' agents move)


def test_social_force_in_chunks_of_envs_gives_each_env_the_velocities_of_its_own_scene(monkeypatch):
    (position, velocity, _, speed, _, present, _), walls, active, goal = scene_batch(range(1, 40, 2))
    group = np.where(np.arange(position.shape[1]) % 3 == 0, -1, np.arange(position.shape[1]) // 3)  # pairs, loners
    per_env = [position, velocity, goal, speed, np.broadcast_to(group, present.shape).copy(), present, present,
               walls, active]

    def run(envs: slice, threads: int) -> np.ndarray:
        return social_force_module.run_social_force(SocialForceConfig(), *(a[envs] for a in per_env), 0.25, threads)

    whole = run(slice(None), 1)
    alone = [run(slice(e, e + 1), 1)[0] for e in range(len(walls))]
    monkeypatch.setattr(env_threads, "MIN_ITEMS_PER_CHUNK", 1)
    np.testing.assert_array_equal(run(slice(None), 3), whole)
    np.testing.assert_array_equal(whole, np.array(alone))
    assert np.abs(whole[present]).max() > 0


def test_chunks_cover_the_batch_in_order_and_small_batches_stay_whole(monkeypatch):
    monkeypatch.setattr(env_threads, "MIN_ITEMS_PER_CHUNK", 100)
    chunks = env_chunks(num_envs=10, items_per_env=51, threads=2)
    assert chunks[0][0] == 0 and chunks[-1][1] == 10
    assert all(a[1] == b[0] for a, b in zip(chunks, chunks[1:]))
    assert len(chunks) == 5 and {end - first for first, end in chunks} == {2}  # 510 items: 5 chunks of >= 100
    assert len(env_chunks(10, 51, 8)) == 5 and len(env_chunks(10, 51, 1)) == 1 and len(env_chunks(10, 5, 4)) == 1
    assert env_chunks(3, 1000, 8) == [(0, 1), (1, 2), (2, 3)]  # never an empty chunk


def test_a_failing_chunk_raises_after_every_other_chunk_is_done(monkeypatch):
    monkeypatch.setattr(env_threads, "MIN_ITEMS_PER_CHUNK", 1)
    done = []

    def work(first: int, end: int) -> None:
        if first == 0:
            raise RuntimeError("chunk 0 failed")
        done.append(first)

    with pytest.raises(RuntimeError, match="chunk 0 failed"):
        run_over_envs(work, num_envs=8, items_per_env=1, threads=2)
    assert sorted(done) == [1, 2, 3, 4, 5, 6, 7]


def _sum_in_chunks(_: object = None) -> int:
    total = []
    run_over_envs(lambda first, end: total.append(sum(range(first, end))), num_envs=64, items_per_env=1, threads=2)
    return sum(total)


def test_a_forked_child_runs_chunks_on_threads_of_its_own(monkeypatch):
    monkeypatch.setattr(env_threads, "MIN_ITEMS_PER_CHUNK", 1)
    assert _sum_in_chunks() == sum(range(64))  # the parent's pool now exists, its threads idle
    with multiprocessing.get_context("fork").Pool(1) as pool:
        assert pool.apply_async(_sum_in_chunks).get(timeout=30) == sum(range(64))


def test_thread_counts_are_checked_and_the_default_follows_omp_num_threads(monkeypatch):
    for bad in (0, -1, 1.5):
        with pytest.raises(ValueError, match="threads must be"):
            resolve_threads(bad)
    with pytest.raises(ValueError, match="threads must be"):
        CrowdNavVectorEnv(num_envs=2, threads=0)
    monkeypatch.setenv("OMP_NUM_THREADS", "1")
    assert default_threads() == 1 and CrowdNavVectorEnv(num_envs=2).sim.human_model.threads == 1
    monkeypatch.delenv("OMP_NUM_THREADS")
    assert resolve_threads(None) == default_threads() >= 1


def test_kernels_release_the_gil():
    assert orca_module.orca_kernel.targetoptions["nogil"] is True
