"""Action kinds and transitions: which states can act, which are reeling, which stance.

An action is either one of the fighter's moves (kind from its data: attack, walk, crouch,
guard, jump, getup) or a built-in state the rules put it in.
"""

from __future__ import annotations

from game.sim.components import Action
from game.sim.fighters import FighterDef, shield_stance

# Built-in states (their kind is their name).
IDLE = "idle"
HITSTUN = "hitstun"
BLOCKSTUN = "blockstun"
LAUNCHED = "launched"  # knocked into the air by a knockdown blow (or a KO)
DOWN = "down"  # lying on the floor
LAND = "land"  # landing recovery after a jump
AIRBORNE = "airborne"  # still in the air after a jumping attack

# States in which a new move may be chosen from input.
FREE_KINDS = frozenset({IDLE, "walk", "crouch", "guard"})
# The patent's "already in shock processing" (step 223): reeling from a blow.
REELING_KINDS = frozenset({HITSTUN, LAUNCHED, DOWN})
# States with no hurt volumes at all: knocked down, getting up.
UNTOUCHABLE_KINDS = frozenset({LAUNCHED, DOWN, "getup"})
# Lying or flying fighters can be walked over; everyone else takes up room.
PASS_THROUGH_KINDS = frozenset({LAUNCHED, DOWN})
# States kept inside the ring: a fighter only leaves it when a blow sends it out.
CONTROLLED_KINDS = frozenset(
    {IDLE, "walk", "crouch", "guard", "attack", "jump", BLOCKSTUN, LAND, AIRBORNE, "getup"}
)
# States that turn to face the opponent every tick.
TRACKING_KINDS = frozenset({IDLE, "walk", "crouch", "guard", BLOCKSTUN, LAND, "getup"})


def start(action: Action, name: str, kind: str, duration: int, cause: str = "") -> None:
    action.name = name
    action.kind = kind
    action.frame = 1
    action.duration = duration
    action.connected = False
    action.cause = cause


def start_move(action: Action, fighter: FighterDef, name: str) -> None:
    move = fighter.moves[name]
    # Held moves (walk, crouch, guard) and jumps (until landing) are open-ended.
    duration = move.duration if move.kind in ("attack", "getup") else 0
    start(action, name, move.kind, duration)


def stance(action: Action, fighter: FighterDef, crouching_guard: bool) -> str:
    """Which hurt volumes apply: "stand", "crouch" or "air"."""
    kind = action.kind
    if kind in (IDLE, HITSTUN, LAND):
        return "stand"
    if kind == BLOCKSTUN:
        return shield_stance(crouching_guard)
    if kind == AIRBORNE:
        return "air"
    move = fighter.moves.get(action.name)
    return move.stance if move is not None else "stand"
