"""Controllers without a device: the CPU, a replay's recorded inputs, a player who does
nothing, a scripted pattern, seeded random presses. Each gives one player's buttons for
the tick a state is about to run (the `session.Controller` protocol); devices live in
`game.app`.

A pattern as the command line writes it (`pattern:P*2,.*8`) is a loop of steps, each a
button set and how many ticks it is held: letters U D B F (directions, relative to
facing: F towards the opponent) and P K G, or `.` for nothing, then `*TICKS`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from game.random_presses import RandomPresses
from game.sim.cpu import LEVEL_ALIASES, LEVELS, cpu_input, level_named
from game.sim.inputs import (
    TickInput,
    parse_pattern,
)
from game.sim.state import GameState
from game.sim.tables import clip


@dataclass(frozen=True)
class CpuController:
    """The CPU policy at a level: a pure function of the state."""

    level: str = "normal"  # "1" to "8", or easy / normal / hard (2, 4, 6)

    def __post_init__(self) -> None:
        if self.level not in LEVELS and self.level not in LEVEL_ALIASES:
            known = ", ".join([*LEVELS, *LEVEL_ALIASES])
            raise ValueError(f"unknown CPU level {clip(self.level)!r} (known: {known})")

    @property
    def label(self) -> str:
        return f"cpu:{self.level}"

    def buttons(self, state: GameState, player: int) -> int:
        return cpu_input(state, player, level_named(self.level))


@dataclass(frozen=True)
class IdleController:
    """Presses nothing, ever."""

    label: str = "idle"

    def buttons(self, state: GameState, player: int) -> int:
        return 0


@dataclass(frozen=True)
class ReplayController:
    """A recording's inputs for one player; nothing once the recording has run out."""

    inputs: Sequence[TickInput]
    label: str = "replay"

    def buttons(self, state: GameState, player: int) -> int:
        tick = state.tick
        return self.inputs[tick][player] if tick < len(self.inputs) else 0


@dataclass(frozen=True)
class PatternController:
    """Buttons as a function of the tick: scripted scenes and tests."""

    pattern: Callable[[int], int]
    label: str = "script"

    def buttons(self, state: GameState, player: int) -> int:
        return self.pattern(state.tick)

    @classmethod
    def looping(cls, text: str) -> PatternController:
        """A looping pattern as the command line writes it (`P*2,.*8`); ValueError with
        what is wrong if it is not one."""
        steps = parse_pattern(text)
        return cls(LoopingPattern(steps), label=f"pattern:{text}")


@dataclass(frozen=True)
class LoopingPattern:
    """(buttons, ticks) steps played in a loop from the match's first tick."""

    steps: tuple[tuple[int, int], ...]

    def __call__(self, tick: int) -> int:
        at = tick % sum(ticks for _, ticks in self.steps)
        for buttons, ticks in self.steps:
            if at < ticks:
                return buttons
            at -= ticks
        raise AssertionError("unreachable: `at` is less than the loop's length")


# A random side's seed, as wide as a match's.
MAX_RANDOM_SEED = (1 << 64) - 1


@dataclass
class RandomController:
    """Seeded random presses (`random:SEED`): a button set held 3 to 24 ticks, then
    another, a pure function of the seed and the tick (`game.random_presses`)."""

    seed: int
    presses: RandomPresses = field(init=False, compare=False, repr=False)

    def __post_init__(self) -> None:
        if not 0 <= self.seed <= MAX_RANDOM_SEED:
            raise ValueError(f"seed must be 0 to {MAX_RANDOM_SEED}, got {self.seed}")
        self.presses = RandomPresses(self.seed)

    @property
    def label(self) -> str:
        return f"random:{self.seed}"

    def buttons(self, state: GameState, player: int) -> int:
        return self.presses(state.tick)


@dataclass
class HeldController:
    """Whatever buttons its owner set last: a scripted scene's hands, or a device the
    window reads into it once per tick."""

    held: int = 0
    label: str = "human"

    def buttons(self, state: GameState, player: int) -> int:
        return self.held
