"""213-215: the shock scale: each head's damped oscillation (patent formula (1)) one
tick on, and the shocks received this tick started. The law itself is `game.sim.shock`.
"""

from __future__ import annotations

from game.sim.components import Fighter, Shock
from game.sim.events import Event, ShockEvent
from game.sim.inputs import TickInput
from game.sim.state import GameState


def update_shock(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    """Advance every head's oscillator one tick, then start any shock received this tick.

    The oscillation runs through hitstop: the freeze is when the shock is seen.
    """
    for _, who, shock in state.world.query(Fighter, Shock):
        law = state.roster[who.fighter_id].law
        shock.s, shock.u = law.advance(shock.s, shock.u)
        shock.ticks_since += 1
        v0 = shock.pending_v0
        if v0 is None:
            continue
        s0 = shock.pending_s0
        if s0 is not None:
            shock.s = s0  # [0044]: the pancake state sets S0 itself
        # [0030], [0042]: S0 is the current S, so a re-hit carries on without a jump.
        shock.u = v0
        events.append(ShockEvent(state.tick, who.player, shock.pending_cause, shock.s, v0))
        shock.pending_v0 = shock.pending_s0 = None
        shock.pending_cause = ""
        shock.ticks_since = 0
