"""A third-party package's components, found through the `crowdnav.plugins` entry-point group: a
tiny plugin (a module and its `*.dist-info/entry_points.txt`, put on the path as an installed
package would be) registers a human model, a reward and a scenario, which `crowdnav components`
lists and `crowdnav evaluate` and `crowdnav sweep` (local processes and a local Ray cluster) use by
name; the sweep workers are fresh processes that load the plugin themselves."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from toy_plugin import with_plugin_path

pytestmark = pytest.mark.xdist_group("test_plugins")

OVERRIDES = ["scenario.type=toy_line", "scenario.num_humans=3", "human_model=toy_statues", "reward.type=toy_goal_only"]


@pytest.fixture(scope="module")
def plugin_path(toy_plugin_path) -> Path:
    return toy_plugin_path


def plugin_env(plugin_path: Path) -> dict[str, str]:
    return with_plugin_path(dict(os.environ), plugin_path)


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


@pytest.mark.slow
def test_a_sweep_on_local_processes_uses_the_plugins_components(plugin_path, tmp_path):
    crowdnav(plugin_path, "sweep", str(sweep_spec(tmp_path)), "--out", str(tmp_path / "out"), "--workers", "2", "-q")
    rows = sweep_rows(tmp_path / "out")
    assert len(rows) == 2 and {float(r["success_rate"]) for r in rows} == {1.0}


@pytest.mark.slow
@pytest.mark.xdist_group("test_sweeps")  # the one local Ray cluster of this worker (tests/conftest.py)
def test_a_sweep_on_a_local_ray_cluster_uses_the_plugins_components(plugin_path, tmp_path, ray_cluster):
    # The cluster's workers start with the plugin's path (conftest), as an installed package's would.
    proc = subprocess.run([sys.executable, "-m", "crowdnav", "sweep", str(sweep_spec(tmp_path)), "--out",
                           str(tmp_path / "out"), "--ray", ray_cluster, "-q"], capture_output=True, text=True,
                          env=plugin_env(plugin_path), timeout=600)
    assert proc.returncode == 0, proc.stderr
    rows = sweep_rows(tmp_path / "out")
    assert len(rows) == 2 and {float(r["success_rate"]) for r in rows} == {1.0}
