"""crowdnav's kernels: cached on disk, so that a later process loads what an earlier one compiled,
and with numba's JIT disabled they run as Python with the same results."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from crowdnav.sim.collision import step_geometry


def geometry_case():
    e, n = 1, 3
    robot = (np.zeros((e, 2)), np.zeros((e, 2)), np.full(e, 0.3), np.array([[0.0, 4.0]]))
    humans = (np.array([[[1.0, 0.0], [0.0, 2.0], [5.0, 5.0]]]), np.zeros((e, n, 2)), np.full((e, n), 0.3),
              np.ones((e, n), dtype=bool))
    out = (np.empty((e, n)), np.empty(e), np.empty((e, 2)), np.empty(e), np.empty(e))
    return robot, humans, out


def test_step_geometry_gives_each_humans_gap_and_the_smallest():
    robot, humans, out = geometry_case()
    step_geometry(*robot, *humans, 0.25, *out)
    gaps, min_gap = out[0], out[1]
    np.testing.assert_allclose(gaps[0], [0.4, 1.4, np.hypot(5, 5) - 0.6])
    assert min_gap[0] == pytest.approx(0.4)


SCRIPT = """
import json
from tests.test_jit import geometry_case
from crowdnav.sim.collision import step_geometry
robot, humans, out = geometry_case()
step_geometry(*robot, *humans, 0.25, *out)
print(json.dumps({"gaps": out[0].tolist(), "loaded": sum(step_geometry.stats.cache_hits.values())}))
"""


def test_a_kernel_compiled_by_one_process_loads_from_the_disk_cache_in_the_next(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    runs = [json.loads(subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True,
                                      env=env, cwd=root).stdout.strip().splitlines()[-1]) for _ in range(2)]
    compiled, loaded = runs
    assert compiled["loaded"] == 0 and loaded["loaded"] == 1
    assert loaded["gaps"] == compiled["gaps"]


def test_with_numbas_jit_disabled_the_kernels_run_as_python_and_play_the_same_episodes(tmp_path):
    # (NUMBA_DISABLE_JIT=1 is how numba's users step through a kernel in Python)
    tables = {}
    for disabled in ("0", "1"):
        out = tmp_path / disabled
        command = [sys.executable, "-m", "crowdnav", "evaluate", "--policy", "orca", "--episodes", "2", "-q",
                   "--out", str(out)]
        subprocess.run(command, check=True, capture_output=True, env={**os.environ, "NUMBA_DISABLE_JIT": disabled})
        tables[disabled] = (out / "episodes.csv").read_text()
    assert tables["1"] == tables["0"]
