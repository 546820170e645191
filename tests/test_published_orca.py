"""Behaviour: the scripted ORCA robot reproduces the published ORCA row of Chen et al. 2019."""

from __future__ import annotations

import pytest

from crowdnav.envs.rollout import run_episodes
from crowdnav.evaluation.summary import summarize
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset
from crowdnav.sim.metrics import episode_metrics
from crowdnav.sim.splits import case_seed

# Table I, invisible robot, 5 humans, 500 test cases (reproduced with the original code).
PUBLISHED = {"success_rate": 0.43, "collision_rate": 0.57, "time_to_goal": 10.86}


def evaluate(visible: bool):
    config = load_preset("crowdnav", {"robot.visible": visible})
    seeds = [case_seed(config.splits, "test", k) for k in range(500)]
    records = run_episodes(config, lambda: make_policy("orca", config), seeds, progress=False)
    return summarize([episode_metrics(r, config.gamma, config.reward.discomfort_dist) for r in records])


@pytest.mark.slow
def test_orca_invisible_matches_the_paper():
    s = evaluate(visible=False)
    assert abs(s["success_rate"].value - PUBLISHED["success_rate"]) <= 0.05
    assert abs(s["collision_rate"].value - PUBLISHED["collision_rate"]) <= 0.05
    assert abs(s["time_to_goal"].value - PUBLISHED["time_to_goal"]) <= 0.5


@pytest.mark.slow
def test_orca_visible_succeeds_far_more_often():
    assert evaluate(visible=True)["success_rate"].value > PUBLISHED["success_rate"] + 0.3
