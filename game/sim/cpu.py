"""The CPU fighter: a deterministic policy (state, player) -> input bitmask.

It reads only the game state and draws randomness only from the state's RNG, and it
keeps no memory of its own, so the same seed always gives the same match and a replay
of its recorded inputs needs no CPU at all. Plans that must last a while ("walk in for
a moment", "guard this attack or not") are drawn from the RNG state at the start of a
time window or of the opponent's move, which the state lets us recover exactly.

The levels differ in how quickly and how often it sees an attack coming, how often it
punishes a whiffed or blocked move, and how willing it is to attack.
"""

from __future__ import annotations

from dataclasses import dataclass

from game.sim import inputs, rng
from game.sim.components import Action, Controls, Motion, Transform
from game.sim.fighters import AttackData, FighterDef, Move
from game.sim.geometry import floor_distance
from game.sim.kinds import ATTACK, BLOCKSTUN, JUMP, LAND, RULES
from game.sim.state import GameState

PLAN_WINDOW_TICKS = 14
EDGE_MARGIN_M = 0.6
KNOCKDOWN_WEIGHT = 0.3

# Salts: each decision draws from its own stream.
_GUARD, _PLAN, _MOVE, _PUNISH, _JUMP_ATTACK, _RANGE = range(6)


@dataclass(frozen=True, slots=True)
class CpuLevel:
    name: str
    reaction_frames: int  # how many frames of an attack pass before it is seen
    guard_chance: float  # chance it guards an attack it has seen
    punish_chance: float  # chance it punishes a move still recovering in range
    aggression: float  # share of plan windows spent attacking when in range
    jump_chance: float  # share of approach windows that become a jump-in
    preferred_range_m: float


LEVELS: dict[str, CpuLevel] = {
    "easy": CpuLevel("easy", 14, 0.20, 0.15, 0.30, 0.10, 0.50),
    "normal": CpuLevel("normal", 9, 0.45, 0.45, 0.45, 0.12, 0.45),
    "hard": CpuLevel("hard", 5, 0.75, 0.85, 0.55, 0.10, 0.42),
}


def cpu_input(state: GameState, player: int, level: CpuLevel) -> int:
    """This tick's buttons for the CPU playing `player` (0 or 1)."""
    world = state.world
    me = state.fighters[player]
    them = state.fighters[1 - player]
    my_action = world.component(me, Action)
    their_action = world.component(them, Action)
    fighter = state.fighter_def(me)
    opponent = state.fighter_def(them)
    held_before = world.component(me, Controls).held
    tm, tt = world.component(me, Transform), world.component(them, Transform)
    distance = floor_distance(tm.x, tm.z, tt.x, tt.z)
    gap = distance - opponent.push_radius_m  # from my feet to their body's edge

    def chance(*salt: int) -> float:
        return rng.draw(state.rng, player, *salt)

    def window_chance(salt: int, window: int = PLAN_WINDOW_TICKS) -> float:
        # The RNG state at the start of this window: the same for every tick in it.
        back = state.tick % window
        start = (state.rng - back * rng.GOLDEN) & rng.MASK64
        return rng.draw(start, player, salt, state.tick - back)

    if state.match.phase != "fight":
        return 0

    # A jump in progress: kick on the way down once close enough.
    if my_action.kind is JUMP and not world.component(me, Motion).grounded:
        air = [m for m in fighter.attacks if m.command is not None and m.command.air]
        if air and gap < 0.9 and world.component(me, Motion).vy < 0.02:
            pick = air[int(window_chance(_JUMP_ATTACK) * len(air)) % len(air)]
            return _press(pick, held_before)
        return 0

    free = RULES[my_action.kind].can_act
    # Guard held while blocking or landing counts too: it holds or rises as they end.
    can_act = free or my_action.kind in (BLOCKSTUN, LAND)

    # Defence: an attack coming that it has noticed.
    threat = _threat(their_action, opponent, gap, level)
    if threat is not None and can_act:
        started = state.tick - their_action.frame
        if rng.draw(state.rng - their_action.frame * rng.GOLDEN, player, _GUARD, started) < (
            level.guard_chance
        ):
            low = threat.low_m < 0.25
            return inputs.GUARD | (inputs.DOWN if low else 0)
    if not free:
        return 0

    # Punish: the opponent is stuck in recovery within reach.
    if _recovering(their_action, opponent):
        started = state.tick - their_action.frame
        lucky = rng.draw(state.rng - their_action.frame * rng.GOLDEN, player, _PUNISH, started)
        quick = _moves_in_range(fighter, gap, fastest=True)
        if quick and lucky < level.punish_chance:
            return _press(quick[0], held_before)

    # Neutral: a plan per window.
    plan = window_chance(_PLAN)
    in_range = _moves_in_range(fighter, gap)
    half = state.config.ring_half_size_m
    my_back_to_edge = _near_edge_behind(tm, half)
    if in_range and plan < level.aggression:
        return _press(_pick(in_range, chance(_MOVE)), held_before)
    # How close it wants to be this window: in jab range sometimes, at kick range others.
    wanted = level.preferred_range_m * (0.55 + 0.5 * window_chance(_RANGE, 2 * PLAN_WINDOW_TICKS))
    if gap > wanted:
        if plan > 1.0 - level.jump_chance and gap < 2.0:
            return inputs.UP | inputs.FORWARD
        # Walk in most of the time; sometimes wait and watch.
        return inputs.FORWARD if plan < 0.85 or my_back_to_edge else 0
    if my_back_to_edge:
        return inputs.FORWARD if plan < 0.6 else inputs.UP | inputs.FORWARD
    if plan > 0.8:
        return inputs.BACK  # step out and make them whiff
    if plan > 0.7:
        return inputs.DOWN  # duck under high blows
    return 0


def _threat(action: Action, opponent: FighterDef, gap: float, level: CpuLevel) -> AttackData | None:
    if action.kind is not ATTACK:
        return None
    attack = opponent.moves[action.name].attack
    if not level.reaction_frames <= action.frame <= attack.last_active:
        return None
    return attack if gap < attack.reach_m + 0.35 else None


def _recovering(action: Action, opponent: FighterDef) -> bool:
    if action.kind is LAND:
        return True
    if action.kind is not ATTACK:
        return False
    attack = opponent.moves[action.name].attack
    return action.frame > attack.last_active and attack.duration - action.frame > 6


def _moves_in_range(fighter: FighterDef, gap: float, *, fastest: bool = False) -> list[Move]:
    moves = [
        m
        for m in fighter.attacks
        if m.command is not None and not m.command.air and m.attack.reach_m + 0.05 >= gap
    ]
    if fastest:
        moves.sort(key=lambda m: (m.attack.startup_frames, m.name))
        return moves[:1]
    return moves


def _pick(moves: list[Move], roll: float) -> Move:
    """A move at random; the slow, risky knockdown blow comes out less often."""
    weights = [KNOCKDOWN_WEIGHT if m.attack.knockdown else 1.0 for m in moves]
    target = roll * sum(weights)
    for move, weight in zip(moves, weights, strict=True):
        target -= weight
        if target < 0.0:
            return move
    return moves[-1]


def _near_edge_behind(t: Transform, half: float) -> bool:
    # Behind me is -facing: would a step back take me near the edge?
    bx, bz = t.x - t.facing_x * EDGE_MARGIN_M, t.z - t.facing_z * EDGE_MARGIN_M
    return abs(bx) > half or abs(bz) > half


def _press(move: Move, held_before: int) -> int:
    """The move's command, released for one tick if its buttons are still held."""
    assert move.command is not None
    direction = move.command.direction_bit
    if held_before & move.command.buttons:
        return direction
    return direction | move.command.buttons
