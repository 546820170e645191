"""Writing results: output directories, resolved config, package version and git revision."""

from __future__ import annotations

import hashlib
import os
import platform
import subprocess
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import yaml

import crowdnav
from crowdnav.atomic_files import write_json_atomic, write_text_atomic
from crowdnav.sim.config import SimConfig


def check_output_dir(path: str | Path, marker: str, overwrite: bool = False) -> Path:
    """Make sure results can be written to directory `path` before any work starts.

    Refuses a path that is a file, an unwritable place, and (unless `overwrite`) a directory that
    already holds a run (its `marker` file exists).
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ValueError(f"{path} is a file, not a directory for results")
    if (path / marker).exists() and not overwrite:
        raise ValueError(f"{path} already holds a run ({marker}): pass --overwrite to replace it or pick another --out")
    other = [name for name in TRAINING_FILES if (path / name).exists()]
    if other:
        raise ValueError(f"{path} holds a training run ({', '.join(other)}): give the results their own --out")
    try:
        path.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=path, prefix=".write-test.")
        os.close(fd)
        os.unlink(probe)
    except OSError as err:
        raise ValueError(f"cannot write results to {path}: {err.strerror}") from None
    return path


TRAINING_FILES = ("checkpoint.pt", "metrics.csv", "train_config.yaml")  # what marks a training directory


def file_sha256(path: str | Path) -> str:
    """The SHA-256 of a file's bytes: which weights an evaluation used, even of a run still training."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def machine_description() -> str:
    """CPU (with its widest x86 vector extension: hosts of one VM kind differ, and so do speeds
    and torch's kernels), cores, Python and NumPy: the machine a table was measured on."""
    return (f"{platform.processor() or platform.machine()} ({vector_isa()}), {os.cpu_count()} cores, "
            f"Python {platform.python_version()}, numpy {np.__version__}")


def vector_isa() -> str:
    """The widest x86 vector extension the CPU has."""
    try:
        with open("/proc/cpuinfo") as cpuinfo:
            flags = next(line for line in cpuinfo if line.startswith("flags")).split()
    except (OSError, StopIteration):
        return "unknown ISA"
    return next((name for flag, name in (("avx512f", "AVX-512"), ("avx2", "AVX2")) if flag in flags), "no AVX2")


def git_revision() -> str:
    """The git commit of the installed source tree, or 'unknown' outside a checkout."""
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=Path(crowdnav.__file__).parent,
                             capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return out.stdout.strip() if out.returncode == 0 else "unknown"


def write_run_metadata(out_dir: str | Path, config: SimConfig, extra: dict[str, Any]) -> None:
    """config.yaml (the resolved setting) and run.json (version, git revision, command options)."""
    out_dir = Path(out_dir)
    write_text_atomic(out_dir / "config.yaml", yaml.safe_dump(config.model_dump(mode="json"), sort_keys=False))
    write_json_atomic(out_dir / "run.json", {"crowdnav_version": crowdnav.__version__,
                                             "git_revision": git_revision(), **extra})
