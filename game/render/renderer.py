"""The frame: sky, stage and shadows, both fighters on their skeletons, the mesh shields,
impact effects, debug volumes and the text overlay, in that order.

`Renderer.draw` reads `MatchView`s (and presentation state) and writes pixels, nothing
else; every game rule it shows (who flashes, which shield is up, which spheres are live)
was decided when the view was extracted. It draws between the previous tick's view and
this one's (`alpha`): positions, facing and the head scale are blended, the pose is
sampled between its frames. The head joint's matrix carries the shock scale S' in the
head's own axes about its centre (patent step 203); a blocked blow's head shake is a
small turn of the same joint.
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

from game.looks import look_of
from game.render import meshes
from game.render.gl import Uniforms, load_program
from game.render.hud import (
    PLAYER_COLORS,
    HeadSpot,
    draw_captions,
    draw_hud,
    draw_markers,
    hud_key,
)
from game.render.model import FighterModel, FloatArray, load_model, recolored
from game.render.overlay import OverlayRenderer
from game.render.presentation import FOV_DEG, CameraRig, Presentation, camera_target
from game.sim.fighters import FighterDef, ShieldShape
from game.sim.skeleton import JOINT_INDEX, JOINTS, Transform3
from game.sim.view import FighterView, MatchView

LIGHT_DIR = glm.normalize(glm.vec3(-0.45, 0.85, 0.55))
FOG_COLOR = (0.72, 0.8, 0.92)
SKY_TOP = (0.25, 0.45, 0.85)
SHIELD_COVERAGE = 0.5
SHIELD_PRIORITY_M = 0.6
SHIELD_FLASH = 0.6  # the shield's brightening at full view.shield.flash
# Fighter tints: a white flash while struck in hitstop, dimmed once knocked out.
FLASH_TINT = (1.45, 1.3, 1.3)
KNOCKED_OUT_TINT = (0.85, 0.85, 0.9)
NO_TINT = (1.0, 1.0, 1.0)
MAX_JOINTS = 16
POSE_CACHE_LIMIT = 20_000

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class DrawOptions:
    """Switches for tests and debugging."""

    shock_scale: bool = True  # fold S' into the head (off: heads never squash)
    shields: bool = True
    debug_volumes: bool = False
    overlay: bool = True
    markers: bool = True  # P1 / P2 over the heads (with the overlay)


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
        # The P1 / P2 markers move every frame: their own overlay, so the HUD's stays cached.
        self.markers = OverlayRenderer(ctx, self.overlay.atlas)
        self.captions = OverlayRenderer(ctx, self.overlay.atlas)
        self._models: dict[tuple[str, int], tuple[moderngl.VertexArray, FighterModel]] = {}
        self._pose_cache: dict[tuple[str, str, float], FloatArray] = {}
        self._shields: dict[ShieldShape, tuple[moderngl.VertexArray, int]] = {}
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

    def model(
        self, fighter: FighterDef, palette: int = 0
    ) -> tuple[moderngl.VertexArray, FighterModel]:
        """The fighter's model in colour scheme `palette` (1: its look's `alt_colors`)."""
        cached = self._models.get((fighter.id, palette))
        if cached is None:
            model = load_model(fighter)
            if palette:
                model = recolored(model, look_of(fighter.id).alt_colors)
            vbo = self.ctx.buffer(model.vertices.tobytes())
            ibo = self.ctx.buffer(model.indices.tobytes())
            vao = self.ctx.vertex_array(
                self.fighter_program,
                [(vbo, "3f 3f 3f 1f", "in_position", "in_normal", "in_color", "in_joint")],
                index_buffer=ibo,
                index_element_size=4,
            )
            cached = (vao, model)
            self._models[(fighter.id, palette)] = cached
        return cached

    def world_triangles(self, view: MatchView) -> FloatArray:
        """The frame's 3D triangles (stage, posed fighters, raised shields) in world space:
        rows of position and colour. The render benchmark's baseline draws exactly these."""
        parts = [meshes.stage_mesh(view.ring_half_size_m)[:, [0, 1, 2, 6, 7, 8]]]
        for fighter in view.fighters:
            _, model = self.model(self.roster[fighter.fighter_id])
            joints, scales = self.joint_matrices(fighter, 1.0, DEFAULT_OPTIONS)
            place = np.array(_place(fighter).to_list(), dtype="f4")
            rows = model.vertices[model.indices]
            index = rows[:, 9].astype(int)
            local = rows[:, 0:3] * scales[index]
            # Stored column-major: joints[i] is the transpose of the joint matrix.
            posed = np.einsum("nij,ni->nj", joints[index][:, :3, :3], local)
            posed += joints[index][:, 3, :3]
            world = posed @ place[:3, :3] + place[3, :3]
            parts.append(np.concatenate([world, rows[:, 6:9]], axis=1))
            if fighter.shield is not None:
                shape = fighter.shield.shape
                disc = meshes.shield_mesh(shape)[:, 0:3] + (
                    0.0,
                    shape.center_height_m,
                    shape.forward_m,
                )
                world = disc @ place[:3, :3] + place[3, :3]
                parts.append(np.concatenate([world, np.full_like(world, 0.6)], axis=1))
        return np.ascontiguousarray(np.concatenate(parts).astype("f4"))

    def _stage_vao(self, half: float) -> tuple[moderngl.VertexArray, float]:
        if self._stage is None or self._stage[1] != half:
            data = meshes.stage_mesh(half)
            vbo = self.ctx.buffer(data.tobytes())
            vao = self.ctx.vertex_array(
                self.stage_program, [(vbo, "3f 3f 3f", "in_position", "in_normal", "in_color")]
            )
            self._stage = (vao, half)
        return self._stage

    def _shield_vao(self, shape: ShieldShape) -> tuple[moderngl.VertexArray, int]:
        cached = self._shields.get(shape)
        if cached is None:
            data = meshes.shield_mesh(shape)
            vbo = self.ctx.buffer(data.tobytes())
            vao = self.ctx.vertex_array(
                self.shield_program, [(vbo, "3f 3f", "in_position", "in_normal")]
            )
            cached = (vao, len(data))
            self._shields[shape] = cached
        return cached

    # -- the frame -----------------------------------------------------------------------

    def draw(
        self,
        view: MatchView,
        size: tuple[int, int],
        presentation: Presentation | None = None,
        options: DrawOptions = DEFAULT_OPTIONS,
        alpha: float = 1.0,
        origin: tuple[int, int] = (0, 0),
        previous: MatchView | None = None,
    ) -> None:
        """Draw one frame into the bound framebuffer, in the viewport at `origin` of `size`.

        `alpha` in [0, 1] draws between `previous` (the view one tick earlier, 0) and
        `view` (1). Without `previous`, or at alpha 1, `view` is drawn exactly as it is.
        """
        ctx = self.ctx
        width, height = size
        ctx.viewport = (origin[0], origin[1], width, height)
        ctx.clear(*FOG_COLOR, 1.0, depth=1.0, viewport=ctx.viewport)
        if previous is None:
            alpha = 1.0  # nothing to come from: the pose too shows its whole frame
        drawn = tuple(
            _between(previous.fighters[i] if previous else None, f, alpha)
            for i, f in enumerate(view.fighters)
        )
        rig = presentation.camera if presentation and presentation.camera else None
        rig = rig or camera_target(view)
        shake = presentation.shake_offset() if presentation else (0.0, 0.0, 0.0)
        eye, look, proj = camera_matrices(rig, size, shake)
        view_proj = _mul(proj, look)
        fog = (6.0, 26.0)

        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE)
        # Nearest first: the fighters, then the stage and sky only where they still show.
        placed = [_place(f) for f in drawn]
        for fighter, model_matrix in zip(drawn, placed, strict=True):
            self._draw_fighter(fighter, model_matrix, view_proj, eye, fog, alpha, options)
        self._draw_stage(view.ring_half_size_m, drawn, view_proj, eye, fog)
        self.sky_uniforms["u_top"] = SKY_TOP
        self.sky_uniforms["u_horizon"] = FOG_COLOR
        self.sky_uniforms["u_horizon_y"] = _horizon_y(view_proj, rig) * 2.0 - 1.0
        self.sky_vao.render(moderngl.TRIANGLES)
        if options.shields:
            for fighter, model_matrix in zip(drawn, placed, strict=True):
                self._draw_shield(fighter, model_matrix, look, proj)
        if presentation is not None:
            self._draw_effects(presentation, view_proj, look)
        if options.debug_volumes:
            self._draw_debug(view, view_proj)
        if options.overlay:
            self.overlay.draw(
                hud_key(view, width, height),
                lambda batch: draw_hud(batch, view, width, height),
                width,
                height,
            )
        if options.overlay and presentation is not None and presentation.captions:
            words = tuple((c.text, c.player, c.alpha()) for c in presentation.captions)
            self.captions.draw(
                (words, width, height),
                lambda batch: draw_captions(batch, words, width, height),
                width,
                height,
            )
        if options.overlay and options.markers:
            # No marker over a fighter lying knocked out: the round is over for them.
            spots = tuple(
                None if f.knocked_out else self.head_on_screen(f, alpha, view_proj, size, options)
                for f in drawn
            )
            # (What the HUD shows where a marker might go: the names and rounds.)
            hud = (tuple(f.name for f in view.fighters), view.rounds_to_win)
            self.markers.draw(
                (spots, width, height, hud),
                lambda batch: draw_markers(batch, view, spots, width, height),
                width,
                height,
            )

    def _draw_stage(
        self,
        half: float,
        fighters: tuple[FighterView, ...],
        view_proj: glm.mat4,
        eye: glm.vec3,
        fog: tuple[float, float],
    ) -> None:
        vao, _ = self._stage_vao(half)
        u = self.stage_uniforms
        u["u_view_proj"] = view_proj
        u["u_eye"] = tuple(eye)
        u["u_light_dir"] = tuple(LIGHT_DIR)
        u["u_fog_start"], u["u_fog_end"] = fog
        u["u_fog_color"] = FOG_COLOR
        vao.render(moderngl.TRIANGLES)
        spots = []
        for fighter in fighters:
            x, y, z = fighter.position
            if y < -0.05:
                continue  # fallen off the ring: no ring under it to shade
            lift = max(0.0, y)
            spots.append((x, z, 0.42 * (1.0 + lift * 0.8), 0.55 / (1.0 + lift * 2.5)))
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
        fighter: FighterView,
        model_matrix: glm.mat4,
        view_proj: glm.mat4,
        eye: glm.vec3,
        fog: tuple[float, float],
        alpha: float,
        options: DrawOptions,
    ) -> None:
        vao, _ = self.model(self.roster[fighter.fighter_id], fighter.palette)
        joints = self.joint_matrices(fighter, alpha, options)
        u = self.fighter_uniforms
        u["u_view_proj"] = view_proj
        u["u_model"] = model_matrix
        u["u_joints"] = joints[0].tobytes()
        u["u_joint_scale"] = joints[1].tobytes()
        u["u_eye"] = tuple(eye)
        u["u_light_dir"] = tuple(LIGHT_DIR)
        u["u_tint"] = (
            FLASH_TINT if fighter.flash else KNOCKED_OUT_TINT if fighter.knocked_out else NO_TINT
        )
        u["u_fog_start"], u["u_fog_end"] = fog
        u["u_fog_color"] = FOG_COLOR
        vao.render(moderngl.TRIANGLES)

    def joint_matrices(
        self, fighter: FighterView, alpha: float, options: DrawOptions
    ) -> tuple[FloatArray, FloatArray]:
        """Column-major joint matrices and per-joint scales for the fighter shader.

        The pose is sampled `1 - alpha` of a frame before the view's frame, except while
        frozen in hitstop, when it holds still.
        """
        frame = float(fighter.frame) - (0.0 if fighter.frozen else 1.0 - alpha)
        definition = self.roster[fighter.fighter_id]
        matrices = self._posed(definition, fighter.pose, max(0.0, frame)).copy()
        scales = np.ones((MAX_JOINTS, 3), dtype="f4")
        head = JOINT_INDEX["head"]
        if fighter.head_shake_deg:
            matrices[head] = matrices[head] @ _yaw(fighter.head_shake_deg)
        if options.shock_scale:
            scales[head] = fighter.head_scale
        # The shader reads column-major mat4s.
        return np.ascontiguousarray(matrices.transpose(0, 2, 1)), scales

    def head_on_screen(
        self,
        fighter: FighterView,
        alpha: float,
        view_proj: glm.mat4,
        size: tuple[int, int],
        options: DrawOptions = DEFAULT_OPTIONS,
    ) -> HeadSpot | None:
        """Where the fighter's drawn head is on screen (pixels from the top left): its
        highest point and how far it reaches left and right, in whatever pose it is
        (standing, crouching, lying); None behind the eye. All from the model's own head:
        every point of the head mesh with all that hangs on it (a cherry, an antenna, a
        hat), as the pose turns it and S' scales it, so a fighter with a tall hat needs
        nothing here."""
        _, model = self.model(self.roster[fighter.fighter_id], fighter.palette)
        joints, scales = self.joint_matrices(fighter, alpha, options)
        head = JOINT_INDEX["head"]
        matrix = joints[head].T  # (stored column-major for the shader)
        local = (model.head_extremes * scales[head]) @ matrix[:3, :3].T + matrix[:3, 3]
        place = np.array(_place(fighter).to_list(), dtype="f4")  # (column-major rows)
        world = local @ place[:3, :3] + place[3, :3]
        to_clip = np.array(view_proj.to_list(), dtype="f4")  # (column-major rows)
        clip = world @ to_clip[:3] + to_clip[3]
        front = clip[:, 3] > 1e-6
        top = int(np.argmax(np.where(front, world[:, 1], -np.inf)))
        if not front[top]:
            return None
        width, height = size
        sx = (clip[front, 0] / clip[front, 3] * 0.5 + 0.5) * width
        top_x = (clip[top, 0] / clip[top, 3] * 0.5 + 0.5) * width
        top_y = (0.5 - clip[top, 1] / clip[top, 3] * 0.5) * height
        return HeadSpot(round(top_x), round(top_y), round(sx.min()), round(sx.max()))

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
        fighter: FighterView,
        model_matrix: glm.mat4,
        look: glm.mat4,
        proj: glm.mat4,
    ) -> None:
        shield = fighter.shield
        if shield is None:
            return
        shape = shield.shape
        vao, _ = self._shield_vao(shape)
        local = glm.mat4(
            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, shape.center_height_m, shape.forward_m, 1
        )
        u = self.shield_uniforms
        u["u_view"] = look
        u["u_proj"] = proj
        u["u_model"] = _mul(model_matrix, local)
        u["u_priority_m"] = SHIELD_PRIORITY_M
        u["u_color"] = PLAYER_COLORS[fighter.player][:3]  # whose shield it is
        u["u_radius"] = shape.radius_m
        u["u_coverage"] = SHIELD_COVERAGE
        u["u_flash"] = SHIELD_FLASH * shield.flash
        vao.render(moderngl.TRIANGLES)

    def _draw_effects(
        self, presentation: Presentation, view_proj: glm.mat4, look: glm.mat4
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
        u["u_right"] = (look[0][0], look[1][0], look[2][0])
        u["u_up"] = (look[0][1], look[1][1], look[2][1])
        # Stars and dust are drawn over everything, as the era's games drew them.
        self.ctx.disable(moderngl.DEPTH_TEST)
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self.effect_vao.render(moderngl.TRIANGLES, vertices=6, instances=len(rows))
        self.ctx.disable(moderngl.BLEND)
        self.ctx.enable(moderngl.DEPTH_TEST)

    def _draw_debug(self, view: MatchView, view_proj: glm.mat4) -> None:
        """The simulation's volumes as they stand this tick (not blended: they are what
        the hit tests used)."""
        rows: list[list[float]] = []
        for fighter in view.fighters:
            for volume in fighter.hurt:
                a, b = _to_world(fighter, volume.a), _to_world(fighter, volume.b)
                meshes.volume_lines(a, b, volume.radius, (0.2, 1.0, 0.3), rows)
            for local, radius in fighter.hitboxes:
                center = _to_world(fighter, local)
                meshes.volume_lines(center, center, radius, (1.0, 0.2, 0.2), rows)
            if fighter.shield is not None:
                shape = fighter.shield.shape
                center = _to_world(fighter, (0.0, shape.center_height_m, shape.forward_m))
                fx, fz = fighter.facing
                left = (fz, 0.0, -fx)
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


def camera_matrices(
    rig: CameraRig, size: tuple[int, int], shake: Vec3 = (0.0, 0.0, 0.0)
) -> tuple[glm.vec3, glm.mat4, glm.mat4]:
    """The eye, the look-at and the projection matrices a frame of `size` is drawn with."""
    width, height = size
    eye = glm.vec3(*rig.eye) + glm.vec3(*shake)
    target = glm.vec3(*rig.target) + glm.vec3(*shake) * 0.5
    look = glm.lookAt(eye, target, glm.vec3(0.0, 1.0, 0.0))
    proj = glm.perspective(glm.radians(FOV_DEG), width / max(1, height), 0.1, 60.0)
    return eye, look, proj


def view_projection(rig: CameraRig, size: tuple[int, int]) -> glm.mat4:
    """World to clip space for a frame of `size` seen from `rig` (no shake)."""
    _, look, proj = camera_matrices(rig, size)
    return _mul(proj, look)


def _between(previous: FighterView | None, current: FighterView, alpha: float) -> FighterView:
    """`current` as drawn `alpha` of the way from `previous`: position, facing (normalised)
    and head scale S' blended. At alpha 1, or with nothing to come from, `current` itself,
    untouched, so a still frame draws exactly the view (the goldens depend on it)."""
    if previous is None or alpha >= 1.0 or previous.fighter_id != current.fighter_id:
        return current
    (px, pz), (cx, cz) = previous.facing, current.facing
    fx, fz = px + (cx - px) * alpha, pz + (cz - pz) * alpha
    length = math.hypot(fx, fz)
    if length > 1e-6:
        facing = (fx / length, fz / length)
    else:  # turning right round passes through zero half way: the nearer tick's facing
        facing = current.facing if alpha >= 0.5 else previous.facing
    return current._replace(
        position=_lerp(previous.position, current.position, alpha),
        facing=facing,
        head_scale=_lerp(previous.head_scale, current.head_scale, alpha),
    )


def _place(fighter: FighterView) -> glm.mat4:
    x, y, z = fighter.position
    fx, fz = fighter.facing
    # Columns: the fighter's left, up, forward, and its place (see geometry.to_world).
    return glm.mat4(fz, 0.0, -fx, 0.0, 0.0, 1.0, 0.0, 0.0, fx, 0.0, fz, 0.0, x, y, z, 1.0)


def _to_world(fighter: FighterView, local: Vec3) -> Vec3:
    """Fighter-local (x its left, y up, z forward) to world: what `_place`'s matrix does."""
    (x, y, z), (fx, fz) = fighter.position, fighter.facing
    lx, ly, lz = local
    return (x + lx * fz + lz * fx, y + ly, z - lx * fx + lz * fz)


def _lerp(a: Vec3, b: Vec3, t: float) -> Vec3:
    return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t)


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
