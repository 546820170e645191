"""A first run's timeline in both of its processes: `crowdnav evaluate --policy orca --episodes 1`
on an empty numba cache, with the time (since this script started) at which each kernel's
compile ended, in the main process and in the child forked to compile the policy's kernels
(`crowdnav.sim.compile_ahead`), the fork, the child's end and the main process's wait for it. It
shows the critical path: what the last process to finish compiled after the fork. Further
arguments go to `evaluate`; `--first-compile` also times a trivial function's compile in a fresh
interpreter (numba's set-up at a process's first compile, which each of the two processes pays).

    python benchmarks/first_run_timeline.py [--first-compile] [EVALUATE ARGUMENTS]
"""

from __future__ import annotations

import time

START = time.time()

import os  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402

os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="crowdnav_numba_")  # before numba loads

FIRST_COMPILE = """
import time
import numpy as np
from numba import njit
@njit
def first(a):
    return a[0] + 1.0
start = time.perf_counter()
first(np.zeros(1))
print(f"{time.perf_counter() - start:.3f}")
"""


def main() -> None:
    log_fd, log_path = tempfile.mkstemp(prefix="crowdnav_timeline_")  # both processes append here

    def mark(what: str) -> None:
        os.write(log_fd, f"{time.time() - START:7.3f}  {os.getpid()}  {what}\n".encode())

    from numba.core import event

    class CompileEnds(event.Listener):
        def on_start(self, ev: event.Event) -> None:
            pass

        def on_end(self, ev: event.Event) -> None:
            name = ev.data["dispatcher"].py_func.__qualname__
            if "<locals>" not in name:  # (numba's own overloads: part of the kernel that needs them)
                mark(f"compiled {name}")

    event.register("numba:compile", CompileEnds())
    mark("numba imported")

    from crowdnav.cli.main import main as crowdnav_main
    from crowdnav.sim import compile_ahead

    fork, exit_now, wait = os.fork, os._exit, compile_ahead.Child.wait

    def marked_fork() -> int:
        mark("fork")
        pid = fork()
        if pid == 0:
            mark("child started")
        return pid

    def marked_exit(status: int) -> None:
        mark("child ends")
        exit_now(status)

    def marked_wait(child: compile_ahead.Child) -> None:
        mark("main waits for the child")
        wait(child)
        mark("main's wait ended")

    os.fork, os._exit, compile_ahead.Child.wait = marked_fork, marked_exit, marked_wait
    arguments = [a for a in sys.argv[1:] if a != "--first-compile"]
    with tempfile.TemporaryDirectory() as out:
        crowdnav_main(["evaluate", "--policy", "orca", "--episodes", "1", "--quiet", "--out",
                       os.path.join(out, "run"), *arguments])
    mark("main's command returned")
    os.close(log_fd)
    with open(log_path) as log:
        lines = log.readlines()
    os.unlink(log_path)
    main_pid = str(os.getpid())
    print("     s  process  event")
    for line in sorted(lines, key=lambda text: float(text.split()[0])):
        seconds, pid, what = line.split(maxsplit=2)
        print(f"{seconds:>6}  {'main ' if pid == main_pid else 'child'}    {what}", end="")
    if "--first-compile" in sys.argv[1:]:
        runs = [subprocess.run([sys.executable, "-c", FIRST_COMPILE], capture_output=True, text=True,
                               check=True).stdout.strip() for _ in range(3)]
        print(f"a trivial function's first compile in a fresh interpreter: {' / '.join(runs)} s")


if __name__ == "__main__":
    main()
