"""The lookahead planner against a brute force over actions through the real simulator."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from crowdnav.envs.observation import observe
from crowdnav.policies.networks import make_network
from crowdnav.policies.value_planner import ValuePlanner, evaluate_states
from crowdnav.presets import load_preset
from crowdnav.sim.simulator import CrowdSimulator, make_reward
from crowdnav.training.targets import discounted_returns, td_targets


STATE_FIELDS = ("human_position", "human_velocity", "human_goal", "human_radius", "human_v_pref", "human_group",
                "human_active", "robot_position", "robot_velocity", "robot_goal", "robot_radius", "robot_v_pref",
                "robot_heading", "robot_visible", "time")


@pytest.mark.parametrize("network", ["sarl", "lm_sarl"])
@pytest.mark.parametrize("transition", ["simulator", "constant_velocity"])
def test_planner_matches_a_brute_force_over_actions(transition, network):
    torch.manual_seed(0)
    config = load_preset("crowdnav")
    sim = CrowdSimulator(config, 3)
    sim.reset([5, 6, 7])
    for _ in range(8):  # move into the crossing so that humans are close
        sim.step(np.tile([0.0, 0.8], (3, 1)))
    obs = observe(sim.state)
    planner = ValuePlanner(make_network(network).eval(), config.time_step, config.gamma, make_reward(config),
                           transition=transition)
    planner.attach(sim)
    look = planner.lookahead(obs)
    discount = config.gamma ** (config.time_step * 1.0)
    for env in range(3):
        scores = []
        for k, action in enumerate(planner.actions):
            trial = CrowdSimulator(config, 1)
            trial.state = sim.state.copy()
            for name in STATE_FIELDS:
                setattr(trial.state, name, getattr(sim.state, name)[env:env + 1].copy())
            reward = trial.step(action[None]).reward[0]
            # The env's own reward for this action equals the planner's.
            assert reward == look.rewards[env, k]
            if transition == "simulator":  # the state the simulator actually reached
                after = observe(trial.state)
                robot, humans = after["robot"], after["humans"]
            else:  # the robot moved by the action, the humans at their current velocity
                robot = obs["robot"][env:env + 1].copy()
                robot[0, 0:2] += action * config.time_step
                robot[0, 2:4] = action
                humans = obs["humans"][env:env + 1].copy()
                humans[0, :, 0:2] += humans[0, :, 2:4] * config.time_step
            with torch.no_grad():
                v = evaluate_states(planner.network, robot, humans, obs["human_mask"][env:env + 1].astype(bool))["value"]
            scores.append(reward + discount * float(v[0]))
        np.testing.assert_allclose(look.scores[env], scores, rtol=1e-5, atol=1e-6)
        assert planner.act_indices(obs)[env] == int(np.argmax(scores))


def test_the_simulator_lookahead_refuses_a_foreign_observation():
    config = load_preset("crowdnav")
    sim = CrowdSimulator(config, 2)
    sim.reset([5, 6])
    planner = ValuePlanner(make_network("sarl").eval(), config.time_step, config.gamma, make_reward(config),
                           transition="simulator")
    with pytest.raises(RuntimeError, match="attach"):
        planner.act(observe(sim.state))
    other = CrowdSimulator(config, 2)
    other.reset([8, 9])
    planner.attach(other)
    with pytest.raises(RuntimeError, match="attached simulator"):
        planner.act(observe(sim.state))


def test_epsilon_one_explores_uniformly():
    config = load_preset("crowdnav")
    sim = CrowdSimulator(config, 200)
    sim.reset(list(range(200)))
    planner = ValuePlanner(make_network("cadrl"), config.time_step, config.gamma, make_reward(config),
                           epsilon=1.0, rng=np.random.default_rng(0))
    chosen = planner.act_indices(observe(sim.state))
    assert len(set(chosen.tolist())) > 60  # 200 draws over 81 actions


def test_td_target_and_discounted_return_by_hand():
    d = 0.9 ** 0.25
    rewards = np.array([0.0, -0.01, 1.0])
    np.testing.assert_allclose(td_targets(rewards, np.array([0.5, 0.7, 123.0]), d), [d * 0.5, -0.01 + d * 0.7, 1.0])
    np.testing.assert_allclose(discounted_returns(rewards, d), [d * -0.01 + d * d * 1.0, -0.01 + d * 1.0, 1.0])
