"""Sweeps: grids of train-and-evaluate (or evaluate-only) cells, run serially, on local worker
processes or as Ray tasks on a cluster, with the same results whichever runs them."""

from crowdnav.sweeps.spec import SweepSpec, SweepSpecError, load_spec
from crowdnav.sweeps.sweep import run_sweep

__all__ = ["SweepSpec", "SweepSpecError", "load_spec", "run_sweep"]
