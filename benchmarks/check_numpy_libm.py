"""How often NumPy's hypot and arctan2 differ from the C library's (what numba calls) on this CPU,
over random inputs: why the simulator keeps these two in NumPy (a jitted version would change
the episodes a seed plays on CPUs where NumPy vectorises them, e.g. with AVX-512).

    python benchmarks/check_numpy_libm.py [--samples 1000000]
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from common import machine


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    y, x = rng.normal(size=(2, args.samples))
    print(machine())
    for name, ours, libm in (("hypot", np.hypot, math.hypot), ("arctan2", np.arctan2, math.atan2)):
        numpy_values = ours(y, x)
        libm_values = np.array([libm(a, b) for a, b in zip(y.tolist(), x.tolist())])
        differ = numpy_values != libm_values
        ulps = np.abs(numpy_values[differ] - libm_values[differ]) / np.spacing(np.abs(libm_values[differ]))
        print(f"{name}: {differ.mean():.2%} of {args.samples} inputs differ, by at most {ulps.max() if differ.any() else 0:.0f} ulp")


if __name__ == "__main__":
    main()
