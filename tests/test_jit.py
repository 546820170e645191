"""crowdnav's numba decorators: a helper (compiled without a CPython wrapper) refuses a call from
Python with a clear error instead of crashing the interpreter, and still works from kernels."""

import numpy as np
import pytest

from crowdnav.sim.collision import step_geometry, step_geometry_from_python


def test_a_helper_called_from_python_raises_and_its_kernel_twin_computes():
    e, n = 1, 3
    robot = (np.zeros((e, 2)), np.zeros((e, 2)), np.full(e, 0.3), np.array([[0.0, 4.0]]))
    humans = (np.array([[[1.0, 0.0], [0.0, 2.0], [5.0, 5.0]]]), np.zeros((e, n, 2)), np.full((e, n), 0.3),
              np.ones((e, n), dtype=bool))
    out = (np.empty((e, n)), np.empty(e), np.empty((e, 2)), np.empty(e), np.empty(e))
    with pytest.raises(TypeError, match="step_geometry is a crowdnav helper kernel"):
        step_geometry(*robot, *humans, 0.25, *out)
    step_geometry_from_python(*robot, *humans, 0.25, *out)  # the same helper, called from a kernel
    gaps, min_gap = out[0], out[1]
    np.testing.assert_allclose(gaps[0], [0.4, 1.4, np.hypot(5, 5) - 0.6])
    assert min_gap[0] == pytest.approx(0.4)
