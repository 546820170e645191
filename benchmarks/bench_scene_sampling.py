"""What drawing a scene costs in Python (`sample_episode`, what `CrowdSimulator.reset` uses for a
first run's few scenes, `PYTHON_SCENES`) against the scenario's batch kernel (`sample_batch`, a
batch of 100 generators), and the kernel's first compile on an empty numba cache (a fresh
interpreter), for CrowdNav's circle crossing at a few crowd sizes. The two paths alternate over
rounds of the same test seeds; min / median / max milliseconds per scene.

    python benchmarks/bench_scene_sampling.py [--rounds 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

from common import host_speed, machine, print_table, spread
from crowdnav.presets import load_preset
from crowdnav.sim.scenarios import make_scenario
from crowdnav.sim.scenarios.base import sample_episode
from crowdnav.sim.splits import case_seed

SETTINGS = [(5, 4.0), (10, 4.0), (20, 4.0), (50, 20.0)]  # humans, circle radius (m)
BATCH = 100
FIRST_COMPILE = """
import time
import numpy as np
from crowdnav.presets import load_preset
from crowdnav.sim.scenarios import make_scenario
config = load_preset("crowdnav")
scenario = make_scenario(config.scenario, config.robot)
start = time.perf_counter()
scenario.sample_batch([np.random.default_rng(0)])
print(time.perf_counter() - start)
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    print(machine(), host_speed(), "before the runs")
    rows = []
    for humans, radius in SETTINGS:
        config = load_preset("crowdnav", {"scenario.num_humans": humans, "scenario.circle_radius": radius})
        scenario = make_scenario(config.scenario, config.robot)
        seeds = [case_seed(config.splits, "test", k) for k in range(BATCH)]
        scenario.sample_batch([np.random.default_rng(seeds[0])])  # compiled (or loaded) before timing
        python, kernel = [], []
        for _ in range(args.rounds):
            start = time.perf_counter()
            for seed in seeds:
                sample_episode(scenario, np.random.default_rng(seed))
            python.append(1e3 * (time.perf_counter() - start) / BATCH)
            start = time.perf_counter()
            scenario.sample_batch([np.random.default_rng(seed) for seed in seeds])
            kernel.append(1e3 * (time.perf_counter() - start) / BATCH)
        rows.append([f"{humans} humans, {radius:g} m circle", spread(python, 3), spread(kernel, 3),
                     f"{statistics.median(python) / statistics.median(kernel):.1f}"])
    with tempfile.TemporaryDirectory() as cache:
        compiles = [float(subprocess.run([sys.executable, "-c", FIRST_COMPILE], capture_output=True, text=True,
                                         check=True, env={**os.environ, "NUMBA_CACHE_DIR": f"{cache}/{k}"}).stdout)
                    for k in range(3)]
    print(host_speed(), "after the runs")
    print_table("ms per scene", ["setting", "Python (sample_episode)", f"batch kernel ({BATCH} a call)", "ratio"],
                rows)
    print(f"\nthe batch kernel's first compile, empty cache (s): {spread(compiles, 3)}")


if __name__ == "__main__":
    main()
