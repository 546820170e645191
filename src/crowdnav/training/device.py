"""Where training runs: `auto` takes a GPU when torch sees one, else the CPU."""

from __future__ import annotations

from typing import Literal

import torch

DEVICES = ("auto", "cpu", "cuda")
Device = Literal["auto", "cpu", "cuda"]


def resolve_device(device: str) -> str:
    """The torch device ("cpu" or "cuda") for a `--device` choice; a clear error for an unknown
    name or a GPU that torch cannot see."""
    if device not in DEVICES:
        raise ValueError(f"unknown device {device!r}; choose one of {list(DEVICES)}")
    if device == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    if device == "cuda" and not torch.cuda.is_available():
        raise ValueError("--device cuda: torch sees no GPU here (torch.cuda.is_available() is False); "
                         "use --device auto or cpu")
    return device
