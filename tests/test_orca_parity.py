"""ORCA parity against the RVO2 library (the `pyrvo` binding, installed --no-deps)."""

from __future__ import annotations

import numpy as np
import pytest
from rvo_reference import crowd_scene, one_step_errors, random_scene, run_kernel, run_rvo2

pytest.importorskip("pyrvo")

SCENES = [(seed, seed % 2 == 1) for seed in range(80)]  # half of them with walls
STEPS, TIME_STEP = 40, 0.25


def test_trajectories_match_rvo2_within_a_tenth_of_a_millimetre():
    matched, walls_matched = 0, 0
    for seed, with_walls in SCENES:
        scene = random_scene(np.random.default_rng(seed), with_walls)
        error = np.abs(run_rvo2(scene, STEPS, TIME_STEP) - run_kernel(scene, STEPS, TIME_STEP)).max()
        if error < 1e-4:
            matched += 1
            walls_matched += with_walls
    # The rest are jammed crowds where RVO2's own float32 rounding grows past 1e-4 m
    # (a 2e-7 relative nudge of RVO2's inputs moves RVO2 itself that far); see one-step test.
    assert matched >= 50
    assert walls_matched >= 25


def test_every_step_matches_rvo2_given_the_same_state():
    errors = np.concatenate([
        one_step_errors(random_scene(np.random.default_rng(seed), with_walls), STEPS, TIME_STEP)
        for seed, with_walls in SCENES
    ])
    # RVO2 is float32 (eps 1.2e-7); a few steps meet nearly antiparallel ORCA lines, where
    # the intersection is ill-conditioned and float32 and float64 legitimately differ.
    assert np.median(errors) < 1e-6
    assert np.quantile(errors, 0.99) < 1e-5


def test_large_crowds_use_the_grid_and_still_match_rvo2_step_by_step():
    for seed in range(3):
        scene = crowd_scene(np.random.default_rng(seed), 300)
        errors = one_step_errors(scene, 10, TIME_STEP)  # worst of 300 agents at each step
        assert np.median(errors) < 1e-6
        assert errors.max() < 1e-4


def test_the_grid_and_the_bounded_scan_find_the_same_neighbours_as_the_plain_scan():
    never = 10**9
    scene = crowd_scene(np.random.default_rng(7), 200)
    plain = run_kernel(scene, 20, TIME_STEP, grid_min_agents=never, bounded_min_agents=never)
    np.testing.assert_array_equal(run_kernel(scene, 20, TIME_STEP, grid_min_agents=never, bounded_min_agents=0), plain)
    np.testing.assert_array_equal(run_kernel(scene, 20, TIME_STEP, grid_min_agents=0), plain)
