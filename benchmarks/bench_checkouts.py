"""A speed change measured in one run: the steady-state steps of `bench_steady_state.py` (a
single `CrowdNavEnv`, and 1024-env VectorEnvs at 5 and at 50 humans), one ORCA robot decision,
and a single env's step as a multiple of one bare RVO2 step of six agents (`pyrvo`, timed in the
same process) for two checkouts of crowdnav (e.g. `git clone . /tmp/base && git -C /tmp/base
checkout OLD`), alternating round by round, each round a fresh process importing that
checkout's `src/`.

    python benchmarks/bench_checkouts.py /tmp/base . [--rounds 6] [--chunks 10]

Prints each checkout's min / median / max over rounds of the per-round medians and the ratio of
the medians (above 1: the second checkout is faster).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

from common import machine

HERE = Path(__file__).resolve().parent
ROUND = """
import json, math, statistics, sys, time
sys.path.insert(0, {here!r})
from bench_steady_state import single_env, vector_env
from gymnasium.vector import AutoresetMode
from crowdnav.envs import CrowdNavVectorEnv
from crowdnav.policies.orca_robot import ORCARobot
from crowdnav.sim.env_threads import default_threads

def orca_decisions(chunks, calls=2000):  # one ORCA robot decision on test case 0's start, µs per call
    env = CrowdNavVectorEnv(1, action_type="continuous", autoreset_mode=AutoresetMode.DISABLED)
    obs, _ = env.reset(options={{"split": "test", "cases": [0]}})
    robot = ORCARobot(env.config.time_step)
    robot.act(obs)
    times = []
    for _ in range(chunks):
        start = time.perf_counter()
        for _ in range(calls):
            robot.act(obs)
        times.append((time.perf_counter() - start) / calls * 1e6)
    return times

def rvo2_steps(chunks, calls=20000):  # one RVO2 step of six agents crossing a circle, µs per step
    import pyrvo
    sim = pyrvo.RVOSimulator(0.25, 10.0, 10, 5.0, 5.0, 0.3, 1.0)
    for k in range(6):
        angle = 2 * 3.141592653589793 * k / 6
        sim.add_agent((4 * math.cos(angle), 4 * math.sin(angle)))
        sim.set_agent_pref_velocity(k, (-math.cos(angle), -math.sin(angle)))
    times = []
    for _ in range(chunks):
        start = time.perf_counter()
        for _ in range(calls):
            sim.do_step()
        times.append((time.perf_counter() - start) / calls * 1e6)
    return times

chunks = {chunks}
env_step = statistics.median(single_env("5", 500, chunks))
print(json.dumps({{"Env, 5 humans (µs per env-step)": env_step,
                  "Env step / one bare RVO2 step of 6 agents": env_step / statistics.median(rvo2_steps(chunks)),
                  "VectorEnv 1024, 5 humans (µs per env-step)":
                      statistics.median(vector_env("5", 1024, True, 100, chunks, default_threads())),
                  "VectorEnv 1024, 50 humans (µs per env-step)":
                      statistics.median(vector_env("50", 1024, True, 100, chunks, default_threads())),
                  "ORCA robot decision, 5 humans (µs)": statistics.median(orca_decisions(chunks))}}))
"""


def one_round(checkout: Path, chunks: int) -> dict[str, float]:
    env = {**os.environ, "PYTHONPATH": str(checkout / "src")}
    code = ROUND.format(here=str(HERE), chunks=chunks)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("first", type=Path, help="a checkout (its src/ is imported)")
    parser.add_argument("second", type=Path)
    parser.add_argument("--rounds", type=int, default=6)
    parser.add_argument("--chunks", type=int, default=10)
    args = parser.parse_args()
    checkouts = [args.first.resolve(), args.second.resolve()]
    for checkout in checkouts:
        if not (checkout / "src" / "crowdnav").is_dir():
            parser.error(f"{checkout} is not a crowdnav checkout (no src/crowdnav)")
    print(f"{machine()}, load average {os.getloadavg()[0]:.2f} before the runs")
    times: list[dict[str, list[float]]] = [{}, {}]
    for _ in range(args.rounds):
        for k, checkout in enumerate(checkouts):
            for name, value in one_round(checkout, args.chunks).items():
                times[k].setdefault(name, []).append(value)
    print(f"| measure | {checkouts[0]} | {checkouts[1]} | first / second |")
    print("|---|---|---|---|")
    for name in times[0]:
        a, b = times[0][name], times[1][name]
        spread = [f"{min(v):.2f} / {statistics.median(v):.2f} / {max(v):.2f}" for v in (a, b)]
        print(f"| {name} | {spread[0]} | {spread[1]} | {statistics.median(a) / statistics.median(b):.2f} |")


if __name__ == "__main__":
    main()
