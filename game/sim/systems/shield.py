"""221-228: the guard shield (embodiment 2) up or down, and the head shake a blocked
blow left counting down.
"""

from __future__ import annotations

from game.sim import inputs
from game.sim.components import Action, Controls, Fighter, Shield
from game.sim.events import Event
from game.sim.inputs import TickInput
from game.sim.kinds import RULES
from game.sim.state import GameState


def update_shields(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    for _, who, shield, controls, action in state.world.query(Fighter, Shield, Controls, Action):
        if shield.shake_ticks:
            shield.shake_ticks -= 1
        held = controls.held
        if not held & inputs.GUARD:
            shield.up = False  # 222 -> 228
            continue
        rules = RULES[action.kind]
        if rules.reeling:
            continue  # 223: hit before guard was pressed: nothing
        # 224: raise it. Only a fighter able to guard raises it: an attack's recovery
        # is a commitment, so guard held through it takes effect when the move ends.
        up = rules.guarding
        shield.up = up
        if up:
            move = state.roster[who.fighter_id].moves.get(action.name)
            shield.crouching = (
                move.stance == "crouch" if move is not None else bool(held & inputs.DOWN)
            )
