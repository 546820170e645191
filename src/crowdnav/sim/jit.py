"""The numba decorator of crowdnav's kernels.

Kernels are cached on disk (a first run on a machine compiles them once; `crowdnav warmup` does it
ahead) and release the GIL while they run, so that `crowdnav.sim.env_threads` can run chunks of a
batch on several threads.
"""

from __future__ import annotations

from numba import njit

kernel = njit(cache=True, nogil=True)
