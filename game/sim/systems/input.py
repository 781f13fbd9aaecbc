"""201: read the controls: this tick's held buttons, the press buffer, and when P and G
were last pressed (P+G: a throw)."""

from __future__ import annotations

from game.sim import inputs
from game.sim.components import NEVER, Controls, Fighter
from game.sim.constants import INPUT_BUFFER_TICKS
from game.sim.events import Event
from game.sim.inputs import TickInput
from game.sim.state import GameState


def read_input(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    fighting = state.match.phase == "fight"
    for _, who, c in state.world.query(Fighter, Controls):
        c.previous = c.held
        c.held = tick_input[who.player] & inputs.ALL_BUTTONS
        if not fighting:
            # Presses made before FIGHT! (or after the round is decided) do not carry over.
            c.buffered = c.buffer_ticks = 0
            c.punch_tick = c.guard_tick = NEVER
            continue
        fresh = c.held & ~c.previous
        if fresh & inputs.PUNCH:
            c.punch_tick = state.tick
        if fresh & inputs.GUARD:
            c.guard_tick = state.tick
        pressed = fresh & inputs.ATTACKS
        if pressed:
            c.buffered |= pressed
            c.buffer_ticks = INPUT_BUFFER_TICKS
        elif c.buffer_ticks:
            c.buffer_ticks -= 1
            if not c.buffer_ticks:
                c.buffered = 0
