"""crowdnav's .npz writer against NumPy's: `np.load` reads back every array as `np.savez` would
have stored it, the archive is a valid zip, and what needs zip64 goes to `np.savez`."""

import zipfile

import numpy as np
import pytest

from crowdnav.sim import npz
from crowdnav.sim.npz import npz_bytes, write_npz_atomic


def arrays_of_every_kind():
    rng = np.random.default_rng(0)
    grid = rng.normal(size=(4, 3))
    return {
        "float": rng.normal(size=(7, 5, 2)), "int8": np.array([-1, 0, 3], dtype=np.int8),
        "int64": np.arange(6, dtype=np.int64).reshape(2, 3), "bool": rng.random(9) < 0.5,
        "scalar": np.array(0.25), "seed": np.array(123456789), "text": np.array("collision"),
        "empty": np.zeros((0, 4)), "fortran": np.asfortranarray(grid), "strided": grid[:, ::2],
        "big_endian": np.arange(3, dtype=">f8"), "unicode_né": np.array([1.5, 2.5], dtype=np.float32),
        "nan_inf": np.array([np.nan, np.inf, -np.inf, -0.0]),
    }


def test_numpy_reads_back_every_array_as_it_reads_np_savez(tmp_path):
    arrays = arrays_of_every_kind()
    np.savez(tmp_path / "numpy.npz", **arrays)
    write_npz_atomic(tmp_path / "ours.npz", arrays)
    with np.load(tmp_path / "numpy.npz") as theirs, np.load(tmp_path / "ours.npz") as ours:
        assert ours.files == theirs.files == list(arrays)
        for key in arrays:
            assert ours[key].dtype == theirs[key].dtype and ours[key].shape == theirs[key].shape, key
            np.testing.assert_array_equal(ours[key], theirs[key], strict=True)
            assert ours[key].tobytes() == theirs[key].tobytes(), key  # bit for bit (-0.0, NaN)
    with zipfile.ZipFile(tmp_path / "ours.npz") as archive:
        assert archive.testzip() is None
        assert {i.compress_type for i in archive.infolist()} == {zipfile.ZIP_STORED}
    assert not list(tmp_path.glob("*.tmp.npz"))


def test_the_same_arrays_give_the_same_bytes_and_objects_are_refused():
    assert npz_bytes(arrays_of_every_kind()) == npz_bytes(arrays_of_every_kind())
    with pytest.raises(ValueError, match="no Python objects"):
        npz_bytes({"objects": np.array([{}, None], dtype=object)})


def test_what_needs_zip64_goes_to_np_savez(tmp_path, monkeypatch):
    assert npz_bytes({f"a{k}": np.zeros(0) for k in range(0x10000)}) is None  # more members than it counts
    monkeypatch.setattr(npz, "npz_bytes", lambda arrays: None)
    write_npz_atomic(tmp_path / "r.npz", {"x": np.arange(3)})
    with np.load(tmp_path / "r.npz") as back:
        np.testing.assert_array_equal(back["x"], np.arange(3))
