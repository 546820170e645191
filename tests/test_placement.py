"""Scene placement: CrowdNav's rejection rule, drawn in blocks with the same numbers, scenes
redrawn instead of failing, and a clear error for crowds that cannot fit."""

from __future__ import annotations

import numpy as np
import pytest

from crowdnav.presets import load_preset
from crowdnav.sim.scenarios import make_scenario
from crowdnav.sim.scenarios.base import Placement, PlacementError, rejection_sample, sample_episode
from crowdnav.sim.scenarios.circle_crossing import place_circle_crosser
from crowdnav.sim.splits import case_seed


def one_try_at_a_time(rng, placement, radius, v_pref, circle_radius):
    """CrowdNav's loop as it reads: angle, then noise, until the start is free."""
    def draw():
        angle = rng.random() * 2 * np.pi
        noise = (rng.random(2) - 0.5) * v_pref
        return circle_radius * np.array([np.cos(angle), np.sin(angle)]) + noise

    position = rejection_sample(draw, lambda p: placement.start_is_free(p, radius), "a circle crosser")
    placement.add(position, -position, radius)


@pytest.mark.parametrize("humans", [5, 20])
def test_block_sampling_draws_the_episodes_of_one_try_at_a_time(humans):
    for seed in range(40):
        placements, rngs = [], []
        for place in (place_circle_crosser, one_try_at_a_time):
            rng = np.random.default_rng(seed)
            placement = Placement(np.array([0.0, -4.0]), np.array([0.0, 4.0]), 0.3, 0.2)
            try:
                for _ in range(humans):
                    place(rng, placement, 0.3, 1.0, 4.0)
            except PlacementError:  # both fail alike: a human with no free start in 10000 tries
                pass
            placements.append(placement.humans())
            rngs.append(rng.random(3))  # the generator is left where the loop leaves it
        for a, b in zip(*placements):
            np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(*rngs)


@pytest.mark.parametrize(("humans", "circle_radius"), [(20, 4.0), (50, 12.0)])
def test_dense_crowds_place_in_every_test_case(humans, circle_radius):
    # 20 humans on CrowdNav's 4 m circle failed 15 of the 500 test cases before scenes were redrawn.
    config = load_preset("crowdnav", {"scenario.num_humans": humans, "scenario.circle_radius": circle_radius})
    scenario = make_scenario(config.scenario, config.robot)
    for k in range(500):
        start = sample_episode(scenario, np.random.default_rng(case_seed(config.splits, "test", k)))
        assert start.human_position.shape == (humans, 2)
        everyone = np.concatenate([start.human_position, start.human_goal, [start.robot_position, start.robot_goal]])
        gaps = np.linalg.norm(everyone[:, None] - everyone[None], axis=-1)
        own = np.eye(len(everyone), dtype=bool)
        own[np.arange(humans), np.arange(humans) + humans] = own[np.arange(humans) + humans, np.arange(humans)] = True
        n = len(everyone)
        own[n - 2, n - 1] = own[n - 1, n - 2] = True
        assert gaps[~own].min() >= 0.3 + 0.3 + config.scenario.spawn_clearance - 1e-9


@pytest.mark.parametrize(("humans", "circle_radius"), [(60, 4.0), (1000, 100.0)])
def test_a_crowd_that_cannot_fit_gets_a_clear_error(humans, circle_radius):
    # 1000 crossers on a 100 m circle took 53 s to fail before the redraw budget and the kernel.
    config = load_preset("crowdnav", {"scenario.num_humans": humans, "scenario.circle_radius": circle_radius})
    scenario = make_scenario(config.scenario, config.robot)
    with pytest.raises(PlacementError, match="too crowded for its size .*fewer humans or a larger scenario"):
        scenario.sample_batch([np.random.default_rng(0)])  # the simulator's path: 0.3 s for 1000 humans
    if humans <= 60:  # the Python scenario path, slower in huge crowds
        with pytest.raises(PlacementError, match="too crowded"):
            sample_episode(scenario, np.random.default_rng(0))
    assert issubclass(PlacementError, ValueError)  # the CLI's usage errors


@pytest.mark.parametrize(("humans", "randomize"), [(5, False), (5, True), (20, False), (12, True)])
def test_the_batched_kernel_draws_the_episodes_of_the_python_scenario(humans, randomize):
    """CircleCrossing.sample_batch (numba, the simulator's path) against sample_episode on
    CircleCrossing.sample, the reference: same scenes, generators left in the same state."""
    config = load_preset("crowdnav", {"scenario.num_humans": humans, "scenario.randomize_attributes": randomize})
    scenario = make_scenario(config.scenario, config.robot)
    assert_batch_draws_the_python_episodes(scenario, config, ("human_position", "human_goal", "human_radius",
                                                              "human_v_pref"))


@pytest.mark.parametrize(("humans", "randomize", "square_width"), [(5, False, 10.0), (5, True, 10.0), (12, True, 6.0),
                                                                 (12, False, 4.5)])
def test_the_batched_square_kernel_draws_the_episodes_of_the_python_scenario(humans, randomize, square_width):
    """SquareCrossing.sample_batch (numba) against sample_episode on SquareCrossing.sample: the same
    starts, goals and attributes, generators left in the same state; the densest setting also
    redraws scenes whose first draw could not place everyone."""
    config = load_preset("square_crossing", {"scenario.num_humans": humans, "scenario.randomize_attributes": randomize,
                                             "scenario.square_width": square_width})
    scenario = make_scenario(config.scenario, config.robot)
    draws = []
    sample = scenario.sample
    scenario.sample = lambda rng: draws.append(rng) or sample(rng)  # counts sample_episode's draws of a scene
    assert_batch_draws_the_python_episodes(scenario, config, ("human_position", "human_goal", "human_radius",
                                                              "human_v_pref"))
    assert (len(draws) > 300) == (square_width == 4.5)  # 300 test seeds; redraws only in the densest setting


def test_a_square_crowd_that_cannot_fit_gets_a_clear_error_and_keeps_its_generator():
    config = load_preset("square_crossing", {"scenario.num_humans": 60, "scenario.square_width": 3.0})
    scenario = make_scenario(config.scenario, config.robot)
    rng = np.random.default_rng(0)
    state = rng.bit_generator.state
    with pytest.raises(PlacementError, match="could not place a square crosser in any of the scene's redraws"):
        scenario.sample_batch([rng])
    assert rng.bit_generator.state == state
    with pytest.raises(PlacementError, match="too crowded"):
        sample_episode(scenario, np.random.default_rng(0))


def assert_batch_draws_the_python_episodes(scenario, config, fields: tuple[str, ...]):
    """`scenario.sample_batch` of 300 test seeds' generators against `sample_episode` of each: the
    same `fields` and robot start, and generators left in exactly the same state."""
    seeds = [case_seed(config.splits, "test", k) for k in range(300)]
    rngs = [np.random.default_rng(s) for s in seeds]
    batch = scenario.sample_batch(rngs)
    for k, seed in enumerate(seeds):
        rng = np.random.default_rng(seed)
        start = sample_episode(scenario, rng)
        for name in fields:
            np.testing.assert_array_equal(getattr(batch, name)[k], getattr(start, name), err_msg=name)
        np.testing.assert_array_equal(batch.robot_position, start.robot_position)
        assert rngs[k].bit_generator.state == rng.bit_generator.state
    return batch



@pytest.mark.parametrize(("humans", "groups", "circle_radius", "randomize"),
                         [(10, 3, 5.0, False), (10, 3, 5.0, True), (50, 15, 14.0, False), (4, 2, 3.0, True),
                          (6, 0, 4.0, False)])
def test_the_batched_group_kernel_draws_the_episodes_of_the_python_scenario(monkeypatch, humans, groups, circle_radius,
                                                                           randomize):
    """GroupCrossing.sample_batch (numba where the first draw places everyone, Python where it
    redraws) against sample_episode on GroupCrossing.sample: the same scenes, groups included, and
    generators left in exactly the same state (also the buffered 32-bit half of the group sizes'
    draws, which the Python path's block sampling empties)."""
    import crowdnav.sim.scenarios.group_crossing as group_crossing
    from crowdnav.sim import pcg64

    config = load_preset("group_strict", {"scenario.num_humans": humans, "scenario.num_groups": groups,
                                          "scenario.circle_radius": circle_radius,
                                          "scenario.randomize_attributes": randomize})
    scenario = make_scenario(config.scenario, config.robot)
    paths = {"python": 0, "emptied": 0}

    def counted_episode(*args):
        paths["python"] += 1
        return sample_episode(*args)

    def counted_write(rng, words, empty_buffer=False):
        paths["emptied"] += empty_buffer
        pcg64.write_state(rng, words, empty_buffer)

    monkeypatch.setattr(group_crossing, "sample_episode", counted_episode)
    monkeypatch.setattr(group_crossing, "write_state", counted_write)
    batch = assert_batch_draws_the_python_episodes(scenario, config, ("human_position", "human_goal", "human_radius",
                                                                      "human_v_pref", "human_group"))
    if (humans, randomize) == (10, True):  # both other paths ran
        assert paths["python"] > 0 and paths["emptied"] > 0
    assert paths["python"] < len(batch.human_group) and (batch.human_group >= 0).sum() >= 2 * groups
