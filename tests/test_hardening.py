"""Bad input gets a clear error, not a silent wrong result: a step before any reset, a fractional
discrete action, more torch threads than CPUs, a curriculum stage that never ends, a scene file
with nobody in it; sweep intervals use Student's t for any number of seeds."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

from crowdnav.cli.main import main
from crowdnav.envs import CrowdNavEnv, CrowdNavVectorEnv
from crowdnav.presets import ConfigError
from crowdnav.sweeps.sweep import mean_interval, t_975
from crowdnav.training.ppo import load_ppo_config


def test_a_step_before_any_reset_is_refused():
    with pytest.raises(RuntimeError, match=r"call reset\(\) before step\(\)"):
        CrowdNavVectorEnv(2).step(np.zeros(2, dtype=int))
    with pytest.raises(RuntimeError, match=r"call reset\(\) before step\(\)"):
        CrowdNavEnv().step(0)


def test_a_batch_too_large_for_the_machines_memory_is_refused_before_it_is_allocated(capsys, monkeypatch):
    import crowdnav.sim.simulator as simulator

    with pytest.raises(ValueError, match=r"need about .* GB for their state; this machine has .* GB free"):
        CrowdNavVectorEnv(10**10)  # about 10 TB: refused at once, on any machine
    monkeypatch.setattr(simulator, "available_memory", lambda: 10**5)
    assert main(["evaluate", "--policy", "orca", "--batch-size", "500", "--episodes", "500", "-q"]) == 2
    assert "use fewer envs" in capsys.readouterr().err
    CrowdNavVectorEnv(2)  # a small batch still fits in 100 kB


def test_a_fractional_discrete_action_is_refused_and_a_whole_float_taken():
    env = CrowdNavEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="discrete actions are whole numbers"):
        env.step(3.7)
    env.step(3.0)
    env.step(np.int64(4))


def test_more_torch_threads_than_cpus_are_refused(capsys):
    assert main(["evaluate", "--policy", "sarl", "--threads", str((os.cpu_count() or 1) + 1), "--episodes", "1"]) == 2
    assert "exceeds this machine's" in capsys.readouterr().err


def test_a_curriculum_stage_that_never_ends_is_refused():
    with pytest.raises(ConfigError, match="curriculum stage 'forever' would never end"):
        load_ppo_config("default", "ppo_group", {"curriculum": [{"name": "forever"}]})


def test_a_scene_file_without_anyone_is_refused(tmp_path, capsys):
    scene = tmp_path / "empty.yaml"
    scene.write_text("time_step: 0.25\n")
    assert main(["simulate", str(scene), "--steps", "3", "--out", str(tmp_path / "out.npz")]) == 2
    assert "nothing to simulate" in capsys.readouterr().err and not (tmp_path / "out.npz").exists()


def test_sweep_intervals_use_students_t_for_any_number_of_seeds():
    stats = pytest.importorskip("scipy.stats")  # the reference
    for dof in (1, 2, 5, 9, 10, 11, 15, 30, 100):
        assert t_975(dof) == pytest.approx(stats.t.ppf(0.975, dof), abs=2e-5), dof
    values = list(np.linspace(0.5, 0.7, 12))
    mean, low, high = mean_interval(values)
    half = stats.t.ppf(0.975, 11) * np.std(values, ddof=1) / math.sqrt(12)
    assert (low, high) == pytest.approx((mean - half, mean + half), abs=1e-6)


def test_view_never_writes_over_a_runs_own_files(tmp_path, capsys):
    run = tmp_path / "run"
    assert main(["evaluate", "--policy", "linear", "--episodes", "2", "-q", "--out", str(run)]) == 0
    table = (run / "episodes.csv").read_text()
    for target in (run / "episodes.csv", run / "episodes" / "episode_100.npz", run / "summary.json"):
        before = target.read_bytes()
        assert main(["view", str(run), "--out", str(target)]) == 2
        assert "is not an .html file" in capsys.readouterr().err
        assert target.read_bytes() == before
    assert (run / "episodes.csv").read_text() == table
    assert main(["view", str(run)]) == 0 and (run / "viewer.html").exists()


def test_a_training_run_that_diverges_stops_and_saves_no_model(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["train", "--policy", "sarl", "--preset", "smoke", "--set", "il_learning_rate=1e10", "--out",
                 str(out), "-q"]) == 2
    assert "training diverged" in capsys.readouterr().err
    assert not (out / "model.pt").exists()


def test_an_infinite_ppo_learning_rate_is_refused():
    with pytest.raises(ConfigError, match="learning_rate"):
        load_ppo_config("smoke", "ppo_group", {"learning_rate": float("inf")})


@pytest.mark.parametrize("grid, message", [
    ("{seed: [0, 1]}", "seed is the training seed: a sweep without a train step has none to vary"),
    ("{train.rl_episodes: [10, 20]}", "train.rl_episodes: a sweep without a train step trains nothing"),
    ("{env.scenario.num_humans: [3, 3.0]}", "two cells have the same parameters"),
])
def test_a_sweep_whose_cells_would_replicate_one_run_is_refused(tmp_path, capsys, grid, message):
    spec = tmp_path / "spec.yaml"
    spec.write_text(f"policy: orca\nevaluate: {{episodes: 2}}\ngrid: {grid}\n")
    assert main(["sweep", str(spec), "--out", str(tmp_path / "out"), "-q"]) == 2
    assert message in capsys.readouterr().err and not (tmp_path / "out" / "cells").exists()


@pytest.mark.slow
def test_a_second_sweep_on_the_same_directory_is_refused_while_the_first_runs(tmp_path, capsys):
    import subprocess
    import sys
    import time

    spec = tmp_path / "spec.yaml"
    spec.write_text("policy: orca\nevaluate: {episodes: 30}\ngrid: {env.scenario.num_humans: [3, 4, 5, 6]}\n")
    out = tmp_path / "out"
    first = subprocess.Popen([sys.executable, "-m", "crowdnav", "sweep", str(spec), "--out", str(out), "--workers",
                              "1", "-q"], stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.time() + 120
        while not (out / "sweep.pid").exists() and time.time() < deadline and first.poll() is None:
            time.sleep(0.05)
        assert (out / "sweep.pid").read_text() == str(first.pid)
        assert main(["sweep", str(spec), "--out", str(out), "-q"]) == 2
        assert f"another sweep (pid {first.pid}) is running in {out}" in capsys.readouterr().err
    finally:
        assert first.wait(timeout=300) == 0, first.stderr.read()
    assert not (out / "sweep.pid").exists() and len((out / "results.csv").read_text().splitlines()) == 5


@pytest.mark.slow
def test_a_lock_left_by_a_dead_sweep_is_taken_over(tmp_path):
    spec = tmp_path / "spec.yaml"
    spec.write_text("policy: linear\nevaluate: {episodes: 2}\ngrid: {env.scenario.num_humans: [3]}\n")
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "sweep.pid").write_text("999999999")  # no such process
    assert main(["sweep", str(spec), "--out", str(tmp_path / "out"), "-q"]) == 0
    assert not (tmp_path / "out" / "sweep.pid").exists()


def test_resume_of_a_run_that_is_not_there_is_refused(tmp_path, capsys):
    assert main(["train", "--policy", "ppo_group", "--preset", "smoke", "--resume", "--out", str(tmp_path / "nope"),
                 "-q"]) == 2
    assert "holds no run to continue" in capsys.readouterr().err and not (tmp_path / "nope").exists()


@pytest.mark.parametrize("damage, message", [
    (lambda text: "garbage,header\n" + text.split("\n", 1)[1], "its header is not"),
    (lambda text: text + "ppo,1,2\n", "has 3 fields"),
])
def test_resume_over_a_damaged_metrics_file_is_refused_and_the_file_kept(tmp_path, capsys, damage, message):
    out = tmp_path / "run"
    assert main(["train", "--policy", "ppo_group", "--preset", "smoke", "--out", str(out), "-q"]) == 0
    metrics = out / "metrics.csv"
    metrics.write_text(damage(metrics.read_text()))
    before = metrics.read_text()
    assert main(["train", "--policy", "ppo_group", "--preset", "smoke", "--resume", "--out", str(out), "-q"]) == 2
    assert message in capsys.readouterr().err and metrics.read_text() == before


def test_a_metrics_line_cut_short_by_a_kill_is_logged_again_on_resume(tmp_path):
    from crowdnav.training.run_log import RunLog

    log = RunLog(tmp_path)
    for step in (10, 20):
        log.append({"phase": "rl", "episodes": step, "loss": 0.5})
    whole = (tmp_path / "metrics.csv").read_text()
    (tmp_path / "metrics.csv").write_text(whole + "rl,30,0.")  # killed while appending the third row
    log.keep_until(20)
    assert (tmp_path / "metrics.csv").read_text() == whole


def test_a_record_holding_nan_is_refused_by_view_and_render(tmp_path, capsys):
    run = tmp_path / "run"
    assert main(["evaluate", "--policy", "linear", "--episodes", "1", "-q", "--out", str(run)]) == 0
    path = run / "episodes" / "episode_100.npz"
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    arrays["human_position"][3, 0, 1] = np.nan
    np.savez(path, **arrays)
    assert main(["view", str(run)]) == 2
    assert "human_position holds NaN or inf" in capsys.readouterr().err and not (run / "viewer.html").exists()
    assert main(["render", str(path), "--format", "png"]) == 2
    assert "human_position holds NaN or inf" in capsys.readouterr().err


def test_a_sweep_cell_whose_model_changed_is_evaluated_again(tmp_path, capsys, monkeypatch):
    import shutil

    from crowdnav.policies.model_files import pretrained_path

    monkeypatch.chdir(tmp_path)
    shutil.copy(pretrained_path("sarl"), tmp_path / "model.pt")
    (tmp_path / "sweep.yaml").write_text("policy: sarl\nevaluate: {preset: crowdnav, episodes: 2}\n"
                                         "grid: {model: [model.pt]}\n")
    args = ["sweep", "sweep.yaml", "--out", "out", "--workers", "1", "--quiet"]
    assert main(args) == 0
    result = next((tmp_path / "out" / "cells").glob("*/result.json"))
    first = result.stat().st_mtime_ns
    assert main(args) == 0 and result.stat().st_mtime_ns == first  # same weights: the cell stays done
    shutil.copy(pretrained_path("sarl"), tmp_path / "model.pt")  # the same bytes written again: still done
    assert main(args) == 0 and result.stat().st_mtime_ns == first
    data = (tmp_path / "model.pt").read_bytes()
    (tmp_path / "model.pt").write_bytes(data + b"\0")  # other bytes (torch ignores the trailing zero)
    assert main(args) == 0 and result.stat().st_mtime_ns != first  # evaluated again


def test_an_evaluation_records_the_checksum_of_the_weights_it_used(tmp_path, capsys):
    import hashlib
    import json

    from crowdnav.policies.model_files import pretrained_path

    assert main(["evaluate", "--policy", "sarl", "--episodes", "1", "--out", str(tmp_path / "e"), "--quiet"]) == 0
    summary = json.loads((tmp_path / "e" / "summary.json").read_text())
    assert summary["model_sha256"] == hashlib.sha256(pretrained_path("sarl").read_bytes()).hexdigest()


def test_results_never_go_into_a_training_directory_nor_a_sweep_into_an_evaluation(tmp_path, capsys):
    (tmp_path / "train").mkdir()
    (tmp_path / "train" / "metrics.csv").write_text("phase,steps\n")
    assert main(["evaluate", "--policy", "orca", "--episodes", "1", "--out", str(tmp_path / "train")]) == 2
    assert "holds a training run (metrics.csv)" in capsys.readouterr().err
    assert main(["evaluate", "--policy", "orca", "--episodes", "1", "--out", str(tmp_path / "ev"), "--quiet"]) == 0
    (tmp_path / "s.yaml").write_text("policy: orca\nevaluate: {episodes: 1}\ngrid: {env.scenario.num_humans: [3]}\n")
    assert main(["sweep", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "ev"), "--quiet"]) == 2
    assert "holds an evaluation or a training run" in capsys.readouterr().err
    (tmp_path / "file").write_text("x")
    assert main(["sweep", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "file"), "--quiet"]) == 2
    assert "is a file" in capsys.readouterr().err


@pytest.mark.parametrize("spec, message", [
    ("policy: foo\ngrid: {env.scenario.num_humans: [3]}\n", "unknown policy 'foo'"),
    ("evaluate: {split: bogus}\ngrid: {env.scenario.num_humans: [3]}\n", "unknown split 'bogus'"),
    ("evaluate: {split: val, episodes: 5000}\ngrid: {env.scenario.num_humans: [3]}\n", "exceed the val split"),
    ("policy: sarl\ngrid: {model: [3]}\n", "model must be the path"),
])
def test_sweep_cells_that_could_only_fail_later_are_refused_before_any_runs(tmp_path, capsys, spec, message):
    (tmp_path / "s.yaml").write_text(spec)
    assert main(["sweep", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert message in capsys.readouterr().err and not (tmp_path / "out" / "cells").exists()


def test_an_unreachable_ray_address_is_one_clear_message(tmp_path, capsys):
    pytest.importorskip("ray")
    (tmp_path / "s.yaml").write_text("evaluate: {episodes: 1}\ngrid: {env.scenario.num_humans: [3]}\n")
    assert main(["sweep", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "out"), "--ray", "127.0.0.1:9",
                 "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "cannot reach a Ray cluster at '127.0.0.1:9'" in err and "Traceback" not in err


@pytest.mark.parametrize("content", [b"a,b\n1,2\n", b"\x80\x04\x95\x0b\x00\x00\x00\x00\x00\x00\x00}\x94\x8c\x01a\x94K\x01s."])
def test_a_file_that_is_no_model_gets_our_message_never_torchs_advice(tmp_path, capsys, content):
    (tmp_path / "m.pt").write_bytes(content)  # a CSV, a pickled dict
    for policy in ("sarl", "ppo_group"):
        assert main(["evaluate", "--policy", policy, "--model", str(tmp_path / "m.pt"), "--episodes", "1"]) == 2
        err = capsys.readouterr().err
        assert "is not a crowdnav model" in err and "weights_only" not in err and err.count("\n") == 1


def test_a_ppo_rollout_longer_than_the_run_is_refused_before_any_env_is_built(tmp_path, capsys):
    assert main(["train", "--policy", "ppo_group", "--preset", "smoke", "--set", "num_envs=100000",
                 "--out", str(tmp_path / "run")]) == 2
    assert "one rollout (num_envs=100000 x n_steps=64" in capsys.readouterr().err
    assert not (tmp_path / "run").exists()


def test_a_record_that_is_no_npz_archive_gets_our_message_not_numpys_pickle_advice(tmp_path, capsys):
    junk = tmp_path / "episode_1.npz"
    junk.write_bytes(b"not an archive at all")
    assert main(["render", str(junk), "--format", "png"]) == 2
    err = capsys.readouterr().err
    assert "not an .npz archive of arrays" in err and "pickle" not in err
