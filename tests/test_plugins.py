"""A third-party package's components, found through the `crowdnav.plugins` entry-point group: a
tiny plugin (a module and its `*.dist-info/entry_points.txt`, put on the path as an installed
package would be) registers a human model, a reward and a scenario, which `crowdnav components`
lists and `crowdnav evaluate` and `crowdnav sweep` (local processes and a local Ray cluster) use by
name; the sweep workers are fresh processes that load the plugin themselves."""

from __future__ import annotations

import csv
import json
import os
import secrets
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

pytestmark = pytest.mark.xdist_group("test_plugins")

PLUGIN = '''
from typing import Literal

import numpy as np

from crowdnav.sim.humans import HUMAN_MODELS
from crowdnav.sim.registry import ComponentConfig
from crowdnav.sim.rewards import REWARDS
from crowdnav.sim.scenarios import SCENARIOS, CrowdConfig
from crowdnav.sim.scenarios.base import Placement, episode


class StatuesConfig(ComponentConfig):
    """Humans frozen where they stand."""
    type: Literal["toy_statues"] = "toy_statues"
    pose: str = "still"


@HUMAN_MODELS.register(StatuesConfig)
class Statues:
    def __init__(self, config):
        self.config = config

    def velocities(self, state, time_step, running):
        return np.zeros_like(state.human_position)


class GoalOnlyConfig(ComponentConfig):
    """A bonus on reaching the goal, nothing else."""
    type: Literal["toy_goal_only"] = "toy_goal_only"
    bonus: float = 2.0


@REWARDS.register(GoalOnlyConfig)
class GoalOnly:
    def __init__(self, config):
        self.bonus = config.bonus

    def __call__(self, ctx, outcome):
        goal = (outcome == 1) * self.bonus
        return goal, {"goal": goal}


class LineConfig(CrowdConfig):
    """Humans standing on the line y = 0, `spacing` apart, left of the robot's path."""
    type: Literal["toy_line"] = "toy_line"
    spacing: float = 1.0


@SCENARIOS.register(LineConfig)
class Line:
    max_walls = 0

    def __init__(self, config, robot):
        self.config, self.robot = config, robot
        self.max_humans = config.num_humans

    def sample(self, rng):
        placement = Placement(np.array([0.0, -4.0]), np.array([0.0, 4.0]), self.robot.radius, 0.0)
        for i in range(self.config.num_humans):
            point = np.array([-(i + 1) * self.config.spacing, 0.0])
            placement.add(point, point, self.config.human_radius)
        return episode(placement, [1.0] * self.config.num_humans, self.robot, np.pi / 2)

    def new_goal(self, rng, position):
        return position.copy()
'''

ENTRY_POINTS = "[crowdnav.plugins]\ntoy = crowdnav_toy_plugin\n"
OVERRIDES = ["scenario.type=toy_line", "scenario.num_humans=3", "human_model=toy_statues", "reward.type=toy_goal_only"]


@pytest.fixture(scope="module")
def plugin_path(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("site")
    (root / "crowdnav_toy_plugin.py").write_text(PLUGIN)
    info = root / "crowdnav_toy_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: crowdnav-toy-plugin\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(ENTRY_POINTS)
    return root


def plugin_env(plugin_path: Path) -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(plugin_path), os.environ.get("PYTHONPATH")]))}


def crowdnav(plugin_path: Path, *argv: str, timeout: int = 300) -> subprocess.CompletedProcess:
    proc = subprocess.run([sys.executable, "-m", "crowdnav", *argv], capture_output=True, text=True,
                          env=plugin_env(plugin_path), timeout=timeout)
    assert proc.returncode == 0, proc.stderr
    return proc


def test_components_lists_the_plugins_components_with_their_fields(plugin_path):
    out = crowdnav(plugin_path, "components").stdout
    sections = dict((block.splitlines()[0], block) for block in out.split("\n\n") if block.strip())
    assert "toy_statues" in sections["human model"] and "pose='still'" in sections["human model"]
    assert "toy_goal_only" in sections["reward"] and "bonus=2.0" in sections["reward"]
    rows = sections["scenario"].splitlines()
    named = next(k for k, row in enumerate(rows) if row.startswith("  toy_line: Humans standing on the line"))
    assert "spacing=1.0" in rows[named + 1] and "num_humans=5" in rows[named + 1]  # its own field and the crowd's
    assert "orca" in sections["human model"] and "circle_crossing" in sections["scenario"]  # the built-ins too
    assert "plugins: toy = crowdnav_toy_plugin" in out
    without = subprocess.run([sys.executable, "-m", "crowdnav", "components"], capture_output=True, text=True)
    assert without.returncode == 0 and "toy_" not in without.stdout and "plugins: none" in without.stdout


def test_evaluate_uses_the_plugins_components_by_name(plugin_path, tmp_path):
    args = [a for o in OVERRIDES for a in ("--set", o)]
    crowdnav(plugin_path, "evaluate", "--policy", "linear", "--episodes", "3", "-q", "--out", str(tmp_path), *args)
    config = yaml.safe_load((tmp_path / "config.yaml").read_text())
    assert config["scenario"]["type"] == "toy_line" and config["human_model"] == {"type": "toy_statues", "pose": "still"}
    record = np.load(tmp_path / "episodes" / "episode_100.npz")
    np.testing.assert_array_equal(record["human_position"][-1], record["human_position"][0])  # statues
    np.testing.assert_array_equal(record["human_position"][0], [[-1.0, 0.0], [-2.0, 0.0], [-3.0, 0.0]])
    assert set(np.unique(record["reward"])) <= {0.0, 2.0} and record["reward"][-1] == 2.0  # reached: the bonus
    assert json.loads((tmp_path / "summary.json").read_text())["success_rate"] == 1.0


def sweep_spec(tmp_path: Path) -> Path:
    grid = {"env." + key: [yaml.safe_load(value)] for key, value in (o.split("=") for o in OVERRIDES)}
    grid["env.scenario.spacing"] = [1.0, 1.5]
    spec = {"policy": "linear", "evaluate": {"preset": "crowdnav", "episodes": 4}, "grid": grid}
    path = tmp_path / "spec.yaml"
    path.write_text(yaml.safe_dump(spec))
    return path


def sweep_rows(out: Path) -> list[dict[str, str]]:
    with open(out / "results.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_a_sweep_on_local_processes_uses_the_plugins_components(plugin_path, tmp_path):
    crowdnav(plugin_path, "sweep", str(sweep_spec(tmp_path)), "--out", str(tmp_path / "out"), "--workers", "2", "-q")
    rows = sweep_rows(tmp_path / "out")
    assert len(rows) == 2 and {float(r["success_rate"]) for r in rows} == {1.0}


@pytest.mark.slow
@pytest.mark.xdist_group("test_sweeps")  # `ray stop` stops every cluster on the machine: never beside the sweep tests'
def test_a_sweep_on_a_local_ray_cluster_uses_the_plugins_components(plugin_path, tmp_path):
    ray_bin = shutil.which("ray", path=os.path.dirname(sys.executable))
    assert ray_bin, "the ray extra is installed by the README's test command"
    token = tmp_path / "token"
    token.write_text(secrets.token_hex(32))
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = {**plugin_env(plugin_path), "RAY_AUTH_TOKEN_PATH": str(token)}  # the workers start with the plugin's path
    subprocess.run([ray_bin, "start", "--head", "--node-ip-address=127.0.0.1", f"--port={port}", "--num-cpus=2",
                    "--include-dashboard=false", "--disable-usage-stats"], env=env, check=True, capture_output=True)
    try:
        proc = subprocess.run([sys.executable, "-m", "crowdnav", "sweep", str(sweep_spec(tmp_path)), "--out",
                               str(tmp_path / "out"), "--ray", f"127.0.0.1:{port}", "-q"], capture_output=True,
                              text=True, env=env, timeout=600)
        assert proc.returncode == 0, proc.stderr
    finally:
        subprocess.run([ray_bin, "stop", "--force"], env=env, capture_output=True)
    rows = sweep_rows(tmp_path / "out")
    assert len(rows) == 2 and {float(r["success_rate"]) for r in rows} == {1.0}
