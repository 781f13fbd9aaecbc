"""Poses: each action's keyframes of joint rotations, and sampling them at a frame.

A pose library (`assets/poses/NAME.toml`) has one table per action: a move's name
(`jab_punch`), a held move (`guard`), or a built-in state (`idle`, `hitstun`, `down`...).
Each has `keys`, a list of inline tables: `at` (the frame), `hips` (offset of the hips
from rest, metres, optional) and any joint's `[x, y, z]` rotation in degrees (see
`skeleton.py` for the axes). Looping poses give `loop_frames`. For attacks `at` may also
name a phase: "startup" (the last startup frame), "active" (the first live frame),
"active_end" (the last live frame) or "end" (the move's last frame), so frame data can
change without re-timing the animation.

Between keys the rotations ease (smoothstep), in the simulation (at whole frames, to place
attack volumes on the limbs) and in the renderer (between ticks) alike.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from game.sim.components import Vec3
from game.sim.skeleton import JOINTS
from game.sim.tables import AssetError, Table, load_toml

PHASES = ("startup", "active", "active_end", "end")
JOINT_NAMES = frozenset(JOINTS)
# A pose library holds at most this many poses (every move and state needs one).
MAX_POSES = 128
# A joint's rotation about each axis, at most (two full turns either way).
MAX_ANGLE_DEG = 720.0


@dataclass(frozen=True, slots=True)
class PoseKey:
    at: int | str
    hips: Vec3
    rotations: tuple[tuple[str, Vec3], ...]


@dataclass(frozen=True, slots=True)
class Pose:
    name: str
    keys: tuple[PoseKey, ...]
    loop_frames: int = 0


@dataclass(frozen=True, slots=True)
class PhaseFrames:
    """The frame numbers a move's named phases stand for."""

    startup: int
    active: int
    active_end: int
    end: int

    def resolve(self, at: int | str) -> int:
        if isinstance(at, int):
            return at
        value: int = getattr(self, at)
        return value


NO_PHASES = PhaseFrames(0, 0, 0, 0)
JointAngles = dict[str, Vec3]


def load_pose_library(path: Path) -> dict[str, Pose]:
    top = Table(path, "", load_toml(path))
    poses: dict[str, Pose] = {}
    for name, table in top.subtables(maximum=MAX_POSES):
        keys: list[PoseKey] = []
        for key in table.table_list("keys"):
            keys.append(_parse_key(key))
        loop = table.integer("loop_frames", default=0)
        table.finish()
        if loop and any(not isinstance(k.at, int) for k in keys):
            raise table.error("keys", "a looping pose needs frame numbers in `at`")
        poses[name] = Pose(name, tuple(keys), loop)
    top.finish()
    return poses


def _parse_key(key: Table) -> PoseKey:
    at_value = key.data.get("at")
    at: int | str
    if isinstance(at_value, str):
        at = key.string("at", choices=PHASES)
    else:
        at = key.integer("at", minimum=0)
    hips = key.vec3("hips", default=[0.0, 0.0, 0.0], limit=2.0)
    rotations = []
    for joint in key.data:
        if joint in ("at", "hips"):
            continue
        if joint not in JOINT_NAMES:
            raise key.error(joint, f"unknown joint (joints: {', '.join(JOINTS)})")
        rotations.append((joint, key.vec3(joint, limit=MAX_ANGLE_DEG)))
    key.finish()
    return PoseKey(at, hips, tuple(rotations))


def sample(pose: Pose, frame: float, phases: PhaseFrames = NO_PHASES) -> tuple[JointAngles, Vec3]:
    """Joint rotations and hips offset of `pose` at `frame` (fractional between ticks)."""
    keys = pose.keys
    times = [float(phases.resolve(k.at)) for k in keys]
    if pose.loop_frames:
        frame = frame % pose.loop_frames
        if frame > times[-1]:
            # Ease from the last key back round to the first.
            span = pose.loop_frames - times[-1] + times[0]
            return _blend(keys[-1], keys[0], (frame - times[-1]) / span if span else 0.0)
    if frame <= times[0]:
        return _blend(keys[0], keys[0], 0.0)
    for i in range(1, len(keys)):
        if frame <= times[i]:
            span = times[i] - times[i - 1]
            t = (frame - times[i - 1]) / span if span > 0.0 else 1.0
            return _blend(keys[i - 1], keys[i], t)
    return _blend(keys[-1], keys[-1], 0.0)


def _blend(a: PoseKey, b: PoseKey, t: float) -> tuple[JointAngles, Vec3]:
    s = t * t * (3.0 - 2.0 * t)
    ra, rb = dict(a.rotations), dict(b.rotations)
    zero = (0.0, 0.0, 0.0)
    angles: JointAngles = {}
    for joint in JOINTS:
        if joint not in ra and joint not in rb:
            continue
        x, y = ra.get(joint, zero), rb.get(joint, zero)
        angles[joint] = (
            x[0] + (y[0] - x[0]) * s,
            x[1] + (y[1] - x[1]) * s,
            x[2] + (y[2] - x[2]) * s,
        )
    ha, hb = a.hips, b.hips
    hips = (ha[0] + (hb[0] - ha[0]) * s, ha[1] + (hb[1] - ha[1]) * s, ha[2] + (hb[2] - ha[2]) * s)
    return angles, hips


def check_pose_names(path: Path, poses: dict[str, Pose], needed: list[str]) -> None:
    for name in needed:
        if name not in poses:
            raise AssetError(f"{path}: {name}: missing pose (every action needs one)")
