"""The simulation's randomness: a 64-bit integer state, advanced once per tick.

No `random` module: the state is part of the game state (saved, loaded, checksummed),
and every draw is a pure function of that state and a salt, so anything that reads it
(the CPU fighter) needs no memory of its own and a replay reproduces it exactly.
SplitMix64 (Steele, Lea and Flood, 2014) is small, fast in pure Python and well mixed.
"""

from __future__ import annotations

MASK64 = (1 << 64) - 1
GOLDEN = 0x9E3779B97F4A7C15


def mix(value: int) -> int:
    """SplitMix64's finaliser: a bijective scramble of 64 bits."""
    z = value & MASK64
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
    return z ^ (z >> 31)


def seed_state(seed: int) -> int:
    return mix(seed & MASK64)


def advance(state: int) -> int:
    """The next tick's RNG state."""
    return (state + GOLDEN) & MASK64


def draw(state: int, *salt: int) -> float:
    """A number in [0, 1) from the state and a salt (player, purpose, time window...)."""
    z = state
    for s in salt:
        z = mix(z ^ ((s * GOLDEN) & MASK64))
    return (mix(z) >> 11) * (1.0 / (1 << 53))
