"""The one entry that advances the game: `step(state, inputs)`, one 60 Hz tick.

`SYSTEMS` is the order the systems run in, the patent's per-frame flow (Fig. 2 with Fig. 4
and Fig. 11 inside it); `game.sim.systems` says what each does, with its patent step.

Commands the match session logs between ticks (restarting the round from the pause
menu) are applied first, before the systems, so a replay or a re-simulation applies
them at the very same tick. Drawing (203-204) is not here: the presentation reads the
view extracted after the step.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from game.sim.events import Event
from game.sim.inputs import TickInput
from game.sim.state import GameState, restart_round
from game.sim.systems import (
    apply_match_rules,
    detect_hits,
    move_fighters,
    read_input,
    resolve_throws,
    select_moves,
    update_shields,
    update_shock,
)

System = Callable[[GameState, TickInput, list[Event]], None]

SYSTEMS: tuple[System, ...] = (
    read_input,
    select_moves,
    move_fighters,
    resolve_throws,
    detect_hits,
    update_shock,
    update_shields,
    apply_match_rules,
)


# What a command does to the state, by its name in the session's log and in replays.
COMMANDS: dict[str, Callable[[GameState], None]] = {"restart_round": restart_round}


def step(state: GameState, tick_input: TickInput, commands: Sequence[str] = ()) -> list[Event]:
    """Advance `state` by one tick; return what happened, for the presentation."""
    for command in commands:
        COMMANDS[command](state)
    events: list[Event] = []
    for system in SYSTEMS:
        system(state, tick_input, events)
    state.tick += 1
    return events
