"""The lookahead planner against a brute force over actions through the real simulator."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from gymnasium.vector import AutoresetMode

from crowdnav.envs.observation import DefaultObservation
from crowdnav.envs.vector_env import CrowdNavVectorEnv
from crowdnav.policies.networks import make_network
from crowdnav.policies.value_planner import ValuePlanner, evaluate_states
from crowdnav.presets import load_preset
from crowdnav.sim.simulator import CrowdSimulator, make_reward, make_termination
from crowdnav.training.targets import discounted_returns, td_targets

STATE_FIELDS = ("human_position", "human_velocity", "human_goal", "human_radius", "human_v_pref", "human_group",
                "human_active", "robot_position", "robot_velocity", "robot_goal", "robot_radius", "robot_v_pref",
                "robot_heading", "robot_visible", "time")


@pytest.mark.parametrize("network", ["sarl", "lm_sarl"])
@pytest.mark.parametrize("transition", ["simulator", "constant_velocity"])
def test_planner_matches_a_brute_force_over_actions(transition, network):
    torch.manual_seed(0)
    config = load_preset("crowdnav")
    env = CrowdNavVectorEnv(3, config=config, action_type="continuous", privileged=True,
                            autoreset_mode=AutoresetMode.DISABLED)
    sim = env.sim
    obs, _ = env.reset(options={"episode_seeds": [5, 6, 7]})
    for _ in range(8):  # move into the crossing so that humans are close
        obs, *_ = env.step(np.tile([0.0, 0.8], (3, 1)))
    planner = ValuePlanner(make_network(network).eval(), config.time_step, config.gamma, make_reward(config),
                           make_termination(config), transition=transition)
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
                after = DefaultObservation().observe(trial.state)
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
        best = int(np.argmax(scores))
        np.testing.assert_array_equal(planner.act(obs)[env], planner.actions[best])
        # What the planner reports of its decision: the same action, its score, weights over the humans.
        actions, decision = planner.decide(obs)
        np.testing.assert_array_equal(actions[env], planner.actions[best])
        np.testing.assert_allclose(decision.value[env], scores[best], rtol=1e-5, atol=1e-6)
        if decision.attention is not None:
            np.testing.assert_allclose(decision.attention[env].sum(), 1.0, rtol=1e-5)


def test_the_simulator_lookahead_needs_the_privileged_observation():
    config = load_preset("crowdnav")
    planner = ValuePlanner(make_network("sarl").eval(), config.time_step, config.gamma, make_reward(config),
                           make_termination(config), transition="simulator")
    assert planner.privileged
    obs, _ = CrowdNavVectorEnv(2, config=config).reset(seed=0)
    with pytest.raises(ValueError, match="privileged=True"):
        planner.act(obs)
    obs, _ = CrowdNavVectorEnv(2, config=config, privileged=True).reset(seed=0)
    assert planner.act(obs).shape == (2, 2)


def test_the_privileged_velocities_are_the_ones_the_next_step_takes():
    config = load_preset("group_crossing")  # social force humans, visible robot
    env = CrowdNavVectorEnv(4, config=config, action_type="continuous", privileged=True)
    obs, _ = env.reset(seed=3)
    for _ in range(5):
        planned = obs["human_next_velocity"]
        obs, *_ = env.step(np.tile([0.3, 0.2], (4, 1)))
        np.testing.assert_array_equal(env.state.human_velocity * env.state.human_active[..., None], planned)


def test_epsilon_one_explores_uniformly():
    config = load_preset("crowdnav")
    obs, _ = CrowdNavVectorEnv(200, config=config).reset(seed=0)
    planner = ValuePlanner(make_network("cadrl"), config.time_step, config.gamma, make_reward(config),
                           make_termination(config), epsilon=1.0, rng=np.random.default_rng(0))
    chosen = planner.choose(planner.lookahead(obs))
    assert len(set(chosen.tolist())) > 60  # 200 draws over 81 actions


def test_td_target_and_discounted_return_by_hand():
    d = 0.9 ** 0.25
    rewards = np.array([0.0, -0.01, 1.0])
    np.testing.assert_allclose(td_targets(rewards, np.array([0.5, 0.7, 123.0]), d), [d * 0.5, -0.01 + d * 0.7, 1.0])
    np.testing.assert_allclose(discounted_returns(rewards, d), [d * -0.01 + d * d * 1.0, -0.01 + d * 1.0, 1.0])
