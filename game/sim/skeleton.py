"""The fighters' skeleton: joint names, hierarchy, rest offsets, and forward kinematics.

One source for both the simulation and the renderer. The simulation places its hurt
volumes on the joints of a stance's pose and its attack volumes on the striking limb at
each live frame, computed once when a fighter loads; the renderer draws the glTF meshes
on the same joints every frame. So what is drawn and what is hit cannot disagree.

Joints (fighter-local axes: x = the fighter's left, y = up, z = forward):

    root                      the point between the feet, on the floor
    `- hips                   the pelvis: crouching lowers it
       |- torso               the waist: bends the whole upper body
       |  |- head             the head's centre: the shock scale acts about it
       |  |- upper_arm_l  -> lower_arm_l  -> fist_l      (shoulder, elbow, fist centre)
       |  `- upper_arm_r  -> lower_arm_r  -> fist_r
       |- thigh_l -> shin_l -> foot_l                    (hip, knee, ankle)
       `- thigh_r -> shin_r -> foot_r

In the rest pose arms and legs hang straight down. A joint's rotation [x, y, z] (degrees)
turns it, and everything below it, about its own origin: first about x, then y, then z,
each in the joint's own axes. Negative x swings a limb forward.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from game.sim.components import Vec3

JOINTS = (
    "root",
    "hips",
    "torso",
    "head",
    "upper_arm_l",
    "lower_arm_l",
    "fist_l",
    "upper_arm_r",
    "lower_arm_r",
    "fist_r",
    "thigh_l",
    "shin_l",
    "foot_l",
    "thigh_r",
    "shin_r",
    "foot_r",
)
PARENT: dict[str, str] = {
    "hips": "root",
    "torso": "hips",
    "head": "torso",
    "upper_arm_l": "torso",
    "lower_arm_l": "upper_arm_l",
    "fist_l": "lower_arm_l",
    "upper_arm_r": "torso",
    "lower_arm_r": "upper_arm_r",
    "fist_r": "lower_arm_r",
    "thigh_l": "hips",
    "shin_l": "thigh_l",
    "foot_l": "shin_l",
    "thigh_r": "hips",
    "shin_r": "thigh_r",
    "foot_r": "shin_r",
}
JOINT_INDEX = {name: i for i, name in enumerate(JOINTS)}

# A rigid transform: 3x3 rotation (row-major) and translation.
Mat3 = tuple[float, float, float, float, float, float, float, float, float]
IDENTITY: Mat3 = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)


@dataclass(frozen=True, slots=True)
class Transform3:
    rotation: Mat3
    translation: Vec3

    def apply(self, p: Vec3) -> Vec3:
        r, t = self.rotation, self.translation
        return (
            r[0] * p[0] + r[1] * p[1] + r[2] * p[2] + t[0],
            r[3] * p[0] + r[4] * p[1] + r[5] * p[2] + t[1],
            r[6] * p[0] + r[7] * p[1] + r[8] * p[2] + t[2],
        )


@dataclass(frozen=True, slots=True)
class Skeleton:
    """A fighter's proportions: rest offsets of every joint from its parent, and radii."""

    offsets: dict[str, Vec3]
    head_radius_m: float
    torso_radius_m: float
    torso_length_m: float  # waist to shoulders
    arm_radius_m: float
    fist_radius_m: float
    leg_radius_m: float
    foot_length_m: float
    ankle_height_m: float


def build_skeleton(
    *,
    hip_height_m: float,
    hip_width_m: float,
    torso_length_m: float,
    shoulder_width_m: float,
    neck_m: float,
    head_radius_m: float,
    upper_arm_m: float,
    lower_arm_m: float,
    thigh_m: float,
    shin_m: float,
    torso_radius_m: float,
    arm_radius_m: float,
    fist_radius_m: float,
    leg_radius_m: float,
    foot_length_m: float,
) -> Skeleton:
    """Joint offsets from designer proportions (all in metres)."""
    ankle = hip_height_m - thigh_m - shin_m
    if ankle <= 0.0:
        raise ValueError("thigh_m + shin_m must be less than hip_height_m")
    half_hips, half_shoulders = hip_width_m / 2.0, shoulder_width_m / 2.0
    offsets: dict[str, Vec3] = {
        "root": (0.0, 0.0, 0.0),
        "hips": (0.0, hip_height_m, 0.0),
        "torso": (0.0, 0.0, 0.0),
        "head": (0.0, torso_length_m + neck_m + head_radius_m, 0.0),
        "upper_arm_l": (half_shoulders, torso_length_m, 0.0),
        "lower_arm_l": (0.0, -upper_arm_m, 0.0),
        "fist_l": (0.0, -lower_arm_m, 0.0),
        "upper_arm_r": (-half_shoulders, torso_length_m, 0.0),
        "lower_arm_r": (0.0, -upper_arm_m, 0.0),
        "fist_r": (0.0, -lower_arm_m, 0.0),
        "thigh_l": (half_hips, 0.0, 0.0),
        "shin_l": (0.0, -thigh_m, 0.0),
        "foot_l": (0.0, -shin_m, 0.0),
        "thigh_r": (-half_hips, 0.0, 0.0),
        "shin_r": (0.0, -thigh_m, 0.0),
        "foot_r": (0.0, -shin_m, 0.0),
    }
    return Skeleton(
        offsets=offsets,
        head_radius_m=head_radius_m,
        torso_radius_m=torso_radius_m,
        torso_length_m=torso_length_m,
        arm_radius_m=arm_radius_m,
        fist_radius_m=fist_radius_m,
        leg_radius_m=leg_radius_m,
        foot_length_m=foot_length_m,
        ankle_height_m=ankle,
    )


def rotation_xyz(degrees: Vec3) -> Mat3:
    """Rx @ Ry @ Rz: about x first, then y, then z, each in the turned axes."""
    ax, ay, az = (math.radians(d) for d in degrees)
    cx, sx = math.cos(ax), math.sin(ax)
    cy, sy = math.cos(ay), math.sin(ay)
    cz, sz = math.cos(az), math.sin(az)
    rx: Mat3 = (1.0, 0.0, 0.0, 0.0, cx, -sx, 0.0, sx, cx)
    ry: Mat3 = (cy, 0.0, sy, 0.0, 1.0, 0.0, -sy, 0.0, cy)
    rz: Mat3 = (cz, -sz, 0.0, sz, cz, 0.0, 0.0, 0.0, 1.0)
    return mat_mul(mat_mul(rx, ry), rz)


def mat_mul(a: Mat3, b: Mat3) -> Mat3:
    return (
        a[0] * b[0] + a[1] * b[3] + a[2] * b[6],
        a[0] * b[1] + a[1] * b[4] + a[2] * b[7],
        a[0] * b[2] + a[1] * b[5] + a[2] * b[8],
        a[3] * b[0] + a[4] * b[3] + a[5] * b[6],
        a[3] * b[1] + a[4] * b[4] + a[5] * b[7],
        a[3] * b[2] + a[4] * b[5] + a[5] * b[8],
        a[6] * b[0] + a[7] * b[3] + a[8] * b[6],
        a[6] * b[1] + a[7] * b[4] + a[8] * b[7],
        a[6] * b[2] + a[7] * b[5] + a[8] * b[8],
    )


def forward_kinematics(
    skeleton: Skeleton, rotations: dict[str, Vec3], hips_offset: Vec3 = (0.0, 0.0, 0.0)
) -> dict[str, Transform3]:
    """Every joint's transform in fighter-local space for one pose.

    `rotations` maps joint names to [x, y, z] degrees (missing joints: 0). `hips_offset`
    moves the hips from their rest place (crouching lowers them, lying down drops them).
    """
    world: dict[str, Transform3] = {}
    for name in JOINTS:
        offset = skeleton.offsets[name]
        if name == "hips":
            offset = (
                offset[0] + hips_offset[0],
                offset[1] + hips_offset[1],
                offset[2] + hips_offset[2],
            )
        angles = rotations.get(name)
        local_rotation = (
            IDENTITY if angles is None or angles == (0.0, 0.0, 0.0) else (rotation_xyz(angles))
        )
        if name == "root":
            world[name] = Transform3(local_rotation, offset)
            continue
        parent = world[PARENT[name]]
        world[name] = Transform3(mat_mul(parent.rotation, local_rotation), parent.apply(offset))
    return world
