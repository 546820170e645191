"""Where training runs and how its rate falls: `--device auto` falls back to the CPU where torch
sees no GPU, `cuda` without one is a clear error, and PPO's learning rate falls linearly."""

from __future__ import annotations

import pytest
import torch

from crowdnav.cli.main import main
from crowdnav.training.device import resolve_device
from crowdnav.training.ppo import learning_rate, load_ppo_config


def test_auto_takes_a_gpu_only_where_torch_sees_one(monkeypatch):
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    assert resolve_device("auto") == "cpu" and resolve_device("cpu") == "cpu"
    with pytest.raises(ValueError, match="torch sees no GPU"):
        resolve_device("cuda")
    with pytest.raises(ValueError, match="unknown device 'tpu'"):
        resolve_device("tpu")
    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)
    assert resolve_device("auto") == "cuda"


def test_train_refuses_a_missing_gpu_before_it_starts(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    assert main(["train", "--policy", "ppo_group", "--preset", "smoke", "--device", "cuda", "--out",
                 str(tmp_path / "run"), "-q"]) == 2
    assert "torch sees no GPU" in capsys.readouterr().err and not (tmp_path / "run").exists()
    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)
    assert main(["train", "--policy", "sarl", "--preset", "smoke", "--device", "cuda", "--out",
                 str(tmp_path / "sarl"), "-q"]) == 2
    assert "trains on the CPU" in capsys.readouterr().err


def test_the_learning_rate_falls_linearly_to_its_final_value():
    constant = load_ppo_config("smoke", "ppo_group")
    assert learning_rate(constant) == constant.learning_rate
    falling = learning_rate(load_ppo_config("density", "ppo_group"))
    assert falling(1.0) == pytest.approx(3e-4) and falling(0.0) == pytest.approx(3e-5)
    assert falling(0.5) == pytest.approx((3e-4 + 3e-5) / 2)
