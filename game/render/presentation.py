"""Presentation-only state: camera, impact effects, camera shake.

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
CAMERA_YAW_DEG = 16.0
SHAKE_DECAY = 0.82
STAR_TICKS = 26
DUST_TICKS = 34
SPARK_TICKS = 14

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
class CameraRig:
    eye: Vec3
    target: Vec3


@dataclass
class Presentation:
    particles: list[Particle] = field(default_factory=list)
    camera: CameraRig | None = None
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
        self.shake *= SHAKE_DECAY
        target = camera_target(view)
        if self.camera is None:
            self.camera = target
        else:
            self.camera = CameraRig(
                _lerp(self.camera.eye, target.eye, CAMERA_FOLLOW),
                _lerp(self.camera.target, target.target, CAMERA_FOLLOW),
            )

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
            if e.knockdown:
                self.shake = max(self.shake, 0.16)
        elif isinstance(e, ev.Block):
            for i in range(6):
                angle = 2.0 * math.pi * i / 6 + e.tick
                self.particles.append(
                    Particle(
                        2,
                        e.point,
                        (math.cos(angle) * 0.03, math.sin(angle) * 0.03, 0.0),
                        0.06,
                        0.0,
                        0.0,
                        (0.6, 0.85, 1.0),
                        0,
                        SPARK_TICKS,
                        key,
                    )
                )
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


def camera_target(view: MatchView) -> CameraRig:
    """From the side, both fighters in frame: player 1 on the left of the screen."""
    (ax, ay, az), (bx, by, bz) = (f.position for f in view.fighters)
    dx, dz = bx - ax, bz - az
    separation = math.hypot(dx, dz)
    if separation < 1e-6:
        dx, dz, separation = 1.0, 0.0, 1.0
    dx, dz = dx / separation, dz / separation
    mid = ((ax + bx) / 2.0, 0.0, (az + bz) / 2.0)
    distance = min(7.5, max(3.6, 2.6 + separation * 1.2))
    # Off the pure side by CAMERA_YAW_DEG, so the shields (discs across the fight line)
    # are seen at an angle rather than edge-on.
    c, s = math.cos(math.radians(CAMERA_YAW_DEG)), math.sin(math.radians(CAMERA_YAW_DEG))
    side = (-dz * c - dx * s, 0.0, dx * c - dz * s)
    height = 0.62 + max(ay, by, 0.0) * 0.5
    eye = (mid[0] + side[0] * distance, height + 0.25 + distance * 0.1, mid[2] + side[2] * distance)
    return CameraRig(eye, (mid[0], height, mid[2]))


def _lerp(a: Vec3, b: Vec3, t: float) -> Vec3:
    return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t)
