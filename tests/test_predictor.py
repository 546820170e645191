"""The lookahead's predictors: the protocol on padded crowds, constant velocity by hand, the learned
network's symmetries, its deterministic training, and the planner with a predictor by name."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from crowdnav.envs.vector_env import CrowdNavVectorEnv
from crowdnav.policies import make_policy
from crowdnav.policies.learned_predictor import LearnedPredictor, NextVelocityNet, load_predictor
from crowdnav.policies.model_files import read_model_file
from crowdnav.policies.transition import PREDICTORS, ConstantVelocity, make_transition
from crowdnav.presets import load_preset
from crowdnav.training.config import load_train_config
from crowdnav.training.predictor import load_predictor_config, train_predictor


def crowd(seed: int = 0, envs: int = 3, humans: int = 6) -> dict[str, np.ndarray]:
    """A hand-made observation: random humans near the robot, two of them a group."""
    rng = np.random.default_rng(seed)
    humans_rows = np.zeros((envs, humans, 5))
    humans_rows[..., 0:2] = rng.uniform(-3, 3, (envs, humans, 2))
    humans_rows[..., 2:4] = rng.uniform(-1, 1, (envs, humans, 2))
    humans_rows[..., 4] = 0.3
    robot = np.zeros((envs, 9))
    robot[:, 0:2], robot[:, 2:4], robot[:, 4] = rng.uniform(-1, 1, (envs, 2)), rng.uniform(-1, 1, (envs, 2)), 0.3
    robot[:, 5:7], robot[:, 7] = [0.0, 4.0], 1.0
    group = np.full((envs, humans), -1)
    group[:, :2] = 0
    return {"robot": robot, "humans": humans_rows, "human_mask": np.ones((envs, humans), dtype=np.int8),
            "human_group": group}


def rotated(obs: dict[str, np.ndarray], angle: float) -> dict[str, np.ndarray]:
    c, s = np.cos(angle), np.sin(angle)
    turn = np.array([[c, -s], [s, c]])
    out = {k: v.copy() for k, v in obs.items()}
    for key, columns in (("humans", (slice(0, 2), slice(2, 4))), ("robot", (slice(0, 2), slice(2, 4), slice(5, 7)))):
        for col in columns:
            out[key][..., col] = obs[key][..., col] @ turn.T
    return out


@pytest.fixture(scope="module")
def predictor() -> LearnedPredictor:
    torch.manual_seed(3)
    return LearnedPredictor(NextVelocityNet(16), robot_visible=True)


def test_constant_velocity_moves_each_human_by_its_velocity():
    obs = crowd()
    moved = ConstantVelocity().next_humans(obs, 0.25)
    np.testing.assert_allclose(moved[..., 0:2], obs["humans"][..., 0:2] + 0.25 * obs["humans"][..., 2:4])
    np.testing.assert_array_equal(moved[..., 2:], obs["humans"][..., 2:])


def test_the_learned_predictor_keeps_padding_and_ignores_it(predictor):
    obs = crowd()
    padded = {k: np.concatenate([v, np.zeros_like(v[:, :3]) if k != "human_group" else np.full_like(v[:, :3], -1)],
                                axis=1) if k != "robot" else v for k, v in obs.items()}
    padded["humans"][:, 6:, 0:2] = 50.0  # padding slots hold garbage a network must not read
    got = predictor.next_humans(padded, 0.25)
    assert got.shape == (3, 9, 5)
    np.testing.assert_array_equal(got[:, 6:, 2:4], 0.0)  # no velocity for nobody
    np.testing.assert_allclose(got[:, :6], predictor.next_humans(obs, 0.25), atol=1e-6)
    np.testing.assert_allclose(got[..., 0:2], padded["humans"][..., 0:2] + 0.25 * got[..., 2:4], atol=1e-6)


def test_the_learned_predictor_turns_with_the_scene_and_sees_the_robot_only_when_visible(predictor):
    obs = crowd(1)
    turned = predictor.next_velocities(rotated(obs, 0.7))
    c, s = np.cos(0.7), np.sin(0.7)
    np.testing.assert_allclose(turned, predictor.next_velocities(obs) @ np.array([[c, -s], [s, c]]).T, atol=1e-5)
    elsewhere = {k: v.copy() for k, v in obs.items()}
    elsewhere["robot"][:, 0:2] += 1.5
    assert not np.allclose(predictor.next_velocities(elsewhere), predictor.next_velocities(obs))
    blind = LearnedPredictor(predictor.network, robot_visible=False)
    np.testing.assert_array_equal(blind.next_velocities(elsewhere), blind.next_velocities(obs))


def test_predictor_training_is_deterministic_for_a_seed_and_its_model_plans(tmp_path):
    config = load_predictor_config("smoke", {"presets": ["group_relaxed"]})
    first, second = train_predictor(config, tmp_path / "a", False), train_predictor(config, tmp_path / "b", False)
    weights = [read_model_file(path, "predictor")["state_dict"] for path in (first, second)]
    assert all(torch.equal(weights[0][k], weights[1][k]) for k in weights[0])
    rows = (tmp_path / "a" / "metrics.csv").read_text().splitlines()
    assert rows[0] == "phase,epoch,train_mse,val_mse,constant_velocity_mse,seconds" and len(rows) == 3
    with pytest.raises(ValueError, match="already holds a predictor run"):
        train_predictor(config, tmp_path / "a", False)
    setting = load_preset("group_relaxed")
    model = load_predictor(tmp_path / "a", robot_visible=setting.robot.visible)
    assert model.robot_visible
    section = PREDICTORS.parse({"type": "learned", "model": str(first)})
    planner = make_policy("sarl", setting, lookahead=section)
    assert planner.transition.name == "learned" and not planner.privileged
    obs, _ = CrowdNavVectorEnv(2, config=setting).reset(seed=0)
    assert planner.act(obs).shape == (2, 2)


def test_a_predictor_is_named_like_every_component():
    assert {"constant_velocity", "simulator", "learned"} <= set(PREDICTORS.names())
    with pytest.raises(ValueError, match="unknown predictor 'oracle'"):
        make_transition("oracle")
    with pytest.raises(ValueError, match="needs the setting"):
        make_transition("learned")
    with pytest.raises(ValueError, match="unknown predictor 'oracle'"):
        load_train_config("smoke", "sarl", {"lookahead": "oracle"})


def test_the_shipped_predictor_foresees_the_simulators_humans_better_than_constant_velocity():
    from crowdnav.training.predictor import evaluate_mse, rollout_steps, step_tensors

    for preset in ("group_relaxed", "crowdnav"):  # visible and invisible robot, social force and ORCA humans
        steps = step_tensors(rollout_steps(preset, "test", 6, progress=False))
        learned, constant = evaluate_mse(load_predictor(None, robot_visible=True).network, steps)
        assert learned < 0.7 * constant, preset
