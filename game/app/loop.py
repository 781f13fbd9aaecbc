"""The fixed-timestep clock: real time drained in 60 Hz ticks (Fiedler, "Fix Your Timestep!").

The accumulator gains the frame's elapsed wall time; each whole tick in it runs the
simulation once. Catch-up is capped (`MAX_TICKS_PER_FRAME`): after a stall (a dragged
window, a debugger) the time beyond the cap is dropped instead of being simulated in a
burst that would take longer still (the spiral of death). `alpha` is how far real time
has got into the next tick, for drawing between the last two ticks.
"""

from __future__ import annotations

from dataclasses import dataclass

from game.sim.constants import TICK_SECONDS

MAX_TICKS_PER_FRAME = 5


@dataclass
class FixedStep:
    tick_seconds: float = TICK_SECONDS
    max_ticks: int = MAX_TICKS_PER_FRAME
    accumulator: float = 0.0
    dropped_seconds: float = 0.0

    def advance(self, elapsed_seconds: float) -> int:
        """Add a frame's elapsed time; return how many ticks to simulate now."""
        self.accumulator += max(0.0, elapsed_seconds)
        ticks = int(self.accumulator // self.tick_seconds)
        # What is left into the next tick (never below zero, whatever the rounding).
        remainder = max(0.0, self.accumulator - ticks * self.tick_seconds)
        if ticks > self.max_ticks:
            self.dropped_seconds += (ticks - self.max_ticks) * self.tick_seconds
            ticks = self.max_ticks
        self.accumulator = remainder
        return ticks

    @property
    def alpha(self) -> float:
        return min(1.0, self.accumulator / self.tick_seconds)
