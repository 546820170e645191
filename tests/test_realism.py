"""The human-model realism protocol on recordings built by hand, where the truth is known."""

from __future__ import annotations

import numpy as np
import pytest

from crowdnav.evaluation.realism import OBSERVED, PREDICTED, realism, windows

FRAMES = OBSERVED + PREDICTED


def walkers(paths: list[np.ndarray]) -> np.ndarray:
    """A recording (K, P, 2) of people each on a path (K, 2)."""
    return np.stack(paths, axis=1)


def straight(start, velocity, frames=FRAMES):
    return np.asarray(start, float) + np.asarray(velocity, float) * 0.4 * np.arange(frames)[:, None]


@pytest.mark.parametrize("predictor", ["constant_velocity", "linear", "orca", "social_force"])
def test_people_walking_straight_and_apart_are_predicted_where_they_go(predictor):
    recording = walkers([straight([0, 0], [1.2, 0]), straight([0, 20], [0, -0.8])])
    result = realism(predictor, recording)
    assert result.people == 2 and result.false_contacts == 0
    assert result.ade < 0.01 and result.fde < 0.01


def test_a_head_on_pair_that_swerved_is_a_false_contact_for_constant_velocity_not_for_orca():
    # Two people walk at each other 0.1 m off one line; in truth both swerve 0.5 m aside to pass.
    swerve = np.concatenate([np.zeros(OBSERVED), np.minimum(np.arange(1, PREDICTED + 1) * 0.2, 0.5)])
    a = straight([-4.0, -0.05], [1.0, 0.0])
    b = straight([4.0, 0.05], [-1.0, 0.0])
    a[:, 1] -= swerve
    b[:, 1] += swerve
    recording = walkers([a, b])
    assert realism("constant_velocity", recording).false_contacts == 1.0  # both meet where they did not
    orca = realism("orca", recording)
    assert orca.false_contacts == 0.0  # ORCA's walkers avoid each other
    assert orca.ade < realism("constant_velocity", recording).ade + 0.5


def test_windows_score_only_people_seen_in_all_twenty_frames():
    late = np.full((FRAMES + 2, 2), np.nan)
    late[3:] = straight([0, 5], [1, 0], FRAMES - 1)
    recording = walkers([straight([0, 0], [1, 0], FRAMES + 2), late])
    samples = windows(recording)
    assert [k0 for k0, _, _ in samples] == [0, 1, 2]
    assert all(scored.tolist() == [0] for _, scored, _ in samples[:2])  # the late one is not in frames 0-19
    assert samples[2][1].tolist() == [0] and samples[2][2].tolist() == [0, 1]  # ... but walks in window 2
    with pytest.raises(ValueError, match="no window"):
        realism("linear", recording[:10])
    with pytest.raises(ValueError, match="unknown predictor"):
        realism("magic", recording)


def test_predict_writes_each_test_sets_figures(tmp_path, capsys):
    import json

    from crowdnav.cli.main import main
    from crowdnav.evaluation.realism import TEST_SETS

    for files in TEST_SETS.values():  # people walking straight, 0.4 s apart, in the split files' format
        for name in files:
            rows = [f"{10 * k}\t{p}\t{0.5 * k + p}\t{3.0 * p}" for k in range(FRAMES + 3) for p in (1, 2)]
            (tmp_path / f"{name}.txt").write_text("\n".join(rows) + "\n")
    out = tmp_path / "cv.json"
    assert main(["predict", "--data", str(tmp_path), "--out", str(out)]) == 0
    report = json.loads(out.read_text())
    assert set(report["scenes"]) == {"eth", "hotel", "univ", "zara1", "zara2"}
    for name, scene in report["scenes"].items():  # 4 windows of 20 in 23 frames, per recording
        assert scene["windows"] == 4 * len(TEST_SETS[name]) and scene["ade"] < 1e-9 and scene["fde"] < 1e-9
    assert report["scenes"]["univ"]["people"] == 2 * report["scenes"]["eth"]["people"]  # two recordings pooled
    assert main(["predict", "--predictor", "magic", "--data", str(tmp_path)]) == 2
    assert "unknown predictor 'magic'" in capsys.readouterr().err
    (tmp_path / "biwi_eth.txt").write_text("0\t1\tx\t2\n")
    assert main(["predict", "--data", str(tmp_path)]) == 2
    assert "biwi_eth.txt:1: not a number" in capsys.readouterr().err


def test_predict_scores_a_lookahead_predictor_on_a_presets_test_episodes(tmp_path, capsys):
    import json

    from crowdnav.cli.main import main

    reports = {}
    for predictor in ("constant_velocity", "learned"):
        out = tmp_path / f"{predictor}.json"
        assert main(["predict", "--predictor", predictor, "--preset", "group_relaxed", "--episodes", "20",
                     "--out", str(out)]) == 0
        reports[predictor] = json.loads(out.read_text())
    cv, learned = (reports[p]["scenes"]["group_relaxed"] for p in ("constant_velocity", "learned"))
    assert cv["windows"] == learned["windows"] > 0 and reports["learned"]["step_seconds"] == 0.25
    assert learned["ade"] < 0.8 * cv["ade"]  # the shipped predictor was trained on such humans
    assert main(["predict", "--predictor", "simulator", "--preset", "group_relaxed", "--episodes", "2"]) == 2
    assert "reads the simulator's next step" in capsys.readouterr().err
    assert main(["predict", "--preset", "crowdnav", "--data", str(tmp_path)]) == 2
    assert "one of them" in capsys.readouterr().err
