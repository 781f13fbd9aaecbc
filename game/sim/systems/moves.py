"""202: decide each fighter's motion: a move from its command, or walking, crouching,
guarding, jumping or standing from the held stick and guard; and actions that run out.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TypeVar

from game.sim import actions, inputs, sequences
from game.sim.components import Action, Controls, Fighter, Freeze, Health, Motion, Reads
from game.sim.constants import INPUT_BUFFER_TICKS
from game.sim.events import Event, Swing
from game.sim.fighters import DIRECTION_KEYS, FighterDef
from game.sim.inputs import TickInput
from game.sim.kinds import AIRBORNE, ATTACK, DOWN, IDLE, JUMP, RULES, THROW
from game.sim.state import GameState
from game.sim.systems.input import CHORD_BUTTONS, CHORD_TICKS

# What a command is looked up under: on the ground or in the air (a bool), or the move a
# string's next move follows (its name).
Context = TypeVar("Context", bool, str)

# A motion's first direction counts if held this many ticks before the press, or fewer.
MOTION_TICKS = 12


def select_moves(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    fighting = state.match.phase == "fight"
    rows = state.world.query(Fighter, Freeze, Action, Controls, Motion)
    for entity, who, freeze, action, controls, motion in rows:
        if freeze.in_hitstop(state.tick):
            continue
        fighter = state.roster[who.fighter_id]
        action.frame += 1
        if action.duration and action.frame > action.duration:
            _end_action(state, entity, action, freeze, motion, fighter, controls)
        if fighting:
            before = action.kind
            _choose(controls, action, motion, fighter, state.tick)
            # A new attack or throw, not one move turning into another (P then P+K).
            if action.frame == 1 and RULES[action.kind].offence and not RULES[before].offence:
                _count_attack(state, who.player)
            # The opponent watches it begin (what it learns of this fighter's habits).
            watcher = state.fighters[1 - who.player]
            sequences.remember(
                state.world.component(watcher, Reads), state.tick, action, CHORD_TICKS
            )
            # A blow begins (a string's next one too); a held move turning into its
            # variant goes on with the same swing.
            if (
                action.frame == 1
                and action.kind is ATTACK
                and fighter.moves[action.name].hold is None
            ):
                events.append(Swing(state.tick, who.player, action.name))
        elif RULES[action.kind].can_act and action.kind is not IDLE:
            actions.enter(action, IDLE)


def _count_attack(state: GameState, player: int) -> None:
    started = state.match.attacks_started
    state.match.attacks_started = (
        (started[0] + 1, started[1]) if player == 0 else (started[0], started[1] + 1)
    )


def _end_action(
    state: GameState,
    entity: int,
    action: Action,
    freeze: Freeze,
    motion: Motion,
    fighter: FighterDef,
    controls: Controls,
) -> None:
    kind = action.kind
    if kind is DOWN:
        if state.world.component(entity, Health).hp <= 0:
            action.duration = 0  # a KO'd fighter stays down
            return
        name = _getup_choice(fighter, controls)
        actions.start_move(action, fighter, name)
        move = fighter.moves[name]
        if move.kind is ATTACK:
            # A rising attack: out of reach until its blow is live.
            controls.clear_buffer()
            freeze.invulnerable_until = state.tick + move.attack.startup_frames - 1
        else:
            # Untouchable while getting up, then invulnerable_frames ticks once standing.
            getup = move.getup
            freeze.invulnerable_until = state.tick + getup.frames + getup.invulnerable_frames - 1
    elif kind is ATTACK and not motion.grounded:
        actions.enter(action, AIRBORNE)
    else:
        actions.enter(action, IDLE)


def _getup_choice(fighter: FighterDef, controls: Controls) -> str:
    """How the fighter gets up: a rising attack on an attack press buffered as it lay
    (with the direction held with it), else the option of the direction held now (a
    roll), else standing in place (`getup`)."""
    getups = fighter.getups
    buttons = controls.buffered & inputs.ATTACKS
    if buttons:
        stick = _direction_key(controls.buffered_stick or controls.held)
        name = getups.get((stick, buttons)) or getups.get(("", buttons))
        if name is not None:
            return name
    held = _direction_key(controls.held)
    return getups.get((held, 0), "getup") if held else "getup"


def throw_pressed(controls: Controls) -> bool:
    """P and G pressed together (up to CHORD_TICKS apart): a throw escape."""
    return abs(controls.punch_tick - controls.guard_tick) <= CHORD_TICKS


def _choose(
    controls: Controls, action: Action, motion: Motion, fighter: FighterDef, tick: int
) -> None:
    held = controls.held
    buffered = controls.buffered
    # A buffered press is the move of the direction held with it (else of the one now).
    stick = _direction_key(controls.buffered_stick or held)
    kind = action.kind
    commands = fighter.commands

    if kind is ATTACK and action.name in fighter.holds:
        # Its buttons still held on the frame its held variant names: that comes out.
        frame, variant = fighter.holds[action.name]
        command = fighter.moves[action.name].command
        assert command is not None  # an attack always has one
        if action.frame == frame and held & command.buttons == command.buttons:
            actions.start_move(action, fighter, variant)
            # Its own frames count from the turn; the blow began at the press.
            action.held_frames = frame - 1
            return
    if _upgrade_to_chord(controls, action, fighter, tick):
        return
    if buffered and kind is ATTACK and action.connected:
        # A string: the next move's command inside its window, once this one connected.
        name = _lookup_follow_up(fighter, action, stick, buffered)
        if name is not None:
            actions.start_move(action, fighter, name)
            controls.clear_buffer()
            return
    if buffered and kind is JUMP and not motion.grounded:
        name = _lookup(commands, True, "", buffered)
        if name is not None:
            actions.start_move(action, fighter, name)
            controls.clear_buffer()
        return
    if kind is JUMP and motion.grounded and not held & inputs.UP:
        # Up let go before the take-off: no jump (a tap of up, a sidestep's first half).
        actions.enter(action, IDLE)
        kind = IDLE
    if not RULES[kind].can_act:
        return
    if buffered:
        # A chord with G (P+G: a throw) before a motion that its P or K would finish.
        chord = (
            _lookup(commands, False, stick, buffered, exact=True)
            if buffered & inputs.GUARD
            else None
        )
        name = (
            chord or _lookup_motion(fighter, controls) or _lookup(commands, False, stick, buffered)
        )
        if name is not None:
            actions.start_move(action, fighter, name)
            controls.clear_buffer()
            return
    if controls.tapped and tick - controls.tapped_tick <= INPUT_BUFFER_TICKS:
        # A double tap of up or down: the sidestep on it, if the fighter has one.
        tap = _direction_key(controls.tapped)
        controls.tapped = 0
        name = fighter.motions.get((tap, tap, 0))
        if name is not None:
            actions.start_move(action, fighter, name)
            return
    if held & inputs.GUARD:
        name = "crouch_guard" if held & inputs.DOWN else "guard"
    elif held & inputs.UP:
        name = "jump"
    elif held & inputs.DOWN:
        name = "crouch"
    elif held & inputs.FORWARD:
        name = "walk_forward"
    elif held & inputs.BACK:
        name = "walk_back"
    else:
        if kind is not IDLE:
            actions.enter(action, IDLE)  # nothing held: stand
        return
    if name != action.name:
        actions.start_move(action, fighter, name)


def _upgrade_to_chord(controls: Controls, action: Action, fighter: FighterDef, tick: int) -> bool:
    """The chord's later button arrives after its first one's move came out: that move
    turns into the chord's (P, then K up to CHORD_TICKS later: P+K; P, then G: the
    throw) on the tick the button arrives, if the move began inside the chord's window
    (so it is on its first CHORD_TICKS + 1 frames, winding up) and has touched nothing.
    A string's move turns only into another move of the same string (P, P+K mashed
    into a string is still the string), a motion's or an air move never. Whether it
    turned."""
    chord = controls.chord
    if not controls.held & ~controls.previous & chord or action.connected:
        return False
    if action.kind is not ATTACK and action.kind is not THROW:
        return False
    if tick - action.frame + 1 < controls.chord_tick:
        return False  # begun before the chord's first press
    move = fighter.moves[action.name]
    begun = move.command
    if begun is None or begun.air or begun.motion or move.hold is not None or move.rising:
        return False
    if begun.buttons & ~chord or begun.buttons == chord:
        return False  # not a part of this chord
    stick = _direction_key(controls.buffered_stick or controls.held) or begun.direction
    tries = [chord]
    attacks = chord & inputs.ATTACKS
    if attacks not in (chord, begun.buttons) and not begun.buttons & ~attacks:
        tries.append(attacks)  # a jab, then G and K: P+K+G has no move, P+K has
    for buttons in tries:
        if move.follows is not None:
            name = _lookup(fighter.follow_ups, move.follows.after, stick, buttons, exact=True)
        else:
            name = _lookup(fighter.commands, False, stick, buttons, exact=True)
        if name is not None and name != action.name:
            actions.start_move(action, fighter, name)
            controls.clear_buffer()
            return True
    return False


def _lookup_motion(fighter: FighterDef, controls: Controls) -> str | None:
    """The move of a motion just made: its buttons pressed with its direction held, its
    first direction held within MOTION_TICKS before the press (D, then F+P)."""
    buttons = controls.buffered & inputs.ATTACKS
    for (first, then, needs), name in fighter.motions.items():
        if needs != buttons or not controls.buffered_stick & DIRECTION_KEYS[then]:
            continue
        held_last = controls.stick_ticks[inputs.STICK_BITS.index(DIRECTION_KEYS[first])]
        if controls.attack_tick - MOTION_TICKS <= held_last:
            return name
    return None


def _lookup_follow_up(
    fighter: FighterDef, action: Action, direction: str, buttons: int
) -> str | None:
    """The string's next move for these buttons, if this frame is inside its window."""
    name = _lookup(fighter.follow_ups, action.name, direction, buttons)
    if name is None:
        return None
    follows = fighter.moves[name].follows
    assert follows is not None  # indexed as a follow-up
    return name if follows.first <= action.frame <= follows.last else None


def _direction_key(held: int) -> str:
    if held & inputs.DOWN:
        return "D"
    if held & inputs.FORWARD:
        return "F"
    if held & inputs.BACK:
        return "B"
    if held & inputs.UP:
        return "U"
    return ""


def _lookup(
    commands: Mapping[tuple[Context, str, int], str],
    context: Context,
    direction: str,
    buttons: int,
    *,
    exact: bool = False,
) -> str | None:
    """The move for these buttons in this context (on the ground or in the air, or after
    a string's move): with the held direction first, then without it. Unless `exact`, a
    chord without a move of its own falls back to its parts: P+G (no throw) to P, K+G
    to K, P+K to P, then K."""
    buttons &= CHORD_BUTTONS
    tries = [buttons]
    attacks = buttons & inputs.ATTACKS
    if not exact and attacks != buttons:
        tries.append(attacks)
    if not exact and attacks == inputs.ATTACKS:
        tries += [inputs.PUNCH, inputs.KICK]
    for b in tries:
        name = commands.get((context, direction, b))
        if name is None and direction:
            name = commands.get((context, "", b))
        if name is not None:
            return name
    return None
