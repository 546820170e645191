"""A tiny training run learns something, and resuming from a checkpoint continues the same run."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from crowdnav.policies.model_files import load_model
from crowdnav.presets import ConfigError
from crowdnav.training.config import load_train_config
from crowdnav.training.td_value import CHECKPOINT_FILE, Run, train, validate


@pytest.mark.slow
def test_tiny_training_beats_untrained_networks(tmp_path):
    # One human, so that a few hundred demonstrations teach the value; the RL phase is the smoke one.
    overrides = {"il_episodes": 300, "il_epochs": 40, "il_learning_rate": 0.02,
                 "env_overrides": {"scenario.num_humans": 1}}
    config = load_train_config("smoke", "sarl", overrides)
    # Untrained planners range from hopeless to lucky with their initial weights: take several.
    untrained = [validate(Run(config.model_copy(update={"seed": s})).network, Run(config).val_sim, 20, config.lookahead)
                 for s in range(6)]
    trained, _ = load_model(train(config, tmp_path, progress=False), "sarl")
    after = validate(trained, Run(config).val_sim, 20, config.lookahead)
    assert after["val_return"] > np.mean([u["val_return"] for u in untrained])
    assert after["val_success"] > np.mean([u["val_success"] for u in untrained])
    assert (tmp_path / "metrics.csv").read_text().count("\n") >= 3
    assert (tmp_path / "train_config.yaml").exists()


@pytest.mark.slow
def test_resume_continues_the_same_run_and_more_rl_episodes_extend_it(tmp_path):
    config = load_train_config("smoke", "cadrl")  # 20 RL episodes
    whole = tmp_path / "whole"
    train(config, whole, progress=False)
    split = tmp_path / "split"
    train(config, split, progress=False, stop_after=10)  # as if interrupted after 10 RL episodes
    assert torch.load(split / CHECKPOINT_FILE, weights_only=False)["episodes"] == 10
    train(config, split, resume=True, progress=False)
    extended = tmp_path / "extended"
    train(config.model_copy(update={"rl_episodes": 10}), extended, progress=False)  # a finished shorter run
    with pytest.raises(ValueError, match="past rl_episodes=5"):
        train(config.model_copy(update={"rl_episodes": 5}), extended, resume=True, progress=False)
    train(config, extended, resume=True, progress=False)
    a = torch.load(whole / CHECKPOINT_FILE, weights_only=False)["network"]
    for run in (split, extended):
        b = torch.load(run / CHECKPOINT_FILE, weights_only=False)["network"]
        for key in a:
            torch.testing.assert_close(a[key], b[key], rtol=0, atol=0)


def test_a_run_directory_is_never_overwritten(tmp_path):
    config = load_train_config("smoke", "cadrl")
    train(config, tmp_path, progress=False, stop_after=10)
    saved = (tmp_path / CHECKPOINT_FILE).read_bytes()
    with pytest.raises(ValueError, match="--resume"):
        train(config, tmp_path, progress=False)
    assert (tmp_path / CHECKPOINT_FILE).read_bytes() == saved


def test_a_checkpoint_from_before_a_new_config_field_resumes_but_another_config_does_not(tmp_path):
    config = load_train_config("smoke", "cadrl")
    train(config, tmp_path, progress=False, stop_after=10)
    state = torch.load(tmp_path / CHECKPOINT_FILE, weights_only=False)
    del state["config"]["fresh_targets"]  # as written before that field existed (default False)
    torch.save(state, tmp_path / CHECKPOINT_FILE)
    with pytest.raises(ValueError, match="another training config"):
        train(config.model_copy(update={"seed": 1}), tmp_path, resume=True, progress=False)
    train(config, tmp_path, resume=True, progress=False)
    assert torch.load(tmp_path / CHECKPOINT_FILE, weights_only=False)["episodes"] == config.rl_episodes


def test_fresh_targets_equal_crowdnavs_stored_ones_under_the_same_target_network():
    from crowdnav.envs.rollout import run_episodes
    from crowdnav.policies import make_policy
    from crowdnav.training.td_value import episode_samples

    stored, fresh = (Run(load_train_config("smoke", "sarl", {"fresh_targets": f})) for f in (False, True))
    fresh.target.load_state_dict(stored.target.state_dict())
    record = run_episodes(stored.train_sim, lambda: make_policy("orca", stored.train_sim), [1000], progress=False)[0]
    at_push = episode_samples(stored, record, imitation=False)
    drawn = episode_samples(fresh, record, imitation=False)
    with torch.no_grad():
        next_value = fresh.target(torch.as_tensor(drawn.next_robot, dtype=torch.float32),
                                  torch.as_tensor(drawn.next_humans, dtype=torch.float32), torch.from_numpy(drawn.next_mask))
    recomputed = drawn.reward + drawn.discount * next_value["value"].numpy()
    np.testing.assert_allclose(recomputed, at_push.reward, rtol=1e-5, atol=1e-6)
    assert drawn.discount[-1] == 0 and record.steps > 5


def test_the_local_map_layout_travels_with_the_model(tmp_path):
    config = load_train_config("smoke", "lm_sarl", {"local_map_layout": "crowdnav", "rl_episodes": 0})
    network, info = load_model(train(config, tmp_path, progress=False), "lm_sarl")
    assert network.local_map == "crowdnav" and info["train_config"]["local_map_layout"] == "crowdnav"
    with pytest.raises(ConfigError, match="lm_sarl only"):
        load_train_config("smoke", "sarl", {"local_map_layout": "crowdnav"})


def test_a_value_baseline_in_the_group_setting_keeps_intrusions_and_plans_with_its_reward(tmp_path):
    from types import SimpleNamespace

    from crowdnav.policies import load_planner
    from crowdnav.presets import load_preset
    from crowdnav.sim.step_context import step_context
    from crowdnav.sim.termination import INTRUSION
    from crowdnav.training.td_value import kept_in_memory

    assert [kept_in_memory(SimpleNamespace(outcome=o)) for o in ("success", "collision", "intrusion", "timeout")] \
        == [True, True, True, False]  # CrowdNav drops the clock's ends only
    group = Run(load_train_config("group", "sarl"))
    assert group.train_sim.reward.failure == -0.25 and group.val_sim.termination.intrusion == "end"
    config = load_train_config("smoke", "sarl", {"env_preset": "group_strict", "rl_episodes": 0,
                                                 "env_overrides": {"reward": {"type": "crowdnav", "failure": -0.5}}})
    path = train(config, tmp_path, progress=False)
    assert load_model(path, "sarl")[1]["planner_reward"]["failure"] == -0.5
    # Evaluated in a setting of CrowdNav's reward, the planner still scores by its own; the shipped one by the setting's.
    setting = load_preset("group_strict")
    ctx = step_context(0.25, np.zeros((1, 2)), np.zeros((1, 2)), np.full(1, 0.3), np.full((1, 2), 5.0),
                       np.full((1, 1, 2), 3.0), np.zeros((1, 1, 2)), np.full((1, 1), 0.3), np.ones((1, 1), bool),
                       np.full((1, 1), -1), np.zeros(1), None)
    intruded = np.array([INTRUSION])
    assert load_planner("sarl", setting, model=path).reward_fn(ctx, intruded)[0][0] == -0.5
    assert load_planner("sarl", setting).reward_fn(ctx, intruded)[0][0] == 0.0


def test_training_leaves_torch_global_rng_alone(tmp_path):
    torch.manual_seed(1234)
    before = torch.get_rng_state()
    config = load_train_config("smoke", "sarl", {"il_episodes": 5, "rl_episodes": 0})
    train(config, tmp_path, progress=False)
    assert torch.equal(torch.get_rng_state(), before)
    # and the network still comes out the same for the same seed
    a = torch.load(tmp_path / CHECKPOINT_FILE, weights_only=True)["network"]
    torch.manual_seed(99)
    train(config, tmp_path / "again", progress=False)
    b = torch.load(tmp_path / "again" / CHECKPOINT_FILE, weights_only=True)["network"]
    assert all(torch.equal(a[k], b[k]) for k in a)


@pytest.mark.slow
def test_kills_at_the_awkward_instants_resume_to_the_uninterrupted_run(tmp_path, monkeypatch):
    """Killed after the imitation row but before its checkpoint, and after an RL validation row but
    before its checkpoint (with a half-written checkpoint left behind): the resumed runs end with the
    uninterrupted run's metrics.csv and weights."""
    import crowdnav.training.td_value as td

    config = load_train_config("smoke", "cadrl")
    whole = tmp_path / "whole"
    train(config, whole, progress=False)

    class Killed(Exception):
        pass

    def kill_at(count: int):
        real, calls = td.save_atomic, []

        def save(obj, path):
            if path.name == CHECKPOINT_FILE:
                calls.append(path)
                if len(calls) == count:
                    (path.parent / f".{CHECKPOINT_FILE}.abc.tmp").write_bytes(b"half")
                    raise Killed
            return real(obj, path)

        return save

    for count in (1, 2):  # 1: the checkpoint after imitation; 2: the one after the first RL validation
        run = tmp_path / f"killed{count}"
        monkeypatch.setattr(td, "save_atomic", kill_at(count))
        with pytest.raises(Killed):
            train(config, run, progress=False)
        monkeypatch.setattr(td, "save_atomic", kill_at(0))
        train(config, run, resume=True, progress=False)
        assert (run / "metrics.csv").read_text().count("\n") == (whole / "metrics.csv").read_text().count("\n")
        strip = lambda text: [line.rsplit(",", 1)[0] for line in text.splitlines()]  # noqa: E731  (seconds vary)
        assert strip((run / "metrics.csv").read_text()) == strip((whole / "metrics.csv").read_text())
        a = torch.load(whole / CHECKPOINT_FILE, weights_only=True)["network"]
        b = torch.load(run / CHECKPOINT_FILE, weights_only=True)["network"]
        assert all(torch.equal(a[k], b[k]) for k in a)
        assert not list(run.glob(".*.tmp"))


def test_a_corrupt_checkpoint_is_a_clear_error(tmp_path):
    config = load_train_config("smoke", "cadrl")
    (tmp_path / CHECKPOINT_FILE).write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError, match="not a readable crowdnav checkpoint"):
        train(config, tmp_path, resume=True, progress=False)


@pytest.mark.slow
def test_killed_at_twenty_random_instants_the_run_ends_as_an_uninterrupted_one(tmp_path):
    import random
    import signal
    import subprocess
    import sys
    import time

    command = [sys.executable, "-m", "crowdnav", "train", "--policy", "cadrl", "--preset", "smoke",
               "--set", "rl_episodes=300", "-q", "--out"]  # 30 checkpoints: more than 20 kills can skip
    whole, killed = tmp_path / "whole", tmp_path / "killed"
    subprocess.run(command + [str(whole)], check=True, capture_output=True)
    rng = random.Random(0)
    kills = 0
    while kills < 20:
        resume = ["--resume"] if killed.is_dir() else []  # (--resume needs the run's directory)
        proc = subprocess.Popen(command + [str(killed), *resume], stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        while not resume and not killed.is_dir() and proc.poll() is None:  # the first one: until it has a run
            time.sleep(0.05)
        time.sleep(rng.uniform(0.5, 3.0))  # start-up takes about 1.5 s, the whole run about 24 s
        if proc.poll() is not None:  # it finished on its own: a fast machine
            break
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        kills += 1
    assert kills == 20
    subprocess.run(command + [str(killed), "--resume"], check=True, capture_output=True)

    def rows(run):  # the last column is wall time, which differs
        return [line.rsplit(",", 1)[0] for line in (run / "metrics.csv").read_text().splitlines()]

    assert rows(killed) == rows(whole)
    a = torch.load(whole / CHECKPOINT_FILE, weights_only=True)["network"]
    b = torch.load(killed / CHECKPOINT_FILE, weights_only=True)["network"]
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert not list(killed.glob(".*.tmp"))
