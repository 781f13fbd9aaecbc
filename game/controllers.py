"""Controllers without a device: the CPU, a replay's recorded inputs, a player who does
nothing, a scripted pattern. Each gives one player's buttons for the tick a state is about
to run (the `session.Controller` protocol); devices live in `game.app`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from game.sim.cpu import LEVELS, cpu_input
from game.sim.inputs import TickInput
from game.sim.state import GameState


@dataclass(frozen=True)
class CpuController:
    """The CPU policy at a level: a pure function of the state."""

    level: str = "normal"

    def __post_init__(self) -> None:
        if self.level not in LEVELS:
            raise ValueError(f"unknown CPU level {self.level!r} (known: {', '.join(LEVELS)})")

    @property
    def label(self) -> str:
        return f"cpu:{self.level}"

    def buttons(self, state: GameState, player: int) -> int:
        return cpu_input(state, player, LEVELS[self.level])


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


@dataclass
class HeldController:
    """Whatever buttons its owner set last: a scripted scene's hands, or a device the
    window reads into it once per tick."""

    held: int = 0
    label: str = "human"

    def buttons(self, state: GameState, player: int) -> int:
        return self.held
