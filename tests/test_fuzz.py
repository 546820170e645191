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
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from crowdnav.cli.main import FIRST_RUN_NOTE, main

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
    err = err.replace(FIRST_RUN_NOTE + "\n", "")  # (said until a command first succeeds on the machine)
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


def mostly(valid: list, broken: list) -> st.SearchStrategy:
    """A value from `valid` three times in four, else one from `broken`."""
    return st.one_of(st.sampled_from(valid), st.sampled_from(valid), st.sampled_from(valid), st.sampled_from(broken))


@st.composite
def sweep_specs(draw) -> dict:
    """Sweep specs, broken in one place or another or valid with tiny budgets."""
    spec = {}
    if draw(st.booleans()):
        spec["policy"] = draw(mostly(["orca", "linear", "orca"], ["foo", 3, None, "sarl", "ppo_group"]))
    spec["evaluate"] = draw(st.fixed_dictionaries({}, optional={
        "preset": mostly(["crowdnav", "corridor"], ["group_strict", "nope", 5]),
        "split": mostly(["test", "val"], ["train", "bogus"]),
        "episodes": mostly([1, 2], [0, -1, 10**6, "x", None]),
        "set": mostly([{}, {"scenario.num_humans": 2}], [{"time_step": -1}, {"nonsense": 1}, "x"]),
        "colour": st.just("red")}))
    if spec["evaluate"].get("episodes") is None:
        spec["evaluate"]["episodes"] = 2  # (the default of 100 is too long for hundreds of cases)
    if draw(st.integers(0, 9)) == 0:
        spec["train"] = draw(st.fixed_dictionaries({"preset": st.sampled_from(["smoke", "smokey", None])}, optional={
            "set": st.sampled_from([{}, {"il_episodes": 2, "rl_episodes": 2}, {"total_steps": 512},
                                    {"il_learning_rate": "x"}, {"rl_episodes": -3}])}))
    values = {"env.scenario.num_humans": mostly([2, 3], [-1, "x", None, 0.5]),
              "eval.robot.visible": mostly([True, False], ["x", 3]),
              "env.scenario.circle_radius": mostly([4.0, 5], [-1, 0, "x"]),
              "seed": st.sampled_from([0, 1, 1.0]), "train.total_steps": st.sampled_from([512, -1]),
              "model": st.sampled_from(["nowhere.pt", 0]), "policy": st.sampled_from(["orca", "foo"]),
              "bogus": st.just(1), "env.nope": st.just(1)}
    keys = mostly(["env.scenario.num_humans", "eval.robot.visible", "env.scenario.circle_radius"],
                  ["seed", "train.total_steps", "model", "policy", "bogus", "env.nope"])
    grid = draw(st.dictionaries(keys, st.just(None), max_size=2))
    spec["grid"] = {k: draw(st.lists(values[k], min_size=1, max_size=2, unique_by=repr)) for k in grid}
    if draw(st.booleans()):
        spec["cells"] = [{k: draw(values[k]) for k in draw(st.dictionaries(keys, st.just(None), max_size=2))}
                         for _ in range(draw(st.integers(0, 2)))]
    return spec


@pytest.mark.slow
@settings(max_examples=500, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(spec=sweep_specs())
def test_any_sweep_spec_runs_or_is_refused_before_a_cell_starts(tmp_path_factory, capsys, spec):
    tmp = tmp_path_factory.mktemp("sweep")
    path, out = tmp / "sweep.yaml", tmp / "out"
    path.write_text(yaml.safe_dump(spec))
    code = main(["sweep", str(path), "--out", str(out), "--workers", "1", "--quiet"])
    clean_or_refused(code, capsys.readouterr().err)
    event("refused" if code == 2 else "ran")
    if code == 2:
        assert not (out / "cells").exists()  # refused before any cell started
    else:
        assert (out / "results.csv").read_text().count("\n") >= 2  # a header and a row per cell
