"""The numba decorator of crowdnav's kernels.

Kernels are cached on disk (a first run on a machine compiles them once; `crowdnav warmup` does it
ahead) and release the GIL while they run, so that `crowdnav.sim.env_threads` can run chunks of a
batch on several threads.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

from numba import njit

F = TypeVar("F", bound=Callable[..., Any])
_compile = njit(cache=True, nogil=True)


def kernel(function: F) -> F:
    """`function` compiled by numba (typed as itself, so that callers' arguments are checked)."""
    return cast(F, _compile(function))
