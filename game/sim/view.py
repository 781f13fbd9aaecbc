"""The view: an immutable, plain-data picture of a match for everything that presents it.

`extract(state)` runs once per tick, after the step. The renderer, the HUD, the screens
(and later sound and the training overlay) read `MatchView`s only, never the world's
components, and compute no game rule of their own: whether a fighter is flashing, which
shield shape is up, how far a blocked blow has turned the head, which attack spheres are
live and what the big banner says are all decided here, next to the rules they come from.

Everything in a view is a number, a string, a bool or a tuple of them, in world space
(metres) unless the name says otherwise, so a view can be kept, compared and drawn
between two ticks (`alpha`) without reaching back into the state. The views are named
tuples (copy one changed with `_replace`): a frozen dataclass costs twice as much to
build, and two fighter views a tick were a fifth of the fight tick's budget.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from game.sim import actions, shock
from game.sim.components import (
    Action,
    Fighter,
    Freeze,
    Health,
    Motion,
    Shield,
    Shock,
    Transform,
    Vec3,
)
from game.sim.constants import ROUND_INTRO_TICKS, TICK_HZ
from game.sim.fighters import FighterDef, ShieldShape, Volume
from game.sim.kinds import HITSTUN, JUGGLED, LAUNCHED
from game.sim.state import DRAW, PLAYER_NAMES, GameState, RoundResult

# The blocked-blow head shake (step 227): the largest turn of the head, in degrees.
HEAD_SHAKE_DEG = 9.0
# How long "FIGHT!" stays up once the round is live, and when the round's winner is named.
FIGHT_SHOWN_TICKS = 45
WINNER_AFTER_TICKS = 70

# How a round ended, as every screen words it.
REASON_TEXT = {"ko": "K.O.", "double_ko": "DOUBLE K.O.", "ring_out": "RING OUT", "time": "TIME"}
# Banner tones: the HUD picks the colour for each.
WHITE, GOLD, RED = "white", "gold", "red"
REASON_TONE = {"ko": RED, "double_ko": RED, "ring_out": GOLD, "time": WHITE}


class ShieldView(NamedTuple):
    """A raised mesh shield: its disc (fighter-local shape) and how bright a blow left it."""

    shape: ShieldShape
    crouching: bool
    # 1.0 the instant a blow is blocked, fading to 0 as the head shake ends.
    flash: float


class FighterView(NamedTuple):
    player: int
    fighter_id: str
    name: str
    # What the fighter is doing: the action's name (a move, or a built-in state) and its
    # kind's value ("attack", "hitstun", ...); the pose drawn for it, and the action's
    # frame (1 = its first tick).
    action: str
    kind: str
    pose: str
    frame: int
    position: Vec3
    facing: tuple[float, float]  # unit vector in the floor plane (x, z)
    grounded: bool
    # Formula (2): S' = 1 + S per head axis (X, Y, Z), clamped for drawing.
    head_scale: Vec3
    # The blocked-blow head shake, a turn of the head about its Y axis.
    head_shake_deg: float
    shield: ShieldView | None
    # Hitstop: the fighter holds still (its pose does not advance between ticks).
    frozen: bool
    # Struck and frozen in hitstop: drawn with a white flash.
    flash: bool
    # Knocked out and lying on the floor: drawn dimmed.
    knocked_out: bool
    health: int
    max_health: int
    # Debug view: what this tick's hit test uses (`actions.hurt_volumes` and
    # `actions.live_hitboxes`), fighter-local: place them with position and facing.
    hurt: tuple[Volume, ...]
    hitboxes: tuple[tuple[Vec3, float], ...]  # (centre, radius)
    # Which colour scheme the fighter wears: 0 its own, 1 its second (player 2 when both
    # sides picked the same fighter, so a mirror match can be told apart).
    palette: int = 0


class MatchView(NamedTuple):
    tick: int
    fighters: tuple[FighterView, FighterView]
    phase: str
    round: int
    timer_seconds: int
    wins: tuple[int, int]
    rounds_to_win: int
    ring_half_size_m: float
    results: tuple[RoundResult, ...]
    winner: str | None  # "p1", "p2", "draw" or None while the match goes on
    # The big message of this moment ("" for none) and its tone (WHITE, GOLD or RED).
    banner: str
    banner_tone: str

    def name_of(self, result: str | None) -> str:
        """A winner as the screens say it: the fighter's name (in a mirror match with
        the side, P1 KIKO), or DRAW."""
        if result in (None, DRAW):
            return "DRAW"
        player = PLAYER_NAMES.index(result)
        mirror = self.fighters[0].fighter_id == self.fighters[1].fighter_id
        return side_name(self.fighters[player].name.upper(), player, mirror)


def side_name(name: str, player: int, mirror: bool) -> str:
    """A fighter's name as the banners say it: in a mirror match both sides have it, so
    the player comes first (P2 KIKO)."""
    return f"{PLAYER_NAMES[player].upper()} {name}" if mirror else name


def extract(state: GameState) -> MatchView:
    """The view of `state` as it stands after its last step."""
    mirror = len({state.fighter_def(entity).id for entity in state.fighters}) == 1
    fighters = tuple(_fighter_view(state, entity, mirror) for entity in state.fighters)
    match = state.match
    left, right = (side_name(f.name.upper(), i, mirror) for i, f in enumerate(fighters))
    banner, tone = _banner(state, left, right)
    return MatchView(
        tick=state.tick,
        fighters=(fighters[0], fighters[1]),
        phase=match.phase,
        round=match.round,
        timer_seconds=math.ceil(max(0, match.timer_ticks) / TICK_HZ),
        wins=match.wins,
        rounds_to_win=state.config.rounds_to_win,
        ring_half_size_m=state.config.ring_half_size_m,
        results=match.results,
        winner=match.winner,
        banner=banner,
        banner_tone=tone,
    )


def _fighter_view(state: GameState, entity: int, mirror: bool) -> FighterView:
    world = state.world
    fighter = state.fighter_def(entity)
    t = world.component(entity, Transform)
    action = world.component(entity, Action)
    freeze = world.component(entity, Freeze)
    health = world.component(entity, Health)
    shield = world.component(entity, Shield)
    grounded = world.component(entity, Motion).grounded
    frozen = freeze.in_hitstop(state.tick)
    raised = None
    if shield.up:
        total = fighter.head_shake_swings * fighter.head_shake_swing_frames
        raised = ShieldView(
            fighter.shield_shape(shield.crouching),
            shield.crouching,
            shield.shake_ticks / total if total else 0.0,
        )
    player = world.component(entity, Fighter).player
    return FighterView(
        player=player,
        fighter_id=fighter.id,
        name=fighter.name,
        action=action.name,
        kind=action.kind.value,
        pose=action.name
        if action.name in fighter.moves or action.name in fighter.poses
        else "idle",
        frame=action.frame,
        position=(t.x, t.y, t.z),
        facing=(t.facing_x, t.facing_z),
        grounded=grounded,
        head_scale=shock.scale(world.component(entity, Shock).s),
        head_shake_deg=_shake_angle(fighter, shield.shake_ticks),
        shield=raised,
        frozen=frozen,
        flash=frozen and action.kind in (HITSTUN, LAUNCHED, JUGGLED),
        knocked_out=health.hp <= 0 and grounded,
        health=health.hp,
        max_health=health.max_hp,
        hurt=actions.hurt_volumes(action, freeze, shield, fighter, state.tick),
        hitboxes=tuple(
            (center, box.radius) for box, center in actions.live_hitboxes(action, fighter)
        ),
        palette=1 if mirror and player == 1 else 0,
    )


def _shake_angle(fighter: FighterDef, ticks_left: int) -> float:
    """Back and forth `head_shake_swings` times, fading out (step 227)."""
    if not ticks_left:
        return 0.0
    total = fighter.head_shake_swings * fighter.head_shake_swing_frames
    elapsed = total - ticks_left
    phase = 2.0 * math.pi * elapsed / fighter.head_shake_swing_frames
    return HEAD_SHAKE_DEG * math.sin(phase) * (ticks_left / total)


def _banner(state: GameState, left: str, right: str) -> tuple[str, str]:
    """The big message of this moment, if any."""
    match = state.match
    names = (left, right)
    if match.phase == "intro":
        if match.phase_ticks < ROUND_INTRO_TICKS * 0.6:
            final = match.round == 2 * state.config.rounds_to_win - 1
            return ("FINAL ROUND" if final else f"ROUND {match.round}"), WHITE
        return "FIGHT!", GOLD
    if match.phase == "fight":
        fought = state.config.round_ticks - match.timer_ticks
        return ("FIGHT!", GOLD) if fought < FIGHT_SHOWN_TICKS else ("", WHITE)
    if match.phase == "round_over" and match.results:
        result = match.results[-1]
        if match.phase_ticks < WINNER_AFTER_TICKS:
            return REASON_TEXT[result.reason], REASON_TONE[result.reason]
        if result.winner == DRAW:
            return "DRAW", WHITE
        return f"{names[PLAYER_NAMES.index(result.winner)]} WINS", GOLD
    if match.phase == "match_over":
        if match.winner in (DRAW, None):
            return "DRAW GAME", WHITE
        return f"{names[PLAYER_NAMES.index(match.winner)]} WINS THE MATCH", GOLD
    return "", WHITE
