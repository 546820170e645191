"""Files holding trained value networks: written by training, read by the learned policies."""

from __future__ import annotations

import hashlib
import io
import os
import tempfile
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from torch import nn

# torch is imported where a file is read or written, so that scripted robots never load it.

MODEL_FILE = "model.pt"  # in a training directory: the best network on validation
PRETRAINED_DIR = Path(__file__).parent / "pretrained"


class ModelFileError(ValueError):
    """A model file that cannot be used."""


def save_atomic(obj: Any, path: str | Path) -> None:
    """torch.save to a temporary file beside `path`, then rename: a crash never leaves half a file."""
    import torch

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    torch.save(obj, tmp)
    os.replace(tmp, path)


def save_model(path: str | Path, policy: str, network: nn.Module, info: dict[str, Any],
               options: dict[str, Any] | None = None) -> None:
    """`options`: the keywords `make_network` built the network with (LM-SARL's map layout)."""
    save_atomic({"policy": policy, "state_dict": network.state_dict(), "options": options or {}, "info": info}, path)


def read_model_file(path: str | Path, policy: str | None = None) -> dict[str, Any]:
    """The dict stored in a model file (tensors and plain values only: loading never runs code),
    with "sha256", the checksum of the bytes it was read from."""
    import torch

    path = Path(path)
    try:
        raw = path.read_bytes()  # read once: the checksum is of the very weights loaded
        with warnings.catch_warnings():  # (torch warns about the pickle protocol of files it then refuses)
            warnings.simplefilter("ignore")
            data = torch.load(io.BytesIO(raw), map_location="cpu", weights_only=True)  # a model file never runs code
    except FileNotFoundError:
        raise ModelFileError(f"no model at {path}") from None
    except IsADirectoryError:
        raise ModelFileError(f"{path} is a directory without a {MODEL_FILE}") from None
    except Exception as err:  # torch raises many kinds for a corrupt file; its advice to load
        # untrusted files with weights_only=False is never passed on
        kind = "holds objects other than tensors and plain values" if "weights_only" in str(err) else "is not a torch file"
        raise ModelFileError(f"{path} is not a crowdnav model: it {kind} ({type(err).__name__}); give a model.pt "
                             "written by `crowdnav train` or a training directory") from None
    if not isinstance(data, dict) or {"policy", "state_dict"} - set(data):
        raise ModelFileError(f"{path} is not a crowdnav model (no policy or weights inside)")
    if policy is not None and data["policy"] != policy:
        raise ModelFileError(f"{path} holds a {data['policy']} model, not {policy}")
    return {**data, "sha256": hashlib.sha256(raw).hexdigest()}


def load_model(path: str | Path, policy: str | None = None) -> tuple[nn.Module, dict[str, Any]]:
    """The value network stored at `path` (a model file, or a training directory holding model.pt)."""
    from crowdnav.policies.networks import make_network

    path = Path(path)
    if path.is_dir():
        path = path / MODEL_FILE
    data = read_model_file(path, policy)
    try:
        network = make_network(data["policy"], **data.get("options", {}))
    except (TypeError, ValueError) as err:
        raise ModelFileError(f"{path}: cannot build its {data['policy']} network: {err}") from None
    try:
        network.load_state_dict(data["state_dict"])
    except RuntimeError as err:
        raise ModelFileError(f"{path}: weights do not fit the {data['policy']} network: {err}") from None
    network.eval()
    return network, {**data.get("info", {}), "sha256": data["sha256"]}


def pretrained_path(policy: str) -> Path:
    """Where the model of `policy` shipped with the package lies."""
    return PRETRAINED_DIR / f"{policy}.pt"
