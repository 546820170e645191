"""What a first run compiles: each kernel once, nothing for walls or large crowds it lacks, no
sampler for a few scenes, and on the command line ORCA (the humans' and the ORCA robot's) in a
forked child (`crowdnav.sim.compile_ahead`).

Every extra numba specialisation (a literal argument, a branch for walls) costs a first run on a
new machine about a second; these checks keep the default evaluation's compile small.
"""

import json
import os
import subprocess
import sys

import pytest

pytestmark = pytest.mark.xdist_group("test_cold_start")  # one worker builds the module's fixtures once

SCRIPT = """
import json, sys
from numba.core import event
from numba.core.registry import CPUDispatcher
from crowdnav.cli.main import main
compiled_here = []  # what this process compiled (not what it loaded from the cache)
class Compiles(event.Listener):
    def on_start(self, ev): pass
    def on_end(self, ev): compiled_here.append(ev.data["dispatcher"].py_func.__qualname__)
event.register("numba:compile", Compiles())
main(["evaluate", "--policy", "orca", "--episodes", "3", "--out", sys.argv[1], "-q", *sys.argv[2:]])
signatures = {f"{name}.{attr}": len(d.signatures) for name, module in list(sys.modules.items())
              if name.startswith("crowdnav") for attr, d in vars(module).items()
              if isinstance(d, CPUDispatcher) and d.__module__ == name and d.signatures}
print(json.dumps({"signatures": signatures, "compiled_here": compiled_here}))
"""


def first_run(tmp, ahead: bool, *args: str) -> tuple[dict, str]:
    """The script on an empty numba cache, compiling ahead in a child or not: (its report, summary.json)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp / "numba_cache"), "CROWDNAV_COMPILE_AHEAD": str(int(ahead))}
    out = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp / "run"), *args], capture_output=True, text=True,
                         check=True, env=env).stdout
    return json.loads(out.strip().splitlines()[-1]), (tmp / "run" / "summary.json").read_text()


@pytest.fixture(scope="module")
def first_runs(tmp_path_factory):
    """The default evaluation's first run, compiling ahead in a child (the default) and not."""
    return {ahead: first_run(tmp_path_factory.mktemp(f"ahead{ahead}"), ahead) for ahead in (True, False)}


def test_a_default_evaluation_compiles_each_kernel_once_and_no_code_for_walls_or_large_crowds(first_runs):
    # Compiling everything here (kernels loaded from a cache do not compile, nor list, their helpers).
    compiled = first_runs[False][0]["signatures"]
    assert "crowdnav.sim.humans.orca_kernel._linear_program2" in compiled  # helpers were compiled here
    assert {k: v for k, v in compiled.items() if v != 1} == {}
    kernel = "crowdnav.sim.humans.orca_kernel."
    unused = ("_obstacle_lines", "_grid_neighbors", "_build_grid", "_scan_neighbors")  # walls, large crowds
    assert not {k for k in compiled if k in {kernel + name for name in unused}}


def test_a_first_command_line_run_leaves_orca_to_a_forked_child_and_plays_the_same(first_runs):
    (ahead, ahead_summary), (alone, alone_summary) = first_runs[True], first_runs[False]
    orca = {"orca_kernel", "_linear_program2"}  # the humans' ORCA and the ORCA robot's
    assert orca | {"_fill_agents", "fused_kernel"} <= set(alone["compiled_here"])
    assert {"fused_kernel", "_fill_agents"} <= set(ahead["compiled_here"])  # the step and the robot's first decision
    assert not orca & set(ahead["compiled_here"])  # loaded from what the child wrote to the cache
    assert ahead["signatures"].keys() >= {"crowdnav.sim.humans.orca_kernel.orca_kernel",
                                          "crowdnav.policies.orca_robot._fill_agents"}
    assert ahead_summary == alone_summary


def test_a_first_run_of_a_few_episodes_draws_its_scenes_in_python(first_runs):
    # 3 scenes: fewer than PYTHON_SCENES, so the sampler's kernel never compiles in either process.
    for report, _ in first_runs.values():
        assert "crowdnav.sim.scenarios.circle_crossing_kernel.sample_circle_crossings" not in report["signatures"]
        assert "sample_circle_crossings" not in report["compiled_here"]


def test_with_walls_the_child_compiles_the_robots_orca_for_walls(tmp_path):
    report, _ = first_run(tmp_path, True, "--preset", "corridor")
    assert {"fused_kernel", "_fill_agents"} <= set(report["compiled_here"])
    assert not {"orca_kernel", "_obstacle_lines"} & set(report["compiled_here"])


def test_a_first_group_run_has_the_child_compile_the_humans_social_force_and_plays_the_same(tmp_path):
    (ahead, ahead_summary), (alone, alone_summary) = (first_run(tmp_path / str(a), a, "--preset", "group_strict")
                                                      for a in (True, False))
    humans = {"social_force_velocities"}
    assert humans <= set(alone["compiled_here"]) and not humans & set(ahead["compiled_here"])
    assert "group_gaps" in ahead["compiled_here"]  # the parent's share (its 3 scenes drawn in Python)
    assert ahead_summary == alone_summary


BATCH_KERNEL_TIER = """
import json
from crowdnav.presets import load_preset
from crowdnav.sim.scenarios.circle_crossing_kernel import sample_circle_crossings
from crowdnav.sim.simulator import PYTHON_SCENES, CrowdSimulator
config = load_preset("crowdnav")
sim = CrowdSimulator(config, num_envs=2)
compiled, scenes = [], []
for first in range(0, PYTHON_SCENES + 4, 2):
    sim.reset([first, first + 1])
    compiled.append(bool(sample_circle_crossings.signatures))
    scenes.append(sim.state.human_position.tolist())
batch = CrowdSimulator(config, num_envs=2)  # the kernel compiled by now: every reset through it
batch_scenes = []
for first in range(0, PYTHON_SCENES + 4, 2):
    batch.reset([first, first + 1])
    batch_scenes.append(batch.state.human_position.tolist())
print(json.dumps({"limit": PYTHON_SCENES, "compiled": compiled, "same": scenes == batch_scenes}))
"""


def test_a_simulator_draws_its_first_scenes_in_python_until_the_batch_kernel_pays(tmp_path):
    """On an empty cache, resets draw their scenes in Python (no sampler compile) until the
    simulator has drawn PYTHON_SCENES of them, then through the batch kernel: the same scenes; on
    a warm cache, through the kernel from the first reset."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba_cache")}
    runs = [json.loads(subprocess.run([sys.executable, "-c", BATCH_KERNEL_TIER], capture_output=True, text=True,
                                      check=True, env=env).stdout) for _ in range(2)]
    empty, warm = runs
    python_resets = empty["limit"] // 2  # two scenes a reset
    assert empty["compiled"] == [False] * python_resets + [True] * (len(empty["compiled"]) - python_resets)
    assert warm["compiled"] == [True] * len(warm["compiled"])
    assert empty["same"] and warm["same"]
