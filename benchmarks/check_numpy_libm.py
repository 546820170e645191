"""Which math functions a numba kernel computes bit for bit as NumPy does on this CPU, over
random inputs: what decides which steps of the simulator may move into kernels without changing
the episodes a seed plays.

Each NumPy ufunc is compared with the same function called element by element inside an
`@njit` loop (what a kernel computes). NumPy vectorises some ufuncs with its own SIMD code (on
AVX-512 CPUs arctan2 among them), numba calls the C library.

    python benchmarks/check_numpy_libm.py [--samples 1000000]
"""

from __future__ import annotations

import argparse

import numpy as np
from numba import njit

from common import machine


@njit(cache=True)
def _binary(y, x, which):
    out = np.empty_like(y)
    for i in range(y.size):
        out[i] = np.hypot(y[i], x[i]) if which == 0 else np.arctan2(y[i], x[i])
    return out


@njit(cache=True)
def _unary(x, which):
    out = np.empty_like(x)
    for i in range(x.size):
        out[i] = np.sin(x[i]) if which == 0 else np.cos(x[i]) if which == 1 else np.sqrt(x[i])
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    y, x = rng.normal(size=(2, args.samples))
    angles = rng.uniform(-10.0, 10.0, args.samples)
    print(machine())
    cases = (("hypot", np.hypot(y, x), _binary(y, x, 0)), ("arctan2", np.arctan2(y, x), _binary(y, x, 1)),
             ("sin", np.sin(angles), _unary(angles, 0)), ("cos", np.cos(angles), _unary(angles, 1)),
             ("sqrt", np.sqrt(np.abs(y)), _unary(np.abs(y), 2)))
    for name, numpy_values, kernel_values in cases:
        differ = numpy_values != kernel_values
        ulps = np.abs(numpy_values[differ] - kernel_values[differ]) / np.spacing(np.abs(kernel_values[differ]))
        print(f"{name}: {differ.mean():.2%} of {args.samples} inputs differ, by at most "
              f"{ulps.max() if differ.any() else 0:.0f} ulp")


if __name__ == "__main__":
    main()
