"""Uncompressed .npz files, as `np.savez` writes them, built in memory and written atomically.

An evaluation writes one record per episode, each of about twenty small arrays, and `np.savez`
spends most of its time in `zipfile`'s per-member bookkeeping: it wrote 500 records about three
times as slowly as this module (`python benchmarks/bench_records.py`). An archive here is a plain
zip of STORED `.npy` members (NumPy's own headers, `numpy.lib.format`), which `np.load` reads as
it reads `np.savez`'s (`tests/test_npz.py`); what needs zip's 64-bit extensions (2 GiB, 65535
members, where `zipfile` starts using them) goes to `np.savez`.
"""

from __future__ import annotations

import io
import struct
import zlib
from pathlib import Path

import numpy as np
from numpy.lib import format as npy_format

_ZIP64_FROM = (1 << 31) - 1  # sizes and offsets from which zipfile writes zip64 records
_VERSION = 20  # the zip version needed for STORED members
_MADE_BY = 3 << 8 | _VERSION  # (Unix: the external attributes hold the file mode)
_DOS_DATE = 1 << 5 | 1  # 1980-01-01, the format's first day: the same arrays give the same bytes
_UTF8_NAME = 0x800


def _npy(array: np.ndarray) -> bytes:
    """`array` as a .npy file (what `np.save` writes)."""
    if array.dtype.hasobject:
        raise ValueError("an .npz written here holds no Python objects (they would need pickling)")
    header = io.BytesIO()
    npy_format.write_array_header_1_0(header, npy_format.header_data_from_array_1_0(array))
    fortran = array.flags.f_contiguous and not array.flags.c_contiguous  # as the header says
    return header.getvalue() + array.tobytes(order="F" if fortran else "C")


def npz_bytes(arrays: dict[str, np.ndarray]) -> bytes | None:
    """The .npz archive of `arrays` (name -> array), or None where it needs zip64."""
    parts, directory, offset = [], [], 0
    for key, value in arrays.items():
        name, data = (key + ".npy").encode("utf-8"), _npy(np.asanyarray(value))
        flags = 0 if name.isascii() else _UTF8_NAME
        crc = zlib.crc32(data)
        local = struct.pack("<4s5H3L2H", b"PK\x03\x04", _VERSION, flags, 0, 0, _DOS_DATE, crc, len(data),
                            len(data), len(name), 0)
        directory.append(struct.pack("<4s6H3L5H2L", b"PK\x01\x02", _MADE_BY, _VERSION, flags, 0, 0, _DOS_DATE, crc,
                                     len(data), len(data), len(name), 0, 0, 0, 0, 0o600 << 16, offset) + name)
        parts += [local, name, data]
        offset += len(local) + len(name) + len(data)
    central = b"".join(directory)
    if offset + len(central) > _ZIP64_FROM or len(directory) > 0xFFFF:
        return None
    end = struct.pack("<4s4H2LH", b"PK\x05\x06", 0, 0, len(directory), len(directory), len(central), offset, 0)
    return b"".join(parts) + central + end


def write_npz_atomic(path: str | Path, arrays: dict[str, np.ndarray]) -> None:
    """Write `arrays` to `path` as an uncompressed .npz: a temporary file beside it, then a rename,
    so that a reader never meets half a file."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp.npz")
    data = npz_bytes(arrays)
    if data is None:
        np.savez(tmp, **arrays)  # type: ignore[arg-type]  # (numpy's stub types **kwds like allow_pickle)
    else:
        tmp.write_bytes(data)
    tmp.replace(path)
