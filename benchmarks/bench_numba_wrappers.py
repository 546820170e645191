"""What numba's wrappers cost a first run: compile time of a function of N array arguments with
its CPython wrapper (callable from Python, as `crowdnav.sim.jit.kernel` compiles) and without it
(callable only from jitted code, as `crowdnav.sim.jit.helper` compiles; timed through a caller of
one argument, less the compile of a function like that caller). The same options as those
decorators, without the disk cache. Each compile runs in a fresh process, rounds alternating;
min / median / max seconds over the rounds.

    python benchmarks/bench_numba_wrappers.py [--rounds 5]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys

from common import machine

ARGS = (1, 5, 10, 20)
ROUND = """
import time, numpy as np
from numba import njit
njit(lambda a: a[0] + 1.0)(np.zeros(3))  # numba's own first-compile setup, outside the timing
n, wrapped = {n}, {wrapped}
names = ", ".join(f"a{{i}}" for i in range(n))
namespace = {{}}
exec(f"def f({{names}}):\\n    return a0[0]\\n", namespace)
exec("def g(a):\\n    return a[0]\\n", namespace)
a = np.zeros((3, 2))
if wrapped:
    f = njit(no_cfunc_wrapper=True)(namespace["f"])
    start = time.perf_counter(); f(*[a] * n); print(time.perf_counter() - start)
else:
    f = njit(no_cpython_wrapper=True, no_cfunc_wrapper=True)(namespace["f"])
    call = ", ".join(["a"] * n)
    scope = {{"f": f}}
    exec(f"def caller(a):\\n    return f({{call}})\\n", scope)
    caller, plain = njit(scope["caller"]), njit(namespace["g"])
    start = time.perf_counter(); plain(a); base = time.perf_counter() - start
    start = time.perf_counter(); caller(a); print(time.perf_counter() - start - base)
"""


def compile_seconds(n: int, wrapped: bool) -> float:
    out = subprocess.run([sys.executable, "-c", ROUND.format(n=n, wrapped=wrapped)], check=True,
                         capture_output=True, text=True).stdout
    return float(out.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    print(machine())
    print("| array arguments | with the CPython wrapper, s | without (a helper), s |")
    print("|---|---|---|")
    for n in ARGS:
        times: dict[bool, list[float]] = {True: [], False: []}
        for _ in range(args.rounds):
            for wrapped in (True, False):
                times[wrapped].append(compile_seconds(n, wrapped))
        cells = [f"{min(v):.3f} / {statistics.median(v):.3f} / {max(v):.3f}" for v in times.values()]
        print(f"| {n} | {cells[0]} | {cells[1]} |")


if __name__ == "__main__":
    main()
