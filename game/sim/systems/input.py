"""201: read the controls: this tick's held buttons, the press buffer, the chord (P, K
and G pressed up to CHORD_TICKS apart count as pressed together: P+K, P+G, K+G), when
P, K and G were last pressed, and the last attack press.

The chord window opens on its first press and lasts CHORD_TICKS ticks: every P, K or G
pressed inside it joins the chord. A press buffered while the fighter is busy therefore
comes out as the chord (P, then K two ticks later, is P+K); a move that already came
out of the chord's first button turns into the chord's move when the next arrives
(`moves._upgrade_to_chord`). It is all plain state in `Controls`: saved, rolled back and
checksummed with the rest.

The buffer keeps a press for INPUT_BUFFER_TICKS ticks of the fighter's own time: it does
not run down while the fighter is frozen in hitstop, so a press made during a blow's
hitstop (the next move of a string) still comes out when the fighter moves again.

In Kids mode (`MatchConfig.kids`) a player's third press in a row of one attack button
plays the fighter's showcase combo (its `[kids] showcase` pattern) in place of the
player's buttons until it ends: the rules see those buttons, so a replay or an online
peer, which have the same config, play it the same."""

from __future__ import annotations

from game.sim import inputs
from game.sim.components import NEVER, Action, Controls, Fighter, Freeze
from game.sim.constants import INPUT_BUFFER_TICKS
from game.sim.events import Event
from game.sim.fighters import FighterDef
from game.sim.inputs import TickInput
from game.sim.kinds import RULES
from game.sim.state import GameState

# Buttons pressed this many ticks apart or closer count as pressed together (a chord).
CHORD_TICKS = 3
# The buttons that make chords (G only with P or K: G alone is a held guard).
CHORD_BUTTONS = inputs.PUNCH | inputs.KICK | inputs.GUARD
# Kids mode: one attack button pressed this many times in a row, each within
# KIDS_REPEAT_TICKS of the last, plays the fighter's showcase combo.
KIDS_PRESSES = 3
KIDS_REPEAT_TICKS = 30
# Two presses of up (or down) this many ticks apart or closer are a double tap.
DOUBLE_TAP_TICKS = 12


def read_input(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    fighting = state.match.phase == "fight"
    for _, who, c, freeze, action in state.world.query(Fighter, Controls, Freeze, Action):
        c.previous = c.held
        c.held = tick_input[who.player] & inputs.ALL_BUTTONS
        if fighting and state.config.kids_mode(who.player):
            free = RULES[action.kind].can_act
            c.held = _kids(state.tick, c, state.roster[who.fighter_id], free)
        if not fighting:
            # Presses made before FIGHT! (or after the round is decided) do not carry over.
            c.clear_buffer()
            c.punch_tick = c.kick_tick = c.guard_tick = c.attack_tick = NEVER
            c.chord, c.chord_tick, c.chord_used = 0, NEVER, 0
            c.stick_ticks = (NEVER, NEVER, NEVER, NEVER)
            c.tap_ticks, c.tapped, c.tapped_tick = (NEVER, NEVER), 0, NEVER
            c.repeat, c.repeats, c.showcase_tick = 0, 0, NEVER
            c.showcase_armed = False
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
        if fresh & inputs.KICK:
            c.kick_tick = state.tick
        if fresh & inputs.GUARD:
            c.guard_tick = state.tick
        pressed = fresh & CHORD_BUTTONS
        buffered = _press(c, state.tick, pressed) if pressed else False
        if not buffered and c.buffered and not freeze.in_hitstop(state.tick):
            # Kept through the INPUT_BUFFER_TICKS ticks after its own, then let go.
            if c.buffer_ticks:
                c.buffer_ticks -= 1
            else:
                c.clear_buffer()


def _press(c: Controls, tick: int, pressed: int) -> bool:
    """P, K or G pressed this tick: into the chord, and into the buffer. The latest press
    is the one that comes out, with the rest of its chord not yet spent (P, then K two
    ticks later: P+K; four ticks later: K); a G press joins a buffered P or K of its
    chord, or waits in the chord for one (G, then P two ticks later: P+G). Whether the
    press went into the buffer."""
    joins = tick - c.chord_tick <= CHORD_TICKS
    if joins:
        c.chord |= pressed
    else:
        c.chord, c.chord_tick, c.chord_used = pressed, tick, 0
    stick = c.held & inputs.DIRECTIONS
    if pressed & inputs.ATTACKS:
        c.buffered = c.chord & ~c.chord_used | pressed
        c.attack_tick = tick
    elif joins and c.buffered:
        c.buffered |= pressed  # G joining a buffered P or K
    else:
        return False
    # The direction held with the chord's last press (else with an earlier one).
    c.buffered_stick = stick or (c.buffered_stick if joins else 0)
    c.buffer_ticks = INPUT_BUFFER_TICKS
    return True


def _kids(tick: int, c: Controls, fighter: FighterDef, free: bool) -> int:
    """Kids mode: while the fighter's showcase combo plays, its buttons instead of the
    player's. The KIDS_PRESSES-th press in a row of one attack button (each within
    KIDS_REPEAT_TICKS of the last) arms it; it starts on the first tick the fighter is
    free to act (the presses before it have their own moves)."""
    showcase = fighter.showcase
    at = tick - c.showcase_tick
    if 0 <= at < len(showcase):
        return showcase[at]
    held = c.held
    fresh = held & ~c.previous & inputs.ATTACKS
    if fresh and showcase and not c.showcase_armed:
        if fresh == c.repeat and tick - c.attack_tick <= KIDS_REPEAT_TICKS:
            c.repeats += 1
        else:
            c.repeat, c.repeats = fresh, 1
        if c.repeats >= KIDS_PRESSES:
            c.repeats = 0
            c.showcase_armed = True
    if c.showcase_armed:
        # The third press, and any attack until the combo starts, are the combo's.
        held &= ~inputs.ATTACKS
    if c.showcase_armed and free:
        c.showcase_armed = False
        c.showcase_tick = tick
        c.clear_buffer()
        return showcase[0]
    return held
