"""The ceiling's saved labels serve a restarted run of the same config only."""

from __future__ import annotations

import logging

import numpy as np

from crowdnav.training import imitation
from crowdnav.training.imitation import DEMONSTRATIONS_FILE, ImitationConfig, load_or_collect


def test_saved_labels_are_reused_by_the_same_config_and_collected_again_for_another(tmp_path, monkeypatch, caplog):
    collected = []

    def collect(venv, steps, *args, **kwargs):
        collected.append(steps)
        return {"target": np.full((steps, 3), len(collected), dtype=np.float32)}

    monkeypatch.setattr(imitation, "collect_demonstrations", collect)
    config = ImitationConfig(steps=4)
    first = load_or_collect(tmp_path, 0, None, config, 0.99, 0, None, labels_for="run A", progress=False)
    again = load_or_collect(tmp_path, 0, None, config, 0.99, 0, None, labels_for="run A", progress=False)
    assert len(collected) == 1 and set(again) == {"target"}
    np.testing.assert_array_equal(again["target"], first["target"])
    with caplog.at_level(logging.WARNING):
        other = load_or_collect(tmp_path, 0, None, config, 0.99, 0, None, labels_for="run B", progress=False)
    assert len(collected) == 2 and other["target"][0, 0] == 2 and "another config" in caplog.text
    # A file without the record (or one cut short) is collected again too.
    np.savez(tmp_path / DEMONSTRATIONS_FILE.format(round=1), target=np.zeros((4, 3), np.float32))
    load_or_collect(tmp_path, 1, None, config, 0.99, 0, None, labels_for="run B", progress=False)
    load_or_collect(tmp_path, 0, None, ImitationConfig(steps=8), 0.99, 0, None, labels_for="run B", progress=False)
    assert collected == [4, 4, 4, 8]


def test_labels_depend_on_what_acts_before_ppo_only():
    from crowdnav.training.ppo import labels_key, load_ppo_config

    imitation = {"imitation": {"steps": 256}}
    base = labels_key(load_ppo_config("smoke", "ppo_group", imitation))
    assert labels_key(load_ppo_config("smoke", "ppo_group", {**imitation, "batch_size": 128, "n_epochs": 3,
                                                             "learning_rate": 1e-5, "total_steps": 4096})) == base
    for changed in ({"seed": 1}, {"imitation": {"steps": 256, "temperature": 0.5}}, {"net_arch": [32, 32]},
                    {"env_preset": "group_relaxed"}):
        assert labels_key(load_ppo_config("smoke", "ppo_group", {**imitation, **changed})) != base
