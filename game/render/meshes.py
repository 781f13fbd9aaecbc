"""Procedural meshes: the ring and its surroundings, the shield's curved disc, debug lines.

Vertex rows are float32: position, normal, colour (stage) or position, normal (shield).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from game.sim.constants import OUTSIDE_FLOOR_M
from game.sim.fighters import ShieldShape, Volume

FloatArray = npt.NDArray[np.float32]
Vec3 = tuple[float, float, float]

RING_TOP = (0.86, 0.78, 0.62)
RING_SIDE = (0.55, 0.2, 0.22)
RING_TRIM = (0.95, 0.82, 0.3)
FLOOR = (0.36, 0.5, 0.34)
FLOOR_EXTENT_M = 30.0


def _quad(
    rows: list[list[float]], a: Vec3, b: Vec3, c: Vec3, d: Vec3, n: Vec3, color: Vec3
) -> None:
    for p in (a, b, c, a, c, d):
        rows.append([*p, *n, *color])


def stage_mesh(half: float) -> FloatArray:
    """The ring platform (top, trim, four sides) and the wide floor around it."""
    rows: list[list[float]] = []
    h = OUTSIDE_FLOOR_M
    _quad(
        rows,
        (-half, 0, -half),
        (-half, 0, half),
        (half, 0, half),
        (half, 0, -half),
        (0, 1, 0),
        RING_TOP,
    )
    trim = 0.07
    for sign in (-1.0, 1.0):
        x = sign * half
        # Sides facing +-x and +-z, with a bright trim band along the top edge.
        _quad(
            rows, (x, 0, -half), (x, 0, half), (x, h, half), (x, h, -half), (sign, 0, 0), RING_SIDE
        )
        _quad(
            rows,
            (x + sign * 0.001, 0, -half),
            (x + sign * 0.001, 0, half),
            (x + sign * 0.001, -trim, half),
            (x + sign * 0.001, -trim, -half),
            (sign, 0, 0),
            RING_TRIM,
        )
        z = sign * half
        _quad(
            rows, (-half, 0, z), (half, 0, z), (half, h, z), (-half, h, z), (0, 0, sign), RING_SIDE
        )
        _quad(
            rows,
            (-half, 0, z + sign * 0.001),
            (half, 0, z + sign * 0.001),
            (half, -trim, z + sign * 0.001),
            (-half, -trim, z + sign * 0.001),
            (0, 0, sign),
            RING_TRIM,
        )
    e = FLOOR_EXTENT_M
    _quad(rows, (-e, h, -e), (-e, h, e), (e, h, e), (e, h, -e), (0, 1, 0), FLOOR)
    return np.asarray(rows, dtype=np.float32)


def shield_mesh(shape: ShieldShape, rings: int = 10, segments: int = 40) -> FloatArray:
    """A curved disc facing +z (the fighter's forward), convex side forward.

    Local to the shield's centre. The bulge is the shape's half-thickness, the same
    thickness the hit test gives the disc.
    """
    radius, bulge = shape.radius_m, shape.half_thickness_m

    def point(r: float, a: float) -> tuple[Vec3, Vec3]:
        x, y = r * math.cos(a), r * math.sin(a)
        z = bulge * (1.0 - (r / radius) ** 2)
        # Normal of z = b (1 - r^2/R^2): (2 b x / R^2, 2 b y / R^2, 1), normalised.
        nx, ny = 2.0 * bulge * x / radius**2, 2.0 * bulge * y / radius**2
        length = math.sqrt(nx * nx + ny * ny + 1.0)
        return (x, y, z), (nx / length, ny / length, 1.0 / length)

    rows: list[list[float]] = []
    for i in range(rings):
        r0, r1 = radius * i / rings, radius * (i + 1) / rings
        for k in range(segments):
            a0, a1 = 2 * math.pi * k / segments, 2 * math.pi * (k + 1) / segments
            quad = [point(r0, a0), point(r1, a0), point(r1, a1), point(r0, a1)]
            for idx in (0, 1, 2, 0, 2, 3):
                p, n = quad[idx]
                rows.append([*p, *n])
    return np.asarray(rows, dtype=np.float32)


def circle_lines(
    center: Vec3,
    radius: float,
    u: Vec3,
    v: Vec3,
    color: Vec3,
    rows: list[list[float]],
    segments: int = 24,
) -> None:
    for k in range(segments):
        for j in (k, k + 1):
            a = 2 * math.pi * j / segments
            c, s = math.cos(a) * radius, math.sin(a) * radius
            rows.append(
                [
                    center[0] + u[0] * c + v[0] * s,
                    center[1] + u[1] * c + v[1] * s,
                    center[2] + u[2] * c + v[2] * s,
                    *color,
                ]
            )


def volume_lines(volume: Volume, to_world: object, color: Vec3, rows: list[list[float]]) -> None:
    """A capsule (or sphere) as three circles at each end and four side lines."""
    assert callable(to_world)
    a, b = to_world(volume.a), to_world(volume.b)
    r = volume.radius
    axes = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    for end in (a, b) if a != b else (a,):
        for i in range(3):
            circle_lines(end, r, axes[i], axes[(i + 1) % 3], color, rows)
    if a != b:
        for off in ((r, 0.0, 0.0), (-r, 0.0, 0.0), (0.0, 0.0, r), (0.0, 0.0, -r)):
            rows.append([a[0] + off[0], a[1] + off[1], a[2] + off[2], *color])
            rows.append([b[0] + off[0], b[1] + off[1], b[2] + off[2], *color])
