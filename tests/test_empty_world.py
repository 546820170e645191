"""With nobody around, every shipped learned policy walks to its goal (their networks never met an
empty world: where nobody is observed they go straight there), and with humans present nothing
changes (the golden test of the shipped models holds that)."""

from __future__ import annotations

import json

import pytest

from crowdnav.cli.main import main

LEARNED = ["cadrl", "lstm_rl", "sarl", "lm_sarl", "ppo", "ppo_group"]


@pytest.mark.parametrize("policy", LEARNED)
def test_every_shipped_learned_policy_reaches_its_goal_in_an_empty_world(policy, tmp_path):
    setting = ["--preset", "group_strict", "--set", "scenario.num_groups=0"] if policy.startswith("ppo") else []
    assert main(["evaluate", "--policy", policy, *setting, "--humans", "0", "--episodes", "20", "-q",
                 "--out", str(tmp_path)]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["success_rate"] >= 0.95 and summary["freezing_rate"] == 0.0
