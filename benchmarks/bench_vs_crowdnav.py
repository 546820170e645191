"""crowdnav's speed against the original CrowdNav (vita-epfl/CrowdNav), measured in one run,
for a machine where the original is installed.

Needs the original's packages importable (`crowd_sim`, `crowd_nav`: its checkout on the path,
e.g. a `.pth` file in the environment's site-packages naming it, with python-rvo2 and a `gym`
of its time, 0.17, whose `make` adds no wrappers) and `--crowdnav` naming that checkout (its
`crowd_nav/configs/env.config`, and `crowd_nav/test.py` for the whole-process row). Neither is
on the package registries; BENCHMARKS.md says how the development machine got them (a
reconstruction checked against the original's published ORCA run). Where the original is
missing the script says so and exits 2. With GitHub at hand, in a virtual environment that has
crowdnav installed:

    git clone https://github.com/vita-epfl/CrowdNav
    git clone https://github.com/sybrenstuvel/Python-RVO2 && (cd Python-RVO2 && pip install cython
        && python setup.py build && python setup.py install)
    pip install gym==0.17.3 matplotlib
    echo "$PWD/CrowdNav" > "$(python -c 'import site; print(site.getsitepackages()[0])')/crowdnav_original.pth"

(not `pip install -e CrowdNav`: the original's setup.py may register a distribution named
crowdnav, as ours is; Python-RVO2's build needs CMake.) `cd CrowdNav/crowd_nav && python test.py
--policy orca` should then print success 0.43, collision 0.57, nav time 10.86.

Each row alternates the two implementations round by round (min / median / max over rounds) and
gives the ratio of the medians (above 1: crowdnav is faster):
1. one env step, 5 ORCA humans, the same random lattice velocities, test cases in order;
2. one ORCA robot decision among 5 humans on test case 0's start;
3. the whole process `python test.py --policy orca` (500 test cases) against `crowdnav evaluate
   --policy orca --quiet`; then on 1 test case (the original's env.config with test_size = 1)
   against `--episodes 1`, with numba's cache warm and empty (a fresh NUMBA_CACHE_DIR per run:
   a first run on a new machine; the original compiles nothing);
4. the original's env step against our VectorEnv's per-env step (1024 envs, 5 humans, steady
   state with autoresets, alternating with row 1's runs): the original steps its envs one by
   one.

    python benchmarks/bench_vs_crowdnav.py --crowdnav PATH/TO/CrowdNav [--rounds 7]
"""

from __future__ import annotations

import argparse
import configparser
import itertools
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from gymnasium.vector import AutoresetMode

from common import host_speed, machine
from crowdnav.envs import CrowdNavEnv, CrowdNavVectorEnv
from crowdnav.policies.orca_robot import ORCARobot

STEPS_PER_ROUND = 2000
DECISIONS_PER_ROUND = 2000
VECTOR_ENVS = 1024
VECTOR_STEPS_PER_ROUND = 20


def refuse(message: str) -> None:
    print(message, file=sys.stderr)
    sys.exit(2)


def original(crowdnav: Path):
    """The original's env with an ORCA robot, configured from its own env.config."""
    try:
        import crowd_sim  # noqa: F401  (registers CrowdSim-v0 with gym)
        import gym
        from crowd_sim.envs.policy.orca import ORCA
        from crowd_sim.envs.utils.action import ActionXY
        from crowd_sim.envs.utils.robot import Robot
    except ImportError as error:
        refuse(f"the original CrowdNav is not importable ({error}); put its checkout on the path, "
               "with python-rvo2 and gym 0.17.3 installed (see this script's docstring)")
    config_file = crowdnav / "crowd_nav" / "configs" / "env.config"
    if not config_file.is_file():
        refuse(f"no {config_file}: --crowdnav must name the original's checkout")
    config = configparser.RawConfigParser()
    config.read(config_file)
    env = gym.make("CrowdSim-v0")
    env.configure(config)
    robot = Robot(config, "robot")
    robot.set_policy(ORCA())
    env.set_robot(robot)
    return env, robot, ActionXY


def rounds(runs: dict[str, Callable[[], float]], count: int) -> dict[str, list[float]]:
    """Each run returns one round's figure; rounds alternate the runs, after one warm-up round
    (numba's cache, the file cache)."""
    times: dict[str, list[float]] = {name: [] for name in runs}
    for run in runs.values():
        run()
    for _ in range(count):
        for name, run in runs.items():
            times[name].append(run())
    return times


def row(name: str, unit: str, theirs: list[float], ours: list[float]) -> str:
    spread = [f"{min(t):.2f} / {statistics.median(t):.2f} / {max(t):.2f}" for t in (theirs, ours)]
    ratio = statistics.median(theirs) / statistics.median(ours)
    return f"| {name} ({unit}) | {spread[0]} | {spread[1]} | {ratio:.2f} |"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--crowdnav", type=Path, required=True, help="the original's checkout")
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args()
    their_env, their_robot, ActionXY = original(args.crowdnav.resolve())
    print(f"{machine()}, load average {os.getloadavg()[0]:.2f}, {host_speed()} before the runs; "
          f"the original CrowdNav at {args.crowdnav}", flush=True)
    our_env = CrowdNavEnv()
    lattice = our_env.vector.actions  # (81, 2) velocities, the same for both
    actions = np.random.default_rng(0).integers(len(lattice), size=STEPS_PER_ROUND).tolist()
    their_actions = [ActionXY(float(lattice[a, 0]), float(lattice[a, 1])) for a in actions]
    test_cases = their_env.case_size["test"]

    def their_steps() -> float:
        their_env.reset("test")  # the next test case
        start = time.perf_counter()
        for action in their_actions:
            _, _, done, _ = their_env.step(action)
            if done:
                their_env.reset("test")
        return (time.perf_counter() - start) / len(their_actions) * 1e6

    case = itertools.count()

    def our_steps() -> float:
        our_env.reset(options={"split": "test", "case": next(case) % test_cases})
        start = time.perf_counter()
        for action in actions:
            _, _, terminated, truncated, _ = our_env.step(action)
            if terminated or truncated:
                our_env.reset(options={"split": "test", "case": next(case) % test_cases})
        return (time.perf_counter() - start) / len(actions) * 1e6

    vector = CrowdNavVectorEnv(num_envs=VECTOR_ENVS)  # autoresets: the steady state
    vector.reset(seed=0)
    vector_actions = np.random.default_rng(0).integers(len(lattice), size=(VECTOR_STEPS_PER_ROUND, VECTOR_ENVS))
    for step_actions in vector_actions:  # warm-up: episodes end at different times, as in a long run
        vector.step(step_actions)

    def vector_steps() -> float:
        start = time.perf_counter()
        for step_actions in vector_actions:
            vector.step(step_actions)
        return (time.perf_counter() - start) / vector_actions.size * 1e6

    steps = rounds({"theirs": their_steps, "ours": our_steps, "vector": vector_steps}, args.rounds)

    their_ob = their_env.reset("test", 0)
    decision_env = CrowdNavVectorEnv(1, action_type="continuous", autoreset_mode=AutoresetMode.DISABLED)
    our_ob, _ = decision_env.reset(options={"split": "test", "cases": [0]})
    our_robot = ORCARobot(decision_env.config.time_step)

    def timed(decide: Callable[[], object]) -> Callable[[], float]:
        def run() -> float:
            start = time.perf_counter()
            for _ in range(DECISIONS_PER_ROUND):
                decide()
            return (time.perf_counter() - start) / DECISIONS_PER_ROUND * 1e6
        return run

    decisions = rounds({"theirs": timed(lambda: their_robot.act(their_ob)),
                        "ours": timed(lambda: our_robot.act(our_ob))}, args.rounds)

    def process(command: list[str], cwd: Path | None = None, empty_cache: bool = False) -> Callable[[], float]:
        def run() -> float:
            with tempfile.TemporaryDirectory() as cache:
                env = dict(os.environ, NUMBA_CACHE_DIR=cache) if empty_cache else None
                start = time.perf_counter()
                subprocess.run(command, cwd=cwd, env=env, check=True, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
                return time.perf_counter() - start
        return run

    their_test = [sys.executable, "test.py", "--policy", "orca"]
    our_evaluate = [str(Path(sys.executable).with_name("crowdnav")), "evaluate", "--policy", "orca", "--quiet"]
    their_dir = args.crowdnav / "crowd_nav"
    processes = rounds({"theirs": process(their_test, their_dir), "ours": process(our_evaluate)}, args.rounds)
    with tempfile.TemporaryDirectory() as scratch:
        one_case = Path(scratch) / "env.config"  # the original's env.config with test_size = 1
        config = configparser.RawConfigParser()
        config.read(their_dir / "configs" / "env.config")
        config.set("env", "test_size", "1")
        with one_case.open("w") as file:
            config.write(file)
        their_one = process(their_test + ["--env_config", str(one_case)], their_dir)
        one_episode = rounds({"theirs": their_one, "ours": process(our_evaluate + ["--episodes", "1"])}, args.rounds)
        first_run = rounds({"theirs": their_one,
                            "ours": process(our_evaluate + ["--episodes", "1"], empty_cache=True)}, args.rounds)

    print(f"load average {os.getloadavg()[0]:.2f}, {host_speed()} after the runs")
    print("| measure | CrowdNav | crowdnav | CrowdNav / crowdnav |")
    print("|---|---|---|---|")
    print(row("single env step, 5 ORCA humans", "µs", steps["theirs"], steps["ours"]))
    print(row("ORCA robot decision, 5 humans", "µs", decisions["theirs"], decisions["ours"]))
    print(row("whole process, `evaluate --policy orca`, 500 test episodes", "s", processes["theirs"],
              processes["ours"]))
    print(row("whole process, 1 episode", "s", one_episode["theirs"], one_episode["ours"]))
    print(row("whole process, 1 episode, ours on an empty numba cache", "s", first_run["theirs"], first_run["ours"]))
    print(row(f"their env step / our VectorEnv per env-step, {VECTOR_ENVS} envs, 5 humans", "µs", steps["theirs"],
              steps["vector"]))


if __name__ == "__main__":
    main()
