"""Starting actions, the stance an action is in, and what can strike or be struck.

An action is one of the fighter's moves or a built-in state (see `kinds.py` for the
kinds and what the rules say about each). `live_hitboxes` and `hurt_volumes` are the
one statement of which attack spheres and hurt volumes take part in this tick's hit
test: the combat system tests them, the debug view draws them.
"""

from __future__ import annotations

from game.sim.components import Action, Freeze, Shield, Vec3
from game.sim.fighters import FighterDef, Hitbox, Volume, shield_stance
from game.sim.kinds import ATTACK, RULES, THROW, ActionKind, StanceRule


def _start(action: Action, name: str, kind: ActionKind, duration: int, cause: str) -> None:
    action.name = name
    action.kind = kind
    action.frame = 1
    action.duration = duration
    action.connected = False
    action.cause = cause
    action.held_frames = 0


def move_age(action: Action) -> int:
    """Frames since the action began as one watching it counts them: its frame, and for
    a held variant the frames its plain move ran before the turn (a charge held on is
    one move from its press, not a new one on the frame it turned)."""
    return action.frame + action.held_frames


def enter(action: Action, kind: ActionKind, duration: int = 0, cause: str = "") -> None:
    """Put the fighter in a built-in state for `duration` frames (0: until ended).

    `cause` is the move that put it there (hitstun, down...).
    """
    _start(action, kind.value, kind, duration, cause)


def start_move(action: Action, fighter: FighterDef, name: str) -> None:
    move = fighter.moves[name]
    # Held moves (walk, crouch, guard) and jumps (until landing) are open-ended.
    duration = 0 if RULES[move.kind].open_ended else move.duration
    _start(action, name, move.kind, duration, "")


def stance(action: Action, fighter: FighterDef, crouching_guard: bool) -> str:
    """Which hurt volumes apply: "stand", "crouch" or "air"."""
    rule = RULES[action.kind].stance
    if rule is StanceRule.MOVE:
        move = fighter.moves.get(action.name)
        return move.stance if move is not None else "stand"
    if rule is StanceRule.SHIELD:
        return shield_stance(crouching_guard)
    fixed: str = rule.value  # (annotated: mypy types a narrowed enum's value as Any)
    return fixed


def in_startup(action: Action, fighter: FighterDef) -> bool:
    """Whether the fighter is winding up an attack or a throw (before its first active
    frame): a blow that lands now is a counter-hit."""
    if action.kind is ATTACK:
        return action.frame < fighter.moves[action.name].attack.first_active
    if action.kind is THROW:
        return action.frame < fighter.moves[action.name].throw.first_active
    return False


def live_hitboxes(action: Action, fighter: FighterDef) -> list[tuple[Hitbox, Vec3]]:
    """The attack spheres that can strike this tick, each with its fighter-local centre:
    an attack in its active frames that has not yet hit or been blocked."""
    if action.kind is not ATTACK or action.connected:
        return []
    attack = fighter.moves[action.name].attack
    frame = action.frame
    if not attack.first_active <= frame <= attack.last_active:
        return []
    return [
        (box, box.centers[frame - box.first_frame])
        for box in attack.hitboxes
        if box.first_frame <= frame <= box.last_frame
    ]


def hurt_volumes(
    action: Action, freeze: Freeze, shield: Shield, fighter: FighterDef, tick: int
) -> tuple[Volume, ...]:
    """The fighter-local volumes a blow can strike this tick: none while untouchable
    (knocked down, getting up) or invulnerable, else the stance's."""
    if RULES[action.kind].untouchable or freeze.invulnerable_until >= tick:
        return ()
    return fighter.hurt[stance(action, fighter, shield.crouching)]
