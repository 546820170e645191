"""Shaped rewards against hand computations, and strict against relaxed group intrusion."""

from __future__ import annotations

import numpy as np
import pytest

from crowdnav.envs.rollout import run_episodes
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset
from crowdnav.sim.metrics import episode_metrics
from crowdnav.sim.outcome import COLLISION, RUNNING, SUCCESS
from crowdnav.sim.rewards import ProgressReward, ProgressRewardConfig, SmoothAvoidReward, SmoothAvoidRewardConfig
from crowdnav.sim.step_context import step_context
from crowdnav.sim.termination import INTRUSION, GroupTermination


def context(robot, velocity, humans, groups, goal=(0.0, 10.0), dt=0.25, time_limit=None):
    humans = np.array(humans, float)
    n = len(humans)
    return step_context(dt, np.array([robot], float), np.array([velocity], float), np.array([0.3]),
                        np.array([goal], float), humans[None], np.zeros((1, n, 2)), np.full((1, n), 0.3),
                        np.ones((1, n), bool), np.array([groups]), np.array([0.25]), time_limit)


def test_progress_reward_terms_by_hand():
    # Robot at the origin steps 0.25 m toward its goal; a pair (group 0) to the side, a lone walker close by.
    ctx = context((0, 0), (0, 1), [(3.0, 0.0), (3.0, 1.0), (0.0, 0.85)], [0, 0, -1])
    config = ProgressRewardConfig(c_prog=2.0, c_disc=3.0, c_group=7.0)
    total, terms = ProgressReward(config)(ctx, np.array([RUNNING]))
    lone_gap = 0.0  # the robot ends at y = 0.25, the walker stands at 0.85: 0.6 apart, minus both radii
    assert terms["progress"][0] == pytest.approx(2.0 * 0.25)
    assert terms["discomfort"][0] == pytest.approx(-3.0 * (0.2 - lone_gap))
    assert terms["goal"][0] == 0.0 and terms["collision"][0] == 0.0 and terms["group"][0] == 0.0
    assert terms["time"][0] == 0.0  # no cost of time by default
    assert total[0] == pytest.approx(sum(t[0] for t in terms.values()))
    _, terms = ProgressReward(config)(ctx, np.array([SUCCESS]))
    assert terms["goal"][0] == config.c_goal
    timed = ProgressRewardConfig(c_prog=2.0, c_disc=3.0, c_group=7.0, c_time=0.4)
    timed_total, terms = ProgressReward(timed)(ctx, np.array([RUNNING]))
    assert terms["time"][0] == pytest.approx(-0.4 * 0.25)  # per second, a step of 0.25 s
    assert timed_total[0] == pytest.approx(total[0] - 0.1)


def test_cost_of_a_time_limit_is_paid_in_proportion_to_each_rows_limit():
    # Two rows, the same step, limits of 30 s and 70 s (and a third without a clock).
    rows = [context((0, 0), (0, 1), [(3.0, 0.0)], [-1], time_limit=np.array([t])) for t in (30.0, 70.0, np.inf)]
    config = ProgressRewardConfig(c_time=0.1, c_time_limit=6.0)
    costs = [ProgressReward(config)(ctx, np.array([RUNNING]))[1]["time"][0] for ctx in rows]
    assert costs[0] == pytest.approx(-(0.1 * 0.25 + 6.0 * 0.25 / 30.0))
    assert costs[1] == pytest.approx(-(0.1 * 0.25 + 6.0 * 0.25 / 70.0))
    assert costs[2] == pytest.approx(-0.1 * 0.25)  # no limit: no share of one
    lookahead = context((0, 0), (0, 1), [(3.0, 0.0)], [-1])  # a planner's lookahead has no clock
    assert ProgressReward(config)(lookahead, np.array([RUNNING]))[1]["time"][0] == pytest.approx(-0.1 * 0.25)
    # A whole limit of waiting costs c_time_limit at any crowd size.
    assert sum(-ProgressReward(ProgressRewardConfig(c_time_limit=6.0))(rows[1], np.array([RUNNING]))[1]["time"][0]
               for _ in range(int(70.0 / 0.25))) == pytest.approx(6.0)


def test_smooth_avoid_sums_over_every_human_and_penalises_group_space():
    # The robot ends inside the pair's capsule: one group intruded.
    ctx = context((0.0, 0.5), (0, 0), [(-1.0, 0.5), (1.0, 0.5), (0.0, 5.0)], [4, 4, -1])
    config = SmoothAvoidRewardConfig(c_avoid=0.1, c_group=2.0)
    total, terms = SmoothAvoidReward(config)(ctx, np.array([RUNNING]))
    gaps = np.array([1.0 - 0.6, 1.0 - 0.6, 4.5 - 0.6])
    assert terms["avoid"][0] == pytest.approx(-0.1 * (0.2 - gaps).sum())
    assert terms["group"][0] == -2.0
    assert terms["progress"][0] == 0.0
    assert total[0] == pytest.approx(terms["avoid"][0] - 2.0)
    # Bounded: the humans 0.4 m and 3.9 m away add nothing (read as written they pay a bonus).
    assert terms["avoid"][0] > 0
    bounded = SmoothAvoidReward(SmoothAvoidRewardConfig(c_avoid=0.1, c_group=2.0, bounded=True))
    assert bounded(ctx, np.array([RUNNING]))[1]["avoid"][0] == 0.0
    close = context((0.0, 0.0), (0, 0), [(0.7, 0.0), (3.0, 0.0)], [-1, -1])  # gaps 0.1 and 2.4 m
    assert bounded(close, np.array([RUNNING]))[1]["avoid"][0] == pytest.approx(-0.1 * (0.2 - 0.1))


def test_strict_ends_on_intrusion_and_relaxed_does_not():
    ctx = context((0.0, 0.5), (0, 0), [(-1.0, 0.5), (1.0, 0.5)], [0, 0])
    assert GroupTermination(strict=True)(ctx)[0] == INTRUSION
    assert GroupTermination(strict=False)(ctx)[0] == RUNNING
    touching = context((0.0, 0.5), (0, 0), [(-0.59, 0.5), (1.0, 0.5)], [0, 0])  # a member's disc too
    assert GroupTermination(strict=True)(touching)[0] == COLLISION  # contact wins over intrusion


def test_strict_and_relaxed_presets_differ_only_in_intrusion():
    strict, relaxed = load_preset("group_strict"), load_preset("group_relaxed")
    assert strict.model_dump(exclude={"termination"}) == relaxed.model_dump(exclude={"termination"})
    seeds = range(100, 140)
    runs = {}
    for name, config in (("strict", strict), ("relaxed", relaxed)):
        records = run_episodes(config, lambda: make_policy("linear", config), seeds, progress=False)
        runs[name] = [(r, episode_metrics(r, config.gamma, config.discomfort_dist)) for r in records]
    for (rs, ms), (rr, mr) in zip(runs["strict"], runs["relaxed"]):
        if rs.outcome == "intrusion":
            assert ms.intrusions == 1 and ms.intrusion_steps == 1  # ended at the first step inside
            assert mr.intrusions >= 1  # the relaxed robot went on through the same group
            np.testing.assert_array_equal(rs.robot_position, rr.robot_position[: rs.steps + 1])
        else:
            assert rs.outcome == rr.outcome
    assert any(r.outcome == "intrusion" for r, _ in runs["strict"])
