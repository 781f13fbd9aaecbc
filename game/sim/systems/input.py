"""201: read the controls: this tick's held buttons, the press buffer, and when P and G
were last pressed (P+G: a throw), and the last attack press.

The buffer keeps a press for INPUT_BUFFER_TICKS ticks of the fighter's own time: it does
not run down while the fighter is frozen in hitstop, so a press made during a blow's
hitstop (the next move of a string) still comes out when the fighter moves again."""

from __future__ import annotations

from game.sim import inputs
from game.sim.components import NEVER, Controls, Fighter, Freeze
from game.sim.constants import INPUT_BUFFER_TICKS
from game.sim.events import Event
from game.sim.inputs import TickInput
from game.sim.state import GameState

# Buttons pressed this many ticks apart or closer count as pressed together.
PAIR_TICKS = 1
# Two presses of up (or down) this many ticks apart or closer are a double tap.
DOUBLE_TAP_TICKS = 12


def read_input(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    fighting = state.match.phase == "fight"
    for _, who, c, freeze in state.world.query(Fighter, Controls, Freeze):
        c.previous = c.held
        c.held = tick_input[who.player] & inputs.ALL_BUTTONS
        if not fighting:
            # Presses made before FIGHT! (or after the round is decided) do not carry over.
            c.clear_buffer()
            c.punch_tick = c.guard_tick = c.attack_tick = NEVER
            c.stick_ticks = (NEVER, NEVER, NEVER, NEVER)
            c.tap_ticks, c.tapped, c.tapped_tick = (NEVER, NEVER), 0, NEVER
            continue
        if c.held & inputs.DIRECTIONS:
            up, down, back, forward = c.stick_ticks
            now, held = state.tick, c.held
            c.stick_ticks = (
                now if held & inputs.UP else up,
                now if held & inputs.DOWN else down,
                now if held & inputs.BACK else back,
                now if held & inputs.FORWARD else forward,
            )
        fresh = c.held & ~c.previous
        if fresh & (inputs.UP | inputs.DOWN):
            up, down = c.tap_ticks
            for bit, last in ((inputs.UP, up), (inputs.DOWN, down)):
                if fresh & bit and state.tick - last <= DOUBLE_TAP_TICKS:
                    c.tapped, c.tapped_tick = bit, state.tick
            c.tap_ticks = (
                state.tick if fresh & inputs.UP else up,
                state.tick if fresh & inputs.DOWN else down,
            )
        if fresh & inputs.PUNCH:
            c.punch_tick = state.tick
        if fresh & inputs.GUARD:
            c.guard_tick = state.tick
        pressed = fresh & inputs.ATTACKS
        if pressed:
            # The latest press is the one that comes out; P and K a tick apart are
            # pressed together (P+K).
            together = state.tick - c.attack_tick <= PAIR_TICKS
            c.buffered = c.buffered | pressed if together else pressed
            c.buffered_stick = c.held & inputs.DIRECTIONS
            c.buffer_ticks = INPUT_BUFFER_TICKS
            c.attack_tick = state.tick
        elif c.buffered and not freeze.in_hitstop(state.tick):
            # Kept through the INPUT_BUFFER_TICKS ticks after its own, then let go.
            if c.buffer_ticks:
                c.buffer_ticks -= 1
            else:
                c.clear_buffer()
