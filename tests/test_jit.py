"""crowdnav's numba decorators: a helper (compiled without a CPython wrapper) refuses a call from
Python with a clear error instead of crashing the interpreter, and still works from kernels; a
kernel loaded from numba's cache runs without numba's compiler registries, which a later compile
in the same process still finds; with numba's JIT disabled the kernels run as Python, alike."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from crowdnav.sim.collision import step_geometry, step_geometry_from_python


def geometry_case():
    e, n = 1, 3
    robot = (np.zeros((e, 2)), np.zeros((e, 2)), np.full(e, 0.3), np.array([[0.0, 4.0]]))
    humans = (np.array([[[1.0, 0.0], [0.0, 2.0], [5.0, 5.0]]]), np.zeros((e, n, 2)), np.full((e, n), 0.3),
              np.ones((e, n), dtype=bool))
    out = (np.empty((e, n)), np.empty(e), np.empty((e, 2)), np.empty(e), np.empty(e))
    return robot, humans, out


def test_a_helper_called_from_python_raises_and_its_kernel_twin_computes():
    robot, humans, out = geometry_case()
    with pytest.raises(TypeError, match="step_geometry is a crowdnav helper kernel"):
        step_geometry(*robot, *humans, 0.25, *out)
    step_geometry_from_python(*robot, *humans, 0.25, *out)  # the same helper, called from a kernel
    gaps, min_gap = out[0], out[1]
    np.testing.assert_allclose(gaps[0], [0.4, 1.4, np.hypot(5, 5) - 0.6])
    assert min_gap[0] == pytest.approx(0.4)


SCRIPT = """
import json, math, sys
import numpy as np
from numba import njit
from tests.test_jit import geometry_case
from crowdnav.sim.collision import step_geometry_from_python
robot, humans, out = geometry_case()
step_geometry_from_python(*robot, *humans, 0.25, *out)
report = {"gaps": out[0].tolist(), "loaded": sum(step_geometry_from_python.stats.cache_hits.values()),
          "registries": "numba.np.linalg" in sys.modules}  # one of the modules a context refresh imports
heading = njit(lambda v: math.atan2(v[1], v[0]) + np.sum(v))  # a compile needs those registries
report["compiled"] = heading(np.array([1.0, 1.0]))
print(json.dumps(report))
"""


def test_a_cached_kernel_loads_without_numbas_compiler_registries_and_a_later_compile_still_works(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    runs = [json.loads(subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True,
                                      env=env, cwd=root).stdout.strip().splitlines()[-1]) for _ in range(2)]
    compiled, loaded = runs
    assert compiled["loaded"] == 0 and loaded["loaded"] == 1
    assert loaded["gaps"] == compiled["gaps"]
    assert compiled["registries"] and not loaded["registries"]
    assert loaded["compiled"] == compiled["compiled"] == math.atan2(1.0, 1.0) + 2.0


STALE_MODULE = """
import os
from numba import njit
from crowdnav.sim.jit import kernel

def add(a, b):
    return a + b

if os.environ["DECORATOR"] == "kernel":
    add = kernel(add)
else:  # the decorator of crowdnav's kernels before they released the GIL
    add = njit(cache=True, no_cfunc_wrapper=True)(add)
print(add(1.0, 2.0), sum(add.stats.cache_hits.values()), add.targetoptions.get("nogil", False))
"""


def test_a_kernel_cached_with_other_compile_flags_compiles_again_instead_of_loading_them(tmp_path):
    (tmp_path / "stale_kernel.py").write_text(STALE_MODULE)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"), "PYTHONPATH": str(tmp_path)}

    def run(decorator: str) -> list[str]:
        out = subprocess.run([sys.executable, "-c", "import stale_kernel"], capture_output=True, text=True, check=True,
                             env={**env, "DECORATOR": decorator}).stdout
        return out.split()

    assert run("njit") == ["3.0", "0", "False"]  # compiled and cached, holding the GIL
    assert run("njit") == ["3.0", "1", "False"]  # (numba's cache loads it in a later process)
    assert run("kernel") == ["3.0", "0", "True"]  # not that entry: compiled again, releasing the GIL
    assert run("kernel") == ["3.0", "1", "True"]  # and its own entry loads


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
