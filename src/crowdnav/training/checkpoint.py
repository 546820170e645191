"""Reading training checkpoints: tensors and plain values only, so loading one never runs code."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch


def read_checkpoint(path: Path) -> dict[str, Any]:
    """A checkpoint's state, written by `crowdnav.policies.model_files.save_atomic`."""
    try:
        return torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # torch raises many kinds for a corrupt or foreign file
        raise ValueError(f"{path} is not a readable crowdnav checkpoint ({type(err).__name__}: {err}); "
                         "checkpoints written before this version cannot be resumed safely") from None
