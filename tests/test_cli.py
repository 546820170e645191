"""The `crowdnav` command with tiny budgets, asserting on what it wrote."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
import yaml
from rvo_reference import PARAMS, run_rvo2

from crowdnav.cli.main import main

SUMMARY_KEYS = {"success_rate", "collision_rate", "timeout_rate", "time_to_goal", "discounted_return",
                "discomfort_frequency", "episodes"}


def test_evaluate_writes_summary_records_and_metadata(tmp_path, capsys):
    assert main(["evaluate", "--policy", "orca", "--episodes", "20", "--out", str(tmp_path), "-q"]) == 0
    table = capsys.readouterr().out
    assert "success rate" in table and "95% CI" in table
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert SUMMARY_KEYS <= set(summary)
    assert summary["episodes"] == 20
    assert summary["success_rate"] + summary["collision_rate"] + summary["timeout_rate"] == pytest.approx(1.0)
    assert len(list((tmp_path / "episodes").glob("episode_*.npz"))) == 20
    assert (tmp_path / "episodes.csv").read_text().count("\n") == 21
    assert yaml.safe_load((tmp_path / "config.yaml").read_text())["scenario"]["num_humans"] == 5
    assert "git_revision" in json.loads((tmp_path / "run.json").read_text())


def test_evaluate_options_change_the_crowd(tmp_path):
    out = tmp_path / "run"
    assert main(["evaluate", "--policy", "linear", "--episodes", "5", "--humans", "7", "--scenario",
                 "square_crossing", "--visible", "--out", str(out), "-q"]) == 0
    config = yaml.safe_load((out / "config.yaml").read_text())
    assert config["scenario"] == config["scenario"] | {"num_humans": 7, "type": "square_crossing"}
    assert config["robot"]["visible"] is True
    record = np.load(out / "episodes" / "episode_100.npz")
    assert record["human_position"].shape[1] == 7


def test_evaluate_bad_input_is_one_clear_message(capsys):
    assert main(["evaluate", "--set", "scenario.num_humans=-1"]) == 2
    err = capsys.readouterr().err
    assert "scenario.num_humans" in err and "Traceback" not in err
    assert main(["evaluate", "--episodes", "600"]) == 2
    assert "600 episodes exceed the test split's 500 cases" in capsys.readouterr().err


@pytest.mark.slow
def test_render_writes_png_and_animation(tmp_path):
    assert main(["evaluate", "--preset", "corridor", "--episodes", "1", "--out", str(tmp_path), "-q"]) == 0
    assert main(["render", str(tmp_path), "--episode", "100", "--out", str(tmp_path / "pic")]) == 0
    png = (tmp_path / "pic.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    movies = list(tmp_path.glob("pic.mp4")) + list(tmp_path.glob("pic.gif"))
    assert movies and movies[0].stat().st_size > 1000


def test_render_refuses_a_file_that_is_no_record(tmp_path, capsys):
    bad = tmp_path / "bad.npz"
    np.savez(bad, x=np.zeros(3))
    assert main(["render", str(bad)]) == 2
    assert "not an episode record" in capsys.readouterr().err


SCENE = {
    "time_step": 0.25,
    "human_model": {"type": "orca", **PARAMS, "radius_margin": 0.0},
    "humans": [
        {"position": [-3.0, 0.1], "goal": [3.0, 0.0], "velocity": [0, 0], "radius": 0.3, "v_pref": 1.0},
        {"position": [3.0, -0.1], "goal": [-3.0, 0.0], "radius": 0.4, "v_pref": 1.2},
        {"position": [0.0, 3.0], "goal": [0.0, -3.0], "radius": 0.25, "v_pref": 0.8, "group": -1},
    ],
    "obstacles": [[-1.0, 1.5, 1.0, 1.5], [1.5, -2.0, 1.5, -1.0]],
}


def test_simulate_replays_a_file_like_rvo2(tmp_path):
    pytest.importorskip("pyrvo")
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(SCENE))
    out = tmp_path / "out.npz"
    assert main(["simulate", str(path), "--steps", "40", "--out", str(out)]) == 0
    data = np.load(out)
    assert data["positions"].shape == (41, 3, 2) and data["velocities"].shape == (41, 3, 2)
    assert "outcome" not in data.files
    humans = SCENE["humans"]
    scene = {
        "position": np.array([h["position"] for h in humans], float),
        "goal": np.array([h["goal"] for h in humans], float),
        "velocity": np.zeros((3, 2)),
        "radius": np.array([h["radius"] for h in humans]),
        "max_speed": np.array([h["v_pref"] for h in humans]),
        "walls": np.array(SCENE["obstacles"], float),
    }
    np.testing.assert_allclose(data["positions"], run_rvo2(scene, 40, 0.25), atol=1e-4)


def test_simulate_with_a_robot_writes_its_track_last_and_the_outcome(tmp_path):
    scene = dict(SCENE, robot={"position": [-4.0, -4.0], "goal": [4.0, 4.0], "visible": True, "policy": "orca"},
                 time_limit=30.0)
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene))
    out = tmp_path / "out.npz"
    assert main(["simulate", str(path), "--steps", "200", "--out", str(out)]) == 0
    data = np.load(out)
    assert data["positions"].shape[1] == 4
    np.testing.assert_allclose(data["positions"][0, 3], [-4.0, -4.0])
    assert str(data["outcome"]) == "success"
    assert np.linalg.norm(data["positions"][-1, 3] - [4.0, 4.0]) < 0.3


@pytest.mark.parametrize("broken, field", [
    ({"humans": [{"position": [0, 0]}]}, "humans.0.goal"),
    ({"humans": [{"position": [0, 0], "goal": [1, 1], "radius": -1}]}, "humans.0.radius"),
    ({"human_model": {"type": "orca", "neighbour_dist": 3}}, "human_model: 'neighbour_dist' is not a field"),
    ({"obstacles": [[0, 0, 1]]}, "obstacles.0"),
    ({"robot": {"position": [0, 0], "goal": [1, 1], "policy": "sarl9"}}, "robot.policy"),
])
def test_simulate_malformed_file_names_the_field_and_exits_2(tmp_path, broken, field):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(broken))
    proc = subprocess.run([sys.executable, "-m", "crowdnav.cli.main", "simulate", str(path), "--steps", "3",
                           "--out", str(tmp_path / "o.npz")], capture_output=True, text=True)
    assert proc.returncode == 2
    assert field in proc.stderr and "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == 1
    assert not (tmp_path / "o.npz").exists()


def test_simulate_unreadable_or_not_yaml(tmp_path, capsys):
    assert main(["simulate", str(tmp_path / "missing.yaml"), "--steps", "1", "--out", str(tmp_path / "o.npz")]) == 2
    assert "cannot read scenario file" in capsys.readouterr().err
    bad = tmp_path / "bad.yaml"
    bad.write_text("humans: [unclosed")
    assert main(["simulate", str(bad), "--steps", "1", "--out", str(tmp_path / "o.npz")]) == 2
    assert "not valid YAML" in capsys.readouterr().err


def test_shipped_sarl_evaluates_without_training(tmp_path):
    assert main(["evaluate", "--policy", "sarl", "--episodes", "10", "--out", str(tmp_path), "-q"]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["episodes"] == 10 and summary["success_rate"] > 0.5


def test_learned_policy_without_a_model_or_with_a_bad_one_is_a_clear_error(tmp_path, capsys, monkeypatch):
    import crowdnav.policies

    # As in an install that ships no LM-SARL model.
    monkeypatch.setattr(crowdnav.policies, "pretrained_path", lambda name: tmp_path / f"{name}.pt")
    assert main(["evaluate", "--policy", "lm_sarl", "--episodes", "2"]) == 2
    assert "crowdnav train --policy lm_sarl" in capsys.readouterr().err
    monkeypatch.undo()
    junk = tmp_path / "junk.pt"
    junk.write_bytes(b"not a model")
    assert main(["evaluate", "--policy", "sarl", "--model", str(junk), "--episodes", "2"]) == 2
    assert "is not a crowdnav model" in capsys.readouterr().err


@pytest.mark.slow
def test_train_cli_writes_a_run_and_refuses_to_overwrite_it(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["train", "--policy", "lstm_rl", "--preset", "smoke", "--out", str(out), "-q"]) == 0
    assert {"model.pt", "checkpoint.pt", "metrics.csv", "train_config.yaml"} <= {p.name for p in out.iterdir()}
    assert main(["evaluate", "--policy", "lstm_rl", "--model", str(out), "--episodes", "3", "-q"]) == 0
    capsys.readouterr()
    assert main(["train", "--policy", "lstm_rl", "--preset", "smoke", "--out", str(out), "-q"]) == 2
    assert "--resume" in capsys.readouterr().err
    assert main(["train", "--policy", "sarl", "--set", "rl_episodes=-5", "--out", str(tmp_path / "x")]) == 2
    assert "rl_episodes" in capsys.readouterr().err


def test_train_logs_to_tensorboard_when_asked(tmp_path):
    pytest.importorskip("tensorboard")
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    out = tmp_path / "run"
    assert main(["train", "--policy", "cadrl", "--preset", "smoke", "--out", str(out), "--tensorboard", "-q"]) == 0
    events = EventAccumulator(str(out / "tensorboard"))
    events.Reload()
    rows = (out / "metrics.csv").read_text().splitlines()[1:]
    assert len(events.Scalars("rl/val_success")) == sum(row.startswith("rl,") for row in rows)


@pytest.mark.slow
def test_render_annotates_with_the_planners_attention_and_action_values(tmp_path):
    assert main(["evaluate", "--policy", "sarl", "--episodes", "1", "--out", str(tmp_path), "-q"]) == 0
    assert main(["render", str(tmp_path), "--episode", "100", "--policy", "sarl", "--format", "gif",
                 "--out", str(tmp_path / "annotated")]) == 0
    assert (tmp_path / "annotated.gif").stat().st_size > 1000


def test_planner_annotations_cover_every_step():
    from crowdnav.envs.rollout import run_episodes
    from crowdnav.evaluation.annotate import annotate
    from crowdnav.policies import load_planner
    from crowdnav.presets import load_preset

    config = load_preset("crowdnav")
    planner = load_planner("sarl", config)
    record = run_episodes(config, lambda: planner, [100], progress=False)[0]
    notes = annotate(record, planner)
    assert notes.action_scores.shape == (record.steps, 81)
    np.testing.assert_allclose(notes.attention.sum(axis=1), 1.0, rtol=1e-5)
    # Every recorded action is the one the planner scored best.
    np.testing.assert_allclose(notes.actions[notes.action_scores.argmax(axis=1)], record.robot_velocity[1:])


def test_evaluate_mixed_with_ten_humans_plays_ten(tmp_path):
    from crowdnav.cli.main import main
    from crowdnav.sim.record import load_record

    assert main(["evaluate", "--preset", "mixed", "--humans", "10", "--episodes", "30", "--out", str(tmp_path), "-q"]) == 0
    counts = [load_record(p).human_radius.shape[0] for p in (tmp_path / "episodes").glob("*.npz")]
    assert len(counts) == 30 and max(counts) == 10


def test_train_and_evaluate_ppo_group_from_the_command_line(tmp_path):
    import json

    from crowdnav.cli.main import main

    run = tmp_path / "run"
    assert main(["train", "--policy", "ppo_group", "--preset", "smoke", "--out", str(run), "-q"]) == 0
    assert {"model.pt", "checkpoint.pt", "checkpoint.json", "metrics.csv", "train_config.yaml"} <= {
        p.name for p in run.iterdir()}
    assert main(["train", "--policy", "ppo_group", "--preset", "smoke", "--out", str(run), "-q"]) == 2  # no --resume
    out = tmp_path / "eval"
    assert main(["evaluate", "--policy", "ppo_group", "--model", str(run), "--preset", "group_strict",
                 "--episodes", "10", "--out", str(out), "-q"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["episodes"] == 10 and 0.0 <= summary["intrusion_rate"] <= 1.0
    assert "intrusions" in (out / "episodes.csv").read_text().splitlines()[0]


def test_evaluate_into_an_earlier_run_keeps_no_stale_records(tmp_path):
    from crowdnav.cli.main import main

    assert main(["evaluate", "--episodes", "5", "--out", str(tmp_path), "-q"]) == 0
    assert main(["evaluate", "--policy", "linear", "--episodes", "2", "--out", str(tmp_path), "-q"]) == 2  # taken
    assert main(["evaluate", "--policy", "linear", "--episodes", "2", "--out", str(tmp_path), "-q",
                 "--overwrite"]) == 0
    assert sorted(p.name for p in (tmp_path / "episodes").iterdir()) == ["episode_100.npz", "episode_101.npz"]


def test_version_and_python_dash_m():
    import crowdnav

    proc = subprocess.run([sys.executable, "-m", "crowdnav", "--version"], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.strip() == f"crowdnav {crowdnav.__version__}"


def test_a_first_run_says_that_it_compiles_once_and_a_later_run_does_not(tmp_path):
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache")}  # a machine that never ran crowdnav
    env.pop("NUMBA_CACHE_DIR", None)
    command = [sys.executable, "-m", "crowdnav", "evaluate", "--policy", "linear", "--episodes", "1", "-q"]
    first, second = (subprocess.run(command, capture_output=True, text=True, env=env, timeout=300) for _ in range(2))
    assert first.returncode == second.returncode == 0, first.stderr
    assert "compiling its numba kernels for this machine, once" in first.stderr
    assert "compiling" not in second.stderr
    assert first.stdout.splitlines()[-1].split() == second.stdout.splitlines()[-1].split() == ["episodes", "1"]


def test_warmup_compiles_every_preset_and_policy_pair_and_marks_the_machine(tmp_path, monkeypatch):
    from crowdnav.evaluation import warmup

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setattr(warmup.numba.config, "CACHE_DIR", "")
    played = []
    monkeypatch.setattr(warmup, "run_episodes", lambda config, make, seeds, **kw: played.append(config) or [])
    assert not warmup.kernels_compiled()
    assert main(["warmup", "-q"]) == 0
    assert warmup.kernels_compiled() and warmup.stamp_path().parent == tmp_path / "crowdnav"
    assert len(played) == len(warmup.warmup_tasks())
    assert {c.human_model.type for c in played} >= {"orca", "social_force"}
    assert "corridor" in {c.scenario.type for c in played}  # walls


@pytest.mark.parametrize("argv, message", [
    (["--safety-space", "-1"], "--safety-space must be non-negative"),
    (["--policy", "sarl", "--safety-space", "0.15"], "--safety-space applies to the orca policy only"),
    (["--policy", "orca", "--model", "x.pt"], "--model applies to learned policies only"),
    (["--policy", "linear", "--lookahead", "simulator"], "--lookahead applies to the value-network planners"),
])
def test_options_that_do_not_apply_are_refused(capsys, argv, message):
    from crowdnav.cli.main import main

    assert main(["evaluate", "--episodes", "1", "-q", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_unusable_output_places_fail_before_any_work(tmp_path, capsys):
    from crowdnav.cli.main import main

    a_file = tmp_path / "file"
    a_file.write_text("x")
    assert main(["evaluate", "--out", str(a_file), "-q"]) == 2
    assert "is a file" in capsys.readouterr().err
    scenario = tmp_path / "s.yaml"
    scenario.write_text("humans: [{position: [0, 0], goal: [1, 1]}]\n")
    assert main(["simulate", str(scenario), "--steps", "2", "--out", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err


@pytest.mark.parametrize("content, message", [
    ("humans: [{position: [.nan, 0], goal: [1, 1]}]\n", "humans.0.position"),
    ("humans: [{position: [0, 0], goal: [.inf, 1]}]\n", "humans.0.goal"),
    ("obstacles: [[0, 0, .nan, 1]]\n", "obstacles.0"),
])
def test_scenario_files_with_nan_or_inf_are_refused(tmp_path, capsys, content, message):
    from crowdnav.cli.main import main

    path = tmp_path / "bad.yaml"
    path.write_text(content)
    assert main(["simulate", str(path), "--steps", "2", "--out", str(tmp_path / "o.npz")]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_a_binary_scenario_file_is_refused(tmp_path, capsys):
    from crowdnav.cli.main import main

    path = tmp_path / "bad.yaml"
    path.write_bytes(bytes(range(256)))
    assert main(["simulate", str(path), "--steps", "2", "--out", str(tmp_path / "o.npz")]) == 2
    assert "is not a text file" in capsys.readouterr().err


def test_an_evaluation_without_humans_reports_strict_json(tmp_path):
    import json

    from crowdnav.cli.main import main

    assert main(["evaluate", "--policy", "sarl", "--humans", "0", "--episodes", "5", "--out", str(tmp_path), "-q"]) == 0
    text = (tmp_path / "summary.json").read_text()
    assert "Infinity" not in text and "NaN" not in text
    summary = json.loads(text)
    assert summary["min_gap"] is None and summary["discounted_return"] is not None  # no humans: no gap
    rewards = np.concatenate([np.load(p)["reward"] for p in (tmp_path / "episodes").glob("*.npz")])
    assert np.isfinite(rewards).all()


def test_agents_starting_at_one_point_are_refused(tmp_path, capsys):
    from crowdnav.cli.main import main

    path = tmp_path / "bad.yaml"
    path.write_text("humans: [{position: [0, 0], goal: [0, 0]}, {position: [0, 0], goal: [1, 0]}]\n")
    assert main(["simulate", str(path), "--steps", "1", "--out", str(tmp_path / "o.npz")]) == 2
    assert "humans.1.position: starts at the same point as humans.0" in capsys.readouterr().err


def test_render_refuses_a_directory_as_output_before_drawing(tmp_path, capsys):
    from crowdnav.cli.main import main

    assert main(["evaluate", "--episodes", "1", "--out", str(tmp_path / "run"), "-q"]) == 0
    assert main(["render", str(tmp_path / "run"), "--episode", "100", "--out", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err
