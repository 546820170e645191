"""The two numba decorators of crowdnav's kernels, both cached on disk.

A first run on a new machine compiles every kernel, and numba's wrappers are a large share of
that: a CPython wrapper adds about 4 ms of compiling per array argument
(`python benchmarks/bench_numba_wrappers.py`), also to a function that Python never calls; the
C-callable wrapper is never used at all. So:

- `kernel`: a function called from Python (it keeps the CPython wrapper);
- `helper`: a function called only from other kernels (no wrapper; Python cannot call it).

(`python benchmarks/compile_profile.py` times what a first run compiles.)
"""

from __future__ import annotations

from numba import njit

kernel = njit(cache=True, no_cfunc_wrapper=True)
helper = njit(cache=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
