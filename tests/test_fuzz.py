"""Fuzzing the inputs a user types: scenario files and config overrides.

For every generated input the command either runs cleanly (exit 0, finite outputs, speeds within
their caps) or refuses with exit code 2 and one message, never a traceback. The example budget is
fixed and the generation derandomized, so CI runs the same cases every time.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from crowdnav.cli.main import main

FLOATS = st.one_of(st.floats(-8, 8), st.sampled_from([0.0, -0.0, 1e-9, 1e6, -1e6, math.nan, math.inf, -math.inf]))
POSITIVE = st.one_of(st.floats(0.05, 2.0), st.sampled_from([0.0, -0.3, 1e-6, 50.0, math.nan, math.inf]))
VEC = st.one_of(st.lists(FLOATS, min_size=2, max_size=2), st.lists(FLOATS, min_size=0, max_size=3), st.just("x"))
HUMAN = st.fixed_dictionaries(
    {"position": VEC, "goal": VEC},
    optional={"velocity": VEC, "radius": POSITIVE, "v_pref": POSITIVE, "group": st.integers(-3, 3)})
ROBOT = st.fixed_dictionaries(
    {"position": VEC, "goal": VEC},
    optional={"radius": POSITIVE, "v_pref": POSITIVE, "visible": st.booleans(),
              "policy": st.sampled_from(["orca", "social_force", "linear", "sarl9"])})
MODEL = st.one_of(
    st.fixed_dictionaries({"type": st.just("orca")}, optional={
        "neighbor_dist": POSITIVE, "max_neighbors": st.integers(-1, 12), "time_horizon": POSITIVE,
        "radius_margin": FLOATS}),
    st.fixed_dictionaries({"type": st.just("social_force")}, optional={
        "relaxation_time": POSITIVE, "repulsion_strength": POSITIVE, "max_speed_factor": POSITIVE}),
    st.sampled_from([{"type": "linear"}, {"type": "static"}, {"type": "boids"}, {}]))
SCENARIO = st.fixed_dictionaries({}, optional={
    "time_step": POSITIVE, "time_limit": st.one_of(st.none(), POSITIVE), "human_model": MODEL,
    "humans": st.lists(HUMAN, max_size=6), "robot": st.one_of(st.none(), ROBOT),
    "obstacles": st.lists(st.lists(FLOATS, min_size=3, max_size=5), max_size=3), "colour": st.just("red")})


def clean_or_refused(code: int, err: str) -> None:
    assert "Traceback" not in err
    if code == 2:
        assert err.startswith("crowdnav: error: ") and err.count("crowdnav: error:") == 1
    else:
        assert code == 0, err


@pytest.mark.slow
@settings(max_examples=1500, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(data=SCENARIO, steps=st.integers(0, 12))
def test_any_scenario_file_runs_cleanly_or_is_refused(tmp_path_factory, capsys, data, steps):
    tmp = tmp_path_factory.mktemp("fuzz")
    path, out = tmp / "scene.yaml", tmp / "out.npz"
    path.write_text(yaml.safe_dump(data, allow_unicode=True))
    code = main(["simulate", str(path), "--steps", str(steps), "--out", str(out)])
    clean_or_refused(code, capsys.readouterr().err)
    if code == 0:
        result = np.load(out)
        assert np.isfinite(result["positions"]).all() and np.isfinite(result["velocities"]).all()
        speeds = np.linalg.norm(result["velocities"], axis=-1)  # (T+1, A)
        v_pref = [h.get("v_pref", 1.0) for h in data.get("humans", [])]
        if data.get("robot"):
            v_pref.append(data["robot"].get("v_pref", 1.0))
        model = (data.get("human_model") or {}).get("type", "orca")
        factor = (data.get("human_model") or {}).get("max_speed_factor", 1.3) if model == "social_force" else 1.0
        caps = np.array(v_pref) * max(factor, 1.0)
        assert (speeds[1:] <= caps + 1e-6).all()  # frame 0 holds the file's initial velocities


OVERRIDE_KEYS = st.sampled_from([
    "scenario.num_humans", "scenario.circle_radius", "scenario.type", "scenario.num_groups", "time_step",
    "time_limit", "robot.v_pref", "robot.radius", "robot.kinematics", "reward.success", "reward.type",
    "termination.type", "termination.intrusion", "human_model.type", "discomfort_dist", "splits.test",
    "scenario.num_human", "robot"])
OVERRIDE_VALUES = st.one_of(st.integers(-2, 12), st.floats(-2, 12), st.sampled_from(
    ["circle_crossing", "group_crossing", "mixed", "orca", "social_force", "groups", "end", "unicycle", "progress",
     "nan", ".inf", "[1, 2]", "{}", "", "zigzag"]))


@settings(max_examples=500, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(overrides=st.dictionaries(OVERRIDE_KEYS, OVERRIDE_VALUES, max_size=3),
       preset=st.sampled_from(["crowdnav", "group_strict", "corridor"]))
@pytest.mark.slow
def test_any_config_override_runs_cleanly_or_is_refused(tmp_path_factory, capsys, overrides, preset):
    tmp = tmp_path_factory.mktemp("fuzz")
    sets = [arg for key, value in overrides.items() for arg in ("--set", f"{key}={value}")]
    code = main(["evaluate", "--preset", preset, "--episodes", "2", "--out", str(tmp / "run"), "-q", *sets])
    clean_or_refused(code, capsys.readouterr().err)
    if code == 0:
        text = (tmp / "run" / "summary.json").read_text()
        assert "NaN" not in text and "Infinity" not in text
