"""Fighter models: glTF 2.0 binary files loaded with trimesh onto the shared skeleton.

A model must have one node per joint of `game.sim.skeleton.JOINTS`, each a child of the
joint the convention names, at the rest offset the fighter's `[skeleton]` gives (within
`REST_TOLERANCE_M`): the simulation hits what the renderer draws only if both agree.
Meshes may hang on a joint node or on any node below it (eyes under the head); they are
baked into that joint's axes, so each vertex belongs to exactly one joint.
"""

from __future__ import annotations

import functools
import logging
import stat
import struct
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
import trimesh

from game.render.gl import RenderError
from game.sim.fighters import FighterDef
from game.sim.skeleton import JOINT_INDEX, JOINTS, PARENT

REST_TOLERANCE_M = 0.002
FloatArray = npt.NDArray[np.float32]


@dataclass(frozen=True)
class FighterModel:
    """Indexed mesh: rows of position (joint-local), normal, colour (RGB), joint index."""

    vertices: FloatArray  # (n, 10) float32
    indices: npt.NDArray[np.uint32]  # (3 * triangles,)
    source: Path

    @property
    def triangle_count(self) -> int:
        return len(self.indices) // 3

    @functools.cached_property
    def head_points(self) -> FloatArray:
        """The head joint's vertices in its own axes, (n, 3): the head and everything on
        it (eyes, a cherry, an antenna, a hat), where its highest point is found."""
        rows = self.vertices[self.vertices[:, 9] == JOINT_INDEX["head"]][:, 0:3]
        if not len(rows):  # (a model with nothing on its head joint: a point there)
            return np.zeros((1, 3), dtype=np.float32)
        return np.unique(rows, axis=0)

    @functools.cached_property
    def head_extremes(self) -> FloatArray:
        """The few `head_points` that can be the head's farthest in some direction (its
        highest, leftmost or rightmost however the pose turns it): the farthest point
        along each of HEAD_DIRECTIONS, 512 spread over the sphere and the six axes.
        A head of thousands of points reduces to a hundred or two, so the P1 / P2
        markers can find them every frame; the farthest along a direction between two
        sampled ones is off by about a millimetre on a round head."""
        points = self.head_points
        return np.unique(points[np.argmax(points @ HEAD_DIRECTIONS.T, axis=0)], axis=0)


# A fighter's model is a few hundred KiB; a bigger file is refused before it is read.
MAX_MODEL_BYTES = 32 << 20
_GLB_HEADER = struct.Struct("<4sII")  # magic, version, total length


def _check_glb_header(path: Path) -> None:
    """A regular file, at most MAX_MODEL_BYTES, starting with a glTF 2 binary header
    whose length is the file's: checked before trimesh reads it (a broken header made it
    guess at text encodings and fail on a module it lacks)."""
    try:
        info = path.stat()
        if not stat.S_ISREG(info.st_mode):
            raise RenderError(f"{path}: not a regular file, not a model")
        if info.st_size > MAX_MODEL_BYTES:
            raise RenderError(f"{path}: larger than {MAX_MODEL_BYTES >> 20} MiB, not a model")
        with path.open("rb") as f:
            head = f.read(_GLB_HEADER.size)
    except OSError as exc:
        raise RenderError(f"{path}: cannot read: {exc.strerror}") from None
    if len(head) < _GLB_HEADER.size:
        raise RenderError(f"{path}: not a glTF binary file (shorter than its header)")
    magic, version, length = _GLB_HEADER.unpack(head)
    if magic != b"glTF" or version != 2:
        raise RenderError(f"{path}: not a glTF 2 binary file (bad header)")
    if length != info.st_size:
        raise RenderError(
            f"{path}: truncated or padded glTF binary ({info.st_size} bytes, header says {length})"
        )


def load_model(fighter: FighterDef) -> FighterModel:
    path = fighter.model_file
    if not path.exists():
        raise RenderError(f"{path}: model file not found (run scripts/build_fighters.py)")
    _check_glb_header(path)
    logging.getLogger("trimesh").setLevel(logging.ERROR)
    try:
        scene = trimesh.load_scene(path, file_type="glb")
    except Exception as exc:  # trimesh raises many kinds on a broken file
        raise RenderError(f"{path}: not a readable glTF binary file ({_first_line(exc)})") from None
    graph = scene.graph
    nodes = set(graph.nodes)
    parents = graph.transforms.parents
    for joint in JOINTS:
        if joint not in nodes:
            raise RenderError(f"{path}: node '{joint}' missing (see the skeleton convention)")
    for joint, parent in PARENT.items():
        if parents.get(joint) != parent:
            raise RenderError(
                f"{path}: node '{joint}' must be a child of '{parent}', "
                f"not of '{parents.get(joint)}'"
            )
    for joint in JOINTS[1:]:
        local, _ = graph.get(frame_to=joint, frame_from=PARENT[joint])
        offset = np.asarray(local)[:3, 3]
        expected = np.asarray(fighter.skeleton.offsets[joint])
        if np.abs(offset - expected).max() > REST_TOLERANCE_M:
            raise RenderError(
                f"{path}: node '{joint}': rest offset {offset.round(3).tolist()} disagrees "
                f"with {fighter.source.name} [skeleton] {expected.round(3).tolist()}"
            )

    chunks: list[FloatArray] = []
    index_chunks: list[npt.NDArray[np.uint32]] = []
    base = 0
    for node in graph.nodes_geometry:
        transform, geometry_name = graph.get(node)
        mesh = scene.geometry.get(geometry_name) if geometry_name else None
        if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
            continue
        owner = _owning_joint(node, parents)
        if owner is None:
            raise RenderError(f"{path}: mesh node '{node}' is not below any skeleton joint")
        # The mesh in its joint's axes: joint^-1 * node (both from the scene's root).
        joint_world, _ = graph.get(owner)
        local = np.linalg.inv(np.asarray(joint_world)) @ np.asarray(transform)
        rows = _vertex_rows(mesh, local, JOINT_INDEX[owner])
        chunks.append(rows)
        index_chunks.append(np.asarray(mesh.faces, dtype=np.uint32).reshape(-1) + base)
        base += len(rows)
    if not chunks:
        raise RenderError(f"{path}: no meshes")
    return FighterModel(
        np.concatenate(chunks).astype(np.float32), np.concatenate(index_chunks), path
    )


def _spread_directions(count: int) -> FloatArray:
    """`count` unit vectors spread evenly over the sphere (a Fibonacci lattice), and the
    six axes."""
    i = np.arange(count) + 0.5
    y = 1.0 - 2.0 * i / count
    turn = np.pi * (3.0 - np.sqrt(5.0)) * i
    ring = np.sqrt(1.0 - y * y)
    spread = np.stack([ring * np.cos(turn), y, ring * np.sin(turn)], axis=1)
    axes = np.concatenate([np.eye(3), -np.eye(3)])
    return np.concatenate([spread, axes]).astype(np.float32)


# The directions a head's extremes are taken along (a constant, made once).
HEAD_DIRECTIONS = _spread_directions(512)


def _owning_joint(node: str, parents: dict[str, str]) -> str | None:
    current: str | None = node
    while current is not None:
        if current in JOINT_INDEX:
            return current
        current = parents.get(current)
    return None


def _vertex_rows(mesh: trimesh.Trimesh, local: npt.NDArray[np.float64], joint: int) -> FloatArray:
    positions = np.asarray(mesh.vertices, dtype=np.float64)
    normals = np.asarray(mesh.vertex_normals, dtype=np.float64)
    rotation = local[:3, :3]
    positions = positions @ rotation.T + local[:3, 3]
    normals = normals @ np.linalg.inv(rotation)
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-9)
    colors = _colors(mesh)
    rows = np.empty((len(positions), 10), dtype=np.float32)
    rows[:, 0:3] = positions
    rows[:, 3:6] = normals
    rows[:, 6:9] = colors
    rows[:, 9] = joint
    return rows


def _colors(mesh: trimesh.Trimesh) -> npt.NDArray[np.float64]:
    visual = mesh.visual
    count = len(mesh.vertices)
    if isinstance(visual, trimesh.visual.ColorVisuals) and visual.kind == "vertex":
        rgba = np.asarray(visual.vertex_colors, dtype=np.float64)
        return rgba[:, :3] / 255.0
    material = getattr(visual, "material", None)
    base = getattr(material, "baseColorFactor", None)
    if base is not None:
        rgba = np.asarray(base, dtype=np.float64).reshape(-1)
        scale = 255.0 if rgba.max() > 1.0 else 1.0
        return np.tile(rgba[:3] / scale, (count, 1))
    return np.full((count, 3), 0.8)


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


def recolored(
    model: FighterModel, colors: Mapping[tuple[int, int, int], tuple[int, int, int]]
) -> FighterModel:
    """The model with each vertex colour in `colors` (0-255 RGB, as the model file holds
    them) replaced: a fighter's second colour scheme."""
    vertices = model.vertices.copy()
    rgb = np.rint(vertices[:, 6:9] * 255.0).astype(np.int32)
    for source, target in colors.items():
        hit = np.all(rgb == np.asarray(source, dtype=np.int32), axis=1)
        vertices[hit, 6:9] = np.asarray(target, dtype=np.float32) / 255.0
    return FighterModel(vertices, model.indices, model.source)
