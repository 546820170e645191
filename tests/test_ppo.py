"""PPO through Stable-Baselines3: the VecEnv adapter, SB3's own helpers, a tiny run, curriculum, resume."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.env_checker import check_env as sb3_check_env
from stable_baselines3.common.env_util import make_vec_env

import crowdnav.envs  # noqa: F401  (registers the env ids)
from crowdnav.envs import CrowdNavEnv, CrowdNavVectorEnv
from crowdnav.envs.sb3 import SB3VecEnv
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset
from crowdnav.training.ppo import CHECKPOINT_FILE, STATE_FILE, RunState, load_ppo_config, train_ppo, validate


def test_sb3_helpers_work_on_crowdnav_envs():
    vec = make_vec_env("crowdnav/GroupCrossing-v0", n_envs=2)  # passes render_mode="rgb_array"
    vec.reset()
    frame = vec.env_method("render")[0]
    assert frame.shape == (400, 400, 3) and frame.dtype == np.uint8
    assert (frame != 255).any()  # something was drawn
    sb3_check_env(CrowdNavEnv(preset="group_strict", observation="groups"))


def test_adapter_resets_in_the_same_step_with_the_terminal_observation():
    kwargs = {"config": load_preset("group_strict"), "observation": "groups"}
    venv = SB3VecEnv.make(6, **kwargs)
    twin = CrowdNavVectorEnv(6, autoreset_mode=AutoresetMode.DISABLED, **kwargs)
    venv.seed(0)
    first = venv.reset()
    twin.reset(options={"episode_seeds": [s["episode_seed"] for s in venv.reset_infos]})
    venv.seed(0)
    np.testing.assert_array_equal(venv.reset()["groups"], first["groups"])  # seeded resets repeat
    twin.reset(options={"episode_seeds": [s["episode_seed"] for s in venv.reset_infos]})
    rng = np.random.default_rng(1)
    for _ in range(150):
        actions = rng.integers(0, 81, 6)
        obs, reward, done, infos = venv.step(actions)
        t_obs, t_reward, t_term, t_trunc, t_info = twin.step(actions)
        if done.any():
            break
    assert done.any()
    np.testing.assert_array_equal(reward, t_reward.astype(np.float32))
    for i in np.flatnonzero(done):
        np.testing.assert_array_equal(infos[i]["terminal_observation"]["robot"], t_obs["robot"][i])
        assert infos[i]["TimeLimit.truncated"] == bool(t_trunc[i] and not t_term[i])
        assert infos[i]["outcome"] == t_info["outcome"][i]
        assert not np.array_equal(obs["robot"][i], t_obs["robot"][i])  # a new episode began
    assert all("terminal_observation" not in infos[i] for i in np.flatnonzero(~done))


@pytest.mark.slow
def test_a_tiny_ppo_run_improves_and_its_model_evaluates(tmp_path):
    # One standing human: learning to walk to the goal is a few thousand steps of PPO.
    setting = {"scenario.num_humans": 1, "human_model": {"type": "static"}}
    overrides = {"env_preset": "crowdnav", "env_overrides": setting, "total_steps": 32_768,
                 "num_envs": 16, "n_steps": 128, "batch_size": 512, "n_epochs": 4, "learning_rate": 1e-3,
                 "ent_coef": 0.0, "val_every_steps": 8192, "val_episodes": 20}
    config = load_ppo_config("smoke", "ppo", overrides)
    model = train_ppo(config, tmp_path / "run", progress=False)
    rows = [line.split(",") for line in (tmp_path / "run" / "metrics.csv").read_text().splitlines()]
    ret = rows[0].index("val_return")
    returns = [float(row[ret]) for row in rows[1:]]  # the first row validates after one rollout
    assert max(returns[1:]) > returns[0] + 0.05
    policy = make_policy("ppo", load_preset("crowdnav", setting), model=model)
    assert policy.observation == "humans"
    assert validate(policy, load_preset("crowdnav", setting), 20)["val_success"] > 0.5
    # What it reports of a decision: the same actions, the critic's value, attention over the humans.
    obs, _ = CrowdNavVectorEnv(8, config=load_preset("crowdnav", setting)).reset(seed=0)
    actions, decision = policy.decide(obs)
    np.testing.assert_array_equal(actions, policy.act(obs))
    inputs = {k: torch.as_tensor(obs[k], dtype=torch.float32) for k in policy.policy.observation_space.spaces}
    with torch.no_grad():
        np.testing.assert_allclose(decision.value, policy.policy.predict_values(inputs).squeeze(-1).numpy(), rtol=1e-6)
    np.testing.assert_allclose(decision.attention.sum(axis=1), 1.0, rtol=1e-5)  # one human, all the weight


def test_curriculum_promotes_on_steps_and_resume_continues(tmp_path):
    stages = [{"name": "relaxed", "env_overrides": {"termination": {"type": "groups", "intrusion": "ignore"}},
               "max_steps": 1024},
              {"name": "bigger", "env_overrides": {"scenario.num_humans": 12}, "max_steps": 1024}]
    config = load_ppo_config("smoke", "ppo_group", {"curriculum": stages, "total_steps": 4096})
    out = tmp_path / "run"
    train_ppo(config, out, progress=False, stop_after=1500)
    assert RunState.model_validate_json((out / STATE_FILE).read_text()).stage == 1
    assert (out / CHECKPOINT_FILE).exists()
    with pytest.raises(ValueError, match="--resume"):
        train_ppo(config, out, progress=False)
    train_ppo(config, out, resume=True, progress=False)
    stages_seen = [line.split(",")[2] for line in (out / "metrics.csv").read_text().splitlines()[1:]]
    assert stages_seen[0] == "relaxed" and "bigger" in stages_seen and stages_seen[-1] == "target"
    state = RunState.model_validate_json((out / STATE_FILE).read_text())
    assert state.steps >= 4096 and state.stage == 2
    with pytest.raises(ValueError, match="another PPO config"):
        train_ppo(config.model_copy(update={"seed": 5}), out, resume=True, progress=False)


def test_curriculum_promotes_when_validation_in_the_stage_passes_its_threshold(tmp_path, monkeypatch):
    import crowdnav.training.ppo as ppo

    calls = []

    def scripted(robot, setting, episodes):  # a stand-in validation: stage success rises 0.2 per call
        relaxed = setting.termination.intrusion == "ignore"
        calls.append(relaxed)
        success = 0.2 * sum(calls) if relaxed else 0.0
        return {"val_success": success, "val_collision": 0.0, "val_intrusion": 0.0, "val_timeout": 1.0 - success,
                "val_time_to_goal": float("nan"), "val_return": 0.0}

    monkeypatch.setattr(ppo, "validate", scripted)
    stage = {"name": "relaxed", "env_overrides": {"termination": {"type": "groups", "intrusion": "ignore"}},
             "promote_success": 0.5}
    config = load_ppo_config("smoke", "ppo_group", {"curriculum": [stage], "total_steps": 4096, "val_every_steps": 512})
    train_ppo(config, tmp_path, progress=False)
    rows = [line.split(",") for line in (tmp_path / "metrics.csv").read_text().splitlines()[1:]]
    stages = [r[2] for r in rows]
    stage_success = [r[-2] for r in rows]
    # Promoted at the third validation (0.6 >= 0.5), strict from then on, never validated relaxed again.
    assert stages[:3] == ["relaxed"] * 3 and set(stages[3:]) == {"target"}
    assert [float(s) for s in stage_success[:3]] == pytest.approx([0.2, 0.4, 0.6])
    assert all(s == "" for s in stage_success[3:])


def test_continuous_action_ppo_trains_and_evaluates(tmp_path):
    config = load_ppo_config("smoke", "ppo_group", {"action_type": "continuous"})
    model = train_ppo(config, tmp_path, progress=False)
    robot = make_policy("ppo_group", load_preset("group_strict"), model=model)
    assert robot.actions is None  # velocities, not lattice indices
    obs = CrowdNavVectorEnv(3, config=load_preset("group_strict"), observation="groups").reset(seed=0)[0]
    velocity = robot.act(obs)
    assert velocity.shape == (3, 2) and (abs(velocity) <= 1.0).all()


class _Payload:
    """Unpickling this creates a file: what a crafted checkpoint would do with a pickle loader."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return (open, (self.marker, "w"))


@pytest.mark.slow
def test_an_interrupted_run_resumes_exactly(tmp_path):
    """Stopped twice and resumed, a run ends with the uninterrupted run's weights and log rows."""
    config = load_ppo_config("smoke", "ppo_group", {"total_steps": 4096, "val_every_steps": 1024,
                                                    "val_episodes": 5})
    train_ppo(config, tmp_path / "whole", progress=False)
    parts = tmp_path / "parts"
    train_ppo(config, parts, progress=False, stop_after=1100)
    train_ppo(config, parts, resume=True, progress=False, stop_after=2600)
    train_ppo(config, parts, resume=True, progress=False)
    whole = torch.load(tmp_path / "whole" / "model.pt", weights_only=True)["state_dict"]
    resumed = torch.load(parts / "model.pt", weights_only=True)["state_dict"]
    for name in whole:
        torch.testing.assert_close(resumed[name], whole[name], rtol=0, atol=0)
    final = [torch.load(d / CHECKPOINT_FILE, weights_only=True)["policy"] for d in (tmp_path / "whole", parts)]
    for name in final[0]:
        torch.testing.assert_close(final[1][name], final[0][name], rtol=0, atol=0)

    def rows(run):
        lines = (run / "metrics.csv").read_text().splitlines()
        return [line.rsplit(",", 1)[0] for line in lines]  # all but the wall-clock seconds

    assert rows(parts) == rows(tmp_path / "whole") and len(rows(parts)) == 1 + 5  # header, 5 validations


def test_resume_never_unpickles_and_explains_a_bad_checkpoint(tmp_path):
    import pickle

    config = load_ppo_config("smoke", "ppo_group", {"total_steps": 2048})
    out = tmp_path / "run"
    train_ppo(config, out, progress=False, stop_after=600)
    checkpoint = out / CHECKPOINT_FILE
    marker = tmp_path / "pwned"
    checkpoint.write_bytes(pickle.dumps(_Payload(marker)))  # a crafted checkpoint
    with pytest.raises(ValueError, match="not a readable crowdnav checkpoint"):
        train_ppo(config, out, resume=True, progress=False)
    assert not marker.exists()
    checkpoint.write_bytes(b"")  # a truncated one
    with pytest.raises(ValueError, match="not a readable crowdnav checkpoint"):
        train_ppo(config, out, resume=True, progress=False)


def test_the_group_policy_records_each_groups_attention_on_its_members():
    from crowdnav.evaluation.evaluate import evaluate, split_seeds

    config = load_preset("group_strict")
    result = evaluate(config, make_policy("ppo_group", config), split_seeds(config, "test", 3), progress=False)
    for record in result.records:
        assert record.attention.shape == (record.steps, len(record.human_group)) and record.value.shape == (record.steps,)
        for weights in record.attention:
            per_entry = {}
            for human, gid in enumerate(record.human_group):
                key = int(gid) if gid >= 0 else f"lone{human}"
                per_entry.setdefault(key, set()).add(float(weights[human]))
            assert all(len(w) == 1 for w in per_entry.values())  # a group's members share its weight
            np.testing.assert_allclose(sum(w.pop() for w in per_entry.values()), 1.0, rtol=1e-5)


def test_a_run_starts_from_the_weights_it_is_given(tmp_path):
    from crowdnav.policies.model_files import ModelFileError, pretrained_path, read_model_file
    from crowdnav.training.ppo import load_initial_weights, make_venv, new_model

    config = load_ppo_config("smoke", "ppo_group", {"init_model": "pretrained", "env_preset": "group_strict_ladder"})
    model = new_model(config, make_venv(config, 0))
    load_initial_weights(model, config)
    shipped = read_model_file(pretrained_path("ppo_group"))["state_dict"]
    for name, tensor in model.policy.state_dict().items():  # 50 observed slots take the 10-slot model's weights
        assert torch.equal(tensor, shipped[name]), name
    wider = load_ppo_config("smoke", "ppo_group", {"init_model": "pretrained", "net_arch": [32]})
    with pytest.raises(ModelFileError, match="do not fit"):
        load_initial_weights(new_model(wider, make_venv(wider, 0)), wider)
    with pytest.raises(ModelFileError, match="no model"):
        train_ppo(load_ppo_config("smoke", "ppo_group", {"init_model": str(tmp_path / "none.pt")}), tmp_path / "run")


def test_a_finished_run_trains_longer_on_resume_with_more_steps_and_nothing_else_may_change(tmp_path):
    config = load_ppo_config("smoke", "ppo_group", {"total_steps": 1024, "val_every_steps": 512, "val_episodes": 3})
    def steps() -> list[int]:
        return [int(line.split(",")[1]) for line in (tmp_path / "metrics.csv").read_text().splitlines()[1:]]

    train_ppo(config, tmp_path, progress=False)
    first = steps()
    longer = config.model_copy(update={"total_steps": 2048})
    train_ppo(longer, tmp_path, resume=True, progress=False)
    assert steps()[: len(first)] == first and first[-1] < 2048 <= steps()[-1]  # it went on from where it ended
    assert "total_steps: 2048" in (tmp_path / "train_config.yaml").read_text()
    with pytest.raises(ValueError, match="only --set total_steps=N may differ"):
        train_ppo(longer.model_copy(update={"learning_rate": 1e-3}), tmp_path, resume=True, progress=False)


def test_a_run_cloned_from_the_ceiling_picks_its_actions_and_keeps_its_labels(tmp_path, monkeypatch):
    from crowdnav.policies.privileged_rollout import soft_choice
    from crowdnav.training import ppo
    from crowdnav.training.imitation import DEMONSTRATIONS_FILE, collect_demonstrations
    from crowdnav.training.ppo import make_venv, new_model

    imitation = {"steps": 256, "rounds": 2, "horizon": 1.0, "epochs": 40, "batch_size": 64}
    config = load_ppo_config("smoke", "ppo_group", {"imitation": imitation, "total_steps": 512, "val_episodes": 4})
    data = collect_demonstrations(make_venv(config, 0), 256, 1.0, 0.0, config.gamma, config.seed, progress=False)
    fresh = new_model(config, make_venv(config, 0)).policy

    def agreement(policy) -> float:
        obs = {k: torch.as_tensor(data[k]) for k in policy.observation_space.spaces}
        with torch.no_grad():
            return float((policy.get_distribution(obs).mode().numpy() == data["target"].argmax(axis=1)).mean())

    cloning_threads = []

    def imitate(*args, **kwargs):
        cloning_threads.append(torch.get_num_threads())
        return real_imitate(*args, **kwargs)

    real_imitate = ppo.imitate
    monkeypatch.setattr(ppo, "imitate", imitate)
    threads = torch.get_num_threads()
    torch.set_num_threads(2)
    try:
        train_ppo(config, tmp_path, progress=False, stop_after=0)
        # The clone is fitted with the run's thread count, not the machine's (sums round by it).
        assert cloning_threads == [config.torch_threads] and torch.get_num_threads() == 2
    finally:
        torch.set_num_threads(threads)
    first = np.load(tmp_path / DEMONSTRATIONS_FILE.format(round=0))
    np.testing.assert_array_equal(first["target"], data["target"])  # the ceiling drove round 0, seeded by the run
    np.testing.assert_array_equal(first["groups"], data["groups"])
    second = np.load(tmp_path / DEMONSTRATIONS_FILE.format(round=1))  # the cloned policy drove round 1
    assert len(second["target"]) == 256 and not np.array_equal(second["groups"], first["groups"])
    rows = (tmp_path / "metrics.csv").read_text().splitlines()
    assert rows[1].startswith("imitation,0,")  # the cloned policy is validated before PPO's first step
    cloned = make_policy("ppo_group", config.target_setting(), model=tmp_path / "model.pt").policy
    assert agreement(cloned) > max(0.5, agreement(fresh) + 0.3)
    assert len(np.unique(data["target"].argmax(axis=1))) > 3  # the ceiling chose among the lattice's actions
    with pytest.raises(ValueError, match="needs action_type 'discrete'"):
        load_ppo_config("smoke", "ppo_group", {"imitation": imitation, "action_type": "continuous"})
    # Smoothed labels keep the clone's mode and leave PPO other actions to try.
    from crowdnav.training.imitation import ImitationConfig, clone

    def entropy_and_agreement(smoothing: float) -> tuple[float, float]:
        policy = new_model(config, make_venv(config, 0)).policy
        clone(policy, data, ImitationConfig(epochs=40, batch_size=64, label_smoothing=smoothing), seed=0,
              progress=False)
        obs = {k: torch.as_tensor(data[k]) for k in policy.observation_space.spaces}
        with torch.no_grad():
            entropy = float(policy.get_distribution(obs).distribution.entropy().mean())
        return entropy, agreement(policy)

    (sure, sure_agreement), (smoothed, smoothed_agreement) = entropy_and_agreement(0.0), entropy_and_agreement(0.3)
    assert smoothed > sure + 0.5 and smoothed_agreement > sure_agreement - 0.1
    # Soft labels: actions within a few temperatures of the best share its weight; a failure gets none.
    scores = np.array([[1.0, 0.95, -1e6, 0.5]])
    np.testing.assert_allclose(soft_choice(scores, 0.0), [[1.0, 0.0, 0.0, 0.0]])
    soft = soft_choice(scores, 0.1)
    np.testing.assert_allclose(soft.sum(), 1.0)
    np.testing.assert_allclose(soft[0, 1] / soft[0, 0], np.exp(-0.5))
    assert soft[0, 2] < 1e-20
