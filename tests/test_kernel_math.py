"""The kernels compute goal distances and gaps with numba's hypot where NumPy's once did: the
episodes a seed plays (and every shipped result) stay the same only while the two agree bit for
bit. NumPy's arctan2 is vectorised with its own code on some CPUs, so it stays in NumPy."""

import numpy as np
from numba import njit


@njit(cache=True)
def _kernel_hypot(y, x):
    out = np.empty_like(y)
    for i in range(y.size):
        out[i] = np.hypot(y[i], x[i])
    return out


def test_numbas_hypot_is_numpys_bit_for_bit():
    rng = np.random.default_rng(0)
    y, x = rng.normal(size=(2, 200_000)) * rng.choice([1e-3, 1.0, 30.0], size=(2, 200_000))
    np.testing.assert_array_equal(_kernel_hypot(y, x), np.hypot(y, x))
