"""The two numba decorators of crowdnav's kernels, both cached on disk.

A first run on a new machine compiles every kernel, and numba's wrappers are a large share of
that: a CPython wrapper adds about 4 ms of compiling per array argument
(`python benchmarks/bench_numba_wrappers.py`), also to a function that Python never calls; the
C-callable wrapper is never used at all. So:

- `kernel`: a function called from Python (it keeps the CPython wrapper, which releases the GIL
  while the kernel runs: `crowdnav.sim.env_threads` runs chunks of a batch on several threads);
- `helper`: a function called only from other kernels (no wrapper; called from Python it raises
  TypeError, where numba's own dispatcher would crash the interpreter).

(`python benchmarks/compile_profile.py` times what a first run compiles.)

Both load cached code without numba's compiler registries (`QuickLoadingCache`): a warm run
compiles nothing, and importing those registries was over a quarter of its time
(BENCHMARKS.md, 2026-12-17 afternoon).
"""

from __future__ import annotations

from typing import Any, Callable

from numba import njit
from numba.core.caching import FunctionCache
from numba.core.registry import CPUDispatcher
from numba.core.runtime import rtsys


# What crowdnav's decorators compile with, beyond numba's defaults: part of every cache entry's key,
# since numba's own key (signature, CPU, bytecode) leaves the flags out, and a kernel cached before
# crowdnav released the GIL would otherwise load still holding it.
COMPILE_FLAGS = "nogil kernels, no cfunc wrappers"


class QuickLoadingCache(FunctionCache):
    """numba's disk cache of one function, loading from it without refreshing the target context,
    its entries keyed also by COMPILE_FLAGS.

    numba's `load_overload` first refreshes the context: it imports and installs every lowering
    registry of its compiler (about 0.4 s, once per process), which loaded code never uses;
    running it needs only numba's runtime, initialised here. A compile still refreshes the context
    itself (`numba.core.compiler.compile_extra`), so nothing is missing when a kernel must compile.
    """

    def _index_key(self, sig: Any, codegen: Any) -> Any:
        return (*super()._index_key(sig, codegen), COMPILE_FLAGS)

    def load_overload(self, sig: Any, target_context: Any) -> Any:
        rtsys.initialize(target_context)
        with self._guard_against_spurious_io_errors():
            return self._load_overload(sig, target_context)


def _quick_loading(dispatcher: CPUDispatcher) -> CPUDispatcher:
    """`dispatcher` with its cache loading through QuickLoadingCache, where numba's internals are
    those it was written for (another numba version keeps numba's own loading)."""
    cache = getattr(dispatcher, "_cache", None)
    if type(cache) is FunctionCache and all(hasattr(cache, name) for name in ("_load_overload", "_index_key",
                                                                              "_guard_against_spurious_io_errors")):
        cache.__class__ = QuickLoadingCache  # a subclass adding no state: only loading and keys change
    return dispatcher


_wrapped = njit(cache=True, no_cfunc_wrapper=True, nogil=True)
_unwrapped = njit(cache=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)


def kernel(func: Callable) -> CPUDispatcher:
    return _quick_loading(_wrapped(func))


class HelperDispatcher(CPUDispatcher):
    """A helper's dispatcher: jitted callers compile and link it as any other; Python gets an error."""

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        raise TypeError(f"{self.py_func.__module__}.{self.py_func.__qualname__} is a crowdnav helper kernel, "
                        "callable only from other jitted functions (it has no CPython wrapper)")


def helper(func: Callable) -> HelperDispatcher:
    dispatcher = _quick_loading(_unwrapped(func))
    if isinstance(dispatcher, CPUDispatcher):  # (with NUMBA_DISABLE_JIT=1, numba returns `func` itself)
        dispatcher.__class__ = HelperDispatcher  # the same object layout: only the call from Python changes
    return dispatcher
