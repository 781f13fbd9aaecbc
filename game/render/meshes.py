"""Procedural meshes: the ring and its surroundings, the shield's curved disc, debug lines.

Vertex rows are float32: position, normal, colour (stage) or position, normal (shield).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from game.sim.constants import OUTSIDE_FLOOR_M
from game.sim.fighters import ShieldShape

FloatArray = npt.NDArray[np.float32]
Vec3 = tuple[float, float, float]

RING_TOP = (0.88, 0.8, 0.64)
RING_TOP_DARK = (0.8, 0.72, 0.56)
RING_SIDE = (0.55, 0.2, 0.22)
RING_TRIM = (0.95, 0.82, 0.3)
FLOOR = (0.36, 0.52, 0.34)
FLOOR_DARK = (0.32, 0.46, 0.3)
FLOOR_EXTENT_M = 24.0


def _quad(
    rows: list[list[float]], a: Vec3, b: Vec3, c: Vec3, d: Vec3, n: Vec3, color: Vec3
) -> None:
    for p in (a, b, c, a, c, d):
        rows.append([*p, *n, *color])


def stage_mesh(half: float) -> FloatArray:
    """The ring platform (tiled top, trim, four sides) and the wide tiled floor around it.

    Tiles are geometry with per-vertex colours, not a pattern computed per pixel: on a
    software rasteriser the floor covers most of the screen, and flat shading keeps it as
    cheap as the benchmark's baseline.
    """
    rows: list[list[float]] = []
    up = (0.0, 1.0, 0.0)
    tiles = 8
    size = 2.0 * half / tiles
    # Checkered tiles (no grout quad beneath: each ring pixel is drawn once), then the
    # trim band along the edge on top.
    for i in range(tiles):
        for k in range(tiles):
            x0, z0 = -half + i * size, -half + k * size
            x1, z1 = x0 + size, z0 + size
            color = RING_TOP if (i + k) % 2 else RING_TOP_DARK
            _quad(rows, (x0, 0.0, z0), (x0, 0.0, z1), (x1, 0.0, z1), (x1, 0.0, z0), up, color)
    band = 0.1
    for a, b, c, d in (
        ((-half, -half), (-half, half), (-half + band, half), (-half + band, -half)),
        ((half - band, -half), (half - band, half), (half, half), (half, -half)),
        ((-half, -half), (-half, -half + band), (half, -half + band), (half, -half)),
        ((-half, half - band), (-half, half), (half, half), (half, half - band)),
    ):
        _quad(
            rows,
            (a[0], 0.002, a[1]),
            (b[0], 0.002, b[1]),
            (c[0], 0.002, c[1]),
            (d[0], 0.002, d[1]),
            up,
            RING_TRIM,
        )
    h = OUTSIDE_FLOOR_M
    trim = 0.07
    for sign in (-1.0, 1.0):
        x = sign * half
        _quad(
            rows, (x, 0, -half), (x, 0, half), (x, h, half), (x, h, -half), (sign, 0, 0), RING_SIDE
        )
        xt = x + sign * 0.002
        _quad(
            rows,
            (xt, 0, -half),
            (xt, 0, half),
            (xt, -trim, half),
            (xt, -trim, -half),
            (sign, 0, 0),
            RING_TRIM,
        )
        z = sign * half
        _quad(
            rows, (-half, 0, z), (half, 0, z), (half, h, z), (-half, h, z), (0, 0, sign), RING_SIDE
        )
        zt = z + sign * 0.002
        _quad(
            rows,
            (-half, 0, zt),
            (half, 0, zt),
            (half, -trim, zt),
            (-half, -trim, zt),
            (0, 0, sign),
            RING_TRIM,
        )
    cells = 16
    cell = 2.0 * FLOOR_EXTENT_M / cells
    for i in range(cells):
        for k in range(cells):
            x0, z0 = -FLOOR_EXTENT_M + i * cell, -FLOOR_EXTENT_M + k * cell
            color = FLOOR if (i + k) % 2 else FLOOR_DARK
            _quad(
                rows,
                (x0, h, z0),
                (x0, h, z0 + cell),
                (x0 + cell, h, z0 + cell),
                (x0 + cell, h, z0),
                up,
                color,
            )
    return np.asarray(rows, dtype=np.float32)


def shadow_quads(spots: list[tuple[float, float, float, float]]) -> FloatArray:
    """Blob shadows lying on the ring: (x, z, radius, strength) -> rows of xyz, uv, alpha."""
    rows: list[list[float]] = []
    for x, z, r, strength in spots:
        corners = ((-1, -1), (1, -1), (1, 1), (-1, -1), (1, 1), (-1, 1))
        for u, v in corners:
            rows.append([x + u * r, 0.003, z + v * r, u, v, strength])
    return np.asarray(rows, dtype=np.float32).reshape(-1, 6)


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


def volume_lines(a: Vec3, b: Vec3, r: float, color: Vec3, rows: list[list[float]]) -> None:
    """A world-space capsule from a to b of radius r (a == b: a sphere) as three circles
    at each end and four side lines."""
    axes = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    for end in (a, b) if a != b else (a,):
        for i in range(3):
            circle_lines(end, r, axes[i], axes[(i + 1) % 3], color, rows)
    if a != b:
        for off in ((r, 0.0, 0.0), (-r, 0.0, 0.0), (0.0, 0.0, r), (0.0, 0.0, -r)):
            rows.append([a[0] + off[0], a[1] + off[1], a[2] + off[2], *color])
            rows.append([b[0] + off[0], b[1] + off[1], b[2] + off[2], *color])
