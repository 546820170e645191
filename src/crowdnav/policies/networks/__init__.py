"""Value networks over the joint robot-crowd state, by policy name."""

from __future__ import annotations

from typing import Any

from torch import nn

from crowdnav.policies.networks.cadrl import CADRL
from crowdnav.policies.networks.lstm_rl import LSTMRL
from crowdnav.policies.networks.sarl import LMSARL, SARL

NETWORKS: dict[str, type[nn.Module]] = {"cadrl": CADRL, "lstm_rl": LSTMRL, "sarl": SARL, "lm_sarl": LMSARL}


def make_network(name: str, **options: Any) -> nn.Module:
    """The network `name`; `options` are its constructor's keywords (LM-SARL: local_map)."""
    if name not in NETWORKS:
        raise ValueError(f"unknown value network {name!r}; choose one of {sorted(NETWORKS)}")
    return NETWORKS[name](**options)


__all__ = ["CADRL", "LSTMRL", "SARL", "LMSARL", "NETWORKS", "make_network"]
