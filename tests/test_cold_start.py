"""What a first run compiles: each kernel once, and nothing for walls or large crowds it lacks.

Every extra numba specialisation (a literal argument, a branch for walls) costs a first run on a
new machine about a second; these checks keep the default evaluation's compile small.
"""

import json
import os
import subprocess
import sys

SCRIPT = """
import json, sys
from numba.core.registry import CPUDispatcher
from crowdnav.cli.main import main
main(["evaluate", "--policy", "orca", "--episodes", "3", "--out", sys.argv[1], "-q"])
compiled = {f"{name}.{attr}": len(d.signatures) for name, module in list(sys.modules.items())
            if name.startswith("crowdnav") for attr, d in vars(module).items()
            if isinstance(d, CPUDispatcher) and d.__module__ == name and d.signatures}
print(json.dumps(compiled))
"""


def test_a_default_evaluation_compiles_each_kernel_once_and_no_code_for_walls_or_large_crowds(tmp_path):
    # An empty cache: kernels loaded from a cache do not compile (nor list) their helpers.
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba_cache")}
    out = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path / "run")], capture_output=True, text=True,
                         check=True, env=env).stdout
    compiled = json.loads(out.strip().splitlines()[-1])
    assert "crowdnav.sim.humans.orca_kernel._linear_program2" in compiled  # helpers were compiled here
    assert {k: v for k, v in compiled.items() if v != 1} == {}
    kernel = "crowdnav.sim.humans.orca_kernel."
    unused = ("_obstacle_lines", "_grid_neighbors", "_build_grid", "_scan_neighbors")  # walls, large crowds
    assert not {k for k in compiled if k in {kernel + name for name in unused}}
