"""Kinds of action: the `ActionKind` enum and one table of what the rules say about each.

An action is either one of the fighter's moves (its kind comes from the move set: attack,
walk, crouch, guard, jump, getup, throw, sidestep) or a built-in state the rules put the
fighter in (idle, hitstun, blockstun, launched, juggled, down, land, airborne, thrown).
Whatever differs from kind to kind, apart from what its own system does with it, is a row
of `RULES` here, not a test of the kind's name somewhere else. A new kind (the sidestep)
is one member, one row, its payload in `fighters.py` and the systems that run it, as the
throw is.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import Enum, StrEnum


class ActionKind(StrEnum):
    """What an action is. Values are stable strings: files, replays and checksums use them."""

    # Moves: the `kind` of a move in a move set.
    ATTACK = "attack"
    WALK = "walk"
    CROUCH = "crouch"
    GUARD = "guard"
    JUMP = "jump"
    GETUP = "getup"
    THROW = "throw"  # P+G at close range: grabs, carries and slams the opponent
    SIDESTEP = "sidestep"  # a double tap of up or down: a step into or out of the screen
    # Built-in states. A fighter in one has the state's value as its action's name.
    IDLE = "idle"
    HITSTUN = "hitstun"
    BLOCKSTUN = "blockstun"
    LAUNCHED = "launched"  # knocked into the air by a knockdown blow (or a KO)
    JUGGLED = "juggled"  # sent up by a launcher: in the air, and struck again there
    DOWN = "down"  # lying on the floor
    LAND = "land"  # landing recovery after a jump
    AIRBORNE = "airborne"  # still in the air after a jumping attack
    THROWN = "thrown"  # grabbed by a throw: held, carried, then slammed to the floor


# Each member as a module name as well, for the systems' 60 Hz loop: on Python 3.11 reading
# an attribute of an Enum class costs about 60 ns (EnumType has a __getattr__ hook), a
# module global about 10 ns.
ATTACK = ActionKind.ATTACK
WALK = ActionKind.WALK
CROUCH = ActionKind.CROUCH
GUARD = ActionKind.GUARD
JUMP = ActionKind.JUMP
GETUP = ActionKind.GETUP
THROW = ActionKind.THROW
SIDESTEP = ActionKind.SIDESTEP
IDLE = ActionKind.IDLE
HITSTUN = ActionKind.HITSTUN
BLOCKSTUN = ActionKind.BLOCKSTUN
LAUNCHED = ActionKind.LAUNCHED
JUGGLED = ActionKind.JUGGLED
DOWN = ActionKind.DOWN
LAND = ActionKind.LAND
AIRBORNE = ActionKind.AIRBORNE
THROWN = ActionKind.THROWN


class StanceRule(Enum):
    """Where an action's stance (which of the fighter's hurt volumes apply) comes from.

    A fixed stance's value is the stance itself, a key of `FighterDef.hurt`.
    """

    STAND = "stand"
    CROUCH = "crouch"
    AIR = "air"
    MOVE = "from the move"  # the move's own `stance` field
    SHIELD = "from the shield"  # crouching or standing, as the guard shield is


@dataclass(frozen=True, slots=True)
class KindRules:
    """What the rules say about every action of one kind. Flags are False unless stated."""

    stance: StanceRule
    # A move set's moves may have this kind (otherwise it is a built-in state).
    move: bool = False
    # Such a move comes out on a command (a getup is started by the rules instead).
    command: bool = False
    # Such a move may have a command all the same: a get-up's option, held (or pressed,
    # for a rising attack) as the fighter gets up.
    optional_command: bool = False
    # As a move it lasts until something ends it (buttons let go, landing), not for a
    # number of frames.
    open_ended: bool = False
    # A new move may be chosen from input.
    can_act: bool = False
    # The patent's "already in shock processing" (step 223): reeling from a blow, so
    # pressing guard does nothing.
    reeling: bool = False
    # No hurt volumes at all: blows pass through.
    untouchable: bool = False
    # Lying or flying: the other fighter walks over it rather than pushing it.
    pass_through: bool = False
    # Kept inside the ring: only a blow sends a fighter out of it.
    kept_in_ring: bool = False
    # Turns to face the opponent every tick.
    tracks_opponent: bool = False
    # The guard shield is up while guard is held.
    guarding: bool = False
    # Starting such a move counts as fighting (the time-over rule: a side that started
    # none loses a round of equal health to one that did).
    offence: bool = False
    # A throw grabs a fighter in this kind (standing or crouching, guarding or not, on
    # the ground); it whiffs on one attacking, reeling, in the air or down.
    throwable: bool = False
    # Held by the opponent's throw: the throw system places it, motion leaves it alone.
    carried: bool = False
    # Flying after a blow: it comes down lying (a knockdown), not on its feet.
    lands_lying: bool = False


RULES: Mapping[ActionKind, KindRules] = {
    ActionKind.ATTACK: KindRules(
        StanceRule.MOVE, move=True, command=True, kept_in_ring=True, offence=True
    ),
    ActionKind.WALK: KindRules(
        StanceRule.MOVE,
        move=True,
        command=True,
        open_ended=True,
        can_act=True,
        kept_in_ring=True,
        tracks_opponent=True,
        throwable=True,
    ),
    ActionKind.CROUCH: KindRules(
        StanceRule.MOVE,
        move=True,
        command=True,
        open_ended=True,
        can_act=True,
        kept_in_ring=True,
        tracks_opponent=True,
        throwable=True,
    ),
    ActionKind.GUARD: KindRules(
        StanceRule.MOVE,
        move=True,
        command=True,
        open_ended=True,
        can_act=True,
        kept_in_ring=True,
        tracks_opponent=True,
        guarding=True,
        throwable=True,
    ),
    # Open-ended: a jump lasts until it lands. (Throwable only before it leaves the floor.)
    ActionKind.JUMP: KindRules(
        StanceRule.AIR,
        move=True,
        command=True,
        open_ended=True,
        kept_in_ring=True,
        throwable=True,
    ),
    ActionKind.GETUP: KindRules(
        StanceRule.CROUCH,
        move=True,
        optional_command=True,
        untouchable=True,
        kept_in_ring=True,
        tracks_opponent=True,
    ),
    # Its own recovery after a whiff is as throwable as standing (two throws at once:
    # whoever grabs first throws; the same tick, both break free).
    ActionKind.THROW: KindRules(
        StanceRule.STAND,
        move=True,
        command=True,
        kept_in_ring=True,
        offence=True,
        throwable=True,
    ),
    # A committed step sideways: straight (linear) blows miss it on its evading frames.
    ActionKind.SIDESTEP: KindRules(
        StanceRule.STAND,
        move=True,
        command=True,
        kept_in_ring=True,
        tracks_opponent=True,
        throwable=True,
    ),
    ActionKind.IDLE: KindRules(
        StanceRule.STAND, can_act=True, kept_in_ring=True, tracks_opponent=True, throwable=True
    ),
    # Kept in the ring: a blow that does not knock down stops a fighter at the edge
    # (only a knockdown's flight or a throw carries it over).
    ActionKind.HITSTUN: KindRules(StanceRule.STAND, reeling=True, kept_in_ring=True),
    ActionKind.BLOCKSTUN: KindRules(
        StanceRule.SHIELD, kept_in_ring=True, tracks_opponent=True, guarding=True
    ),
    ActionKind.LAUNCHED: KindRules(
        StanceRule.STAND, reeling=True, untouchable=True, pass_through=True, lands_lying=True
    ),
    # A launcher's victim can be struck in the air (a juggle) until the juggle's limit.
    ActionKind.JUGGLED: KindRules(
        StanceRule.AIR, reeling=True, pass_through=True, lands_lying=True
    ),
    ActionKind.DOWN: KindRules(StanceRule.STAND, reeling=True, untouchable=True, pass_through=True),
    ActionKind.LAND: KindRules(
        StanceRule.STAND, kept_in_ring=True, tracks_opponent=True, throwable=True
    ),
    ActionKind.AIRBORNE: KindRules(StanceRule.AIR, kept_in_ring=True),
    ActionKind.THROWN: KindRules(
        StanceRule.STAND, reeling=True, untouchable=True, pass_through=True, carried=True
    ),
}

# The kinds a move set's moves may have, and the built-in states (in declaration order).
MOVE_KINDS = tuple(kind for kind in ActionKind if RULES[kind].move)
BUILT_IN_STATES = tuple(kind for kind in ActionKind if not RULES[kind].move)
