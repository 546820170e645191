"""Configs and presets: overrides work, bad values name the field and what it accepts."""

from __future__ import annotations

import pytest

from crowdnav.presets import ConfigError, load_preset, parse_override, preset_names
from crowdnav.sim.scenarios import make_scenario


def test_every_preset_loads():
    assert {"crowdnav", "square_crossing", "mixed", "group_crossing", "corridor"} <= set(preset_names())
    for name in preset_names():
        load_preset(name)


def test_crowdnav_preset_is_the_papers_setting():
    c = load_preset("crowdnav")
    assert (c.time_step, c.time_limit, c.scenario.num_humans, c.robot.visible) == (0.25, 24.0, 5, False)
    assert c.human_model.type == "orca" and c.human_model.radius_margin == 0.01


def test_overrides_apply_dotted_keys():
    c = load_preset("crowdnav", dict([parse_override("scenario.num_humans=10"), parse_override("robot.visible=true")]))
    assert c.scenario.num_humans == 10 and c.robot.visible is True


def test_unknown_key_names_the_field():
    with pytest.raises(ConfigError, match=r"scenario: 'num_human' is not a field of the scenario 'circle_crossing' "
                                          r"\(its fields: circle_radius, human_radius, .*num_humans"):
        load_preset("crowdnav", {"scenario.num_human": 3})
    with pytest.raises(ConfigError, match=r"'num_groups' is not a field of the scenario 'circle_crossing'"):
        load_preset("crowdnav", {"scenario.num_groups": 3})  # a field of another scenario


def test_an_old_key_names_its_new_place():
    with pytest.raises(ConfigError, match=r"scenario: a scenario is named by 'type' now, not 'name'.*scenario.type"):
        load_preset("crowdnav", {"scenario.name": "corridor"})


def test_a_section_given_another_type_keeps_the_fields_the_new_type_has():
    c = load_preset("group_strict", {"scenario.type": "circle_crossing"})
    assert (c.scenario.type, c.scenario.num_humans, c.scenario.circle_radius) == ("circle_crossing", 10, 5.0)
    assert not hasattr(c.scenario, "num_groups")
    c = load_preset("group_strict", {"scenario.type": "corridor", "scenario.corridor_width": 5.0})
    assert (c.scenario.num_humans, c.scenario.corridor_width, c.scenario.corridor_length) == (10, 5.0, 14.0)
    assert load_preset("group_strict", {"human_model": "linear"}).human_model.type == "linear"  # a name alone
    assert load_preset("crowdnav", {"robot.kinematics": "unicycle"}).robot.kinematics.type == "unicycle"
    same = load_preset("group_strict", {"scenario.type": "group_crossing"})
    assert same == load_preset("group_strict")  # the same type: nothing dropped


def test_bad_value_names_the_field_and_allowed_values():
    with pytest.raises(ConfigError, match=r"scenario: unknown scenario 'zigzag'; choose one of \[.*'circle_crossing'"):
        load_preset("crowdnav", {"scenario.type": "zigzag"})
    with pytest.raises(ConfigError, match=r"time_step: Input should be greater than 0"):
        load_preset("crowdnav", {"time_step": -1})
    with pytest.raises(ConfigError, match=r"human_model: .*unknown human model 'boids'; choose one of \[.*'linear', 'orca',.*'social_force', 'static'\]"):
        load_preset("crowdnav", {"human_model": {"type": "boids"}})


def test_unknown_preset_and_malformed_override():
    with pytest.raises(ConfigError, match="unknown preset 'nope'"):
        load_preset("nope")
    with pytest.raises(ConfigError, match="key=value"):
        parse_override("scenario.num_humans")


def test_too_many_groups_for_the_crowd_is_a_clear_error():
    c = load_preset("group_crossing", {"scenario.num_humans": 3, "scenario.num_groups": 2})
    with pytest.raises(ValueError, match="too few"):
        make_scenario(c.scenario, c.robot)


def test_mixed_scenario_scales_crowdnavs_counts_to_num_humans():
    import numpy as np

    from crowdnav.sim.scenarios.mixed import DYNAMIC_COUNTS, STATIC_COUNTS

    five, ten = (make_scenario(load_preset("mixed", {"scenario.num_humans": n}).scenario,
                               load_preset("mixed").robot) for n in (5, 10))
    assert (five.max_humans, ten.max_humans) == (5, 10)
    counts5 = [five.sample(np.random.default_rng(s)).num_humans for s in range(300)]
    counts10 = [ten.sample(np.random.default_rng(s)).num_humans for s in range(300)]
    assert set(counts5) <= set(STATIC_COUNTS) | set(DYNAMIC_COUNTS)
    # Same draws, twice the crowd: each episode of 10 holds twice the humans of its episode of 5.
    assert counts10 == [2 * c for c in counts5] and max(counts10) == 10


def test_a_time_step_longer_than_the_time_limit_is_refused():
    with pytest.raises(ConfigError, match=r"time_step=100.0 s is longer than time_limit=24.0 s"):
        load_preset("crowdnav", {"time_step": 100})
    assert load_preset("crowdnav", {"time_step": 24.0}).time_step == 24.0
