"""Presentation-only state: camera, impact effects, camera shake.

The camera shows the fight from the side, as fighting games do: it looks across the line
between the fighters (player 1 on the left), far enough out for both with room around
them, aimed at the height blows land at, and further out when a fighter nears the ring's
edge, so the edge is in frame before a ring-out. It turns with the fighters by orbiting the
point between them (never cutting across, never behind either one's shoulder) and moves a
share of the way each tick, so it never jumps.

It reacts to events and follows `MatchView`s; it is never written back to the simulation,
so rolling the simulation back and forth cannot change the fight (only how it looks).
Each particle remembers the key of the event that spawned it, so an event a rollback takes
back takes its particles with it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from game.sim import events as ev
from game.sim.events import EventKey
from game.sim.view import MatchView

CAMERA_FOLLOW = 0.12  # share of the way to the target the camera moves each tick
CAMERA_TURN_MAX_DEG = 3.0  # the most the camera orbits in one tick (a swap of sides: ~1 s)
# Vertical field of view; frames are 16:9 (the window letterboxes to it).
FOV_DEG = 38.0
FRAME_ASPECT = 16 / 9
# Off the pure side, towards player 1, so the shields (discs across the fight line) are
# seen at an angle rather than edge-on: at 14 degrees, or held to the point between the
# fighters, a raised shield at close range showed as a line. Never more than
# MAX_OFF_SIDE_DEG off the side, so the eye is always well out to the side of the fight
# line, never behind a fighter looking over its shoulder.
CAMERA_YAW_DEG = 24.0
MAX_OFF_SIDE_DEG = 30.0
# How much the fighters' facing counts in the fight line's direction, as metres of
# separation: it decides when they stand (or lie) nearly on top of each other.
FACING_WEIGHT_M = 0.3
FRAME_MARGIN_M = 0.85  # room on screen beyond each fighter, at their distance
CAMERA_NEAREST_M = 3.0
CAMERA_FARTHEST_M = 8.0
STRIKE_HEIGHT_M = 0.62  # where the camera aims: between the chibis' heads and bellies
# A fighter nearer the ring's edge than this starts the pull-out; at the edge itself the
# camera is EDGE_PULL_M further out and EDGE_LIFT_M higher, the edge in frame.
EDGE_NEAR_M = 1.1
EDGE_PULL_M = 1.5
EDGE_LIFT_M = 0.35
SHAKE_DECAY = 0.82
STAR_TICKS = 26
DUST_TICKS = 34
SPARK_TICKS = 14
# A caption (THROW, ESCAPE, COUNTER, BACK HIT) stays this long, under its player's bar.
CAPTION_TICKS = 60
CAPTION_FADE_TICKS = 15
# What a throw event says, and on whose side (the thrower's, the one who broke free).
THROW_WORD = "THROW"
ESCAPE_WORD = "ESCAPE!"
# A counter-hit's word (on the striker's side) and its ring of red sparks.
COUNTER_WORD = "COUNTER"
COUNTER_SPARKS = 10
# A blow from the side or behind says so (a counter-hit's word wins).
FLANK_WORDS = {"side": "SIDE HIT", "back": "BACK HIT"}

Vec3 = tuple[float, float, float]


@dataclass
class Particle:
    kind: int  # 0 star, 1 dust, 2 spark
    position: Vec3
    velocity: Vec3
    size: float
    spin: float
    spin_rate: float
    color: tuple[float, float, float]
    age: int = 0
    lifetime: int = STAR_TICKS
    # The event that spawned it: a rollback that removes the event removes the particle.
    key: EventKey = (0, "", 0)


@dataclass
class Caption:
    """A word shown for a moment under one player's health bar (the event's key, as a
    particle's: a rollback that removes the event removes the word)."""

    text: str
    player: int
    key: EventKey
    age: int = 0
    lifetime: int = CAPTION_TICKS

    def alpha(self) -> float:
        """Opacity, fading out over the last CAPTION_FADE_TICKS (in steps of a quarter,
        so the overlay is rebuilt only a few times as it fades)."""
        left = self.lifetime - self.age
        if left >= CAPTION_FADE_TICKS:
            return 1.0
        return max(0.25, round(4.0 * left / CAPTION_FADE_TICKS) / 4.0)


@dataclass
class CameraRig:
    eye: Vec3
    target: Vec3


@dataclass(frozen=True)
class CameraShot:
    """Where the camera is, as the rig follows it: the point it looks at, the direction
    it looks from (radians about Y, from +X towards +Z), how far out and how high."""

    center: Vec3
    yaw: float
    distance: float
    lift: float

    def rig(self) -> CameraRig:
        cx, cy, cz = self.center
        eye = (
            cx + math.cos(self.yaw) * self.distance,
            cy + self.lift,
            cz + math.sin(self.yaw) * self.distance,
        )
        return CameraRig(eye, self.center)

    def toward(self, goal: CameraShot, share: float) -> CameraShot:
        """`share` of the way to `goal`, orbiting (the yaw by the shorter way round, at
        most CAMERA_TURN_MAX_DEG a tick): the eye never cuts across the ring."""
        turn = (goal.yaw - self.yaw + math.pi) % (2.0 * math.pi) - math.pi
        limit = math.radians(CAMERA_TURN_MAX_DEG)
        return CameraShot(
            _lerp(self.center, goal.center, share),
            self.yaw + max(-limit, min(limit, turn * share)),
            self.distance + (goal.distance - self.distance) * share,
            self.lift + (goal.lift - self.lift) * share,
        )


@dataclass
class Presentation:
    particles: list[Particle] = field(default_factory=list)
    captions: list[Caption] = field(default_factory=list)
    camera: CameraRig | None = None
    shot: CameraShot | None = None
    shake: float = 0.0
    ticks: int = 0

    def update(
        self, view: MatchView, fired: Sequence[ev.Event], cancelled: Sequence[ev.Event]
    ) -> None:
        """One tick of presentation, after the step whose view is `view`.

        `fired` are the events appearing for the first time, `cancelled` those a rollback
        removed (`MatchSession.drain_effects()`), so an event re-simulated after a
        rollback fires once. Cancelling comes first: a key in both is an event a
        rollback replaced by a different one. A cancelled event's particles go at once;
        the camera shake it started is left to decay (a few ticks), since undoing it
        would jerk the camera more than the shake itself does.
        """
        self.ticks += 1
        if cancelled:
            gone = {e.key for e in cancelled}
            self.particles = [p for p in self.particles if p.key not in gone]
            self.captions = [c for c in self.captions if c.key not in gone]
        for e in fired:
            self._spawn(e)
        for p in self.particles:
            p.age += 1
            x, y, z = p.position
            vx, vy, vz = p.velocity
            drag = 0.86 if p.kind != 1 else 0.92
            if p.kind == 0:
                vy -= 0.002
            p.position = (x + vx, y + vy, z + vz)
            p.velocity = (vx * drag, vy * drag, vz * drag)
            p.spin += p.spin_rate
        self.particles = [p for p in self.particles if p.age < p.lifetime]
        for c in self.captions:
            c.age += 1
        self.captions = [c for c in self.captions if c.age < c.lifetime]
        self.shake *= SHAKE_DECAY
        goal = camera_shot(view)
        self.shot = goal if self.shot is None else self.shot.toward(goal, CAMERA_FOLLOW)
        self.camera = self.shot.rig()

    def shake_offset(self) -> Vec3:
        t = self.ticks
        a = self.shake
        return (a * math.sin(t * 1.9), a * math.cos(t * 2.7) * 0.7, 0.0)

    def _spawn(self, e: ev.Event) -> None:
        key = e.key
        if isinstance(e, ev.Hit):
            count = 5 + min(4, e.damage // 4)
            for i in range(count):
                angle = 2.0 * math.pi * i / count + e.tick * 0.7
                speed = 0.035 + 0.01 * (i % 3)
                self.particles.append(
                    Particle(
                        0,
                        e.point,
                        (
                            math.cos(angle) * speed * 0.6,
                            math.sin(angle) * speed + 0.01,
                            math.sin(angle + 1.3) * speed * 0.6,
                        ),
                        0.07 + 0.015 * (i % 2),
                        angle,
                        0.2 if i % 2 else -0.2,
                        (1.0, 0.9, 0.2),
                        key=key,
                    )
                )
            self.particles.append(
                Particle(0, e.point, (0.0, 0.0, 0.0), 0.16, 0.0, 0.05, (1.0, 1.0, 0.6), 0, 10, key)
            )
            self.shake = max(self.shake, 0.012 * e.damage if e.damage >= 9 else 0.0)
            if e.counter:
                # A counter-hit: a red ring of sparks round the star, and the word.
                self._spark_ring(e.point, COUNTER_SPARKS, 0.0, 0.045, 0.07, (1.0, 0.25, 0.2), key)
                self._caption(Caption(COUNTER_WORD, e.attacker, key))
            elif e.flank in FLANK_WORDS:
                self._caption(Caption(FLANK_WORDS[e.flank], e.attacker, key))
            if e.knockdown:
                self.shake = max(self.shake, 0.16)
        elif isinstance(e, ev.Block):
            self._spark_ring(e.point, 6, float(e.tick), 0.03, 0.06, (0.6, 0.85, 1.0), key)
        elif isinstance(e, ev.Throw):
            self._caption(Caption(THROW_WORD, e.attacker, key))
        elif isinstance(e, ev.ThrowEscape):
            self._caption(Caption(ESCAPE_WORD, e.defender, key))
        elif isinstance(e, ev.Knockdown):
            x, y, z = e.point
            for i in range(10):
                angle = 2.0 * math.pi * i / 10
                self.particles.append(
                    Particle(
                        1,
                        (x + math.cos(angle) * 0.2, y + 0.06, z + math.sin(angle) * 0.2),
                        (math.cos(angle) * 0.02, 0.006, math.sin(angle) * 0.02),
                        0.16,
                        angle,
                        0.0,
                        (0.8, 0.74, 0.62),
                        0,
                        DUST_TICKS,
                        key,
                    )
                )
            self.shake = max(self.shake, 0.08)

    def _spark_ring(
        self,
        point: Vec3,
        count: int,
        turn: float,
        speed: float,
        size: float,
        color: tuple[float, float, float],
        key: EventKey,
    ) -> None:
        """`count` sparks flying out from `point` in a ring (turned by `turn` radians)."""
        for i in range(count):
            angle = 2.0 * math.pi * i / count + turn
            velocity = (math.cos(angle) * speed, math.sin(angle) * speed, 0.0)
            self.particles.append(
                Particle(2, point, velocity, size, 0.0, 0.0, color, 0, SPARK_TICKS, key)
            )

    def _caption(self, caption: Caption) -> None:
        # One word a side: a newer one replaces the last.
        self.captions = [c for c in self.captions if c.player != caption.player]
        self.captions.append(caption)


def camera_target(view: MatchView) -> CameraRig:
    """Where the camera settles for `view` (the rig follows it a share each tick)."""
    return camera_shot(view).rig()


def camera_shot(view: MatchView) -> CameraShot:
    """From the side, both fighters in frame with the strike between them: player 1 on
    the left of the screen, pulled out when either nears the ring's edge."""
    (ax, ay, az), (bx, by, bz) = (f.position for f in view.fighters)
    separation = math.hypot(bx - ax, bz - az)
    # The fight line: from player 1 to player 2, steadied by the way each faces the
    # other, so that fighters on top of each other (a fall, a cross-up) do not spin it.
    (pfx, pfz), (qfx, qfz) = (f.facing for f in view.fighters)
    dx = bx - ax + FACING_WEIGHT_M * (pfx - qfx)
    dz = bz - az + FACING_WEIGHT_M * (pfz - qfz)
    length = math.hypot(dx, dz)
    if length < 1e-6:
        dx, dz, length = 1.0, 0.0, 1.0
    dx, dz = dx / length, dz / length
    separation = max(separation, 1e-6)
    # Wide enough for both with FRAME_MARGIN_M beyond each (the frame's half width).
    half_fov_x = math.atan(math.tan(math.radians(FOV_DEG) / 2.0) * FRAME_ASPECT)
    distance = (separation / 2.0 + FRAME_MARGIN_M) / math.tan(half_fov_x)
    distance = min(CAMERA_FARTHEST_M, max(CAMERA_NEAREST_M, distance))
    # How near the nearer fighter is to the ring's edge: 0 far inside, 1 at or past it.
    half = view.ring_half_size_m
    gap = min(half - max(abs(x), abs(z)) for x, _, z in ((ax, ay, az), (bx, by, bz)))
    near = min(1.0, max(0.0, 1.0 - gap / EDGE_NEAR_M))
    near = near * near * (3.0 - 2.0 * near)  # eased: the pull-out starts and ends gently
    distance += EDGE_PULL_M * near
    # The side of the fight line from which player 1 is on the left (the right of the
    # direction to player 2, seen from above), turned CAMERA_YAW_DEG towards player 1.
    along = distance * math.sin(math.radians(CAMERA_YAW_DEG))
    side_x, side_z = -dz, dx
    eye_x = side_x * distance - dx * along
    eye_z = side_z * distance - dz * along
    yaw = math.atan2(eye_z, eye_x)
    height = STRIKE_HEIGHT_M + max(ay, by, 0.0) * 0.5
    center = ((ax + bx) / 2.0, height, (az + bz) / 2.0)
    return CameraShot(
        center, yaw, math.hypot(eye_x, eye_z), 0.25 + distance * 0.1 + EDGE_LIFT_M * near
    )


def _lerp(a: Vec3, b: Vec3, t: float) -> Vec3:
    return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t)
