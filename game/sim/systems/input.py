"""201: read the controls: this tick's held buttons and the press buffer."""

from __future__ import annotations

from game.sim import inputs
from game.sim.components import Controls, Fighter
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
            continue
        pressed = c.held & ~c.previous & inputs.ATTACKS
        if pressed:
            c.buffered |= pressed
            c.buffer_ticks = INPUT_BUFFER_TICKS
        elif c.buffer_ticks:
            c.buffer_ticks -= 1
            if not c.buffer_ticks:
                c.buffered = 0
