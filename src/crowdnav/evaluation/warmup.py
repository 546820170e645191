"""Compile crowdnav's numba kernels once per machine, ahead of use.

numba caches every compiled kernel on disk; a first run on a new machine (or after an upgrade)
compiles the kernels it needs, which takes tens of seconds. `warm_up` plays a few steps of every
shipped preset with every scripted policy, and of a value planner's lookahead, so that all of
them land in the cache (what an install script or a container build runs: `crowdnav warmup`).
A stamp beside numba's cache, keyed by crowdnav's sources and the numba version, tells whether
this machine has compiled them already (`kernels_compiled`), so that a first run can say why it is
slow.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numba
from tqdm import tqdm

import crowdnav
from crowdnav.envs.rollout import run_episodes
from crowdnav.presets import load_preset, preset_names
from crowdnav.sim.splits import case_seed

SCRIPTED = ("orca", "social_force", "linear")
STEPS = 3  # per episode: enough to go through every kernel of a step


def _sources_key() -> str:
    """A digest of crowdnav's modules and numba's version: a change of either compiles again."""
    digest = hashlib.sha256(numba.__version__.encode())
    package = Path(crowdnav.__file__).parent
    for path in sorted(package.rglob("*.py")):
        digest.update(path.relative_to(package).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def stamp_path() -> Path:
    """Where the stamp lies: numba's cache directory when one is set (NUMBA_CACHE_DIR), else the
    user's cache directory."""
    cache_dir = getattr(numba.config, "CACHE_DIR", "")  # (set from NUMBA_CACHE_DIR when numba loads)
    root = Path(cache_dir) if cache_dir else Path(
        os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "crowdnav"
    return root / f"kernels-{_sources_key()}.stamp"


def kernels_compiled() -> bool:
    """Whether this machine has compiled the kernels of this crowdnav (a run or `warm_up` did)."""
    return stamp_path().exists()


def mark_compiled() -> None:
    """Record that the kernels are compiled (a machine whose cache cannot be written just keeps
    saying so)."""
    path = stamp_path()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.touch()
    except OSError:
        pass


def warmup_tasks() -> list[tuple[str, str]]:
    """(preset, policy) pairs whose episodes go through every kernel: each preset with each
    scripted policy, and SARL's lookahead on the CrowdNav preset."""
    return [(preset, policy) for preset in preset_names() for policy in SCRIPTED] + [("crowdnav", "sarl")]


def warm_up(progress: bool = True) -> int:
    """Play STEPS steps of two episodes of every warmup task, compiling what is not cached yet, and
    mark the kernels compiled. Returns the number of tasks."""
    from crowdnav.policies import make_policy  # (torch, for the value planner's task)

    tasks = warmup_tasks()
    for preset, policy_name in tqdm(tasks, desc="compiling kernels", unit="task", disable=not progress):
        config = load_preset(preset)
        policy = make_policy(policy_name, config)
        seeds = [case_seed(config.splits, "test", k) for k in range(2)]
        run_episodes(config, lambda: policy, seeds, max_steps=STEPS, progress=False)
    mark_compiled()
    return len(tasks)
