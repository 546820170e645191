"""NumPy's PCG64 generator stepped inside numba kernels, so that a kernel draws exactly the
numbers `np.random.Generator.random()` would, from the same generator, and leaves it where the
Python draws would have left it.

A generator's state travels as four uint64 words (state high/low, increment high/low):
`read_state(rng)` before the kernel, `write_state(rng, words)` after it.
"""

from __future__ import annotations

import numpy as np
from numba import njit, uint64

from crowdnav.sim.jit import kernel

MULT_HIGH = np.uint64(2549297995355413924)  # PCG_DEFAULT_MULTIPLIER_128 (numpy/random/src/pcg64)
MULT_LOW = np.uint64(4865540595714422341)
MASK64 = (1 << 64) - 1


def read_state(rng: np.random.Generator) -> np.ndarray:
    """(4,) uint64 words of a PCG64 generator's state; raises for other bit generators."""
    state = rng.bit_generator.state
    if state["bit_generator"] != "PCG64":
        raise TypeError(f"expected a PCG64 generator, got {state['bit_generator']}")
    s, inc = state["state"]["state"], state["state"]["inc"]
    return np.array([s >> 64, s & MASK64, inc >> 64, inc & MASK64], dtype=np.uint64)


def generator_state(rng: np.random.Generator) -> list[int]:
    """A PCG64 generator's whole state as plain ints (state, increment, has_uint32, uinteger)."""
    state = rng.bit_generator.state
    if state["bit_generator"] != "PCG64":
        raise TypeError(f"expected a PCG64 generator, got {state['bit_generator']}")
    return [state["state"]["state"], state["state"]["inc"], state["has_uint32"], state["uinteger"]]


def generator_from_state(values: list[int]) -> np.random.Generator:
    """A PCG64 generator at the state a snapshot stored (`generator_state`)."""
    bit_generator = np.random.PCG64()
    bit_generator.state = {"bit_generator": "PCG64", "state": {"state": int(values[0]), "inc": int(values[1])},
                           "has_uint32": int(values[2]), "uinteger": int(values[3])}
    return np.random.Generator(bit_generator)


def write_state(rng: np.random.Generator, words: np.ndarray, empty_buffer: bool = False) -> None:
    """Set the generator's state words; its buffered 32-bit half stays, unless `empty_buffer` (as
    PCG64's `advance` leaves it)."""
    state = dict(rng.bit_generator.state)
    state["state"] = {"state": (int(words[0]) << 64) | int(words[1]), "inc": (int(words[2]) << 64) | int(words[3])}
    if empty_buffer:
        state["has_uint32"], state["uinteger"] = 0, 0
    rng.bit_generator.state = state


@njit(cache=True, inline="always")
def _mul_high(x, y):
    """High 64 bits of the 128-bit product of two uint64."""
    low32 = uint64(0xFFFFFFFF)
    x0, x1, y0, y1 = x & low32, x >> uint64(32), y & low32, y >> uint64(32)
    w0 = x0 * y0
    t = x1 * y0 + (w0 >> uint64(32))
    w1 = (t & low32) + x0 * y1
    return x1 * y1 + (t >> uint64(32)) + (w1 >> uint64(32))


@kernel
def next_uint64(words):
    """Advance the state (words, in place) one step and return PCG64's XSL-RR output."""
    high, low, inc_high, inc_low = words[0], words[1], words[2], words[3]
    new_high = _mul_high(low, MULT_LOW) + low * MULT_HIGH + high * MULT_LOW
    new_low = low * MULT_LOW
    added = new_low + inc_low
    new_high = new_high + inc_high + (uint64(1) if added < new_low else uint64(0))
    words[0], words[1] = new_high, added
    value = new_high ^ added
    rotation = new_high >> uint64(58)
    return (value >> rotation) | (value << ((uint64(64) - rotation) & uint64(63)))


@kernel
def next_double(words):
    """`Generator.random()`: 53 random bits as a float in [0, 1)."""
    return float(next_uint64(words) >> uint64(11)) * (1.0 / 9007199254740992.0)


@kernel
def uniform(words, low, high):
    """`Generator.uniform(low, high)`."""
    return low + (high - low) * next_double(words)
