"""Disjoint seed ranges for validation, test and training episodes ("test case k" = one seed)."""

from __future__ import annotations

import numpy as np

from crowdnav.sim.config import SplitConfig

SPLITS = ("val", "test", "train")
TRAIN_SPAN = 2**31  # seeds available to the train split


def split_start(splits: SplitConfig, split: str) -> int:
    """The first seed of `split` (val, test or train)."""
    if split not in SPLITS:
        raise ValueError(f"unknown split {split!r}; choose one of {list(SPLITS)}")
    return {"val": 0, "test": splits.val, "train": splits.val + splits.test}[split]


def split_size(splits: SplitConfig, split: str) -> int | None:
    """Number of cases in a split; None for the open-ended train split."""
    split_start(splits, split)
    return {"val": splits.val, "test": splits.test, "train": None}[split]


def case_seed(splits: SplitConfig, split: str, case: int) -> int:
    """The seed of case `case` of `split`."""
    size = split_size(splits, split)
    if case < 0 or (size is not None and case >= size):
        raise ValueError(f"case {case} is outside the {split} split (size {size})")
    return split_start(splits, split) + case


def split_of(splits: SplitConfig, seed: int) -> str:
    """The split a seed belongs to."""
    if seed < splits.val:
        return "val"
    return "test" if seed < splits.val + splits.test else "train"


def random_train_seed(rng: np.random.Generator, splits: SplitConfig) -> int:
    """A seed of the training split drawn from `rng`."""
    return split_start(splits, "train") + int(rng.integers(0, TRAIN_SPAN))
