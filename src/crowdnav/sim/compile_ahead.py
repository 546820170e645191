"""A first run on a new machine compiles its numba kernels one after another: seconds of one core
while the other idles. `in_child(work)` runs `work` in a forked child whose compiles land in
numba's disk cache while the parent compiles other kernels; when the parent then calls a kernel
the child compiled, numba loads it from the cache instead of compiling it again. The parent waits
for the child (`Child.wait`) before it calls such a kernel: where it calls one from a path that
also compiles its own kernels (the ORCA robot's decision: its agent fill here, ORCA in the child),
the caller of the child's kernel waits (`wait_for_child`, in ORCA's `solve`).

The child is a copy of the parent: nothing it does reaches the parent except the cache files, so
`work` may run a policy on a throwaway observation; the child exits without returning (its
errors and output are dropped: the parent meets any real error itself). It runs only where it
is safe and useful:
- the command line asked for it (`allowed()` around a command): a library's user (a notebook, a
  Ray worker, a test) keeps a process that never forks; CROWDNAV_COMPILE_AHEAD=0 turns it off;
- the platform forks (Linux) and torch is not loaded (its thread pools do not survive a fork);
- the kernel named as the sign of a first run has never been compiled on this machine, and this
  process has not forked for it before.
"""

from __future__ import annotations

import os
import signal
import sys
import time
from contextlib import contextmanager
from typing import TYPE_CHECKING, Callable, Iterator

if TYPE_CHECKING:  # (the command line imports this module before it knows whether numba is needed)
    from numba.core.dispatcher import Dispatcher

_enabled = False
_forked = False
_running: Child | None = None  # the child started and not waited for yet
WAIT_LIMIT_S = 60.0  # a child that takes longer is killed; the parent then compiles what is left


@contextmanager
def allowed() -> Iterator[None]:
    """Let `in_child` fork inside this block (the command line's choice; see the module docstring)."""
    global _enabled
    _enabled = os.environ.get("CROWDNAV_COMPILE_AHEAD", "1") != "0"
    try:
        yield
    finally:
        _enabled = False


def never_compiled(kernel: Dispatcher) -> bool:
    """Whether numba's disk cache holds no version of `kernel` (nor this process a compiled one)."""
    try:  # numba's internals: another numba version, or NUMBA_DISABLE_JIT, reads as compiled
        return not kernel.signatures and not os.path.exists(kernel._cache._cache_file._index_path)
    except AttributeError:
        return False


class Child:
    """A forked child compiling; `wait()` before calling the kernels it compiles."""

    def __init__(self, pid: int) -> None:
        self.pid = pid
        self.ended = False

    def wait(self) -> None:
        global _running
        if _running is self:
            _running = None
        if self.ended:
            return
        self.ended = True
        deadline = time.monotonic() + WAIT_LIMIT_S
        while os.waitpid(self.pid, os.WNOHANG) == (0, 0):
            if time.monotonic() > deadline:
                os.kill(self.pid, signal.SIGKILL)
                os.waitpid(self.pid, 0)
                return
            time.sleep(0.005)


def wait_for_child() -> None:
    """Wait for the child started by `in_child`, if one is still running: for a caller about to call
    a kernel that the child compiles first (ORCA's `solve`), so that the kernel loads from what the
    child wrote instead of compiling a second time here."""
    if _running is not None:
        _running.wait()


def in_child(work: Callable[[], object], first_run_sign: Dispatcher) -> Child | None:
    """Start `work` in a forked child where the module docstring allows it, else None (the caller
    then compiles everything itself, as it would without this module)."""
    global _forked, _running
    if _forked or not (_enabled and hasattr(os, "fork") and sys.platform == "linux" and "torch" not in sys.modules
                       and never_compiled(first_run_sign)):
        return None
    _forked = True
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid:
        _running = Child(pid)
        return _running
    try:  # the child: compile quietly, never return into the parent's code
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.dup2(null, 2)
        work()
    finally:
        os._exit(0)
