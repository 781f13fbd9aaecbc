"""The systems of one tick, in the patent's order (Fig. 2, Fig. 4, Fig. 11).

Each is a plain function `(state, inputs, events) -> None` over the world's components;
`step.SYSTEMS` lists them in the order they run. Frame data are integers; positions are
metres and velocities metres per tick.
"""

from __future__ import annotations

from game.sim import actions, geometry, inputs
from game.sim.components import (
    Action,
    Controls,
    Freeze,
    Health,
    Motion,
    Shield,
    Shock,
    Transform,
    Vec3,
)
from game.sim.constants import (
    GRAVITY_MPS2,
    GROUND_FRICTION_PER_TICK,
    INPUT_BUFFER_TICKS,
    OUTSIDE_FLOOR_M,
    ROUND_INTRO_TICKS,
    ROUND_OVER_TICKS,
    TICK_HZ,
)
from game.sim.events import (
    KO,
    Block,
    Event,
    Fight,
    Hit,
    Knockdown,
    MatchEnd,
    RingOut,
    RoundEnd,
    RoundStart,
    ShockEvent,
)
from game.sim.fighters import FighterDef, JumpData, Move
from game.sim.inputs import TickInput
from game.sim.kinds import (
    AIRBORNE,
    ATTACK,
    BLOCKSTUN,
    DOWN,
    HITSTUN,
    IDLE,
    JUMP,
    LAND,
    LAUNCHED,
    RULES,
    WALK,
)
from game.sim.rng import advance as advance_rng
from game.sim.shock import initial_velocity, pancake_s0
from game.sim.state import DRAW, PLAYER_NAMES, GameState, RoundResult, start_round

GRAVITY_PER_TICK2 = GRAVITY_MPS2 / (TICK_HZ * TICK_HZ)
# World up: the direction the floor strikes a falling fighter in (a ground contact).
UP: Vec3 = (0.0, 1.0, 0.0)


# -- 201: read the controls ------------------------------------------------------------


def read_input(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    world = state.world
    fighting = state.match.phase == "fight"
    for player, entity in enumerate(state.fighters):
        c = world.component(entity, Controls)
        c.previous = c.held
        c.held = tick_input[player] & inputs.ALL_BUTTONS
        if not fighting:
            # Presses made before FIGHT! (or after the round is decided) do not carry over.
            c.buffered = c.buffer_ticks = 0
            continue
        pressed = c.held & ~c.previous & inputs.ATTACKS
        if pressed:
            c.buffered |= pressed
            c.buffer_ticks = INPUT_BUFFER_TICKS
        elif c.buffer_ticks:
            c.buffer_ticks -= 1
            if not c.buffer_ticks:
                c.buffered = 0


# -- 202: decide each character's motion -----------------------------------------------


def select_moves(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    world = state.world
    fighting = state.match.phase == "fight"
    for entity in state.fighters:
        if world.component(entity, Freeze).in_hitstop(state.tick):
            continue
        action = world.component(entity, Action)
        fighter = state.fighter_def(entity)
        action.frame += 1
        if action.duration and action.frame > action.duration:
            _end_action(state, entity, action, fighter)
        if fighting:
            _choose(
                world.component(entity, Controls), action, world.component(entity, Motion), fighter
            )
        elif RULES[action.kind].can_act and action.kind is not IDLE:
            actions.enter(action, IDLE)


def _end_action(state: GameState, entity: int, action: Action, fighter: FighterDef) -> None:
    kind = action.kind
    if kind is DOWN:
        if state.world.component(entity, Health).hp <= 0:
            action.duration = 0  # a KO'd fighter stays down
            return
        actions.start_move(action, fighter, "getup")
        getup = fighter.moves["getup"].getup
        freeze = state.world.component(entity, Freeze)
        # Untouchable while getting up, then for invulnerable_frames ticks once standing.
        freeze.invulnerable_until = state.tick + getup.frames + getup.invulnerable_frames - 1
    elif kind is ATTACK and not state.world.component(entity, Motion).grounded:
        actions.enter(action, AIRBORNE)
    else:
        actions.enter(action, IDLE)


def _choose(controls: Controls, action: Action, motion: Motion, fighter: FighterDef) -> None:
    held = controls.held
    buffered = controls.buffered
    kind = action.kind
    commands = fighter.commands

    if buffered and kind is JUMP and not motion.grounded:
        name = _lookup(commands, True, "", buffered)
        if name is not None:
            actions.start_move(action, fighter, name)
            controls.buffered = controls.buffer_ticks = 0
        return
    if buffered and kind is ATTACK and action.frame <= 2:
        # P and K a tick apart still count as pressed together: the single-button move
        # that came out first turns into the P+K move.
        begun = fighter.moves[action.name].command
        if begun is not None and not begun.air and begun.buttons | buffered == inputs.ATTACKS:
            combo = _lookup(commands, False, _direction_key(held), inputs.ATTACKS, exact=True)
            if combo is not None and combo != action.name:
                actions.start_move(action, fighter, combo)
                controls.buffered = controls.buffer_ticks = 0
        return
    if not RULES[kind].can_act:
        return
    if buffered:
        name = _lookup(commands, False, _direction_key(held), buffered)
        if name is not None:
            actions.start_move(action, fighter, name)
            controls.buffered = controls.buffer_ticks = 0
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
    commands: dict[tuple[bool, str, int], str],
    air: bool,
    direction: str,
    buttons: int,
    *,
    exact: bool = False,
) -> str | None:
    """The move for these buttons: with the held direction first, then without it."""
    buttons &= inputs.ATTACKS
    tries = [buttons] if exact or buttons != inputs.ATTACKS else [buttons, inputs.PUNCH]
    if not exact and buttons == inputs.ATTACKS:
        tries.append(inputs.KICK)
    for b in tries:
        name = commands.get((air, direction, b))
        if name is None and direction:
            name = commands.get((air, "", b))
        if name is not None:
            return name
    return None


# -- movement ---------------------------------------------------------------------------


def move_fighters(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    world = state.world
    half = state.config.ring_half_size_m
    for entity in state.fighters:
        if world.component(entity, Freeze).in_hitstop(state.tick):
            continue
        t = world.component(entity, Transform)
        m = world.component(entity, Motion)
        action = world.component(entity, Action)
        fighter = state.fighter_def(entity)
        kind = action.kind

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
            elif kind is ATTACK:
                attack = fighter.moves[action.name].attack
                if action.frame <= attack.last_active:
                    t.x += t.facing_x * attack.lunge_per_tick
                    t.z += t.facing_z * attack.lunge_per_tick
        if not m.grounded:
            m.vy -= GRAVITY_PER_TICK2
        t.x += m.vx
        t.y += m.vy
        t.z += m.vz

        floor = 0.0 if -half <= t.x <= half and -half <= t.z <= half else OUTSIDE_FLOOR_M
        if not m.grounded and t.y <= floor:
            t.y = floor
            m.vy = 0.0
            m.grounded = True
            _land(state, entity, action, fighter, t, events)
        elif m.grounded and t.y > floor:
            m.grounded = False  # slid over the ring's edge: falls
        if RULES[kind].kept_in_ring:
            _clamp_to_ring(t, half)

    _push_apart(state)
    _face_each_other(state)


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
    action: Action,
    fighter: FighterDef,
    t: Transform,
    events: list[Event],
) -> None:
    shock = state.world.component(entity, Shock)
    player = _player(state, entity)
    if action.kind is LAUNCHED:
        # The floor strikes the back of the head: a ground-contact shock (step 211).
        actions.enter(action, DOWN, fighter.down_frames, action.cause)
        axes = geometry.head_axes(t, lying=True)
        direction = geometry.in_axes(axes, UP)
        shock.pending_v0 = initial_velocity(
            direction, fighter.fall_shock_strength, fighter.material.volume_keeping
        )
        shock.pending_cause = "ground"
        events.append(Knockdown(state.tick, player, (t.x, t.y, t.z)))
    elif action.kind in _LANDS_ON_FEET:
        jump = fighter.moves["jump"].jump
        actions.enter(action, LAND, max(1, jump.landing_frames))
        if fighter.landing_pancake_c > 0.0:
            # [0044]'s pancake, flattened along Y: the head lands and squashes.
            shock.pending_s0 = pancake_s0(1, fighter.landing_pancake_c)
            shock.pending_v0 = (0.0, 0.0, 0.0)
            shock.pending_cause = "landing"


# The kinds that come down from a jump on their feet (a launched fighter lands lying).
_LANDS_ON_FEET = (JUMP, AIRBORNE, ATTACK)


def _player(state: GameState, entity: int) -> int:
    return 0 if entity == state.fighters[0] else 1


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
    reach = state.fighter_def(a).push_radius_m + state.fighter_def(b).push_radius_m
    d = geometry.floor_distance(ta.x, ta.z, tb.x, tb.z)
    if d >= reach or abs(ta.y - tb.y) >= reach * 2.0:
        return
    if d > 1e-9:
        nx, nz = (tb.x - ta.x) / d, (tb.z - ta.z) / d
    else:
        nx, nz = ta.facing_x, ta.facing_z
    half_size = state.config.ring_half_size_m
    push = (reach - d) * 0.5
    ta.x -= nx * push
    ta.z -= nz * push
    tb.x += nx * push
    tb.z += nz * push
    for t, kind in ((ta, ka), (tb, kb)):
        if RULES[kind].kept_in_ring:
            _clamp_to_ring(t, half_size)
    # One of them against the rope: the other takes what is left.
    d = geometry.floor_distance(ta.x, ta.z, tb.x, tb.z)
    if d < reach:
        rest = reach - d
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


# -- 211: hit detection ------------------------------------------------------------------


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
    if action.kind is not ATTACK or action.connected:
        return None
    fighter = state.fighter_def(attacker)
    move = fighter.moves[action.name]
    attack = move.attack
    frame = action.frame
    if not attack.first_active <= frame <= attack.last_active:
        return None
    d_action = world.component(defender, Action)
    if RULES[d_action.kind].untouchable:
        return None
    if world.component(defender, Freeze).invulnerable_until >= state.tick:
        return None
    ta = world.component(attacker, Transform)
    td = world.component(defender, Transform)
    shield = world.component(defender, Shield)
    d_fighter = state.fighter_def(defender)
    volumes = d_fighter.hurt[actions.stance(d_action, d_fighter, shield.crouching)]
    shape = d_fighter.shield_shape(shield.crouching)
    for box in attack.hitboxes:
        if not box.first_frame <= frame <= box.last_frame:
            continue
        center = geometry.to_world(ta, box.centers[frame - box.first_frame])
        # The hit test includes the shield's volume (step 225): it stands in front.
        if shield.up:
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
            # With the shield up a blow never shocks: a body touch is a block too.
            return attacker, defender, move, "shield" if shield.up else best[1], best[2]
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
    health = world.component(defender, Health)
    health.hp = max(0, health.hp - attack.damage)
    _freeze(state, attacker, defender, attack.hitstop_frames)

    ta = world.component(attacker, Transform)
    td = world.component(defender, Transform)
    m = world.component(defender, Motion)
    action = world.component(defender, Action)
    d_fighter = state.fighter_def(defender)
    # Knockdown blows, the finishing blow, and any blow that catches a fighter in the air.
    knockdown = attack.knockdown or health.hp <= 0 or not m.grounded
    if knockdown:
        actions.enter(action, LAUNCHED, 0, move.name)
        m.vx = ta.facing_x * d_fighter.launch_travel_per_tick
        m.vz = ta.facing_z * d_fighter.launch_travel_per_tick
        m.vy = d_fighter.launch_rise_per_tick
        m.grounded = False
    else:
        actions.enter(action, HITSTUN, attack.hitstun_frames, move.name)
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
    p_att, p_def = _player(state, attacker), _player(state, defender)
    events.append(
        Hit(state.tick, p_att, p_def, move.name, part, point, head_dir, attack.damage, knockdown)
    )
    if health.hp <= 0:
        events.append(KO(state.tick, p_def))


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
    events.append(
        Block(state.tick, _player(state, attacker), _player(state, defender), move.name, point)
    )


# -- 213-215: shock scale ----------------------------------------------------------------


def update_shock(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    """Advance every head's oscillator one tick, then start any shock received this tick.

    The oscillation runs through hitstop: the freeze is when the shock is seen.
    """
    world = state.world
    for player, entity in enumerate(state.fighters):
        shock = world.component(entity, Shock)
        law = state.fighter_def(entity).law
        shock.s, shock.u = law.advance(shock.s, shock.u)
        shock.ticks_since += 1
        v0 = shock.pending_v0
        if v0 is None:
            continue
        s0 = shock.pending_s0
        if s0 is not None:
            shock.s = s0  # [0044]: the pancake state sets S0 itself
        # [0030], [0042]: S0 is the current S, so a re-hit carries on without a jump.
        shock.u = v0
        events.append(ShockEvent(state.tick, player, shock.pending_cause, shock.s, v0))
        shock.pending_v0 = shock.pending_s0 = None
        shock.pending_cause = ""
        shock.ticks_since = 0


# -- 221-228: the guard shield -------------------------------------------------------------


def update_shields(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    world = state.world
    for entity in state.fighters:
        shield = world.component(entity, Shield)
        if shield.shake_ticks:
            shield.shake_ticks -= 1
        held = world.component(entity, Controls).held
        action = world.component(entity, Action)
        if not held & inputs.GUARD:
            shield.up = False  # 222 -> 228
            continue
        rules = RULES[action.kind]
        if rules.reeling:
            continue  # 223: hit before guard was pressed: nothing
        # 224: raise it. Only a fighter able to guard raises it: an attack's recovery
        # is a commitment, so guard held through it takes effect when the move ends.
        up = rules.guarding
        shield.up = up
        if up:
            move = state.fighter_def(entity).moves.get(action.name)
            shield.crouching = (
                move.stance == "crouch" if move is not None else bool(held & inputs.DOWN)
            )


# -- match rules -----------------------------------------------------------------------------


def apply_match_rules(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    match = state.match
    match.phase_ticks += 1
    if match.phase == "intro":
        if match.phase_ticks == 1:
            events.append(RoundStart(state.tick, match.round))
        if match.phase_ticks >= ROUND_INTRO_TICKS:
            match.phase = "fight"
            match.phase_ticks = 0
            events.append(Fight(state.tick, match.round))
    elif match.phase == "fight":
        match.timer_ticks -= 1
        _judge_round(state, events)
    elif match.phase == "round_over" and match.phase_ticks >= ROUND_OVER_TICKS:
        if match.winner is not None:
            match.phase = "match_over"
            match.phase_ticks = 0
            events.append(MatchEnd(state.tick, match.winner))
        else:
            match.round += 1
            start_round(state)
    state.rng = advance_rng(state.rng)


def _judge_round(state: GameState, events: list[Event]) -> None:
    world = state.world
    match = state.match
    half = state.config.ring_half_size_m
    healths = [world.component(e, Health) for e in state.fighters]
    out = []
    for entity in state.fighters:
        t = world.component(entity, Transform)
        out.append(abs(t.x) > half or abs(t.z) > half)
    ko = [h.hp <= 0 for h in healths]
    winner: str
    if ko[0] or ko[1]:
        reason = "double_ko" if ko[0] and ko[1] else "ko"
        winner = DRAW if reason == "double_ko" else PLAYER_NAMES[1 if ko[0] else 0]
    elif out[0] or out[1]:
        reason = "ring_out"
        for player in (0, 1):
            if out[player]:
                events.append(RingOut(state.tick, player))
        winner = DRAW if out[0] and out[1] else PLAYER_NAMES[1 if out[0] else 0]
    elif match.timer_ticks <= 0:
        reason = "time"
        # More health (as a share of each fighter's maximum) wins; equal is a draw.
        left = healths[0].hp * healths[1].max_hp
        right = healths[1].hp * healths[0].max_hp
        winner = DRAW if left == right else PLAYER_NAMES[0 if left > right else 1]
    else:
        return
    fought = state.config.round_ticks - match.timer_ticks
    match.results = (*match.results, RoundResult(match.round, winner, reason, fought))
    w1, w2 = match.wins
    if winner in (DRAW, PLAYER_NAMES[0]):
        w1 += 1
    if winner in (DRAW, PLAYER_NAMES[1]):
        w2 += 1
    match.wins = (w1, w2)
    need = state.config.rounds_to_win
    if w1 >= need or w2 >= need:
        match.winner = DRAW if w1 == w2 else PLAYER_NAMES[0 if w1 > w2 else 1]
    match.phase = "round_over"
    match.phase_ticks = 0
    events.append(RoundEnd(state.tick, match.round, winner, reason))
