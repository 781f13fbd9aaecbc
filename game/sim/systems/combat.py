"""211: hit detection, and what a blow does: a hit (damage, hitstun or a knockdown, the
shock to come) or a block (blockstun, the head shake); hitstop for both fighters.

A blow that lands on a fighter winding up its own attack or throw (before the move's
first active frame) is a counter-hit: COUNTER_DAMAGE_PCT more damage and
COUNTER_HITSTUN_FRAMES more hitstun, so pressing a slow move into a quick one costs. A
blow thrown in the air is never one.

A launcher (`launch_mps` in the move data) sends the fighter it hits straight up, into
the juggled state: every blow that reaches it in the air pops it up a little
(JUGGLE_POP_PER_TICK) and does less damage than the one before (JUGGLE_DAMAGE_PCT), and the
JUGGLE_LIMIT-th knocks it out of reach for the rest of its fall, so every juggle ends.

A blow from the defender's side or back (`flank_of`: a sidestep round a fighter in an
attack, who does not turn) says so in its Hit and holds the defender longer
(FLANK_HITSTUN_FRAMES); the shock's direction in the head's axes already follows the
geometry (the patent's X row for a blow into the side of the head).

Whether a blow is blocked is the level rule, as in Virtua Fighter: a standing guard
stops high and mid blows, a crouching guard low ones (`GUARD_STOPS`), and a high blow
passes over any crouching fighter. A blow the guard stops is blocked when its sphere
touches the shield disc or the body behind it, and it is stopped (and sparks) on the
disc; a blow the guard does not stop goes past the shield and hits if it reaches the body.
"""

from __future__ import annotations

import math

from game.sim import actions, geometry
from game.sim.components import (
    Action,
    Fighter,
    Freeze,
    Health,
    Juggle,
    Motion,
    Shield,
    Shock,
    Struck,
    Transform,
    Vec3,
)
from game.sim.constants import TICK_HZ
from game.sim.events import KO, Block, Event, Hit
from game.sim.fighters import Level, Move
from game.sim.inputs import TickInput
from game.sim.kinds import BLOCKSTUN, HITSTUN, JUGGLED, LAUNCHED, SIDESTEP
from game.sim.shock import initial_velocity, pancake_s0
from game.sim.state import GameState

# The levels a raised guard stops, by whether it is raised crouching.
GUARD_STOPS: dict[bool, frozenset[Level]] = {
    False: frozenset((Level.HIGH, Level.MID)),
    True: frozenset((Level.LOW,)),
}
HIGH = Level.HIGH
# A counter-hit's extra damage (per cent of the blow's, rounded half up) and hitstun.
COUNTER_DAMAGE_PCT = 25
COUNTER_HITSTUN_FRAMES = 4
# Juggles: the share of its damage the 1st, 2nd, 3rd... blow in the air does (rounded
# half up, at least 1), as many blows as there are shares; how fast each blow pops the
# fighter up (metres per second), and how fast it carries it away.
JUGGLE_DAMAGE_PCT = (70, 50, 35)
JUGGLE_LIMIT = len(JUGGLE_DAMAGE_PCT)
JUGGLE_POP_PER_TICK = 2.5 / TICK_HZ
JUGGLE_CARRY_PER_TICK = 0.25 / TICK_HZ
# A blow from the side or from behind (a fighter who stepped round one that could not
# turn): this much more hitstun. Within 60 degrees of the facing is the front.
# A low knockdown (a sweep) carries the fighter it fells this share of the fighter's own
# knockdown travel (`knockdown_travel_mps`): it falls about where it stood, so a sweep
# repeated from the middle of the ring rings nobody out in three knockdowns (carried the
# whole way, one from the starting mark fell 1.4 m and two were out).
SWEEP_CARRY_SHARE = 0.25
FLANK_HITSTUN_FRAMES = {"front": 0, "side": 3, "back": 6}
FLANK_COS = 0.5


def detect_hits(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    if state.match.phase != "fight":
        return
    world = state.world
    a, b = state.fighters
    now = state.tick
    if world.component(a, Freeze).in_hitstop(now) or world.component(b, Freeze).in_hitstop(now):
        return
    # Test both directions before applying either, so simultaneous blows trade.
    contacts = [c for c in (_contact(state, a, b), _contact(state, b, a)) if c is not None]
    for attacker, defender, move, part, point in contacts:
        if part == "shield":
            _apply_block(state, attacker, defender, move, point, events)
        else:
            _apply_hit(state, attacker, defender, move, part, point, events)


# (attacker, defender, the attack, the part struck or "shield", the point of contact)
Contact = tuple[int, int, Move, str, Vec3]


def _contact(state: GameState, attacker: int, defender: int) -> Contact | None:
    world = state.world
    action = world.component(attacker, Action)
    fighter = state.fighter_def(attacker)
    boxes = actions.live_hitboxes(action, fighter)
    if not boxes:
        return None
    shield = world.component(defender, Shield)
    d_fighter = state.fighter_def(defender)
    d_action = world.component(defender, Action)
    volumes = actions.hurt_volumes(
        d_action, world.component(defender, Freeze), shield, d_fighter, state.tick
    )
    if not volumes:
        return None
    move = fighter.moves[action.name]
    level = move.attack.level
    if d_action.kind is SIDESTEP and not move.attack.circular:
        step = d_fighter.moves[d_action.name].sidestep
        if step.evade_first <= d_action.frame <= step.evade_last:
            return None  # stepped aside: a straight blow misses
    # The guard is raised in the stance the defender is in this tick: one switching from
    # a crouching guard to a standing one (or back) guards in its new stance at once.
    crouching = actions.stance(d_action, d_fighter, shield.crouching) == "crouch"
    if level is HIGH and crouching:
        return None  # ducked: a high blow passes over a crouch
    ta = world.component(attacker, Transform)
    td = world.component(defender, Transform)
    shape = d_fighter.shield_shape(crouching)
    stopped = shield.up and level in GUARD_STOPS[crouching]
    for box, local in boxes:
        center = geometry.to_world(ta, local)
        # The hit test includes the shield's volume (step 225): it stands in front.
        if stopped:
            point = geometry.sphere_hits_shield(center, box.radius, td, shape)
            if point is not None:
                return attacker, defender, move, "shield", point
        # The part struck is the one the sphere goes deepest into.
        best: tuple[float, str, Vec3] | None = None
        for volume in volumes:
            touch = geometry.sphere_hits_volume(center, box.radius, td, volume)
            if touch is not None and (best is None or touch[0] > best[0]):
                best = (touch[0], volume.part, touch[1])
        if best is not None:
            if stopped:
                # Round the shield's edge to the body: still stopped on the disc.
                return attacker, defender, move, "shield", geometry.shield_gap(center, td, shape)[1]
            return attacker, defender, move, best[1], best[2]
    return None


def _apply_hit(
    state: GameState,
    attacker: int,
    defender: int,
    move: Move,
    part: str,
    point: tuple[float, float, float],
    events: list[Event],
) -> None:
    world = state.world
    attack = move.attack
    world.component(attacker, Action).connected = True
    action = world.component(defender, Action)
    d_fighter = state.fighter_def(defender)
    # (A blow thrown from a jump never is: the jump is in view long before it lands.)
    aerial = move.command is not None and move.command.air
    counter = not aerial and actions.in_startup(action, d_fighter)
    damage = attack.damage
    if counter:
        damage += (attack.damage * COUNTER_DAMAGE_PCT + 50) // 100
    juggle = world.component(defender, Juggle)
    juggled = action.kind is JUGGLED
    if juggled:
        share = JUGGLE_DAMAGE_PCT[juggle.hits]
        juggle.hits += 1
        damage = max(1, (damage * share + 50) // 100) if damage else 0
    health = world.component(defender, Health)
    health.hp = max(0, health.hp - damage)
    _freeze(state, attacker, defender, attack.hitstop_frames)

    ta = world.component(attacker, Transform)
    td = world.component(defender, Transform)
    m = world.component(defender, Motion)
    flank = flank_of(td, ta)
    # Knockdown blows, the finishing blow, and any blow that catches a fighter in the air;
    # launchers, and blows that juggle.
    launch = attack.launch_per_tick > 0.0 and m.grounded and health.hp > 0
    knockdown = attack.knockdown or health.hp <= 0 or not m.grounded or launch
    if juggled and health.hp > 0:
        # Popped up again; at the limit, out of reach until it lands.
        last = juggle.hits >= JUGGLE_LIMIT
        actions.enter(action, LAUNCHED if last else JUGGLED, 0, move.name)
        m.vx = ta.facing_x * JUGGLE_CARRY_PER_TICK
        m.vz = ta.facing_z * JUGGLE_CARRY_PER_TICK
        m.vy = max(m.vy, 0.0) + JUGGLE_POP_PER_TICK
    elif launch:
        # Straight up, where the launcher's own follow-ups can reach it.
        juggle.hits = 0
        actions.enter(action, JUGGLED, 0, move.name)
        m.vx = m.vz = 0.0
        m.vy = attack.launch_per_tick
        m.grounded = False
    elif knockdown:
        actions.enter(action, LAUNCHED, 0, move.name)
        # A sweep takes the legs away: the fighter falls about where it stood.
        travel = d_fighter.launch_travel_per_tick
        if attack.level is Level.LOW:
            travel *= SWEEP_CARRY_SHARE
        m.vx = ta.facing_x * travel
        m.vz = ta.facing_z * travel
        m.vy = d_fighter.launch_rise_per_tick
        m.grounded = False
    else:
        stun = attack.hitstun_frames + (COUNTER_HITSTUN_FRAMES if counter else 0)
        stun += FLANK_HITSTUN_FRAMES[flank]
        actions.enter(action, HITSTUN, stun, move.name)
        m.vx = ta.facing_x * attack.pushback_per_tick
        m.vz = ta.facing_z * attack.pushback_per_tick
    world.component(defender, Shield).up = False

    # The blow's direction in the struck head's own axes (step 211's "which attack and
    # its 3D direction"), then Fig. 6 (step 213) through the shock system.
    blow_world = geometry.direction_to_world(ta, attack.blow)
    # (Knocked-down fighters cannot be hit, so the struck head is always upright.)
    head_dir = geometry.in_axes(geometry.head_axes(td, lying=False), blow_world)
    shock = world.component(defender, Shock)
    if attack.pancake is not None:
        shock.pending_s0 = pancake_s0(*attack.pancake)
        shock.pending_v0 = (0.0, 0.0, 0.0)
    else:
        shock.pending_s0 = None
        shock.pending_v0 = initial_velocity(
            head_dir, attack.shock_strength, d_fighter.material.volume_keeping
        )
    shock.pending_cause = "blow"
    world.component(defender, Struck).remember(move.name, attack.level.value, state.tick)
    p_att, p_def = _player(state, attacker), _player(state, defender)
    events.append(
        Hit(
            state.tick,
            p_att,
            p_def,
            move.name,
            part,
            point,
            head_dir,
            damage,
            knockdown,
            counter,
            flank,
        )
    )
    if health.hp <= 0:
        events.append(KO(state.tick, p_def))


def flank_of(defender: Transform, attacker: Transform) -> str:
    """Which side of the defender the attacker strikes from: "front", "side" or "back",
    by the angle between the defender's facing and the way to the attacker (within 60
    degrees of the facing: front; more than 120: back)."""
    dx, dz = attacker.x - defender.x, attacker.z - defender.z
    length = math.hypot(dx, dz)
    if length < 1e-9:
        return "front"
    along = (dx * defender.facing_x + dz * defender.facing_z) / length
    if along >= FLANK_COS:
        return "front"
    return "back" if along <= -FLANK_COS else "side"


def _player(state: GameState, entity: int) -> int:
    return state.world.component(entity, Fighter).player


def _freeze(state: GameState, attacker: int, defender: int, frames: int) -> None:
    """Hitstop: both fighters hold still for the next `frames` ticks."""
    until = state.tick + frames
    state.world.component(attacker, Freeze).hitstop_until = until
    state.world.component(defender, Freeze).hitstop_until = until


def _apply_block(
    state: GameState,
    attacker: int,
    defender: int,
    move: Move,
    point: tuple[float, float, float],
    events: list[Event],
) -> None:
    world = state.world
    attack = move.attack
    world.component(attacker, Action).connected = True
    _freeze(state, attacker, defender, attack.block_hitstop_frames)
    ta = world.component(attacker, Transform)
    m = world.component(defender, Motion)
    action = world.component(defender, Action)
    actions.enter(action, BLOCKSTUN, attack.blockstun_frames, move.name)
    m.vx = ta.facing_x * attack.pushback_per_tick
    m.vz = ta.facing_z * attack.pushback_per_tick
    # Step 227: the blow only shakes the head, a set number of times. No shock.
    d_fighter = state.fighter_def(defender)
    world.component(defender, Shield).shake_ticks = (
        d_fighter.head_shake_swings * d_fighter.head_shake_swing_frames
    )
    world.component(defender, Struck).remember(move.name, attack.level.value, state.tick)
    events.append(
        Block(state.tick, _player(state, attacker), _player(state, defender), move.name, point)
    )
