"""The two numba decorators of crowdnav's kernels, both cached on disk.

A first run on a new machine compiles every kernel, and numba's wrappers are a large share of
that: a CPython wrapper adds about 4 ms of compiling per array argument
(`python benchmarks/bench_numba_wrappers.py`), also to a function that Python never calls; the
C-callable wrapper is never used at all. So:

- `kernel`: a function called from Python (it keeps the CPython wrapper);
- `helper`: a function called only from other kernels (no wrapper; called from Python it raises
  TypeError, where numba's own dispatcher would crash the interpreter).

(`python benchmarks/compile_profile.py` times what a first run compiles.)
"""

from __future__ import annotations

from typing import Any, Callable

from numba import njit
from numba.core.registry import CPUDispatcher

kernel = njit(cache=True, no_cfunc_wrapper=True)
_unwrapped = njit(cache=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)


class HelperDispatcher(CPUDispatcher):
    """A helper's dispatcher: jitted callers compile and link it as any other; Python gets an error."""

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        raise TypeError(f"{self.py_func.__module__}.{self.py_func.__qualname__} is a crowdnav helper kernel, "
                        "callable only from other jitted functions (it has no CPython wrapper)")


def helper(func: Callable) -> HelperDispatcher:
    dispatcher = _unwrapped(func)
    dispatcher.__class__ = HelperDispatcher  # the same object layout: only the call from Python changes
    return dispatcher
