"""How an episode step ends: an extensible table of outcomes with small integer codes.

Each outcome says whether it ends the episode, whether it counts as a success, and whether it is a
truncation (the time limit) rather than a termination. Every consumer (envs, metrics, summaries,
pictures) reads this table, so a new rule registers its outcome once:

    INTRUSION = register_outcome("intrusion", ends_episode=True, success=False)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class OutcomeKind:
    """One row of the outcome table: its code and name, whether it ends the episode, counts as a
    success, or is the clock running out."""

    code: int
    name: str
    ends_episode: bool
    success: bool
    truncation: bool  # ended by the clock (Gymnasium's `truncated`), not by what happened


_KINDS: list[OutcomeKind] = []
MAX_OUTCOMES = 127  # codes are int8
# Lookup arrays indexed by code, rebuilt on registration (the env reads them every step).
_NAMES = np.array([], dtype=str)
_ENDS = np.zeros((2, 0), dtype=bool)  # per code: terminates (ends, not by the clock), truncates


def register_outcome(name: str, *, ends_episode: bool = True, success: bool = False, truncation: bool = False) -> int:
    """The code of outcome `name`, registering it if new; the same name must keep its properties."""
    for kind in _KINDS:
        if kind.name == name:
            if (kind.ends_episode, kind.success, kind.truncation) != (ends_episode, success, truncation):
                raise ValueError(f"outcome {name!r} is already registered with other properties: {kind}")
            return kind.code
    if len(_KINDS) >= MAX_OUTCOMES:
        raise ValueError(f"at most {MAX_OUTCOMES} outcomes can be registered")
    _KINDS.append(OutcomeKind(len(_KINDS), name, ends_episode, success, truncation))
    global _NAMES, _ENDS
    _NAMES = np.array([k.name for k in _KINDS])
    _ENDS = np.array([[k.ends_episode and not k.truncation for k in _KINDS], [k.truncation for k in _KINDS]])
    return len(_KINDS) - 1


RUNNING = register_outcome("running", ends_episode=False)
SUCCESS = register_outcome("success", success=True)
COLLISION = register_outcome("collision")
TIMEOUT = register_outcome("timeout", truncation=True)


def outcome_kind(name_or_code: str | int) -> OutcomeKind:
    """The outcome an episode-end name or code stands for."""
    if isinstance(name_or_code, (int, np.integer)):
        if 0 <= int(name_or_code) < len(_KINDS):
            return _KINDS[int(name_or_code)]
    else:
        for kind in _KINDS:
            if kind.name == name_or_code:
                return kind
    raise ValueError(f"unknown outcome {name_or_code!r}; registered: {[k.name for k in _KINDS]}")


def outcome_name(code: int) -> str:
    """The name of one outcome code."""
    return _KINDS[code].name


def outcome_names(codes: np.ndarray) -> np.ndarray:
    """Names (same shape) of an array of outcome codes."""
    return _NAMES[codes]


def episode_end(codes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(terminated, truncated) boolean arrays for an array of outcome codes."""
    return _ENDS[0][codes], _ENDS[1][codes]


def end_table() -> np.ndarray:
    """`episode_end`'s lookup for kernels: (2, codes) whether each code terminates, truncates."""
    return _ENDS
