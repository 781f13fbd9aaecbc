"""The frame: sky, stage and shadows, both fighters on their skeletons, the mesh shields,
impact effects, debug volumes and the text overlay, in that order.

`Renderer.draw` reads a `GameState` (and presentation state) and writes pixels, nothing
else. The head joint's matrix carries the shock scale S' in the head's own axes about its
centre (patent step 203); a blocked blow's head shake is a small turn of the same joint.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import cast

import moderngl
import numpy as np
from pyglm import glm

from game.render import meshes
from game.render.gl import Uniforms, load_program
from game.render.hud import draw_hud, hud_key
from game.render.model import FighterModel, FloatArray, load_model
from game.render.overlay import OverlayRenderer
from game.render.presentation import CameraRig, Presentation, camera_target
from game.sim import actions, geometry, shock
from game.sim.components import Action, Freeze, Health, Motion, Shield, Shock, Transform
from game.sim.fighters import FighterDef, Volume, shield_stance
from game.sim.kinds import RULES, ActionKind
from game.sim.skeleton import JOINT_INDEX, JOINTS, Transform3
from game.sim.state import GameState

FOV_DEG = 38.0
LIGHT_DIR = glm.normalize(glm.vec3(-0.45, 0.85, 0.55))
FOG_COLOR = (0.72, 0.8, 0.92)
SKY_TOP = (0.25, 0.45, 0.85)
SHIELD_COLOR = (0.35, 0.8, 1.0)
SHIELD_COVERAGE = 0.5
SHIELD_PRIORITY_M = 0.6
HEAD_SHAKE_DEG = 9.0
MAX_JOINTS = 16
POSE_CACHE_LIMIT = 20_000


@dataclass(frozen=True)
class DrawOptions:
    """Switches for tests and debugging."""

    shock_scale: bool = True  # fold S' into the head (off: heads never squash)
    shields: bool = True
    debug_volumes: bool = False
    overlay: bool = True


DEFAULT_OPTIONS = DrawOptions()


class Renderer:
    def __init__(self, ctx: moderngl.Context, roster: Mapping[str, FighterDef]) -> None:
        self.ctx = ctx
        self.roster = roster
        self.fighter_program = load_program(ctx, "fighter")
        self.stage_program = load_program(ctx, "stage")
        self.shield_program = load_program(ctx, "shield")
        self.sky_program = load_program(ctx, "sky")
        self.effect_program = load_program(ctx, "effect")
        self.debug_program = load_program(ctx, "flat")
        self.fighter_uniforms = Uniforms(self.fighter_program, "shaders/fighter.glsl")
        self.stage_uniforms = Uniforms(self.stage_program, "shaders/stage.glsl")
        self.shield_uniforms = Uniforms(self.shield_program, "shaders/shield.glsl")
        self.sky_uniforms = Uniforms(self.sky_program, "shaders/sky.glsl")
        self.effect_uniforms = Uniforms(self.effect_program, "shaders/effect.glsl")
        self.debug_uniforms = Uniforms(self.debug_program, "shaders/flat.glsl")
        self.overlay = OverlayRenderer(ctx)
        self._models: dict[str, tuple[moderngl.VertexArray, FighterModel]] = {}
        self._pose_cache: dict[tuple[str, str, float], FloatArray] = {}
        self._shields: dict[tuple[str, str], tuple[moderngl.VertexArray, int]] = {}
        self._stage: tuple[moderngl.VertexArray, float] | None = None
        # Horizontal bands, so the gradient's bend is carried by the vertices.
        bands = np.linspace(-1.0, 1.0, 25)
        strip = [
            (x, y)
            for y0, y1 in itertools.pairwise(bands)
            for x, y in ((-1, y0), (1, y0), (1, y1), (-1, y0), (1, y1), (-1, y1))
        ]
        sky = ctx.buffer(np.asarray(strip, dtype="f4").tobytes())
        self.sky_vao = ctx.vertex_array(self.sky_program, [(sky, "2f", "in_position")])
        corners = np.array([-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1], dtype="f4")
        self.corner_buffer = ctx.buffer(corners)
        self.particle_buffer = ctx.buffer(reserve=4 * 10 * 512, dynamic=True)
        self.effect_vao = ctx.vertex_array(
            self.effect_program,
            [
                (self.corner_buffer, "2f", "in_corner"),
                (
                    self.particle_buffer,
                    "3f 1f 1f 4f 1f/i",
                    "in_center",
                    "in_size",
                    "in_spin",
                    "in_color",
                    "in_kind",
                ),
            ],
        )
        self.shadow_program = load_program(ctx, "shadow")
        self.shadow_uniforms = Uniforms(self.shadow_program, "shaders/shadow.glsl")
        self.shadow_buffer = ctx.buffer(reserve=4 * 6 * 6 * 2, dynamic=True)
        self.shadow_vao = ctx.vertex_array(
            self.shadow_program,
            [(self.shadow_buffer, "3f 2f 1f", "in_position", "in_uv", "in_strength")],
        )
        self.debug_buffer = ctx.buffer(reserve=4 * 6 * 20000, dynamic=True)
        self.debug_vao = ctx.vertex_array(
            self.debug_program, [(self.debug_buffer, "3f 3f", "in_position", "in_color")]
        )

    # -- resources ---------------------------------------------------------------------

    def model(self, fighter: FighterDef) -> tuple[moderngl.VertexArray, FighterModel]:
        cached = self._models.get(fighter.id)
        if cached is None:
            model = load_model(fighter)
            vbo = self.ctx.buffer(model.vertices.tobytes())
            ibo = self.ctx.buffer(model.indices.tobytes())
            vao = self.ctx.vertex_array(
                self.fighter_program,
                [(vbo, "3f 3f 3f 1f", "in_position", "in_normal", "in_color", "in_joint")],
                index_buffer=ibo,
                index_element_size=4,
            )
            cached = (vao, model)
            self._models[fighter.id] = cached
        return cached

    def world_triangles(self, state: GameState) -> FloatArray:
        """The frame's 3D triangles (stage, posed fighters, raised shields) in world space:
        rows of position and colour. The render benchmark's baseline draws exactly these."""
        parts = [meshes.stage_mesh(state.config.ring_half_size_m)[:, [0, 1, 2, 6, 7, 8]]]
        for entity in state.fighters:
            _, model = self.model(state.fighter_def(entity))
            joints, scales = self.joint_matrices(state, entity, 1.0, DEFAULT_OPTIONS)
            place = np.array(self._place(state, entity, None, 1.0).to_list(), dtype="f4")
            rows = model.vertices[model.indices]
            index = rows[:, 9].astype(int)
            local = rows[:, 0:3] * scales[index]
            # Stored column-major: joints[i] is the transpose of the joint matrix.
            posed = np.einsum("nij,ni->nj", joints[index][:, :3, :3], local)
            posed += joints[index][:, 3, :3]
            world = posed @ place[:3, :3] + place[3, :3]
            parts.append(np.concatenate([world, rows[:, 6:9]], axis=1))
            shield = state.world.component(entity, Shield)
            if shield.up:
                shape = state.fighter_def(entity).shield_shape(shield.crouching)
                disc = meshes.shield_mesh(shape)[:, 0:3] + (
                    0.0,
                    shape.center_height_m,
                    shape.forward_m,
                )
                world = disc @ place[:3, :3] + place[3, :3]
                parts.append(np.concatenate([world, np.full_like(world, 0.6)], axis=1))
        return np.ascontiguousarray(np.concatenate(parts).astype("f4"))

    def _stage_vao(self, state: GameState) -> tuple[moderngl.VertexArray, float]:
        half = state.config.ring_half_size_m
        if self._stage is None or self._stage[1] != half:
            data = meshes.stage_mesh(half)
            vbo = self.ctx.buffer(data.tobytes())
            vao = self.ctx.vertex_array(
                self.stage_program, [(vbo, "3f 3f 3f", "in_position", "in_normal", "in_color")]
            )
            self._stage = (vao, half)
        return self._stage

    def _shield_vao(self, fighter: FighterDef, stance: str) -> tuple[moderngl.VertexArray, int]:
        key = (fighter.id, stance)
        cached = self._shields.get(key)
        if cached is None:
            data = meshes.shield_mesh(fighter.shields[stance])
            vbo = self.ctx.buffer(data.tobytes())
            vao = self.ctx.vertex_array(
                self.shield_program, [(vbo, "3f 3f", "in_position", "in_normal")]
            )
            cached = (vao, len(data))
            self._shields[key] = cached
        return cached

    # -- the frame -----------------------------------------------------------------------

    def draw(
        self,
        state: GameState,
        size: tuple[int, int],
        presentation: Presentation | None = None,
        options: DrawOptions = DEFAULT_OPTIONS,
        alpha: float = 1.0,
        origin: tuple[int, int] = (0, 0),
    ) -> None:
        """Draw one frame into the bound framebuffer, in the viewport at `origin` of `size`.

        `alpha` in [0, 1] draws between the previous tick (0) and this one (1).
        """
        ctx = self.ctx
        width, height = size
        ctx.viewport = (origin[0], origin[1], width, height)
        ctx.clear(*FOG_COLOR, 1.0, depth=1.0, viewport=ctx.viewport)
        rig = presentation.camera if presentation and presentation.camera else None
        rig = rig or camera_target(state)
        shake = presentation.shake_offset() if presentation else (0.0, 0.0, 0.0)
        eye = glm.vec3(*rig.eye) + glm.vec3(*shake)
        target = glm.vec3(*rig.target) + glm.vec3(*shake) * 0.5
        view = glm.lookAt(eye, target, glm.vec3(0.0, 1.0, 0.0))
        proj = glm.perspective(glm.radians(FOV_DEG), width / max(1, height), 0.1, 60.0)
        view_proj = _mul(proj, view)
        fog = (6.0, 26.0)

        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE)
        # Nearest first: the fighters, then the stage and sky only where they still show.
        placed = [self._place(state, e, presentation, alpha) for e in state.fighters]
        for entity, model_matrix in zip(state.fighters, placed, strict=True):
            self._draw_fighter(state, entity, model_matrix, view_proj, eye, fog, alpha, options)
        self._draw_stage(state, view_proj, eye, fog, presentation, alpha)
        self.sky_uniforms["u_top"] = SKY_TOP
        self.sky_uniforms["u_horizon"] = FOG_COLOR
        self.sky_uniforms["u_horizon_y"] = _horizon_y(view_proj, rig) * 2.0 - 1.0
        self.sky_vao.render(moderngl.TRIANGLES)
        if options.shields:
            for entity, model_matrix in zip(state.fighters, placed, strict=True):
                self._draw_shield(state, entity, model_matrix, view, proj)
        if presentation is not None:
            self._draw_effects(presentation, view_proj, view)
        if options.debug_volumes:
            self._draw_debug(state, view_proj)
        if options.overlay:
            self.overlay.draw(
                hud_key(state, width, height),
                lambda batch: draw_hud(batch, state, width, height),
                width,
                height,
            )

    def _place(
        self, state: GameState, entity: int, presentation: Presentation | None, alpha: float
    ) -> glm.mat4:
        t = state.world.component(entity, Transform)
        x, y, z = t.x, t.y, t.z
        if presentation is not None and presentation.previous and alpha < 1.0:
            px, py, pz = presentation.previous[state.fighters.index(entity)]
            x, y, z = px + (x - px) * alpha, py + (y - py) * alpha, pz + (z - pz) * alpha
        fx, fz = t.facing_x, t.facing_z
        # Columns: the fighter's left, up, forward, and its place (see geometry.to_world).
        return glm.mat4(fz, 0.0, -fx, 0.0, 0.0, 1.0, 0.0, 0.0, fx, 0.0, fz, 0.0, x, y, z, 1.0)

    def _draw_stage(
        self,
        state: GameState,
        view_proj: glm.mat4,
        eye: glm.vec3,
        fog: tuple[float, float],
        presentation: Presentation | None,
        alpha: float,
    ) -> None:
        vao, _ = self._stage_vao(state)
        u = self.stage_uniforms
        u["u_view_proj"] = view_proj
        u["u_eye"] = tuple(eye)
        u["u_light_dir"] = tuple(LIGHT_DIR)
        u["u_fog_start"], u["u_fog_end"] = fog
        u["u_fog_color"] = FOG_COLOR
        vao.render(moderngl.TRIANGLES)
        spots = []
        for entity in state.fighters:
            t = state.world.component(entity, Transform)
            if t.y < -0.05:
                continue  # fallen off the ring: no ring under it to shade
            lift = max(0.0, t.y)
            spots.append((t.x, t.z, 0.42 * (1.0 + lift * 0.8), 0.55 / (1.0 + lift * 2.5)))
        if spots:
            data = meshes.shadow_quads(spots)
            self.shadow_buffer.write(data.tobytes())
            self.shadow_uniforms["u_view_proj"] = view_proj
            self.ctx.enable(moderngl.BLEND)
            self.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
            self.shadow_vao.render(moderngl.TRIANGLES, vertices=len(data))
            self.ctx.disable(moderngl.BLEND)

    def _draw_fighter(
        self,
        state: GameState,
        entity: int,
        model_matrix: glm.mat4,
        view_proj: glm.mat4,
        eye: glm.vec3,
        fog: tuple[float, float],
        alpha: float,
        options: DrawOptions,
    ) -> None:
        fighter = state.fighter_def(entity)
        vao, _ = self.model(fighter)
        joints = self.joint_matrices(state, entity, alpha, options)
        u = self.fighter_uniforms
        u["u_view_proj"] = view_proj
        u["u_model"] = model_matrix
        u["u_joints"] = joints[0].tobytes()
        u["u_joint_scale"] = joints[1].tobytes()
        u["u_eye"] = tuple(eye)
        u["u_light_dir"] = tuple(LIGHT_DIR)
        u["u_tint"] = _tint(state, entity)
        u["u_fog_start"], u["u_fog_end"] = fog
        u["u_fog_color"] = FOG_COLOR
        vao.render(moderngl.TRIANGLES)

    def joint_matrices(
        self, state: GameState, entity: int, alpha: float, options: DrawOptions
    ) -> tuple[FloatArray, FloatArray]:
        """Column-major joint matrices and per-joint scales for the fighter shader."""
        fighter = state.fighter_def(entity)
        action = state.world.component(entity, Action)
        frozen = state.world.component(entity, Freeze).in_hitstop(state.tick)
        frame = float(action.frame) - (0.0 if frozen else 1.0 - alpha)
        matrices = self._posed(fighter, _pose_name(action, fighter), max(0.0, frame)).copy()
        scales = np.ones((MAX_JOINTS, 3), dtype="f4")
        head = JOINT_INDEX["head"]
        shield = state.world.component(entity, Shield)
        if shield.shake_ticks:
            matrices[head] = matrices[head] @ _yaw(_shake_angle(fighter, shield.shake_ticks))
        if options.shock_scale:
            scales[head] = shock.scale(state.world.component(entity, Shock).s)
        # The shader reads column-major mat4s.
        return np.ascontiguousarray(matrices.transpose(0, 2, 1)), scales

    def _posed(self, fighter: FighterDef, pose: str, frame: float) -> FloatArray:
        """Row-major joint matrices of a pose at a frame; whole frames are kept, since a
        fight shows the same few hundred again and again."""
        key = (fighter.id, pose, frame)
        cached = self._pose_cache.get(key)
        if cached is None:
            joints = fighter.joints(pose, frame)
            cached = np.tile(np.eye(4, dtype="f4"), (MAX_JOINTS, 1, 1))
            for name in JOINTS:
                cached[JOINT_INDEX[name]] = _mat4(joints[name])
            if frame.is_integer() and len(self._pose_cache) < POSE_CACHE_LIMIT:
                self._pose_cache[key] = cached
        return cached

    def _draw_shield(
        self,
        state: GameState,
        entity: int,
        model_matrix: glm.mat4,
        view: glm.mat4,
        proj: glm.mat4,
    ) -> None:
        shield = state.world.component(entity, Shield)
        if not shield.up:
            return
        fighter = state.fighter_def(entity)
        stance = shield_stance(shield.crouching)
        shape = fighter.shields[stance]
        vao, _ = self._shield_vao(fighter, stance)
        local = glm.mat4(
            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, shape.center_height_m, shape.forward_m, 1
        )
        total = fighter.head_shake_swings * fighter.head_shake_swing_frames
        u = self.shield_uniforms
        u["u_view"] = view
        u["u_proj"] = proj
        u["u_model"] = _mul(model_matrix, local)
        u["u_priority_m"] = SHIELD_PRIORITY_M
        u["u_color"] = SHIELD_COLOR
        u["u_radius"] = shape.radius_m
        u["u_coverage"] = SHIELD_COVERAGE
        u["u_flash"] = 0.6 * shield.shake_ticks / total if total else 0.0
        vao.render(moderngl.TRIANGLES)

    def _draw_effects(
        self, presentation: Presentation, view_proj: glm.mat4, view: glm.mat4
    ) -> None:
        particles = presentation.particles[:512]
        if not particles:
            return
        rows = []
        for q in particles:
            life = q.age / q.lifetime
            fade = 1.0 - max(0.0, life - 0.6) / 0.4
            grow = 1.0 + life * (1.5 if q.kind == 1 else 0.3)
            rows.append([*q.position, q.size * grow, q.spin, *q.color, fade, float(q.kind)])
        data = np.asarray(rows, dtype="f4")
        self.particle_buffer.write(data.tobytes())
        u = self.effect_uniforms
        u["u_view_proj"] = view_proj
        u["u_right"] = (view[0][0], view[1][0], view[2][0])
        u["u_up"] = (view[0][1], view[1][1], view[2][1])
        # Stars and dust are drawn over everything, as the era's games drew them.
        self.ctx.disable(moderngl.DEPTH_TEST)
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self.effect_vao.render(moderngl.TRIANGLES, vertices=6, instances=len(rows))
        self.ctx.disable(moderngl.BLEND)
        self.ctx.enable(moderngl.DEPTH_TEST)

    def _draw_debug(self, state: GameState, view_proj: glm.mat4) -> None:
        rows: list[list[float]] = []
        for entity in state.fighters:
            fighter = state.fighter_def(entity)
            t = state.world.component(entity, Transform)
            action = state.world.component(entity, Action)
            shield = state.world.component(entity, Shield)
            if not RULES[action.kind].untouchable:
                stance = actions.stance(action, fighter, shield.crouching)
                for volume in fighter.hurt[stance]:
                    meshes.volume_lines(
                        volume, lambda p, t=t: geometry.to_world(t, p), (0.2, 1.0, 0.3), rows
                    )
            move = fighter.moves.get(action.name)
            if move is not None and move.kind is ActionKind.ATTACK:
                for box in move.attack.hitboxes:
                    if box.first_frame <= action.frame <= box.last_frame:
                        c = geometry.to_world(t, box.centers[action.frame - box.first_frame])
                        meshes.volume_lines(
                            Volume("hit", c, c, box.radius),
                            lambda p: p,
                            (1.0, 0.2, 0.2),
                            rows,
                        )
            if shield.up:
                shape = fighter.shield_shape(shield.crouching)
                center = geometry.shield_center(t, shape)
                left = (t.facing_z, 0.0, -t.facing_x)
                meshes.circle_lines(
                    center, shape.radius_m, left, (0.0, 1.0, 0.0), (0.3, 0.9, 1.0), rows, 40
                )
        if not rows:
            return
        data = np.asarray(rows, dtype="f4")
        self.debug_buffer.write(data.tobytes())
        self.debug_uniforms["u_view_proj"] = view_proj
        self.ctx.disable(moderngl.DEPTH_TEST)
        self.debug_vao.render(moderngl.LINES, vertices=len(rows))
        self.ctx.enable(moderngl.DEPTH_TEST)


def _pose_name(action: Action, fighter: FighterDef) -> str:
    known = action.name in fighter.moves or action.name in fighter.poses
    return action.name if known else ActionKind.IDLE.value


def _mat4(t: Transform3) -> FloatArray:
    r, p = t.rotation, t.translation
    return np.array(
        [
            [r[0], r[1], r[2], p[0]],
            [r[3], r[4], r[5], p[1]],
            [r[6], r[7], r[8], p[2]],
            [0.0, 0.0, 0.0, 1.0],
        ],
        dtype="f4",
    )


def _yaw(degrees: float) -> FloatArray:
    a = math.radians(degrees)
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]], dtype="f4")


def _shake_angle(fighter: FighterDef, ticks_left: int) -> float:
    """Back and forth `head_shake_swings` times, fading out (step 227)."""
    total = fighter.head_shake_swings * fighter.head_shake_swing_frames
    elapsed = total - ticks_left
    phase = 2.0 * math.pi * elapsed / fighter.head_shake_swing_frames
    return HEAD_SHAKE_DEG * math.sin(phase) * (ticks_left / total)


def _tint(state: GameState, entity: int) -> tuple[float, float, float]:
    """A white flash while a struck fighter is frozen in hitstop."""
    action = state.world.component(entity, Action)
    frozen = state.world.component(entity, Freeze).in_hitstop(state.tick)
    if frozen and action.kind in (ActionKind.HITSTUN, ActionKind.LAUNCHED):
        return (1.45, 1.3, 1.3)
    hp = state.world.component(entity, Health)
    if hp.hp <= 0 and state.world.component(entity, Motion).grounded:
        return (0.85, 0.85, 0.9)
    return (1.0, 1.0, 1.0)


def _horizon_y(view_proj: glm.mat4, rig: CameraRig) -> float:
    far = glm.vec4(
        rig.target[0] + (rig.target[0] - rig.eye[0]) * 20.0,
        0.0,
        rig.target[2] + (rig.target[2] - rig.eye[2]) * 20.0,
        1.0,
    )
    clip = cast(glm.vec4, view_proj * far)
    if clip.w <= 0.0:
        return 0.3
    return float(min(0.95, max(0.05, clip.y / clip.w * 0.5 + 0.5)))


def _mul(a: glm.mat4, b: glm.mat4) -> glm.mat4:
    # PyGLM's stubs type mat4 * mat4 loosely; the product is a mat4.
    return cast(glm.mat4, a * b)
