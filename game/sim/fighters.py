"""Fighter and move definitions: loaded from TOML in `assets/`, checked, then frozen.

A fighter file names a move set (`assets/movesets/NAME.toml`) and may override any field
of any move; it also gives its body (health, hurt volumes per stance, shield shape) and
its material (hardness in Hz, viscosity as a half-life in ms), which become the patent's
omega and k. Frame counts are integers at 60 Hz; speeds are given in metres per second
and turned into metres per tick here, once.

A move is what every move has (name, kind, command, stance, pose) and its kind's payload:
`AttackData` (frame data, level, damage, blow, hitboxes...), `ThrowData` (range, frames,
escape window, damage, where the victim lands), `WalkData`, `JumpData`, `GetupData`;
crouching and guarding need none. What the rules say about each kind is in
`kinds.py`.

Local axes of a fighter (and of its head): x = the fighter's left, y = up, z = forward
(glTF's convention, right-handed). Positions in files are in those axes, in metres,
relative to the point between the feet.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path
from typing import Any

from game.paths import FIGHTERS_DIR, MOVESETS_DIR, POSES_DIR
from game.sim import inputs
from game.sim.components import Vec3
from game.sim.constants import GRAVITY_MPS2, GROUND_FRICTION_PER_TICK, TICK_HZ
from game.sim.kinds import ATTACK, BUILT_IN_STATES, MOVE_KINDS, RULES, ActionKind, StanceRule
from game.sim.poses import (
    NO_PHASES,
    PhaseFrames,
    Pose,
    check_pose_names,
    load_pose_library,
    sample,
)
from game.sim.shock import ShockLaw, strength_from_peak
from game.sim.skeleton import JOINTS, Skeleton, Transform3, build_skeleton, forward_kinematics
from game.sim.tables import AssetError, Table, clip, load_toml

STANCES = ("stand", "crouch", "air")
# Moves every fighter must have, so the game can always walk, guard, jump and get up.
REQUIRED_MOVES = {
    "walk_forward": ActionKind.WALK,
    "walk_back": ActionKind.WALK,
    "crouch": ActionKind.CROUCH,
    "jump": ActionKind.JUMP,
    "guard": ActionKind.GUARD,
    "crouch_guard": ActionKind.GUARD,
    "getup": ActionKind.GETUP,
}
AXIS_NAMES = {"x": 0, "y": 1, "z": 2}

# Direction keys of a command, most specific first.
DIRECTION_KEYS = {"": 0, "F": inputs.FORWARD, "B": inputs.BACK, "D": inputs.DOWN, "U": inputs.UP}
BUTTON_KEYS = {"P": inputs.PUNCH, "K": inputs.KICK, "G": inputs.GUARD}


class Limb(StrEnum):
    """What strikes in an attack: the patent's |V| rule makes kicks harder than punches."""

    PUNCH = "punch"
    KICK = "kick"


class Level(StrEnum):
    """Where an attack must be guarded, as in Virtua Fighter: a standing guard stops high
    and mid blows, a crouching guard stops low ones; a crouch ducks under high ones."""

    HIGH = "high"
    MID = "mid"
    LOW = "low"


@dataclass(frozen=True, slots=True)
class Volume:
    """A capsule from a to b with a radius (a == b: a sphere), in fighter-local metres."""

    part: str
    a: Vec3
    b: Vec3
    radius: float


@dataclass(frozen=True, slots=True)
class Hitbox:
    """An attack sphere on a joint of the striking limb, live from `first_frame` to
    `last_frame`. `centers` holds its fighter-local centre at each of those frames, placed
    by forward kinematics on the move's pose when the fighter loads."""

    joint: str
    offset: Vec3  # from the joint's origin, in the joint's axes
    radius: float
    first_frame: int
    last_frame: int
    centers: tuple[Vec3, ...] = ()


@dataclass(frozen=True, slots=True)
class ShieldShape:
    """The mesh shield's disc: centre height and distance in front, radius, half-thickness.

    The drawn shield is curved (convex to the opponent); the hit test uses the flat disc
    thickened by `half_thickness_m`, which covers the curve's bulge.
    """

    center_height_m: float
    forward_m: float
    radius_m: float
    half_thickness_m: float


@dataclass(frozen=True, slots=True)
class Command:
    """When a move comes out: held direction, pressed buttons, on the ground or in the air."""

    direction: str  # "", "F", "B", "D" or "U"
    buttons: int
    air: bool
    # A motion's first step: this direction held just before (within MOTION_TICKS of
    # the press), then `direction` with the buttons ("D,F+P"). "" for none.
    motion: str = ""

    @property
    def direction_bit(self) -> int:
        """The input bit of the held direction (0 for none)."""
        return DIRECTION_KEYS[self.direction]

    @property
    def text(self) -> str:
        step = f"{self.motion},{self.direction}" if self.motion else self.direction
        parts = (["AIR"] if self.air else []) + ([step] if step else [])
        parts += [k for k, bit in BUTTON_KEYS.items() if self.buttons & bit]
        return "+".join(parts)


@dataclass(frozen=True, slots=True)
class Follow:
    """Where a move of a string comes out: its command pressed on frames `first` to `last`
    of the move it follows (`after`), once that move has hit or been blocked (a string
    does not go on from a whiff). A press buffered before the window comes out on its
    first frame."""

    after: str
    first: int
    last: int


@dataclass(frozen=True, slots=True)
class Hold:
    """A held variant: the move comes out of the attack `of` when that attack's buttons
    are still held on its frame `frame` (a tap gives `of`, a hold this move)."""

    of: str
    frame: int


@dataclass(frozen=True, slots=True)
class AttackData:
    """An attack's frame data and what its blow does."""

    limb: Limb
    level: Level
    startup_frames: int
    active_frames: int
    recovery_frames: int
    damage: int
    hitstun_frames: int
    blockstun_frames: int
    hitstop_frames: int
    block_hitstop_frames: int
    # The blow's direction in the attacker's axes (unit), and the patent's |V| (1/s).
    blow: Vec3
    shock_strength: float
    knockdown: bool
    pushback_per_tick: float
    lunge_per_tick: float
    hitboxes: tuple[Hitbox, ...]
    # [0044]: an optional pancake state instead of Fig. 6 (flat axis, c).
    pancake: tuple[int, float] | None
    # A launcher: on hit it sends the opponent straight up at this speed (metres per
    # tick), into the air where blows juggle it. 0: not a launcher.
    launch_per_tick: float = 0.0
    # Swung round from the side (a hook, a roundhouse, a sweep): it catches a fighter
    # stepping aside, where a straight blow misses.
    circular: bool = False
    # Found when the hitboxes are placed on the limbs (see `_place_hitboxes`): how far in
    # front of the attacker's feet the move reaches (lunge included), and the lowest
    # point its hitboxes reach (low attacks come in under 0.3 m).
    reach_m: float = 0.0
    low_m: float = 0.0

    @property
    def duration(self) -> int:
        return self.startup_frames + self.active_frames + self.recovery_frames

    @property
    def first_active(self) -> int:
        return self.startup_frames + 1

    @property
    def last_active(self) -> int:
        return self.startup_frames + self.active_frames

    @property
    def phases(self) -> PhaseFrames:
        return PhaseFrames(self.startup_frames, self.first_active, self.last_active, self.duration)


@dataclass(frozen=True, slots=True)
class ThrowData:
    """A throw (P+G at close range): it grabs on its active frames a fighter within
    `range_m` who is throwable (see `kinds.KindRules.throwable`); the victim may break
    free by pressing P+G within `escape_frames` of the grab, else it is carried to
    `land_offset_m` and slammed down: a knockdown with the ground-contact shock, or
    [0044]'s pancake. A whiff recovers for `whiff_recovery_frames`: punishable."""

    startup_frames: int
    active_frames: int
    whiff_recovery_frames: int
    range_m: float  # the most floor distance between the two fighters' centres
    escape_frames: int  # the victim is held (and may escape) this long, then carried
    hold_frames: int  # from the grab to the slam
    recovery_frames: int  # the thrower's, after the slam
    damage: int
    land_offset_m: tuple[float, float]  # (left, forward) in the thrower's axes at the grab
    lift_m: float  # how high the victim is swung on its way there
    pancake: tuple[int, float] | None

    @property
    def duration(self) -> int:
        """A whiff's length (a grab makes it `hold_frames + recovery_frames` from the grab)."""
        return self.startup_frames + self.active_frames + self.whiff_recovery_frames

    @property
    def first_active(self) -> int:
        return self.startup_frames + 1

    @property
    def last_active(self) -> int:
        return self.startup_frames + self.active_frames

    @property
    def phases(self) -> PhaseFrames:
        # "end" is where a landed throw ends when it grabs on its first active frame.
        end = self.first_active + self.hold_frames + self.recovery_frames
        return PhaseFrames(self.startup_frames, self.first_active, self.last_active, end)


@dataclass(frozen=True, slots=True)
class WalkData:
    speed_per_tick: float  # signed: forward > 0

    @property
    def duration(self) -> int:
        return 0

    @property
    def phases(self) -> PhaseFrames:
        return NO_PHASES


@dataclass(frozen=True, slots=True)
class JumpData:
    startup_frames: int  # crouching to spring; it takes off after them
    landing_frames: int
    rise_per_tick: float
    travel_per_tick: float  # when forward or back is held at take-off

    @property
    def duration(self) -> int:
        # Take-off and landing only: the jump itself lasts until it lands.
        return self.startup_frames + self.landing_frames

    @property
    def phases(self) -> PhaseFrames:
        return PhaseFrames(0, 0, 0, self.duration)


@dataclass(frozen=True, slots=True)
class GetupData:
    frames: int
    # Untouchable while getting up, then this many ticks more once standing.
    invulnerable_frames: int
    # A roll: how far it travels over its frames, (side, forward) metres, side > 0 into
    # the screen (up on the stick: the fighter's left for player 1, its right for player
    # 2, as the camera always shows player 1 on the left). (0, 0): it stands in place.
    travel_m: tuple[float, float] = (0.0, 0.0)

    @property
    def duration(self) -> int:
        return self.frames

    @property
    def phases(self) -> PhaseFrames:
        return PhaseFrames(0, 0, 0, self.frames)


@dataclass(frozen=True, slots=True)
class SidestepData:
    """A step into or out of the screen: `travel_m` sideways over its frames (> 0 into
    the screen, as a roll's), evading straight blows on frames `evade_first` to
    `evade_last` (a circular blow still hits)."""

    frames: int
    evade_first: int
    evade_last: int
    travel_m: float

    @property
    def duration(self) -> int:
        return self.frames

    @property
    def phases(self) -> PhaseFrames:
        return PhaseFrames(self.evade_first - 1, self.evade_first, self.evade_last, self.frames)


# What a move of each kind carries beyond its name, command and stance (crouch and guard:
# nothing). Each has the frames it lasts (`duration`) and the frame numbers its pose's
# named phases stand for (`phases`).
Payload = AttackData | ThrowData | WalkData | JumpData | GetupData | SidestepData


@dataclass(frozen=True, slots=True)
class Move:
    """One move's data: what every move has, and its kind's payload."""

    name: str
    kind: ActionKind
    command: Command | None  # None: the rules start it (a getup)
    stance: str
    payload: Payload | None = None
    # The pose that animates it (and places its hitboxes): its own name unless given.
    pose: str = ""
    # A string's later move: it comes out only from the move it follows (P, P, K).
    follows: Follow | None = None
    # A rising attack: it comes out only as the fighter gets up, on its command.
    rising: bool = False
    # A held variant: it comes out of another attack whose buttons are held on.
    hold: Hold | None = None

    @property
    def pose_name(self) -> str:
        return self.pose or self.name

    @property
    def duration(self) -> int:
        """Frames the move lasts as data gives them (0 for one with no payload)."""
        return 0 if self.payload is None else self.payload.duration

    @property
    def phases(self) -> PhaseFrames:
        return NO_PHASES if self.payload is None else self.payload.phases

    # The payload as its type, for code that has already checked the kind. (Written out
    # rather than through one generic helper: systems read them every tick.)
    @property
    def attack(self) -> AttackData:
        if isinstance(self.payload, AttackData):
            return self.payload
        raise self._not_a(AttackData)

    @property
    def throw(self) -> ThrowData:
        if isinstance(self.payload, ThrowData):
            return self.payload
        raise self._not_a(ThrowData)

    @property
    def walk(self) -> WalkData:
        if isinstance(self.payload, WalkData):
            return self.payload
        raise self._not_a(WalkData)

    @property
    def jump(self) -> JumpData:
        if isinstance(self.payload, JumpData):
            return self.payload
        raise self._not_a(JumpData)

    @property
    def getup(self) -> GetupData:
        if isinstance(self.payload, GetupData):
            return self.payload
        raise self._not_a(GetupData)

    @property
    def sidestep(self) -> SidestepData:
        if isinstance(self.payload, SidestepData):
            return self.payload
        raise self._not_a(SidestepData)

    def _not_a(self, payload_type: type) -> TypeError:
        return TypeError(f"{self.name} is a {self.kind} move, it has no {payload_type.__name__}")


@dataclass(frozen=True, slots=True)
class Material:
    name: str
    hardness_hz: float
    half_life_ms: float
    volume_keeping: bool


@dataclass(frozen=True, slots=True)
class FighterDef:
    """Everything the simulation needs to know about one fighter, read-only."""

    id: str
    name: str
    source: Path
    material: Material
    law: ShockLaw
    health: int
    push_radius_m: float
    hurt: dict[str, tuple[Volume, ...]]
    shields: dict[str, ShieldShape]
    moves: dict[str, Move]
    # (air, direction key, buttons) -> move name, for the moves that start from neutral
    commands: dict[tuple[bool, str, int], str]
    # (the move followed, direction key, buttons) -> the string's next move
    follow_ups: dict[tuple[str, str, int], str]
    # A move -> the moves of a string that may follow it (only moves that have some)
    next_moves: dict[str, tuple[str, ...]]
    # (direction key, buttons) -> a get-up option or rising attack, chosen as the
    # fighter gets up (no command: the plain `getup`)
    getups: dict[tuple[str, int], str]
    # (motion's first direction, then direction, buttons) -> move ("D,F+P")
    motions: dict[tuple[str, str, int], str]
    # An attack -> (the frame its buttons must still be held on, its held variant)
    holds: dict[str, tuple[int, str]]
    # A knocked-down fighter landing on the floor: |V| of that ground contact.
    fall_shock_strength: float
    # A jump landing: the pancake c of [0044], flattened along Y.
    landing_pancake_c: float
    down_frames: int
    launch_rise_per_tick: float
    launch_travel_per_tick: float
    # How fast it falls: gravity on this fighter in the air (metres per tick per tick).
    # A light fighter floats (higher jumps, longer juggles), a heavy one drops.
    gravity_per_tick2: float
    head_shake_swings: int
    head_shake_swing_frames: int
    skeleton: Skeleton
    poses: dict[str, Pose]
    # Lying down (the `down` pose): how far the body reaches behind the fighter's centre
    # (the head, radius included) and in front of it (the feet), in metres. The ring-edge
    # rule slides a fighter lying on the ring in until all of it lies on the ring.
    lying_reach_m: tuple[float, float]
    # The glTF model the renderer draws on the skeleton.
    model_file: Path
    # Kids mode's showcase combo: the buttons it plays, one entry a tick, when a player
    # with Kids mode on presses one attack button three times in a row (() for none).
    showcase: tuple[int, ...]
    # A digest of the fighter's files: a replay recorded with other data cannot replay.
    digest: str

    def joints(self, action: str, frame: float) -> dict[str, Transform3]:
        """The skeleton posed for an action (move or built-in state) at a frame."""
        move = self.moves.get(action)
        pose = self.poses[move.pose_name if move is not None else action]
        return pose_joints(self.skeleton, pose, frame, move)

    def shield_shape(self, crouching: bool) -> ShieldShape:
        """The shield disc raised crouching or standing."""
        return self.shields[shield_stance(crouching)]

    @property
    def attacks(self) -> list[Move]:
        return [m for m in self.moves.values() if m.kind is ATTACK]

    @property
    def openers(self) -> list[Move]:
        """The attacks that come out from neutral (not a string's later moves, nor rising
        attacks)."""
        return [
            m
            for m in self.moves.values()
            if m.kind is ATTACK and m.follows is None and not m.rising and m.hold is None
        ]

    def string_of(self, name: str) -> list[str]:
        """The moves of the string that `name` ends, first to last (just `name` if it
        follows nothing)."""
        chain = [name]
        follows = self.moves[name].follows
        while follows is not None:
            chain.append(follows.after)
            follows = self.moves[follows.after].follows
        return chain[::-1]

    @property
    def throws(self) -> list[Move]:
        return [m for m in self.moves.values() if m.kind is ActionKind.THROW]


def shield_stance(crouching: bool) -> str:
    """Which of the two shield shapes (and stances) a raised guard takes."""
    return "crouch" if crouching else "stand"


def _per_tick(mps: float) -> float:
    return mps / TICK_HZ


def parse_command(table: Table, key: str) -> Command:
    text = table.string(key)
    tokens = text.upper().split("+")
    air = "AIR" in tokens
    tokens = [t for t in tokens if t != "AIR"]
    # A motion: "D,F+P" is down, then forward with punch.
    motion = ""
    steps = [t for t in tokens if "," in t]
    if len(steps) == 1:
        first, _, then = steps[0].partition(",")
        if first in DIRECTION_KEYS and then in DIRECTION_KEYS and first and then:
            motion = first
            tokens = [then if t == steps[0] else t for t in tokens]
    directions = [t for t in tokens if t in DIRECTION_KEYS and t]
    buttons = [t for t in tokens if t in BUTTON_KEYS]
    unknown = [t for t in tokens if t not in DIRECTION_KEYS and t not in BUTTON_KEYS]
    bad = unknown or len(directions) > 1 or len(set(buttons)) != len(buttons)
    # A motion: two directions, then buttons; the same direction twice and nothing else
    # is a double tap ("U,U": a sidestep).
    tapped = motion and directions == [motion]
    if bad or (motion and (air or (not buttons and not tapped) or (tapped and buttons))):
        raise table.error(
            key, f'cannot read command "{clip(text)}" (use e.g. "P", "F+K", "AIR+K", "D,F+P")'
        )
    mask = 0
    for b in buttons:
        mask |= BUTTON_KEYS[b]
    direction = directions[0] if directions else ""
    return Command(direction=direction, buttons=mask, air=air, motion=motion)


# A blow's damage, or a throw's, at most (health is at most 10,000).
MAX_DAMAGE = 1000


def _unit(table: Table, key: str) -> Vec3:
    x, y, z = table.vec3(key)
    length = math.sqrt(x * x + y * y + z * z)
    if length == 0.0:
        raise table.error(key, "the blow direction must not be [0, 0, 0]")
    return (x / length, y / length, z / length)


def parse_move(table: Table, name: str) -> Move:
    kind = ActionKind(table.string("kind", choices=MOVE_KINDS))
    rules = RULES[kind]
    stance = table.string("stance", choices=STANCES, default="stand")
    if rules.stance is not StanceRule.MOVE:
        stance = rules.stance.value  # the kind fixes it (a jump is in the air)
    has_command = rules.command or (rules.optional_command and table.has("command"))
    command = parse_command(table, "command") if has_command else None
    parse_payload = PAYLOAD_PARSERS.get(kind)
    # Kinds with no payload (crouch, guard) are held for as long as the buttons are.
    payload = None if parse_payload is None else parse_payload(table, command)
    pose = table.string("pose") if table.has("pose") else ""
    follows = None
    if table.has("follows"):
        if kind is not ATTACK:
            raise table.error("follows", f"only an attack can follow another, not a {kind}")
        first, last = table.int_pair("window")
        follows = Follow(table.string("follows"), first, last)
    rising = table.boolean("rising", default=False)
    if rising and (kind is not ATTACK or follows is not None):
        raise table.error("rising", "only an attack that follows nothing can be a rising attack")
    hold = None
    if table.has("hold_of"):
        if kind is not ATTACK or follows is not None or rising:
            raise table.error("hold_of", "only an attack that follows nothing can be held on")
        hold = Hold(table.string("hold_of"), table.integer("hold_frame", minimum=1))
    if rising and command is not None and command.air:
        raise table.error("command", "a rising attack comes out on the ground, not AIR+")
    table.finish()
    return Move(name, kind, command, stance, payload, pose, follows, rising, hold)


def _parse_attack(table: Table, command: Command | None) -> AttackData:
    if command is not None and not command.buttons & inputs.ATTACKS:
        text = table.string("command")
        raise table.error("command", f'an attack needs P or K in its command, got "{clip(text)}"')
    limb = Limb(table.string("limb", choices=tuple(Limb)))
    level = Level(table.string("level", choices=tuple(Level)))
    startup = table.integer("startup_frames", minimum=1)
    active = table.integer("active_frames", minimum=1)
    recovery = table.integer("recovery_frames", minimum=0)
    hitboxes: list[Hitbox] = []
    for box in table.table_list("hitboxes"):
        first, last = (
            box.int_pair("frames") if box.has("frames") else (startup + 1, startup + active)
        )
        if not startup < first <= last <= startup + active:
            raise box.error(
                "frames",
                f"[{first}, {last}] must lie in the active frames "
                f"[{startup + 1}, {startup + active}]",
            )
        joint = box.string("joint", choices=JOINTS)
        offset = box.vec3("offset", default=[0.0, 0.0, 0.0], limit=1.0)
        hitboxes.append(
            Hitbox(joint, offset, box.number("radius_m", positive=True, maximum=1.0), first, last)
        )
        box.finish()
    pancake = _parse_pancake(table)
    hitstop = table.integer("hitstop_frames", minimum=0)
    knockdown = table.boolean("knockdown", default=False)
    launch = table.number("launch_mps", minimum=0.0, maximum=12.0, default=0.0)
    if launch and knockdown:
        raise table.error("launch_mps", "a launcher juggles rather than knocks down: drop one")
    lunge = table.number("lunge_m", minimum=0.0, maximum=2.0, default=0.0)
    return AttackData(
        limb=limb,
        level=level,
        startup_frames=startup,
        active_frames=active,
        recovery_frames=recovery,
        damage=table.integer("damage", minimum=0, maximum=MAX_DAMAGE),
        hitstun_frames=table.integer("hitstun_frames", minimum=1),
        blockstun_frames=table.integer("blockstun_frames", minimum=1),
        hitstop_frames=hitstop,
        block_hitstop_frames=table.integer("block_hitstop_frames", default=max(1, hitstop // 2)),
        blow=_unit(table, "blow"),
        shock_strength=strength_from_peak(
            table.number("shock_peak_pct", positive=True, maximum=50.0) / 100.0
        ),
        knockdown=knockdown,
        pushback_per_tick=table.number("pushback_m", minimum=0.0, maximum=2.0)
        * (1.0 - GROUND_FRICTION_PER_TICK),
        lunge_per_tick=lunge / (startup + active),
        hitboxes=tuple(hitboxes),
        pancake=pancake,
        launch_per_tick=_per_tick(launch),
        circular=table.boolean("circular", default=False),
    )


def _parse_pancake(table: Table) -> tuple[int, float] | None:
    if not table.has("pancake"):
        return None
    p = table.table("pancake")
    pancake = (
        AXIS_NAMES[p.string("flat_axis", choices=tuple(AXIS_NAMES))],
        p.number("c", positive=True, maximum=0.5),
    )
    p.finish()
    return pancake


THROW_BUTTONS = inputs.PUNCH | inputs.GUARD


def _parse_throw(table: Table, command: Command | None) -> ThrowData:
    if command is None or command.buttons != THROW_BUTTONS or command.air:
        text = table.string("command")
        raise table.error(
            "command", f'a throw is P+G on the ground (e.g. "B+P+G"), got "{clip(text)}"'
        )
    hold = table.integer("hold_frames", minimum=2)
    escape = table.integer("escape_frames", minimum=0)
    if escape >= hold:
        raise table.error("escape_frames", f"must be under hold_frames ({hold}), got {escape}")
    return ThrowData(
        startup_frames=table.integer("startup_frames", minimum=1),
        active_frames=table.integer("active_frames", minimum=1),
        whiff_recovery_frames=table.integer("whiff_recovery_frames", minimum=0),
        range_m=table.number("range_m", positive=True, maximum=2.0),
        escape_frames=escape,
        hold_frames=hold,
        recovery_frames=table.integer("recovery_frames", minimum=0),
        damage=table.integer("damage", minimum=0, maximum=MAX_DAMAGE),
        land_offset_m=table.vec2("land_offset_m"),
        lift_m=table.number("lift_m", minimum=0.0, maximum=2.0),
        pancake=_parse_pancake(table),
    )


def _parse_walk(table: Table, command: Command | None) -> WalkData:
    return WalkData(
        speed_per_tick=_per_tick(table.number("speed_mps", minimum=-10.0, maximum=10.0))
    )


def _parse_jump(table: Table, command: Command | None) -> JumpData:
    return JumpData(
        startup_frames=table.integer("startup_frames", minimum=1),
        landing_frames=table.integer("landing_frames", minimum=0),
        rise_per_tick=_per_tick(table.number("rise_mps", positive=True, maximum=20.0)),
        travel_per_tick=_per_tick(table.number("travel_mps", minimum=0.0, maximum=10.0)),
    )


def _parse_getup(table: Table, command: Command | None) -> GetupData:
    return GetupData(
        frames=table.integer("frames", minimum=1),
        invulnerable_frames=table.integer("invulnerable_frames", minimum=0),
        travel_m=_travel(table),
    )


def _travel(table: Table) -> tuple[float, float]:
    if not table.has("travel_m"):
        return (0.0, 0.0)
    side, forward = table.vec2("travel_m")
    if math.hypot(side, forward) > 3.0:
        raise table.error("travel_m", f"a roll travels at most 3 m, got [{side}, {forward}]")
    return (side, forward)


def _parse_sidestep(table: Table, command: Command | None) -> SidestepData:
    double_tap = command is not None and command.motion == command.direction
    if command is None or not double_tap or command.direction not in ("U", "D"):
        text = table.string("command")
        raise table.error(
            "command", f'a sidestep is a double tap of up or down ("U,U"), got "{clip(text)}"'
        )
    frames = table.integer("frames", minimum=1)
    first, last = table.int_pair("evade_frames")
    if not 1 <= first <= last <= frames:
        raise table.error("evade_frames", f"[{first}, {last}] must lie in [1, {frames}]")
    return SidestepData(
        frames=frames,
        evade_first=first,
        evade_last=last,
        travel_m=table.number("travel_m", minimum=-3.0, maximum=3.0),
    )


# How each kind's payload is read from its move's table (crouch and guard have none).
PAYLOAD_PARSERS: dict[ActionKind, Callable[[Table, Command | None], Payload]] = {
    ActionKind.ATTACK: _parse_attack,
    ActionKind.THROW: _parse_throw,
    ActionKind.WALK: _parse_walk,
    ActionKind.JUMP: _parse_jump,
    ActionKind.GETUP: _parse_getup,
    ActionKind.SIDESTEP: _parse_sidestep,
}


# A showcase combo lasts at most this many ticks (five seconds).
MAX_SHOWCASE_TICKS = 300


def _parse_showcase(table: Table) -> tuple[int, ...]:
    """`[kids] showcase = "P*2,.*4,P*2,.*8,K*2"`: the pattern, one entry a tick."""
    if not table.has("showcase"):
        table.finish()
        return ()
    text = table.string("showcase")
    try:
        steps = inputs.parse_pattern(text)
    except ValueError as exc:
        raise table.error("showcase", str(exc)) from None
    ticks = sum(n for _, n in steps)
    if ticks > MAX_SHOWCASE_TICKS:
        raise table.error("showcase", f"lasts {ticks} ticks, at most {MAX_SHOWCASE_TICKS}")
    table.finish()
    return tuple(buttons for buttons, n in steps for _ in range(n))


def _parse_skeleton(table: Table) -> Skeleton:
    keys = (
        "hip_height_m",
        "hip_width_m",
        "torso_length_m",
        "shoulder_width_m",
        "neck_m",
        "head_radius_m",
        "upper_arm_m",
        "lower_arm_m",
        "thigh_m",
        "shin_m",
        "torso_radius_m",
        "arm_radius_m",
        "fist_radius_m",
        "leg_radius_m",
        "foot_length_m",
    )
    values = {key: table.number(key, minimum=0.0, maximum=3.0) for key in keys}
    table.finish()
    try:
        return build_skeleton(**values)
    except ValueError as exc:
        raise table.error("thigh_m", str(exc)) from None


# The pose (and frame) whose joints carry the hurt volumes of each stance.
STANCE_POSES = {"stand": "idle", "crouch": "crouch", "air": "airborne"}
# Built-in states need poses too (moves need one each, by their own name).
BUILT_IN_POSES = tuple(kind.value for kind in BUILT_IN_STATES)


def _hurt_volumes(skeleton: Skeleton, joints: dict[str, Transform3]) -> tuple[Volume, ...]:
    """Head sphere, torso capsule and a capsule round both legs, on a pose's joints."""
    head = joints["head"].translation
    torso = joints["torso"]
    r = skeleton.torso_radius_m
    chest = torso.apply((0.0, skeleton.torso_length_m - r * 0.5, 0.0))
    waist = torso.apply((0.0, r * 0.5, 0.0))
    hip = _midpoint(joints["thigh_l"].translation, joints["thigh_r"].translation)
    ankle = _midpoint(joints["foot_l"].translation, joints["foot_r"].translation)
    spread = abs(joints["thigh_l"].translation[0] - joints["thigh_r"].translation[0]) / 2.0
    return (
        Volume("head", head, head, skeleton.head_radius_m),
        Volume("torso", waist, chest, r),
        Volume("legs", hip, ankle, skeleton.leg_radius_m + spread),
    )


def _midpoint(a: Vec3, b: Vec3) -> Vec3:
    return ((a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0, (a[2] + b[2]) / 2.0)


def pose_joints(
    skeleton: Skeleton, pose: Pose, frame: float, move: Move | None = None
) -> dict[str, Transform3]:
    """Forward kinematics of `pose` at `frame`: every joint, fighter-local."""
    angles, hips = sample(pose, frame, NO_PHASES if move is None else move.phases)
    return forward_kinematics(skeleton, angles, hips)


def _place_hitboxes(move: Move, skeleton: Skeleton, pose: Pose) -> Move:
    """Put each attack sphere on its limb at every live frame (one source with the drawing)."""
    attack = move.attack
    boxes = []
    for box in attack.hitboxes:
        centers = tuple(
            pose_joints(skeleton, pose, frame, move)[box.joint].apply(box.offset)
            for frame in range(box.first_frame, box.last_frame + 1)
        )
        boxes.append(dataclasses.replace(box, centers=centers))
    lunge = attack.lunge_per_tick * (attack.startup_frames + attack.active_frames)
    placed = dataclasses.replace(
        attack,
        hitboxes=tuple(boxes),
        reach_m=lunge + max(c[2] + b.radius for b in boxes for c in b.centers),
        low_m=min(c[1] - b.radius for b in boxes for c in b.centers),
    )
    return dataclasses.replace(move, payload=placed)


def _merge_move(base: dict[str, Any], override: dict[str, Any]) -> dict[str, Any]:
    merged = copy.deepcopy(base)
    merged.update(copy.deepcopy(override))
    return merged


@dataclass(frozen=True)
class Moveset:
    path: Path
    raw_moves: dict[str, Any]
    poses_path: Path
    poses: dict[str, Pose]


def load_moveset(
    name: str, *, moveset_dir: Path = MOVESETS_DIR, poses_dir: Path = POSES_DIR
) -> Moveset:
    path = moveset_dir / f"{name}.toml"
    raw = load_toml(path)
    top = Table(path, "", raw)
    poses_path = poses_dir / f"{top.name('poses')}.toml"
    moves = top.table("moves")
    # Check the move set on its own, so its errors name its own file.
    parsed = [parse_move(table, name) for name, table in moves.subtables()]
    _index_commands(path, parsed)
    _index_follow_ups(path, {move.name: move for move in parsed})
    _index_getups(path, {move.name: move for move in parsed})
    _index_motions(path, {move.name: move for move in parsed})
    _index_holds(path, {move.name: move for move in parsed})
    top.finish()
    poses = load_pose_library(poses_path)
    return Moveset(path, raw["moves"], poses_path, poses)


def _index_commands(path: Path, moves: list[Move]) -> dict[tuple[bool, str, int], str]:
    """(air, direction, buttons) -> move name, for the moves that start from neutral;
    two moves on one command is an error."""
    commands: dict[tuple[bool, str, int], str] = {}
    for move in moves:
        if move.command is None or move.follows is not None or _gets_up(move):
            continue
        if move.command.motion or move.hold is not None:
            continue  # indexed apart: `motions`, `holds`
        key = (move.command.air, move.command.direction, move.command.buttons)
        if key in commands:
            raise AssetError(
                f"{path}: moves.{move.name}.command: {move.command.text} is already "
                f"used by moves.{commands[key]}"
            )
        commands[key] = move.name
    return commands


def _index_motions(path: Path, moves: dict[str, Move]) -> dict[tuple[str, str, int], str]:
    """(first direction, then direction, buttons) -> the move on that motion."""
    motions: dict[tuple[str, str, int], str] = {}
    for move in moves.values():
        command = move.command
        if command is None or not command.motion:
            continue
        if move.follows is not None or _gets_up(move):
            raise AssetError(
                f"{path}: moves.{move.name}.command: a motion starts a move from neutral"
            )
        if not command.buttons and move.kind is not ActionKind.SIDESTEP:
            raise AssetError(
                f"{path}: moves.{move.name}.command: a double tap ({command.text}) is a "
                "sidestep's command"
            )
        key = (command.motion, command.direction, command.buttons)
        if key in motions:
            raise AssetError(
                f"{path}: moves.{move.name}.command: {command.text} is already used by "
                f"moves.{motions[key]}"
            )
        motions[key] = move.name
    return motions


def _gets_up(move: Move) -> bool:
    """A get-up's option or a rising attack: its command counts only as the fighter
    gets up (indexed apart, in `FighterDef.getups`)."""
    return move.rising or move.kind is ActionKind.GETUP


def _index_getups(path: Path, moves: dict[str, Move]) -> dict[tuple[str, int], str]:
    """(direction, buttons) -> the get-up option or rising attack; two on one command is
    an error."""
    getups: dict[tuple[str, int], str] = {}
    for move in moves.values():
        if move.command is None or not _gets_up(move):
            continue
        key = (move.command.direction, move.command.buttons)
        if key in getups:
            raise AssetError(
                f"{path}: moves.{move.name}.command: {move.command.text} getting up is "
                f"already used by moves.{getups[key]}"
            )
        getups[key] = move.name
    return getups


def _index_holds(path: Path, moves: dict[str, Move]) -> dict[str, tuple[int, str]]:
    """An attack -> (frame, its held variant), each checked: the variant says the same
    command as the ground attack it comes out of (the buttons held), on a frame of that
    attack's startup, and an attack has at most one."""
    holds: dict[str, tuple[int, str]] = {}
    for move in moves.values():
        hold = move.hold
        if hold is None:
            continue
        where = f"{path}: moves.{move.name}"
        base = moves.get(hold.of)
        if base is None or base.kind is not ATTACK or base.hold is not None:
            raise AssetError(f"{where}.hold_of: {clip(hold.of)} is not an attack of this fighter")
        assert move.command is not None and base.command is not None  # attacks have one
        if base.command.air or base.command.motion or base.command.text != move.command.text:
            raise AssetError(
                f"{where}.command: a held variant has the command of the ground attack it "
                f"comes out of ({base.command.text}), got {move.command.text}"
            )
        if not hold.frame <= base.attack.startup_frames:
            raise AssetError(
                f"{where}.hold_frame: {hold.frame} must lie in {hold.of}'s startup "
                f"[1, {base.attack.startup_frames}] (before it strikes)"
            )
        if hold.of in holds:
            raise AssetError(
                f"{where}.hold_of: {hold.of} already has a held variant, moves.{holds[hold.of][1]}"
            )
        holds[hold.of] = (hold.frame, move.name)
    return holds


# The most moves in one string (P, P, K is three).
MAX_STRING_MOVES = 6


def _index_follow_ups(path: Path, moves: dict[str, Move]) -> dict[tuple[str, str, int], str]:
    """(move followed, direction, buttons) -> the string's next move, with each link
    checked: it follows a ground attack, inside that move's frames after it strikes,
    and every string ends (no loops, at most MAX_STRING_MOVES moves)."""
    follow_ups: dict[tuple[str, str, int], str] = {}
    for move in moves.values():
        follows = move.follows
        if follows is None:
            continue
        where = f"{path}: moves.{move.name}"
        before = moves.get(follows.after)
        if before is None or before.kind is not ATTACK:
            raise AssetError(
                f"{where}.follows: {clip(follows.after)} is not an attack of this fighter"
            )
        assert move.command is not None  # an attack always has one
        if move.command.air or (before.command is not None and before.command.air):
            raise AssetError(f"{where}.follows: strings are on the ground, not in the air")
        earliest, latest = before.attack.first_active, before.attack.duration
        if not earliest <= follows.first <= follows.last <= latest:
            raise AssetError(
                f"{where}.window: [{follows.first}, {follows.last}] must lie in "
                f"{follows.after}'s frames from its first active one [{earliest}, {latest}]"
            )
        key = (follows.after, move.command.direction, move.command.buttons)
        if key in follow_ups:
            raise AssetError(
                f"{where}.command: {move.command.text} after {follows.after} is already "
                f"used by moves.{follow_ups[key]}"
            )
        follow_ups[key] = move.name
        seen = [move.name]
        link: Follow | None = follows
        while link is not None:
            if link.after in seen or len(seen) >= MAX_STRING_MOVES:
                raise AssetError(
                    f"{where}.follows: the string {' <- '.join(seen)} <- {link.after} "
                    f"never ends (at most {MAX_STRING_MOVES} moves, no loops)"
                )
            seen.append(link.after)
            following = moves.get(link.after)
            link = None if following is None else following.follows
    return follow_ups


def load_fighter(
    path: Path, *, moveset_dir: Path = MOVESETS_DIR, poses_dir: Path = POSES_DIR
) -> FighterDef:
    """Read and check one fighter file (and its move set); raise AssetError if unusable."""
    top = Table(path, "", load_toml(path))
    name = top.string("name")
    moveset = load_moveset(top.name("moveset"), moveset_dir=moveset_dir, poses_dir=poses_dir)
    moveset_path, base_moves, poses = moveset.path, moveset.raw_moves, moveset.poses
    model = top.name("model", default=f"{path.stem}.glb")
    # The fighter's own poses (for its own moves), beside the move set's library.
    own_poses_path = poses_dir / f"{top.name('poses')}.toml" if top.has("poses") else None
    if own_poses_path is not None:
        poses = _add_own_poses(poses, moveset.poses_path, own_poses_path)

    mat = top.table("material")
    material = Material(
        name=mat.string("name"),
        hardness_hz=mat.number("hardness_hz", positive=True, maximum=15.0),
        half_life_ms=mat.number("half_life_ms", minimum=1.0, maximum=10_000.0),
        volume_keeping=mat.boolean("volume_keeping", default=False),
    )
    mat.finish()

    body = top.table("body")
    health = body.integer("health", minimum=1, maximum=10_000)
    push_radius = body.number("push_radius_m", positive=True, maximum=1.0)
    fall_peak = body.number("fall_shock_peak_pct", positive=True, maximum=50.0) / 100.0
    landing_c = body.number("landing_pancake_c", minimum=0.0, maximum=0.5)
    down_frames = body.integer("down_frames", minimum=1)
    launch_rise = _per_tick(body.number("knockdown_rise_mps", positive=True, maximum=20.0))
    launch_travel = _per_tick(body.number("knockdown_travel_mps", minimum=0.0, maximum=20.0))
    gravity_pct = body.number("gravity_pct", minimum=50.0, maximum=200.0, default=100.0)
    swings = body.integer("head_shake_swings", minimum=1)
    swing_frames = body.integer("head_shake_swing_frames", minimum=2)
    body.finish()

    skeleton = _parse_skeleton(top.table("skeleton"))
    showcase = _parse_showcase(top.table("kids", required=False))

    shield_table = top.table("shield")
    shields: dict[str, ShieldShape] = {}
    for stance in ("stand", "crouch"):
        s = shield_table.table(stance)
        shields[stance] = ShieldShape(
            s.number("center_height_m", positive=True, maximum=3.0),
            s.number("forward_m", minimum=0.0, maximum=3.0),
            s.number("radius_m", positive=True, maximum=3.0),
            s.number("half_thickness_m", positive=True, maximum=3.0),
        )
        s.finish()
    shield_table.finish()

    overrides = top.table("moves", required=False)
    overrides.subtables()  # each a table, and at most MAX_ITEMS of them
    moves: dict[str, Move] = {}
    for move_name, base in base_moves.items():
        if overrides.has(move_name):
            override = overrides.table(move_name)
            merged = Table(path, override.where, _merge_move(base, override.data))
            moves[move_name] = parse_move(merged, move_name)
        else:
            moves[move_name] = parse_move(
                Table(moveset_path, f"moves.{move_name}", base), move_name
            )
    for move_name in overrides.data:
        if move_name not in base_moves:
            extra = overrides.table(move_name)
            moves[move_name] = parse_move(extra, move_name)
    top.finish()

    for required, kind in REQUIRED_MOVES.items():
        if required not in moves:
            raise AssetError(f"{path}: moves.{required}: missing (every fighter needs it)")
        if moves[required].kind is not kind:
            raise AssetError(f"{path}: moves.{required}.kind: expected {kind}")

    levels = {m.attack.level for m in moves.values() if m.kind is ATTACK}
    for level in Level:
        if level not in levels:
            raise AssetError(
                f"{path}: moves: no {level} attack (every fighter needs a high, a mid and a "
                "low one, so that no one guard stops them all)"
            )

    # The move set alone was checked; a clash now comes from this file's moves.
    commands = _index_commands(path, list(moves.values()))
    follow_ups = _index_follow_ups(path, moves)
    getups = _index_getups(path, moves)
    motions = _index_motions(path, moves)
    holds = _index_holds(path, moves)

    # A missing pose is named in the library it belongs in: the move set's for shared
    # moves, the fighter's own for its own moves.
    shared = [m.pose_name for m in moves.values() if m.name in base_moves]
    check_pose_names(moveset.poses_path, poses, [*BUILT_IN_POSES, *shared])
    own = [m.pose_name for m in moves.values() if m.name not in base_moves]
    check_pose_names(own_poses_path or moveset.poses_path, poses, own)
    hurt = {
        stance: _hurt_volumes(skeleton, pose_joints(skeleton, poses[pose_name], 0.0))
        for stance, pose_name in STANCE_POSES.items()
    }
    for move_name, move in moves.items():
        if move.kind is ATTACK:
            moves[move_name] = _place_hitboxes(move, skeleton, poses[move.pose_name])

    law = ShockLaw.from_material(material.hardness_hz, material.half_life_ms)
    lying = pose_joints(skeleton, poses["down"], 0.0)
    back = max(0.0, skeleton.head_radius_m - lying["head"].translation[2])
    front = max(0.0, *(lying[f].translation[2] + skeleton.foot_length_m for f in _FEET))
    return FighterDef(
        id=path.stem,
        name=name,
        source=path,
        material=material,
        law=law,
        health=health,
        push_radius_m=push_radius,
        hurt=hurt,
        shields=shields,
        moves=moves,
        commands=commands,
        follow_ups=follow_ups,
        getups=getups,
        motions=motions,
        holds=holds,
        next_moves={
            after: tuple(n for (a, _, _), n in follow_ups.items() if a == after)
            for after in {a for a, _, _ in follow_ups}
        },
        fall_shock_strength=strength_from_peak(fall_peak),
        landing_pancake_c=landing_c,
        down_frames=down_frames,
        launch_rise_per_tick=launch_rise,
        launch_travel_per_tick=launch_travel,
        gravity_per_tick2=GRAVITY_MPS2 * gravity_pct / 100.0 / (TICK_HZ * TICK_HZ),
        head_shake_swings=swings,
        head_shake_swing_frames=swing_frames,
        skeleton=skeleton,
        poses=poses,
        lying_reach_m=(back, front),
        model_file=path.parent / model,
        showcase=showcase,
        digest=hashlib.blake2b(
            path.read_bytes()
            + moveset_path.read_bytes()
            + moveset.poses_path.read_bytes()
            + (b"" if own_poses_path is None else own_poses_path.read_bytes()),
            digest_size=8,
        ).hexdigest(),
    )


def _add_own_poses(poses: dict[str, Pose], library_path: Path, own_path: Path) -> dict[str, Pose]:
    """The move set's poses and a fighter's own library (its own moves' poses); a name
    in both is an error, so a fighter never silently redraws a shared move."""
    own = load_pose_library(own_path)
    for name in own:
        if name in poses:
            raise AssetError(
                f"{own_path}: {name}: already a pose of {library_path.name} (give this "
                "fighter's move its own name, or a `pose` field)"
            )
    return {**poses, **own}


_FEET = ("foot_l", "foot_r")


def load_roster(
    fighters_dir: Path = FIGHTERS_DIR,
    *,
    moveset_dir: Path = MOVESETS_DIR,
    poses_dir: Path = POSES_DIR,
) -> dict[str, FighterDef]:
    """Every fighter in `assets/fighters/` (or another folder, with its move sets and poses,
    as the tests' fixture roster), by id (file stem), in name order."""
    paths = sorted(fighters_dir.glob("*.toml"))
    if not paths:
        raise AssetError(f"{fighters_dir}: no fighter files (*.toml)")
    return {p.stem: load_fighter(p, moveset_dir=moveset_dir, poses_dir=poses_dir) for p in paths}
