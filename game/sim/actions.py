"""Starting actions, and the stance an action is in.

An action is one of the fighter's moves or a built-in state (see `kinds.py` for the
kinds and what the rules say about each).
"""

from __future__ import annotations

from game.sim.components import Action
from game.sim.fighters import FighterDef, shield_stance
from game.sim.kinds import RULES, ActionKind, StanceRule


def _start(action: Action, name: str, kind: ActionKind, duration: int, cause: str) -> None:
    action.name = name
    action.kind = kind
    action.frame = 1
    action.duration = duration
    action.connected = False
    action.cause = cause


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
