"""The glTF fighter models, the shaders and the GL context: what loads, and what a broken
one says.

Every unusable model, shader or context must raise `RenderError` with one line naming the
file (and the node, where one is to blame). Broken models are built with the very code
that builds the shipped ones (scripts/build_fighters.py), changed in exactly one place, so
each failure is due to that one change. The shipped models must also agree with the
simulation: the head is drawn on the joint the head hurt sphere sits on, and the fist on
the joint the punch hitboxes sit on.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import logging
import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType
from typing import Any

import moderngl
import numpy as np
import numpy.typing as npt
import pytest
import trimesh

from game import cli
from game.paths import FIGHTERS_DIR, ROOT
from game.render import gl
from game.render.gl import RenderError, create_offscreen_context, load_program
from game.render.model import FighterModel, load_model
from game.sim.fighters import FighterDef, Limb
from game.sim.skeleton import JOINT_INDEX, JOINTS, PARENT, Transform3

SHIPPED = sorted(p.stem for p in FIGHTERS_DIR.glob("*.toml"))
MAX_TRIANGLES = 12_000
NUDGE_M = 0.05


def _load_build_script() -> ModuleType:
    path = ROOT / "scripts" / "build_fighters.py"
    spec = importlib.util.spec_from_file_location("build_fighters", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("build_fighters", module)  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


BUILD = _load_build_script()


@pytest.fixture(autouse=True)
def _quiet_trimesh(caplog: pytest.LogCaptureFixture) -> Iterator[None]:
    """trimesh logs a traceback for its scipy-less normals fallback; it is not news here."""
    caplog.set_level(logging.ERROR, logger="trimesh")
    yield


@pytest.fixture(scope="module")
def models(shipped_roster: dict[str, FighterDef]) -> dict[str, FighterModel]:
    return {name: load_model(fighter) for name, fighter in shipped_roster.items()}


def build_glb(
    fighter: FighterDef,
    *,
    drop: str | None = None,
    reparent: tuple[str, str] | None = None,
    nudge: tuple[str, tuple[float, float, float]] | None = None,
    stray_mesh: bool = False,
) -> bytes:
    """The fighter's model as scripts/build_fighters.py builds it, changed in one place."""
    skeleton, look = fighter.skeleton, BUILD.LOOKS[fighter.id]
    scene = trimesh.Scene()
    for joint in JOINTS:
        if joint == drop:
            continue
        parent = "world" if joint == "root" else PARENT[joint]
        if reparent is not None and reparent[0] == joint:
            parent = reparent[1]
        offset = np.asarray(skeleton.offsets[joint], dtype=np.float64)
        if nudge is not None and nudge[0] == joint:
            offset = offset + np.asarray(nudge[1])
        matrix = trimesh.transformations.translation_matrix(offset)
        scene.graph.update(frame_from=parent, frame_to=joint, matrix=matrix)
        for part, mesh in BUILD.joint_parts(joint, skeleton, look).items():
            name = f"{joint}.{part}"
            scene.add_geometry(mesh, node_name=name, geom_name=name, parent_node_name=joint)
    if stray_mesh:
        # Hung on the scene's root, not on any joint.
        stray = BUILD.sphere(0.05, (0.0, 1.5, 0.0), (255, 0, 255))
        scene.add_geometry(stray, node_name="stray_ball", geom_name="stray_ball")
    data: bytes = scene.export(file_type="glb", include_normals=True)
    return data


def _with_model(fighter: FighterDef, path: Path) -> FighterDef:
    return dataclasses.replace(fighter, model_file=path)


def _error_of(fighter: FighterDef, path: Path) -> str:
    with pytest.raises(RenderError) as info:
        load_model(_with_model(fighter, path))
    message = str(info.value)
    assert message.strip(), "empty error message"
    assert "\n" not in message.strip(), f"not one line: {message!r}"
    assert str(path) in message, f"the file is not named: {message!r}"
    return message.replace(str(path), "<file>")  # test names in tmp_path must not match


# -- the shipped models ----------------------------------------------------------------


def test_every_shipped_fighter_has_a_model(shipped_roster: dict[str, FighterDef]) -> None:
    assert sorted(shipped_roster) == SHIPPED
    for fighter in shipped_roster.values():
        assert fighter.model_file.is_file(), fighter.model_file


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_model_loads(models: dict[str, FighterModel], name: str) -> None:
    model = models[name]
    vertices, indices = model.vertices, model.indices
    assert vertices.ndim == 2 and vertices.shape[1] == 10
    assert vertices.dtype == np.float32
    assert np.isfinite(vertices).all()
    joints = vertices[:, 9]
    assert np.array_equal(joints, np.round(joints)), "joint indices must be whole numbers"
    used = set(joints.astype(int).tolist())
    assert used <= set(range(len(JOINTS))), sorted(used - set(range(len(JOINTS))))
    assert len(JOINTS) == 16
    for joint in ("head", "fist_l", "fist_r", "foot_l", "foot_r", "torso"):
        assert JOINT_INDEX[joint] in used, f"{name}: nothing drawn on {joint}"
    assert len(indices) % 3 == 0
    assert 0 < model.triangle_count < MAX_TRIANGLES, model.triangle_count
    assert int(indices.max()) < len(vertices)
    normals = np.linalg.norm(vertices[:, 3:6], axis=1)
    assert np.allclose(normals, 1.0, atol=1e-3), "normals must be unit length"
    colors = vertices[:, 6:9]
    assert colors.min() >= 0.0 and colors.max() <= 1.0


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_model_is_built_from_the_current_skeleton(
    shipped_roster: dict[str, FighterDef],
    models: dict[str, FighterModel],
    name: str,
    tmp_path: Path,
) -> None:
    """Rebuilt from today's [skeleton], the model loads to the same vertices as shipped."""
    path = tmp_path / f"{name}.glb"
    path.write_bytes(build_glb(shipped_roster[name]))
    rebuilt = load_model(_with_model(shipped_roster[name], path))
    assert rebuilt.triangle_count == models[name].triangle_count
    assert np.allclose(rebuilt.vertices, models[name].vertices, atol=1e-5), (
        f"{name}.glb is stale: run scripts/build_fighters.py"
    )


def _joint_local(transform: Transform3, point: tuple[float, float, float]) -> npt.NDArray[Any]:
    """A fighter-local point in a posed joint's own axes (rotation is orthonormal)."""
    rotation = np.asarray(transform.rotation, dtype=np.float64).reshape(3, 3)
    return rotation.T @ (np.asarray(point) - np.asarray(transform.translation))


def _centroid(model: FighterModel, joint: str) -> npt.NDArray[Any]:
    rows = model.vertices[model.vertices[:, 9] == JOINT_INDEX[joint]]
    assert len(rows), f"no vertices on {joint}"
    return rows[:, :3].astype(np.float64).mean(axis=0)


@pytest.mark.parametrize("name", SHIPPED)
def test_head_is_drawn_where_the_head_hurt_sphere_is(
    shipped_roster: dict[str, FighterDef], models: dict[str, FighterModel], name: str
) -> None:
    fighter = shipped_roster[name]
    head_sphere = next(v for v in fighter.hurt["stand"] if v.part == "head")
    assert head_sphere.a == head_sphere.b, "the head hurt volume is a sphere"
    assert head_sphere.radius == pytest.approx(fighter.skeleton.head_radius_m)
    joints = fighter.joints("idle", 0.0)
    # Where the simulation's head sphere sits, in the head joint's axes (the origin).
    sphere_local = _joint_local(joints["head"], head_sphere.a)
    assert np.abs(sphere_local).max() < 1e-6, sphere_local
    centroid = _centroid(models[name], "head")
    assert abs(centroid[0] - sphere_local[0]) < 0.03, centroid
    assert abs(centroid[1] - sphere_local[1]) < fighter.skeleton.head_radius_m, centroid


@pytest.mark.parametrize("name", SHIPPED)
def test_fist_is_drawn_where_the_punch_hitboxes_are(
    shipped_roster: dict[str, FighterDef], models: dict[str, FighterModel], name: str
) -> None:
    fighter = shipped_roster[name]
    punches = [m.attack for m in fighter.attacks if m.attack.limb is Limb.PUNCH]
    boxes = [b for m in punches for b in m.hitboxes if b.joint == "fist_r"]
    assert boxes, f"{name}: no punch hitbox on fist_r"
    centroid = _centroid(models[name], "fist_r")
    for box in boxes:
        distance = float(np.linalg.norm(centroid - np.asarray(box.offset)))
        assert distance < 0.01, f"{name}: fist mesh {distance * 100:.1f} cm from the hitbox"


# -- broken model files ------------------------------------------------------------------


def test_missing_model_file(shipped_roster: dict[str, FighterDef], tmp_path: Path) -> None:
    message = _error_of(shipped_roster["kiko"], tmp_path / "x.glb")
    assert "not found" in message


@pytest.mark.parametrize(
    "content",
    [
        pytest.param(np.random.default_rng(0).bytes(4096), id="random-bytes"),
        pytest.param(b"# not a model\nname = 'kiko'\n" * 20, id="text-file"),
        pytest.param(b"", id="empty"),
    ],
)
def test_file_that_is_not_gltf(
    shipped_roster: dict[str, FighterDef], tmp_path: Path, content: bytes
) -> None:
    path = tmp_path / "x.glb"
    path.write_bytes(content)
    message = _error_of(shipped_roster["kiko"], path)
    assert "glTF" in message


def test_truncated_glb(shipped_roster: dict[str, FighterDef], tmp_path: Path) -> None:
    data = (FIGHTERS_DIR / "kiko.glb").read_bytes()
    path = tmp_path / "x.glb"
    path.write_bytes(data[: len(data) // 2])
    message = _error_of(shipped_roster["kiko"], path)
    assert "glTF" in message


@pytest.mark.parametrize(
    "change",
    [
        pytest.param(lambda d: b"glTX" + d[4:], id="bad-magic"),
        pytest.param(lambda d: d[:4] + (1).to_bytes(4, "little") + d[8:], id="version-1"),
        pytest.param(lambda d: d[:12] + b"\xff" * 40 + d[52:], id="bad-json-chunk"),
        pytest.param(lambda d: d + b"\0" * 16, id="padded"),
        pytest.param(lambda d: d[:11], id="short-header"),
    ],
)
def test_a_broken_glb_header_or_chunk_is_one_line(
    shipped_roster: dict[str, FighterDef], tmp_path: Path, change: Any
) -> None:
    """Checked before trimesh reads it: never "No module named 'charset_normalizer'"."""
    path = tmp_path / "x.glb"
    path.write_bytes(change((FIGHTERS_DIR / "kiko.glb").read_bytes()))
    message = _error_of(shipped_roster["kiko"], path)
    assert "glTF" in message and "module" not in message, message


def test_rebuilt_model_loads(shipped_roster: dict[str, FighterDef], tmp_path: Path) -> None:
    """The control for the broken models below: unchanged, the rebuild loads."""
    path = tmp_path / "x.glb"
    path.write_bytes(build_glb(shipped_roster["kiko"]))
    assert load_model(_with_model(shipped_roster["kiko"], path)).triangle_count > 0


@pytest.mark.parametrize("joint", ["fist_l", "head", "foot_r"])
def test_model_missing_a_joint_node(
    shipped_roster: dict[str, FighterDef], tmp_path: Path, joint: str
) -> None:
    path = tmp_path / "x.glb"
    path.write_bytes(build_glb(shipped_roster["kiko"], drop=joint))
    message = _error_of(shipped_roster["kiko"], path)
    assert f"'{joint}'" in message and "missing" in message


def test_joint_under_the_wrong_parent(
    shipped_roster: dict[str, FighterDef], tmp_path: Path
) -> None:
    path = tmp_path / "x.glb"
    path.write_bytes(build_glb(shipped_roster["kiko"], reparent=("head", "hips")))
    message = _error_of(shipped_roster["kiko"], path)
    assert "'head'" in message and "'torso'" in message and "'hips'" in message


@pytest.mark.parametrize(
    "nudge",
    [("lower_arm_r", (NUDGE_M, 0.0, 0.0)), ("head", (0.0, NUDGE_M, 0.0))],
    ids=["lower_arm_r-x", "head-y"],
)
def test_rest_offset_disagrees_with_the_skeleton(
    shipped_roster: dict[str, FighterDef],
    tmp_path: Path,
    nudge: tuple[str, tuple[float, float, float]],
) -> None:
    fighter = shipped_roster["kiko"]
    path = tmp_path / "x.glb"
    path.write_bytes(build_glb(fighter, nudge=nudge))
    message = _error_of(fighter, path)
    assert f"node '{nudge[0]}'" in message
    assert fighter.source.name in message and "[skeleton]" in message


def test_mesh_under_no_joint(shipped_roster: dict[str, FighterDef], tmp_path: Path) -> None:
    path = tmp_path / "x.glb"
    path.write_bytes(build_glb(shipped_roster["kiko"], stray_mesh=True))
    message = _error_of(shipped_roster["kiko"], path)
    assert "'stray_ball'" in message


# -- no EGL, broken shaders --------------------------------------------------------------


def _no_display(*args: object, **kwargs: object) -> moderngl.Context:
    raise Exception("cannot open display")


def test_missing_egl_is_one_render_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(moderngl, "create_context", _no_display)
    with pytest.raises(RenderError) as info:
        create_offscreen_context()
    message = str(info.value)
    assert "\n" not in message
    assert "EGL" in message and "cannot open display" in message


def test_render_without_egl_is_one_error_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    monkeypatch.setattr(moderngl, "create_context", _no_display)
    out = tmp_path / "x.png"
    code = cli.main(["render", "--scene", "idle", "--out", str(out)])
    captured = capsys.readouterr()
    assert code == 2
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("chibi-shock: error:"), lines[0]
    assert "EGL" in lines[0]
    assert "Traceback" not in captured.err + captured.out
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_shader_that_does_not_compile(
    gl_context: Any, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    broken = tmp_path / "fighter.glsl"
    broken.write_text(
        "#if defined VERTEX_SHADER\nvoid main() { gl_Position = nonsense; }\n#endif\n"
        "#if defined FRAGMENT_SHADER\nout vec4 color;\nvoid main() { color = 1 +; }\n#endif\n",
        encoding="utf-8",
    )
    monkeypatch.setattr(gl, "SHADERS_DIR", tmp_path)
    with pytest.raises(RenderError) as info:
        load_program(gl_context, "fighter")
    message = str(info.value)
    assert "\n" not in message, message
    assert str(broken) in message
    assert "compile" in message.replace(str(broken), "")


def test_shader_file_that_is_missing(
    gl_context: Any, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setattr(gl, "SHADERS_DIR", tmp_path)
    with pytest.raises(RenderError) as info:
        load_program(gl_context, "fighter")
    message = str(info.value)
    assert "\n" not in message
    assert str(tmp_path / "fighter.glsl") in message


def test_shipped_shader_compiles(gl_context: Any) -> None:
    """The control for the shader tests: the real file compiles on the same context."""
    program = load_program(gl_context, "fighter")
    program.release()
