"""3D geometry of the fight: fighter-local to world, head axes, and volume overlap tests.

Only arithmetic and square roots (correctly rounded under IEEE 754), so results are the
same on every machine. Vectors are plain tuples; this runs many times per tick.
"""

from __future__ import annotations

from math import sqrt

from game.sim.components import Transform, Vec3
from game.sim.fighters import ShieldShape, Volume


def to_world(t: Transform, local: Vec3) -> Vec3:
    """Fighter-local (x = its left, y = up, z = forward) to world coordinates."""
    lx, ly, lz = local
    fx, fz = t.facing_x, t.facing_z
    # left = up x forward = (fz, 0, -fx)
    return (t.x + lx * fz + lz * fx, t.y + ly, t.z - lx * fx + lz * fz)


def direction_to_world(t: Transform, local: Vec3) -> Vec3:
    lx, ly, lz = local
    fx, fz = t.facing_x, t.facing_z
    return (lx * fz + lz * fx, ly, -lx * fx + lz * fz)


def head_axes(t: Transform, lying: bool) -> tuple[Vec3, Vec3, Vec3]:
    """The head's X (sideways, to its left), Y (crown) and Z (face) axes in world space.

    Upright, they are the fighter's own axes. A fighter knocked down lies on its back,
    feet towards where it faced: the crown points backwards and the face up.
    """
    fx, fz = t.facing_x, t.facing_z
    left = (fz, 0.0, -fx)
    if lying:
        return left, (-fx, 0.0, -fz), (0.0, 1.0, 0.0)
    return left, (0.0, 1.0, 0.0), (fx, 0.0, fz)


def in_axes(axes: tuple[Vec3, Vec3, Vec3], d: Vec3) -> Vec3:
    """A world direction expressed in the given axes."""
    x, y, z = axes
    return (
        d[0] * x[0] + d[1] * x[1] + d[2] * x[2],
        d[0] * y[0] + d[1] * y[1] + d[2] * y[2],
        d[0] * z[0] + d[1] * z[1] + d[2] * z[2],
    )


def closest_on_segment(a: Vec3, b: Vec3, p: Vec3) -> Vec3:
    abx, aby, abz = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    denom = abx * abx + aby * aby + abz * abz
    if denom == 0.0:
        return a
    t = ((p[0] - a[0]) * abx + (p[1] - a[1]) * aby + (p[2] - a[2]) * abz) / denom
    t = 0.0 if t < 0.0 else 1.0 if t > 1.0 else t
    return (a[0] + abx * t, a[1] + aby * t, a[2] + abz * t)


def sphere_hits_volume(
    center: Vec3, radius: float, t: Transform, volume: Volume
) -> tuple[float, Vec3] | None:
    """(depth, contact point) if the sphere overlaps the fighter-local capsule placed by `t`."""
    a = to_world(t, volume.a)
    b = a if volume.a == volume.b else to_world(t, volume.b)
    q = closest_on_segment(a, b, center)
    dx, dy, dz = center[0] - q[0], center[1] - q[1], center[2] - q[2]
    reach = radius + volume.radius
    d2 = dx * dx + dy * dy + dz * dz
    if d2 > reach * reach:
        return None
    # Report the point on the capsule's surface facing the attack.
    d = sqrt(d2)
    if d == 0.0:
        return reach, q
    f = volume.radius / d
    return reach - d, (q[0] + dx * f, q[1] + dy * f, q[2] + dz * f)


def shield_center(t: Transform, shape: ShieldShape) -> Vec3:
    return to_world(t, (0.0, shape.center_height_m, shape.forward_m))


def sphere_hits_shield(
    center: Vec3, radius: float, t: Transform, shape: ShieldShape
) -> Vec3 | None:
    """Contact point if the sphere touches the shield's (thickened) upright disc."""
    gap2, hit = shield_gap(center, t, shape)
    return hit if gap2 <= radius * radius else None


def shield_gap(center: Vec3, t: Transform, shape: ShieldShape) -> tuple[float, Vec3]:
    """(squared distance, nearest point) from a point to the shield's thickened disc: the
    point is where a blow that reaches the body behind the shield is stopped."""
    c = shield_center(t, shape)
    nx, nz = t.facing_x, t.facing_z  # the disc faces where the fighter faces
    px, py, pz = center[0] - c[0], center[1] - c[1], center[2] - c[2]
    off = px * nx + pz * nz  # distance along the disc's normal
    ix, iy, iz = px - off * nx, py, pz - off * nz  # in the disc's plane
    d_in = sqrt(ix * ix + iy * iy + iz * iz)
    off_abs = abs(off) - shape.half_thickness_m
    off_abs = max(off_abs, 0.0)
    rim = d_in - shape.radius_m
    if rim <= 0.0:
        return off_abs * off_abs, (c[0] + ix, c[1] + iy, c[2] + iz)
    k = shape.radius_m / d_in
    return rim * rim + off_abs * off_abs, (c[0] + ix * k, c[1] + iy * k, c[2] + iz * k)


def floor_distance(ax: float, az: float, bx: float, bz: float) -> float:
    dx, dz = bx - ax, bz - az
    return sqrt(dx * dx + dz * dz)
