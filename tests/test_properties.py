"""Property tests on random scenes for every human model."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from crowdnav.presets import load_preset
from crowdnav.sim.humans import SocialForceConfig
from crowdnav.sim.scenarios import SCENARIOS
from crowdnav.sim.simulator import CrowdSimulator

MODELS = {
    "orca": {"human_model": {"type": "orca"}},
    "social_force": {"human_model": {"type": "social_force"}},
    "linear": {"human_model": {"type": "linear"}},
    "static": {"human_model": {"type": "static"}},
}


@settings(max_examples=15, deadline=None)
@given(model=st.sampled_from(sorted(MODELS)), scenario=st.sampled_from(["circle_crossing", "square_crossing",
                                                                       "group_crossing", "corridor"]),
       humans=st.integers(4, 20), seed=st.integers(0, 10_000), randomize=st.booleans(), visible=st.booleans())
def test_random_scenes_stay_finite_and_within_speed_caps(model, scenario, humans, seed, randomize, visible):
    overrides = {k: v for k, v in MODELS[model].items()}
    overrides.update({"scenario.type": scenario, "scenario.num_humans": humans,
                      "scenario.randomize_attributes": randomize, "robot.visible": visible})
    fields = SCENARIOS.config_model(scenario).model_fields
    overrides.update({f"scenario.{k}": v for k, v in {"num_groups": 2, "circle_radius": 8.0}.items()  # room for 20
                      if k in fields})
    config = load_preset("crowdnav", overrides)
    sim = CrowdSimulator(config, num_envs=3)
    sim.reset([seed, seed + 1, seed + 2])
    rng = np.random.default_rng(seed)
    cap = SocialForceConfig().max_speed_factor if model == "social_force" else 1.0
    for _ in range(40):
        sim.step(rng.uniform(-1, 1, (3, 2)))
        s = sim.state
        assert np.isfinite(s.human_position).all() and np.isfinite(s.human_velocity).all()
        speed = np.linalg.norm(s.human_velocity, axis=-1)
        assert (speed <= cap * s.human_v_pref + 1e-9).all()


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_group_members_stay_together_in_open_space(seed):
    # Groups only, robot invisible and far away: nothing but the group forces and each other.
    config = load_preset("group_crossing", {"scenario.num_humans": 8, "scenario.num_groups": 3,
                                            "robot.visible": False})
    sim = CrowdSimulator(config, num_envs=1)
    sim.reset([seed])
    s = sim.state
    s.robot_position[:] = 1000.0
    groups = s.human_group[0]
    start_spread = {}
    for g in set(groups[groups >= 0].tolist()):
        members = s.human_position[0, groups == g]
        start_spread[g] = np.linalg.norm(members - members.mean(axis=0), axis=1).max()
    for _ in range(40):
        sim.step(np.zeros((1, 2)))
        for g, spread in start_spread.items():
            members = s.human_position[0, groups == g]
            # Members stay within a couple of metres of their centre, however the crossing goes.
            assert np.linalg.norm(members - members.mean(axis=0), axis=1).max() < spread + 1.5
