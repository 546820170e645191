"""How an episode step ends, as small integer codes that batch into arrays."""

from __future__ import annotations

from enum import IntEnum


class Outcome(IntEnum):
    RUNNING = 0
    SUCCESS = 1
    COLLISION = 2
    TIMEOUT = 3


# Plain ints for per-step array code: looking up an IntEnum member costs about a microsecond.
RUNNING, SUCCESS, COLLISION, TIMEOUT = (int(o) for o in Outcome)
