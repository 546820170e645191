"""`crowdnav view` and `crowdnav report` without a browser: inputs, errors, what is written."""

from __future__ import annotations

import base64
import json
import re
import shutil
from importlib import resources

import numpy as np
import pytest

from crowdnav.cli.main import main
from crowdnav.evaluation.runs import load_evaluation
from crowdnav.sim.record import load_record, save_record
from crowdnav.viz.viewer import encode_episode

pytestmark = pytest.mark.xdist_group("test_reports")  # one worker builds the module's fixtures once


@pytest.fixture(scope="module")
def orca_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("eval") / "orca"
    assert main(["evaluate", "--policy", "orca", "--episodes", "6", "--out", str(out), "--quiet"]) == 0
    return out


def test_records_keep_decisions_and_older_records_still_load(orca_run, tmp_path):
    record = load_record(next((orca_run / "episodes").glob("*.npz")))
    assert record.attention is None and record.value is None  # ORCA reports no decisions
    with_decisions = record.__class__(**{**record.__dict__, "attention": np.full((record.steps, 5), 0.2),
                                         "value": np.arange(record.steps, dtype=float)})
    save_record(with_decisions, tmp_path / "r.npz")
    back = load_record(tmp_path / "r.npz")
    np.testing.assert_array_equal(back.attention, with_decisions.attention)
    np.testing.assert_array_equal(back.value, with_decisions.value)


def test_viewer_embeds_positions_to_the_centimetre(orca_run):
    run = load_evaluation(orca_run)
    record = next(run.records())
    encoded = encode_episode(run.episodes[0], record)
    positions = np.frombuffer(base64.b64decode(encoded["positions"]), dtype="<i2").reshape(record.steps + 1, -1, 2)
    np.testing.assert_allclose(positions[:, 0] / 100, record.robot_position, atol=0.005)
    np.testing.assert_allclose(positions[:, 1:] / 100, record.human_position, atol=0.005)
    far = record.__class__(**{**record.__dict__, "robot_position": record.robot_position + 400.0})
    with pytest.raises(ValueError, match="leaves the viewer"):
        encode_episode(run.episodes[0], far)


def test_view_writes_one_file_with_every_episode_and_no_network_reference(orca_run, tmp_path, capsys):
    out = tmp_path / "v.html"
    assert main(["view", str(orca_run), "--out", str(out)]) == 0
    html = out.read_text()
    data = json.loads(re.search(r'<script type="application/json" id="crowdnav-data">(.*?)</script>', html, re.S)[1])
    assert [e["metrics"]["seed"] for e in data["episodes"]] == [r["seed"] for r in load_evaluation(orca_run).episodes]
    assert not re.search(r"(src|href)=\"https?:", html) and "fetch(" not in html
    assert resources.files("crowdnav.viz").joinpath("viewer.html").is_file()  # shipped as package data


def test_view_and_report_refuse_what_is_not_a_run(orca_run, tmp_path, capsys):
    assert main(["view", str(tmp_path)]) == 2
    assert "holds no evaluation run" in capsys.readouterr().err
    broken = tmp_path / "broken"
    shutil.copytree(orca_run, broken)
    victim = sorted((broken / "episodes").glob("*.npz"))[0]
    victim.unlink()
    assert main(["view", str(broken)]) == 2
    assert "1 episode records are missing" in capsys.readouterr().err
    assert main(["report", str(tmp_path / "nothing"), "--out", str(tmp_path / "r")]) == 2
    assert "is not a run directory" in capsys.readouterr().err
    assert not (tmp_path / "r" / "report.html").exists()


def test_report_plots_a_training_log_and_keeps_an_existing_report(orca_run, tmp_path, capsys):
    training = tmp_path / "ppo_group"
    training.mkdir()
    shutil.copy(resources.files("crowdnav.policies") / "pretrained" / "ppo_group.metrics.csv", training / "metrics.csv")
    out = tmp_path / "report"
    assert main(["report", str(orca_run), str(training), "--out", str(out)]) == 0
    markdown = (out / "report.md").read_text()
    assert "![learning_curves](figures/learning_curves.png)" in markdown
    assert (out / "figures" / "learning_curves.png").stat().st_size > 0
    assert "[orca: replay its 6 episodes](viewers/00_orca.html)" in markdown and (out / "viewers" / "00_orca.html").is_file()
    assert main(["report", str(orca_run), "--out", str(out)]) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert main(["report", str(training), "--out", str(out), "--overwrite"]) == 0
    assert not list((out / "viewers").glob("*.html"))  # the earlier report's viewer is gone with it
