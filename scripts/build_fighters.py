"""Build the shipped fighters' glTF models (assets/fighters/NAME.glb) with trimesh.

Run `.venv/bin/python scripts/build_fighters.py` after changing a fighter's `[skeleton]`
or its look below; the .glb files are committed, the game only loads them.

Each model is a node hierarchy named by the skeleton convention (game/sim/skeleton.py,
README "Skeleton convention"): one node per joint at its rest offset from its parent, with
that part's mesh in the joint's own axes (arms and legs hang down, the fighter faces +Z,
+X is its left). Decorations (eyes, hair, antenna) are child nodes of the head, so the
shock scale squashes them with it. Colours are vertex colours; normals are included.
"""

from __future__ import annotations

import logging
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from game.paths import FIGHTERS_DIR  # noqa: E402
from game.sim.fighters import load_fighter  # noqa: E402
from game.sim.skeleton import JOINTS, PARENT, Skeleton  # noqa: E402

Color = tuple[int, int, int]


@dataclass(frozen=True)
class Look:
    skin: Color
    outfit: Color
    trim: Color
    hair: Color
    eyes: Color
    # "round" (ears), "hair" (a bun and a headband), "robot", "pudding" (a caramel cap and
    # a cherry) or "rock" (a lumpy stone with a moss cap and a brow)
    head_style: str


LOOKS = {
    "bonbon": Look(
        (255, 196, 160), (236, 96, 48), (255, 220, 64), (250, 140, 60), (40, 24, 24), "round"
    ),
    "kiko": Look(
        (255, 214, 186), (52, 92, 196), (236, 236, 240), (44, 30, 36), (30, 30, 60), "hair"
    ),
    "tetsu": Look(
        (176, 186, 198), (96, 108, 124), (230, 190, 40), (120, 130, 146), (40, 230, 255), "robot"
    ),
    "purin": Look(
        (252, 222, 120), (255, 244, 214), (236, 120, 150), (150, 78, 30), (60, 30, 20), "pudding"
    ),
    "gan": Look(
        (150, 146, 136), (104, 96, 88), (92, 140, 66), (82, 128, 58), (255, 150, 40), "rock"
    ),
}


def colored(mesh: trimesh.Trimesh, color: Color) -> trimesh.Trimesh:
    mesh.visual.vertex_colors = np.tile([*color, 255], (len(mesh.vertices), 1)).astype(np.uint8)
    return mesh


def sphere(
    radius: float,
    center: tuple[float, float, float],
    color: Color,
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0),
    detail: int = 2,
) -> trimesh.Trimesh:
    mesh = trimesh.creation.icosphere(subdivisions=detail, radius=radius)
    mesh.apply_scale(scale)
    mesh.apply_translation(center)
    return colored(mesh, color)


def limb(length: float, radius: float, color: Color) -> trimesh.Trimesh:
    """A capsule from the joint (origin) straight down to (0, -length, 0)."""
    mesh = trimesh.creation.capsule(height=length, radius=radius, count=[10, 6])
    # trimesh's capsule is centred on the origin along Z; turn it to hang along -Y.
    mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]))
    mesh.apply_translation((0.0, -length / 2.0, 0.0))
    return colored(mesh, color)


def box(
    extents: tuple[float, float, float], center: tuple[float, float, float], color: Color
) -> trimesh.Trimesh:
    mesh = trimesh.creation.box(extents=extents)
    mesh.apply_translation(center)
    return colored(mesh, color)


def rock(radius: float, color: Color, seed: int) -> trimesh.Trimesh:
    """A lumpy stone: a coarse sphere with each vertex pushed in or out a little (a
    fixed seed, so the model builds the same every time)."""
    mesh = trimesh.creation.icosphere(subdivisions=2, radius=radius)
    rng = np.random.default_rng(seed)
    bumps = 1.0 + rng.uniform(-0.07, 0.07, size=(len(mesh.vertices), 1))
    mesh.vertices = mesh.vertices * bumps
    # Faceted, like cut stone: no shared vertices, so each face keeps its own normal.
    mesh.unmerge_vertices()
    return colored(mesh, color)


def head_parts(s: Skeleton, look: Look) -> dict[str, trimesh.Trimesh]:
    """The head and its decorations, all in the head joint's axes (origin = head centre)."""
    r = s.head_radius_m
    parts: dict[str, trimesh.Trimesh] = {}
    if look.head_style == "robot":
        head = trimesh.creation.box(extents=(1.8 * r, 1.7 * r, 1.7 * r))
        parts["head_mesh"] = colored(head, look.skin)
        parts["visor"] = box((1.5 * r, 0.42 * r, 0.1 * r), (0.0, 0.1 * r, 0.86 * r), (20, 24, 32))
        eye_z = 0.92 * r
        parts["antenna"] = box((0.08 * r, 0.5 * r, 0.08 * r), (0.0, 1.05 * r, 0.0), look.trim)
        parts["antenna_ball"] = sphere(0.14 * r, (0.0, 1.35 * r, 0.0), (240, 60, 60), detail=2)
        parts["ear_l"] = box((0.2 * r, 0.5 * r, 0.5 * r), (0.95 * r, 0.0, 0.0), look.trim)
        parts["ear_r"] = box((0.2 * r, 0.5 * r, 0.5 * r), (-0.95 * r, 0.0, 0.0), look.trim)
    elif look.head_style == "rock":
        parts["head_mesh"] = rock(r, look.skin, seed=3)
        eye_z = 0.9 * r
        parts["moss"] = sphere(
            r * 0.9, (0.0, 0.5 * r, -0.05 * r), look.hair, scale=(1.0, 0.45, 1.0), detail=1
        )
        parts["brow"] = box(
            (1.3 * r, 0.22 * r, 0.3 * r), (0.0, 0.32 * r, 0.78 * r), (112, 108, 100)
        )
        parts["crack"] = box(
            (0.06 * r, 0.5 * r, 0.08 * r), (-0.55 * r, -0.1 * r, 0.8 * r), (70, 66, 60)
        )
    else:
        parts["head_mesh"] = sphere(r, (0.0, 0.0, 0.0), look.skin, detail=3)
        eye_z = 0.9 * r
        if look.head_style == "pudding":
            # The caramel cap poured over the top, dripping down the sides, and a cherry.
            parts["caramel"] = sphere(
                r * 1.04, (0.0, 0.56 * r, 0.0), look.hair, scale=(1.0, 0.5, 1.0), detail=3
            )
            for i, angle in enumerate((0.6, 1.9, 3.3, 4.5, 5.6)):
                x, z = 0.86 * r * np.sin(angle), 0.86 * r * np.cos(angle)
                if z > 0.6 * r:
                    continue  # no drip over the face
                parts[f"drip_{i}"] = sphere(
                    0.2 * r, (x, 0.3 * r, z), look.hair, scale=(1.0, 1.6, 1.0), detail=1
                )
            parts["cream"] = sphere(
                0.32 * r, (0.0, 1.05 * r, 0.0), (255, 252, 244), scale=(1.0, 0.7, 1.0)
            )
            parts["cherry"] = sphere(0.2 * r, (0.0, 1.35 * r, 0.0), (220, 30, 50))
            parts["stem"] = box(
                (0.04 * r, 0.3 * r, 0.04 * r), (0.04 * r, 1.6 * r, 0.0), (60, 120, 40)
            )
        elif look.head_style == "round":
            parts["hair"] = sphere(
                r * 1.03, (0.0, 0.18 * r, -0.1 * r), look.hair, scale=(1.0, 0.8, 0.95), detail=2
            )
            parts["ear_l"] = sphere(0.32 * r, (0.72 * r, 0.72 * r, -0.05 * r), look.hair)
            parts["ear_r"] = sphere(0.32 * r, (-0.72 * r, 0.72 * r, -0.05 * r), look.hair)
            parts["cheek_l"] = sphere(
                0.13 * r,
                (0.5 * r, -0.25 * r, 0.8 * r),
                (255, 140, 140),
                scale=(1.0, 0.6, 0.5),
                detail=1,
            )
            parts["cheek_r"] = sphere(
                0.13 * r,
                (-0.5 * r, -0.25 * r, 0.8 * r),
                (255, 140, 140),
                scale=(1.0, 0.6, 0.5),
                detail=1,
            )
        else:
            parts["hair"] = sphere(
                r * 1.05, (0.0, 0.14 * r, -0.16 * r), look.hair, scale=(1.0, 0.9, 0.95), detail=2
            )
            parts["bun"] = sphere(0.36 * r, (0.0, 0.55 * r, -0.85 * r), look.hair)
            parts["headband"] = sphere(
                r * 1.07, (0.0, 0.42 * r, 0.0), (220, 40, 48), scale=(1.0, 0.16, 1.0)
            )
    for side, x in (("l", 0.36 * r), ("r", -0.36 * r)):
        parts[f"eye_{side}"] = sphere(
            0.17 * r, (x, 0.0, eye_z), look.eyes, scale=(0.8, 1.15, 0.5), detail=1
        )
        parts[f"eye_shine_{side}"] = sphere(
            0.06 * r, (x + 0.04 * r, 0.07 * r, eye_z + 0.07 * r), (255, 255, 255), detail=1
        )
    parts["mouth"] = sphere(
        0.12 * r, (0.0, -0.42 * r, 0.88 * r), (150, 50, 60), scale=(1.0, 0.45, 0.5), detail=1
    )
    return parts


def joint_parts(name: str, s: Skeleton, look: Look) -> dict[str, trimesh.Trimesh]:
    """The meshes hung on one joint, in its own axes."""
    upper = -s.offsets["lower_arm_l"][1]
    lower = -s.offsets["fist_l"][1]
    thigh = -s.offsets["shin_l"][1]
    shin = -s.offsets["foot_l"][1]
    if name == "hips":
        half = s.offsets["thigh_l"][0]
        return {
            "pelvis": sphere(
                s.torso_radius_m * 1.02,
                (0.0, 0.0, 0.0),
                look.outfit,
                scale=((half + s.leg_radius_m) / s.torso_radius_m, 0.7, 0.9),
            )
        }
    if name == "torso":
        # The same capsule the simulation hurts: waist to chest.
        r = s.torso_radius_m
        body = limb(s.torso_length_m - r, r, look.outfit)
        body.apply_translation((0.0, s.torso_length_m - r * 0.5, 0.0))
        belt = sphere(
            s.torso_radius_m * 1.06,
            (0.0, s.torso_radius_m * 0.35, 0.0),
            look.trim,
            scale=(1.0, 0.22, 1.0),
        )
        return {"body": body, "belt": belt}
    if name == "head":
        return head_parts(s, look)
    stone = look.head_style == "rock"
    if name.startswith("upper_arm"):
        parts = {"sleeve": limb(upper, s.arm_radius_m * 1.1, look.outfit)}
        if stone:  # a boulder on each shoulder
            parts["boulder"] = rock(s.arm_radius_m * 1.9, look.skin, seed=len(name))
        return parts
    if name.startswith("lower_arm"):
        return {"forearm": limb(lower, s.arm_radius_m, look.skin)}
    if name.startswith("fist"):
        if stone:
            return {"fist_mesh": rock(s.fist_radius_m, look.skin, seed=len(name) + 7)}
        return {"fist_mesh": sphere(s.fist_radius_m, (0.0, 0.0, 0.0), look.trim, detail=2)}
    if name.startswith("thigh"):
        return {"leg": limb(thigh, s.leg_radius_m * 1.1, look.outfit)}
    if name.startswith("shin"):
        return {"shin_mesh": limb(shin, s.leg_radius_m, look.skin)}
    if name.startswith("foot"):
        h = s.ankle_height_m
        return {
            "shoe": box(
                (s.leg_radius_m * 2.2, h * 1.6, s.foot_length_m),
                (0.0, -h * 0.3, s.foot_length_m * 0.3),
                look.trim,
            )
        }
    return {}


def build(fighter_id: str) -> Path:
    fighter = load_fighter(FIGHTERS_DIR / f"{fighter_id}.toml")
    look = LOOKS[fighter_id]
    s = fighter.skeleton
    scene = trimesh.Scene()
    for joint in JOINTS:
        parent = "world" if joint == "root" else PARENT[joint]
        matrix = trimesh.transformations.translation_matrix(s.offsets[joint])
        scene.graph.update(frame_from=parent, frame_to=joint, matrix=matrix)
        for part, mesh in joint_parts(joint, s, look).items():
            mesh_name = f"{joint}.{part}"
            scene.add_geometry(
                mesh, node_name=mesh_name, geom_name=mesh_name, parent_node_name=joint
            )
    out = fighter.model_file
    tmp = out.with_suffix(".glb.tmp")
    tmp.write_bytes(scene.export(file_type="glb", include_normals=True))
    tmp.replace(out)
    return out


def main() -> None:
    # trimesh logs a fallback for normals when scipy is absent; the result is the same.
    logging.getLogger("trimesh").setLevel(logging.ERROR)
    for fighter_id in LOOKS:
        path = build(fighter_id)
        print(f"wrote {path.relative_to(ROOT)} ({path.stat().st_size // 1024} KiB)")


if __name__ == "__main__":
    main()
