"""Movement: walking, jumping, lunges, gravity and landing, the ring's edge, fighters
pushing each other apart, and turning to face each other.

The ring's edge: a fighter is in the ring while its centre (the point between its feet)
is on the ring, out of it once the centre is past the edge, never in between:
- a fighter in the ring in a kind kept there (walking, guarding, attacking, reeling
  from a blow that does not knock down...) stops at the edge; only a flying one (a
  knockdown blow, a throw) crosses it, and then falls;
- out of the ring, below the ring's surface, it is moved clear of the ring's side wall
  (by its push radius standing, by its lying length lying down) as it falls, and lies
  and gets up there;
- lying on the ring with its head or feet over the edge, it slides in until all of it
  lies on the ring.
"""

from __future__ import annotations

from game.sim import actions, geometry, inputs
from game.sim.components import Action, Controls, Fighter, Freeze, Motion, Shock, Transform, Vec3
from game.sim.constants import GROUND_FRICTION_PER_TICK, OUTSIDE_FLOOR_M
from game.sim.events import Event, Knockdown, TakeOff
from game.sim.fighters import FighterDef, JumpData
from game.sim.inputs import TickInput
from game.sim.kinds import (
    AIRBORNE,
    ATTACK,
    DOWN,
    GETUP,
    JUMP,
    LAND,
    RULES,
    SIDESTEP,
    WALK,
    ActionKind,
)
from game.sim.shock import initial_velocity, pancake_s0
from game.sim.state import GameState

# World up: the direction the floor strikes a falling fighter in (a ground contact).
UP: Vec3 = (0.0, 1.0, 0.0)
# How fast a fighter who fell out is moved clear of the ring's wall while falling, and a
# fighter lying over the edge slides in (metres per tick).
WALL_CLEAR_PER_TICK = 0.05
LYING_SLIDE_PER_TICK = 0.04


def move_fighters(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    world = state.world
    half = state.config.ring_half_size_m
    rows = world.query(Fighter, Freeze, Transform, Motion, Action)
    for entity, who, freeze, t, m, action in rows:
        if freeze.in_hitstop(state.tick):
            continue
        kind = action.kind
        if RULES[kind].carried:
            continue  # a thrown fighter goes where the throw carries it (systems/throws.py)
        fighter = state.roster[who.fighter_id]
        was_in = in_ring(t, half)

        if kind is WALK:
            speed = fighter.moves[action.name].walk.speed_per_tick
            m.vx, m.vz = t.facing_x * speed, t.facing_z * speed
        elif m.grounded:
            m.vx *= GROUND_FRICTION_PER_TICK
            m.vz *= GROUND_FRICTION_PER_TICK
            if kind is JUMP:
                jump = fighter.moves[action.name].jump
                if action.frame > jump.startup_frames:
                    _take_off(world.component(entity, Controls).held, t, m, jump)
                    events.append(TakeOff(state.tick, who.player))
            elif kind is ATTACK:
                attack = fighter.moves[action.name].attack
                if action.frame <= attack.last_active:
                    t.x += t.facing_x * attack.lunge_per_tick
                    t.z += t.facing_z * attack.lunge_per_tick
            elif kind is GETUP:
                getup = fighter.moves[action.name].getup
                _roll(t, getup.travel_m, getup.frames, who.player)
            elif kind is SIDESTEP:
                step = fighter.moves[action.name].sidestep
                _roll(t, (step.travel_m, 0.0), step.frames, who.player)
        if not m.grounded:
            m.vy -= fighter.gravity_per_tick2
        t.x += m.vx
        t.y += m.vy
        t.z += m.vz
        if was_in and RULES[kind].kept_in_ring:
            # Before the floor is looked at: it stops at the edge, it never starts to fall.
            _clamp_to_ring(t, half)

        inside = in_ring(t, half)
        floor = 0.0 if inside else OUTSIDE_FLOOR_M
        if not m.grounded and t.y <= floor:
            t.y = floor
            m.vy = 0.0
            m.grounded = True
            _land(state, entity, who.player, action, fighter, t, events)
        elif m.grounded and t.y > floor:
            m.grounded = False  # crossed the ring's edge: falls
        if not inside and t.y < 0.0:
            _clear_the_wall(t, half, _reach_in(fighter, action.kind, t, half), m.grounded)
        elif inside and action.kind is DOWN:
            _slide_in_lying(t, half, fighter)

    _push_apart(state)
    _face_each_other(state)


def _roll(t: Transform, travel: tuple[float, float], frames: int, player: int) -> None:
    """A get-up's roll or a sidestep: its travel (side, forward) spread evenly over its
    frames, forward along the facing and sideways into the screen (up on the stick): the
    fighter's left for player 1 and its right for player 2, as the camera shows player 1
    on the left."""
    side, forward = travel
    if not side and not forward:
        return
    side = side if player == 0 else -side
    # The fighter's left in the floor plane, for a facing (fx, fz): (fz, -fx).
    t.x += (t.facing_x * forward + t.facing_z * side) / frames
    t.z += (t.facing_z * forward - t.facing_x * side) / frames


def in_ring(t: Transform, half: float) -> bool:
    """The ring-out rule: a fighter is in the ring while its centre is on it."""
    return -half <= t.x <= half and -half <= t.z <= half


def _reach_in(fighter: FighterDef, kind: ActionKind, t: Transform, half: float) -> float:
    """How far the body of a fighter out of the ring reaches back towards the ring."""
    if kind is not DOWN:
        return fighter.push_radius_m
    back, front = fighter.lying_reach_m
    # Along the axis it is out on, towards the ring: -sign * facing.
    out_x = abs(t.x) - half >= abs(t.z) - half
    f = t.facing_x if out_x else t.facing_z
    sign = 1.0 if (t.x if out_x else t.z) > 0.0 else -1.0
    towards = -sign * f  # > 0: it faces the ring, its feet reach in
    return max(fighter.push_radius_m, towards * front, -towards * back)


def _clear_the_wall(t: Transform, half: float, reach: float, grounded: bool) -> None:
    """Out of the ring and below its surface: move off the ring's side wall, along the
    axis it is out on (at once once it lies on the outside floor)."""
    out_x = abs(t.x) - half >= abs(t.z) - half
    value = t.x if out_x else t.z
    sign = 1.0 if value > 0.0 else -1.0
    need = half + reach
    if sign * value >= need:
        return
    moved = need if grounded else min(need, sign * value + WALL_CLEAR_PER_TICK)
    if out_x:
        t.x = sign * moved
    else:
        t.z = sign * moved


def _slide_in_lying(t: Transform, half: float, fighter: FighterDef) -> None:
    """Lying on the ring with its head or feet over the edge: slide in."""
    back, front = fighter.lying_reach_m
    for axis in ("x", "z"):
        value = t.x if axis == "x" else t.z
        f = t.facing_x if axis == "x" else t.facing_z
        ends = (value + f * front, value - f * back)
        over = max(ends) - half
        under = -half - min(ends)
        if over > 0.0:
            value -= min(over, LYING_SLIDE_PER_TICK)
        elif under > 0.0:
            value += min(under, LYING_SLIDE_PER_TICK)
        if axis == "x":
            t.x = value
        else:
            t.z = value


def _take_off(held: int, t: Transform, m: Motion, jump: JumpData) -> None:
    travel = 0.0
    if held & inputs.FORWARD:
        travel = jump.travel_per_tick
    elif held & inputs.BACK:
        travel = -jump.travel_per_tick
    m.vx, m.vz = t.facing_x * travel, t.facing_z * travel
    m.vy = jump.rise_per_tick
    m.grounded = False


def _land(
    state: GameState,
    entity: int,
    player: int,
    action: Action,
    fighter: FighterDef,
    t: Transform,
    events: list[Event],
) -> None:
    shock = state.world.component(entity, Shock)
    if RULES[action.kind].lands_lying:
        actions.enter(action, DOWN, fighter.down_frames, action.cause)
        ground_contact(state, entity, player, fighter, t, events)
    elif action.kind in _LANDS_ON_FEET:
        jump = fighter.moves["jump"].jump
        actions.enter(action, LAND, max(1, jump.landing_frames))
        if fighter.landing_pancake_c > 0.0:
            # [0044]'s pancake, flattened along Y: the head lands and squashes.
            shock.pending_s0 = pancake_s0(1, fighter.landing_pancake_c)
            shock.pending_v0 = (0.0, 0.0, 0.0)
            shock.pending_cause = "landing"


def ground_contact(
    state: GameState,
    entity: int,
    player: int,
    fighter: FighterDef,
    t: Transform,
    events: list[Event],
    pancake: tuple[int, float] | None = None,
) -> None:
    """A fighter knocked down (a fall, a throw's slam) hits the floor: the floor strikes the
    back of the head, a ground-contact shock (step 211), or [0044]'s pancake instead."""
    shock = state.world.component(entity, Shock)
    if pancake is not None:
        shock.pending_s0 = pancake_s0(*pancake)
        shock.pending_v0 = (0.0, 0.0, 0.0)
    else:
        direction = geometry.in_axes(geometry.head_axes(t, lying=True), UP)
        shock.pending_v0 = initial_velocity(
            direction, fighter.fall_shock_strength, fighter.material.volume_keeping
        )
    shock.pending_cause = "ground"
    events.append(Knockdown(state.tick, player, (t.x, t.y, t.z)))


# The kinds that come down from a jump on their feet (a launched fighter lands lying).
_LANDS_ON_FEET = (JUMP, AIRBORNE, ATTACK)


def _clamp_to_ring(t: Transform, half: float) -> None:
    if t.x > half:
        t.x = half
    elif t.x < -half:
        t.x = -half
    if t.z > half:
        t.z = half
    elif t.z < -half:
        t.z = -half


def _push_apart(state: GameState) -> None:
    """Fighters never overlap: split the overlap, or give it all to one held by the edge."""
    world = state.world
    a, b = state.fighters
    ta, tb = world.component(a, Transform), world.component(b, Transform)
    ka, kb = world.component(a, Action).kind, world.component(b, Action).kind
    if RULES[ka].pass_through or RULES[kb].pass_through:
        return
    half_size = state.config.ring_half_size_m
    ins = (in_ring(ta, half_size), in_ring(tb, half_size))
    if ins[0] != ins[1]:
        return  # one on the ring, one down on the outside floor
    reach = state.fighter_def(a).push_radius_m + state.fighter_def(b).push_radius_m
    d = geometry.floor_distance(ta.x, ta.z, tb.x, tb.z)
    if d >= reach or abs(ta.y - tb.y) >= reach * 2.0:
        return
    if d > 1e-9:
        nx, nz = (tb.x - ta.x) / d, (tb.z - ta.z) / d
    else:
        nx, nz = ta.facing_x, ta.facing_z
    push = (reach - d) * 0.5
    ta.x -= nx * push
    ta.z -= nz * push
    tb.x += nx * push
    tb.z += nz * push
    for t, kind, was_in in ((ta, ka, ins[0]), (tb, kb, ins[1])):
        if was_in and RULES[kind].kept_in_ring:
            _clamp_to_ring(t, half_size)
    # One of them against the rope: the other takes what is left.
    d = geometry.floor_distance(ta.x, ta.z, tb.x, tb.z)
    if d < reach:
        rest = reach - d
        if d > 1e-9:
            # Along the line between them now: a clamp may have turned it off the first
            # one, and the rest along that would leave them a hair too close.
            nx, nz = (tb.x - ta.x) / d, (tb.z - ta.z) / d
        at_edge_a = max(abs(ta.x), abs(ta.z)) >= half_size
        t, sign = (tb, 1.0) if at_edge_a else (ta, -1.0)
        t.x += nx * rest * sign
        t.z += nz * rest * sign


def _face_each_other(state: GameState) -> None:
    world = state.world
    a, b = state.fighters
    ta, tb = world.component(a, Transform), world.component(b, Transform)
    dx, dz = tb.x - ta.x, tb.z - ta.z
    d = geometry.floor_distance(ta.x, ta.z, tb.x, tb.z)
    if d < 1e-6:
        return
    fx, fz = dx / d, dz / d
    if RULES[world.component(a, Action).kind].tracks_opponent:
        ta.facing_x, ta.facing_z = fx, fz
    if RULES[world.component(b, Action).kind].tracks_opponent:
        tb.facing_x, tb.facing_z = -fx, -fz
