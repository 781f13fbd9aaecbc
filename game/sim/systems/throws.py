"""Throws: the grab, the escape window, the carry and the slam.

A throw (P+G, a move of kind THROW) grabs on its active frames an opponent within its
`range_m`, in front of it, on the ground and in a throwable kind (standing, crouching,
walking, guarding either way: a throw beats both guards; not attacking, reeling, in the
air or down, where it whiffs and its whiff recovery is punishable). The victim, THROWN,
is held where it stands for `escape_frames` ticks, during which P+G breaks free (both
separate, no damage); then it is carried in an arc to `land_offset_m` (the thrower's axes)
and slammed down: damage, a knockdown and the ground-contact shock (or the throw's
pancake). Landing past the ring's edge is a ring-out; the victim falls to the outside floor.
Two throws that grab on the same tick break each other.

The carry and the slam go on after the round is decided (a throw never leaves a fighter
hanging in the air); a grab needs the fight phase.
"""

from __future__ import annotations

from game.sim import actions, geometry
from game.sim.components import (
    Action,
    Controls,
    Fighter,
    Freeze,
    Health,
    Motion,
    Shield,
    Struck,
    Transform,
)
from game.sim.events import KO, Event, Throw, ThrowEscape
from game.sim.fighters import ThrowData
from game.sim.inputs import TickInput
from game.sim.kinds import DOWN, IDLE, LAUNCHED, RULES, THROW, THROWN
from game.sim.state import GameState
from game.sim.systems.motion import ground_contact, in_ring
from game.sim.systems.moves import throw_pressed

_THROWING = (THROW, THROWN)
# A broken throw pushes both fighters apart (metres per tick, slowing by friction).
ESCAPE_PUSH_PER_TICK = 0.06


def resolve_throws(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    a, b = state.fighters
    world = state.world
    ka, kb = world.component(a, Action).kind, world.component(b, Action).kind
    if ka not in _THROWING and kb not in _THROWING:
        return  # nobody throwing or thrown: the usual tick
    for thrower, victim, victim_kind in ((a, b, kb), (b, a, ka)):
        if victim_kind is THROWN:
            _hold(state, thrower, victim, events)
    if state.match.phase != "fight":
        return
    grabs = [(t, v) for t, v in ((a, b), (b, a)) if _can_grab(state, t, v)]
    if len(grabs) == 2:
        # Both grabbed on the same tick: they break each other's hold.
        for thrower, victim in grabs:
            _break_free(state, thrower, victim, events)
    elif grabs:
        _grab(state, *grabs[0], events)


def _throw(state: GameState, thrower: int) -> ThrowData:
    action = state.world.component(thrower, Action)
    return state.fighter_def(thrower).moves[action.name].throw


def _can_grab(state: GameState, thrower: int, victim: int) -> bool:
    world = state.world
    action = world.component(thrower, Action)
    if action.kind is not THROW or action.connected:
        return False
    if world.component(thrower, Freeze).in_hitstop(state.tick):
        return False
    data = _throw(state, thrower)
    if not data.first_active <= action.frame <= data.last_active:
        return False
    v_action = world.component(victim, Action)
    if not RULES[v_action.kind].throwable or not world.component(victim, Motion).grounded:
        return False  # attacking, reeling, in the air or down: the throw whiffs
    if world.component(victim, Freeze).invulnerable_until >= state.tick:
        return False
    if world.component(victim, Health).hp <= 0:
        return False
    tt, tv = world.component(thrower, Transform), world.component(victim, Transform)
    dx, dz = tv.x - tt.x, tv.z - tt.z
    in_front = dx * tt.facing_x + dz * tt.facing_z > 0.0
    return in_front and geometry.floor_distance(tt.x, tt.z, tv.x, tv.z) <= data.range_m


def _player(state: GameState, entity: int) -> int:
    return state.world.component(entity, Fighter).player


def _grab(state: GameState, thrower: int, victim: int, events: list[Event]) -> None:
    world = state.world
    action = world.component(thrower, Action)
    data = _throw(state, thrower)
    action.connected = True
    # From the grab: held, carried, slammed, then the thrower's recovery.
    action.duration = action.frame + data.hold_frames + data.recovery_frames
    world.component(thrower, Motion).vx = world.component(thrower, Motion).vz = 0.0
    v_action = world.component(victim, Action)
    actions.enter(v_action, THROWN, 0, action.name)  # open-ended: ended here, by the slam
    m = world.component(victim, Motion)
    m.vx = m.vy = m.vz = 0.0
    world.component(victim, Shield).up = False
    controls = world.component(victim, Controls)
    controls.clear_buffer()
    world.component(victim, Struck).remember(action.name, "throw", state.tick)
    tv = world.component(victim, Transform)
    events.append(
        Throw(
            state.tick,
            _player(state, thrower),
            _player(state, victim),
            action.name,
            (tv.x, tv.y, tv.z),
        )
    )


def _hold(state: GameState, thrower: int, victim: int, events: list[Event]) -> None:
    """One tick of a victim in a throw: the escape window, the carry, the slam."""
    world = state.world
    v_action = world.component(victim, Action)
    data = state.fighter_def(thrower).moves[v_action.cause].throw
    held = v_action.frame - 1  # ticks since the grab
    if held <= 0:
        return
    if held <= data.escape_frames:
        # P+G pressed since the grab (the later of the two presses counts).
        controls = world.component(victim, Controls)
        grabbed_at = state.tick - held
        if throw_pressed(controls) and max(controls.punch_tick, controls.guard_tick) >= grabbed_at:
            _break_free(state, thrower, victim, events)
        return
    # Carried from where it was held to where it lands, in an arc.
    tt, tv = world.component(thrower, Transform), world.component(victim, Transform)
    left, forward = data.land_offset_m
    tx, _, tz = geometry.to_world(tt, (left, 0.0, forward))
    carry = data.hold_frames - data.escape_frames
    step = held - data.escape_frames  # 1 .. carry
    world.component(victim, Motion).grounded = False  # off its feet until the slam
    remaining = carry - step + 1
    tv.x += (tx - tv.x) / remaining
    tv.z += (tz - tv.z) / remaining
    s = step / carry
    tv.y = 4.0 * data.lift_m * s * (1.0 - s)
    if step >= carry:
        _slam(state, thrower, victim, data, events)


def _slam(
    state: GameState, thrower: int, victim: int, data: ThrowData, events: list[Event]
) -> None:
    world = state.world
    tt, tv = world.component(thrower, Transform), world.component(victim, Transform)
    # It lands facing the thrower (on its back, feet towards it).
    dx, dz = tt.x - tv.x, tt.z - tv.z
    d = geometry.floor_distance(tt.x, tt.z, tv.x, tv.z)
    if d > 1e-9:
        tv.facing_x, tv.facing_z = dx / d, dz / d
    tv.y = 0.0
    health = world.component(victim, Health)
    health.hp = max(0, health.hp - data.damage)
    v_action = world.component(victim, Action)
    m = world.component(victim, Motion)
    m.vx = m.vy = m.vz = 0.0
    player = _player(state, victim)
    fighter = state.fighter_def(victim)
    if in_ring(tv, state.config.ring_half_size_m):
        actions.enter(v_action, DOWN, fighter.down_frames, v_action.cause)
        m.grounded = True
        ground_contact(state, victim, player, fighter, tv, events, data.pancake)
    else:
        # Thrown past the edge: a ring-out; it falls to the outside floor and lands there.
        actions.enter(v_action, LAUNCHED, 0, v_action.cause)
        m.grounded = False
    if health.hp <= 0:
        events.append(KO(state.tick, player))


def _break_free(state: GameState, thrower: int, victim: int, events: list[Event]) -> None:
    """P+G in time (or two grabs at once): both stand, pushed apart, no damage."""
    world = state.world
    move = world.component(thrower, Action).name
    if world.component(victim, Action).kind is THROWN:
        move = world.component(victim, Action).cause
    tt, tv = world.component(thrower, Transform), world.component(victim, Transform)
    for entity, sign in ((thrower, -1.0), (victim, 1.0)):
        actions.enter(world.component(entity, Action), IDLE)
        m = world.component(entity, Motion)
        m.vx = tt.facing_x * ESCAPE_PUSH_PER_TICK * sign
        m.vz = tt.facing_z * ESCAPE_PUSH_PER_TICK * sign
        controls = world.component(entity, Controls)
        controls.clear_buffer()
    tv.y = 0.0
    world.component(victim, Motion).grounded = True
    events.append(ThrowEscape(state.tick, _player(state, thrower), _player(state, victim), move))
