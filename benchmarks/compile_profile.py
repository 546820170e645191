"""What a first run compiles, and for how long: `crowdnav evaluate --policy orca --episodes 1` on
an empty numba cache, with numba's compile events timed per function (nested: a kernel's time
includes the helpers it compiles). These are the main process's compiles: the command line has a
forked child compile the policy's kernels meanwhile (`crowdnav.sim.compile_ahead`), which this
process then loads from the cache; `CROWDNAV_COMPILE_AHEAD=0 python benchmarks/compile_profile.py`
profiles every compile in one process. Further arguments go to `evaluate` (`--preset corridor`:
walls); `--env` profiles a first `CrowdNavEnv` reset and step instead (a library process: no child).

    python benchmarks/compile_profile.py [EVALUATE ARGUMENTS | --env]
"""

from __future__ import annotations

import os
import sys
import tempfile
import time

os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="crowdnav_numba_")  # before numba loads

from numba.core import event  # noqa: E402

from crowdnav.cli.main import main as crowdnav_main  # noqa: E402


class CompileTimes(event.Listener):
    def __init__(self) -> None:
        self.started: dict[tuple, float] = {}
        self.seconds: dict[str, list[float]] = {}

    @staticmethod
    def key(ev: event.Event) -> tuple:
        return id(ev.data["dispatcher"]), str(ev.data["args"])

    def on_start(self, ev: event.Event) -> None:
        self.started[self.key(ev)] = time.perf_counter()

    def on_end(self, ev: event.Event) -> None:
        name = ev.data["dispatcher"].py_func.__qualname__
        self.seconds.setdefault(name, []).append(time.perf_counter() - self.started[self.key(ev)])


def main() -> None:
    listener = CompileTimes()
    event.register("numba:compile", listener)
    start = time.perf_counter()
    if sys.argv[1:] == ["--env"]:
        from crowdnav.envs import CrowdNavEnv

        env = CrowdNavEnv()
        env.reset(seed=0)
        env.step(0)
    else:
        with tempfile.TemporaryDirectory() as out:
            crowdnav_main(["evaluate", "--policy", "orca", "--episodes", "1", "--quiet", "--out",
                           os.path.join(out, "run"), *sys.argv[1:]])
    print(f"\nin-process total {time.perf_counter() - start:.2f} s; compiles (s, nested):", file=sys.stderr)
    for name, values in sorted(listener.seconds.items(), key=lambda kv: -sum(kv[1]))[:15]:
        print(f"  {name:<40} {len(values)} x {sum(values):.2f}", file=sys.stderr)


if __name__ == "__main__":
    main()
