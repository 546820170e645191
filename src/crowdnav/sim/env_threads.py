"""A kernel over a batch of envs, run on several threads in chunks of envs.

Each env's arithmetic in crowdnav's kernels is independent of the others', so a batch splits
into contiguous chunks of envs (views: the same array types, so nothing compiles again) that
kernels compiled with `nogil` run at once, with results bit for bit those of one call
(`tests/test_env_threads.py`). The calling thread works too, and chunks go to whichever thread
is free, so a thread that waits for a core on a busy host delays a chunk, not half the step; a
batch too small to pay for the hand-over (`MIN_ITEMS_PER_CHUNK`) runs in one call.
"""

from __future__ import annotations

import os
import queue
import threading
from collections.abc import Callable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from concurrent.futures import ThreadPoolExecutor

# Agents (env x agent pairs) per chunk at least, so that a chunk's work outweighs handing it to a
# thread: evaluate's batches of 100 envs of CrowdNav's 5 humans stay on one thread; of 20 humans
# they run on two, and 1024 envs of 5 humans (`python benchmarks/bench_env_threads.py` measures it).
MIN_ITEMS_PER_CHUNK = 1024
CHUNKS_PER_THREAD = 4

_pools: dict[int, ThreadPoolExecutor] = {}
_pools_lock = threading.Lock()


def default_threads() -> int:
    """The CPUs this process may run on, at most OMP_NUM_THREADS where it is set (the variable
    compute libraries share, and the one Ray sets to a task's CPUs)."""
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    limit = os.environ.get("OMP_NUM_THREADS", "")
    return max(1, min(cpus, int(limit))) if limit.isdigit() and int(limit) > 0 else cpus


def resolve_threads(threads: int | None) -> int:
    """`threads`, or `default_threads()` for None; a clear error below 1."""
    if threads is None:
        return default_threads()
    if int(threads) != threads or threads < 1:
        raise ValueError(f"threads must be a whole number of at least 1, got {threads!r}")
    return int(threads)


def env_chunks(num_envs: int, items_per_env: int, threads: int) -> list[tuple[int, int]]:
    """[(first env, end env)] covering the batch in order: one chunk unless it has at least
    MIN_ITEMS_PER_CHUNK items per chunk for two, and at most CHUNKS_PER_THREAD per thread."""
    chunks = min(num_envs, threads * CHUNKS_PER_THREAD, num_envs * items_per_env // MIN_ITEMS_PER_CHUNK)
    if threads < 2 or chunks < 2:
        return [(0, num_envs)]
    bounds = [num_envs * k // chunks for k in range(chunks + 1)]
    return list(zip(bounds[:-1], bounds[1:]))


def run_over_envs(work: Callable[[int, int], None], num_envs: int, items_per_env: int, threads: int) -> None:
    """Call `work(first, end)` on each chunk of `env_chunks`: the calling thread and up to
    `threads - 1` pool threads take chunks from one queue until it is empty. Returns when every
    chunk is done, raising then the error of a chunk that failed."""
    chunks = env_chunks(num_envs, items_per_env, threads)
    if len(chunks) == 1:
        work(0, num_envs)
        return
    todo: queue.SimpleQueue[tuple[int, int]] = queue.SimpleQueue()
    for chunk in chunks:
        todo.put(chunk)

    def drain() -> None:
        while True:
            try:
                first, end = todo.get_nowait()
            except queue.Empty:
                return
            work(first, end)

    helpers = [_executor(threads - 1).submit(drain) for _ in range(min(threads, len(chunks)) - 1)]
    try:
        drain()
    finally:  # (no chunk may still be writing when this returns, also on an error)
        errors = [helper.exception() for helper in helpers]
    for error in errors:
        if error is not None:
            raise error


def _executor(threads: int) -> ThreadPoolExecutor:
    """The process's pool of `threads` helper threads (shared, so that many envs in one process do not
    multiply threads; they idle between steps)."""
    # (imported here: about 10 ms, `python -X importtime`, that only runs using threads pay)
    from concurrent.futures import ThreadPoolExecutor

    with _pools_lock:
        if threads not in _pools:
            _pools[threads] = ThreadPoolExecutor(threads, thread_name_prefix="crowdnav-envs")
        return _pools[threads]


def _forget_pools() -> None:
    """In a forked child: the parent's pool threads do not exist there, and a pool that believes
    it has idle ones would never run a chunk; new pools start when first needed."""
    global _pools_lock
    _pools.clear()
    _pools_lock = threading.Lock()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_forget_pools)
