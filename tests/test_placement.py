"""Scene placement: CrowdNav's rejection rule against its loop written out, scenes redrawn
instead of failing, batched resets that draw each env's own episode, and a clear error for
crowds that cannot fit."""

from __future__ import annotations

import numpy as np
import pytest

from crowdnav.presets import load_preset
from crowdnav.sim.scenarios import make_scenario
from crowdnav.sim.scenarios.base import MAX_ATTEMPTS, RESTART_BUDGET, PlacementError, sample_episode
from crowdnav.sim.splits import case_seed


def crowdnav_circle_crossing(rng, humans, circle_radius=4.0, clearance=0.2, randomize=False):
    """CrowdNav's circle crossing as its loop reads (attributes, then angle and noise until the
    start is free), with crowdnav's rule for a human that finds no start in MAX_ATTEMPTS tries:
    the scene is drawn again from the same generator, the redraws limited to RESTART_BUDGET tries."""
    restarted, budget = False, RESTART_BUDGET
    while True:
        agents = [((0.0, -circle_radius), (0.0, circle_radius), 0.3)]
        v_prefs = []
        for _ in range(humans):
            v_pref, radius = (rng.uniform(0.5, 1.5), rng.uniform(0.3, 0.5)) if randomize else (1.0, 0.3)
            for _ in range(MAX_ATTEMPTS):
                if restarted:
                    if budget <= 0:
                        raise PlacementError("out of budget")
                    budget -= 1
                angle = rng.random() * 2 * np.pi
                x = circle_radius * np.cos(angle) + (rng.random() - 0.5) * v_pref
                y = circle_radius * np.sin(angle) + (rng.random() - 0.5) * v_pref
                if all(np.hypot(x - s[0], y - s[1]) >= radius + r + clearance and
                       np.hypot(x - g[0], y - g[1]) >= radius + r + clearance for s, g, r in agents):
                    agents.append(((x, y), (-x, -y), radius))
                    v_prefs.append(v_pref)
                    break
            else:
                break
        else:
            return np.array([a[0] for a in agents[1:]]), np.array([a[2] for a in agents[1:]]), np.array(v_prefs)
        restarted = True


@pytest.mark.parametrize(("humans", "randomize"), [(5, False), (5, True), (12, True), (20, False)])
def test_the_circle_crossing_kernel_draws_crowdnavs_episodes(humans, randomize):
    """The scenario's scenes against CrowdNav's loop written out in Python: the same starts and
    attributes from the same generator (20 humans on the 4 m circle redraw some scenes)."""
    config = load_preset("crowdnav", {"scenario.num_humans": humans, "scenario.randomize_attributes": randomize})
    scenario = make_scenario(config.scenario, config.robot)
    for k in range(200):
        seed = case_seed(config.splits, "test", k)
        start = sample_episode(scenario, np.random.default_rng(seed))
        position, radius, v_pref = crowdnav_circle_crossing(np.random.default_rng(seed), humans, randomize=randomize)
        np.testing.assert_array_equal(start.human_position, position)
        np.testing.assert_array_equal(start.human_radius, radius)
        np.testing.assert_array_equal(start.human_v_pref, v_pref)
        np.testing.assert_array_equal(start.human_goal, -start.human_position)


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
        sample_episode(scenario, np.random.default_rng(0))  # 0.3 s for 1000 humans
    assert issubclass(PlacementError, ValueError)  # the CLI's usage errors


@pytest.mark.parametrize(("preset", "overrides"), [
    ("crowdnav", {"scenario.num_humans": 20}), ("square_crossing", {"scenario.num_humans": 12,
                                                                     "scenario.square_width": 4.5}),
    ("mixed", {"scenario.num_humans": 15, "scenario.randomize_attributes": True})])
def test_scenes_drawn_together_are_the_scenes_drawn_one_at_a_time(preset, overrides):
    """A batched reset (the simulator's) draws each env's episode as one reset of that env would:
    the same scenes and generators left in the same state, dense settings' redraws included."""
    config = load_preset(preset, overrides)
    assert_batch_draws_each_episode(make_scenario(config.scenario, config.robot), config,
                                    ("human_position", "human_goal", "human_radius", "human_v_pref"))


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


def assert_batch_draws_each_episode(scenario, config, fields: tuple[str, ...]):
    """The simulator's reset of 300 test seeds at once (`sample_batch` where the scenario has one)
    against `sample_episode` of each seed alone: the same `fields` and robot start, and generators
    left in exactly the same state."""
    from crowdnav.sim.simulator import CrowdSimulator

    seeds = [case_seed(config.splits, "test", k) for k in range(300)]
    sim = CrowdSimulator(config, num_envs=len(seeds))
    sim.reset(seeds)
    for k, seed in enumerate(seeds):
        rng = np.random.default_rng(seed)
        start = sample_episode(scenario, rng)
        n = start.num_humans
        for name in fields:
            np.testing.assert_array_equal(getattr(sim.state, name)[k, :n], getattr(start, name), err_msg=name)
        np.testing.assert_array_equal(sim.state.robot_position[k], start.robot_position)
        assert sim.rngs[k].bit_generator.state == rng.bit_generator.state


@pytest.mark.parametrize(("humans", "groups", "circle_radius", "randomize"),
                         [(10, 3, 5.0, False), (10, 3, 5.0, True), (50, 15, 14.0, False), (4, 2, 3.0, True),
                          (6, 0, 4.0, False)])
def test_group_scenes_drawn_together_are_the_scenes_drawn_one_at_a_time(monkeypatch, humans, groups, circle_radius,
                                                                      randomize):
    """GroupCrossing's scenes, groups included, drawn for 300 envs at once as for each alone, and
    the generators left in exactly the same state (also the buffered 32-bit half of the group
    sizes' draws, which a lone walker's long search empties); the settings redraw some scenes."""
    import crowdnav.sim.scenarios.group_crossing as group_crossing
    from crowdnav.sim import pcg64

    config = load_preset("group_strict", {"scenario.num_humans": humans, "scenario.num_groups": groups,
                                          "scenario.circle_radius": circle_radius,
                                          "scenario.randomize_attributes": randomize})
    scenario = make_scenario(config.scenario, config.robot)
    emptied = []
    monkeypatch.setattr(group_crossing, "write_state",
                        lambda rng, words, empty_buffer=False: emptied.append(empty_buffer) or
                        pcg64.write_state(rng, words, empty_buffer))
    assert_batch_draws_each_episode(scenario, config, ("human_position", "human_goal", "human_radius",
                                                       "human_v_pref", "human_group"))
    if (humans, randomize) == (10, True):
        assert any(emptied) and len(emptied) > 600  # (300 + 300 scenes, and redraws of some)
