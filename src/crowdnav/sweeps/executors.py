"""Where cells run: in this process, on local worker processes, or as Ray tasks on a cluster.

Each executor takes jobs (spec JSON, cell parameters, cell directory, base directory) and calls
`on_done(index, row)` as cells finish; a worker that dies has its cell run again (up to `retries`
more times).
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import socket
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from crowdnav.sim.env_threads import default_threads
from crowdnav.sweeps.cell import run_cell

log = logging.getLogger(__name__)
Job = tuple[str, dict[str, Any], str, str]
OnDone = Callable[[int, dict[str, Any]], None]


def run_serial(jobs: list[Job], on_done: OnDone) -> None:
    """Run the jobs one after another in this process, reporting each to `on_done`."""
    for index, job in enumerate(jobs):
        on_done(index, run_cell(*job))


def share_cpus(threads: int) -> None:
    """A worker's share of the CPUs for its env threads (`crowdnav.sim.env_threads`), passed as
    Ray passes a task's: OMP_NUM_THREADS, unless the user set it."""
    os.environ.setdefault("OMP_NUM_THREADS", str(threads))


def run_processes(jobs: list[Job], workers: int, on_done: OnDone, retries: int = 2) -> None:
    """A pool of `workers` processes, each with its share of the CPUs (`share_cpus`); if one dies,
    the pool is rebuilt and its unfinished cells rerun."""
    pending = dict(enumerate(jobs))
    attempts = {index: 0 for index in pending}
    share = (max(1, default_threads() // workers),)
    while pending:
        with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"), initializer=share_cpus,
                                 initargs=share) as pool:
            futures = {pool.submit(run_cell, *job): index for index, job in pending.items()}
            try:
                while futures:
                    done, _ = wait(futures, return_when=FIRST_COMPLETED)
                    for future in done:
                        index = futures.pop(future)
                        row = future.result()
                        del pending[index]
                        on_done(index, row)
            except BrokenProcessPool:
                log.warning("a worker process died; rerunning its unfinished cells")
                for index in pending:
                    attempts[index] += 1
                    if attempts[index] > retries:
                        raise RuntimeError(f"cell {jobs[index][2]} failed {attempts[index]} times: its worker died") from None


def check_reachable(address: str, timeout: float = 5.0) -> None:
    """Refuse a HOST:PORT where nothing listens, at once (Ray's own client keeps retrying for
    minutes); "auto" and ray:// addresses are left to Ray."""
    host, sep, port = address.rpartition(":")
    if address == "auto" or "://" in address or not sep or not port.isdigit():
        return
    try:
        socket.create_connection((host, int(port)), timeout=timeout).close()
    except OSError as err:
        raise ValueError(f"--ray {address}: cannot reach a Ray cluster at {address!r} ({err.strerror or err}); start "
                         "one with `ray start --head` (after `ray get-auth-token --generate`, see the README) or drop "
                         "--ray") from None


def run_ray(jobs: list[Job], address: str, on_done: OnDone, retries: int = 2) -> None:
    """Ray tasks on the cluster at `address` ("auto": the one this machine belongs to); Ray reruns
    a task whose worker died (`max_retries`)."""
    try:
        import ray
    except ImportError:
        raise ValueError("--ray needs the ray package: pip install 'crowdnav[ray]'") from None
    check_reachable(address)
    try:
        ray.init(address=address, ignore_reinit_error=True, log_to_driver=False)
    except Exception as err:  # (ConnectionError, ValueError, Ray's own: an unreachable or unnamed cluster)
        where = "no Ray cluster runs on this machine" if address == "auto" else f"cannot reach a Ray cluster at {address!r}"
        raise ValueError(f"--ray {address}: {where} ({type(err).__name__}); start one with `ray start --head` "
                         "(after `ray get-auth-token --generate`, see the README) or drop --ray") from None
    task = ray.remote(max_retries=retries, num_cpus=1)(run_cell)
    refs = {task.remote(*job): index for index, job in enumerate(jobs)}
    try:
        while refs:
            done, _ = ray.wait(list(refs), num_returns=1)
            for ref in done:
                on_done(refs.pop(ref), ray.get(ref))
    finally:
        ray.shutdown()
