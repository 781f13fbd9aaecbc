"""`bench --render`: milliseconds per full frame at 1280x720 offscreen, against a baseline.

The full frame is the `shield` scene (two fighters mid-exchange, stage, mesh shield,
overlay, impact effects). The baseline, in the same run and context, is a bare moderngl
program drawing the same number of triangles with flat colour: what any renderer of this
scene must pay for rasterising it.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping

import moderngl
from pyglm import glm

from game.bench import spread
from game.render.gl import Uniforms, load_program
from game.render.offscreen import OffscreenTarget
from game.render.presentation import Presentation, camera_target
from game.render.scenes import SCENES
from game.sim.fighters import FighterDef
from game.sim.view import MatchView

SIZE = (1280, 720)
WARMUP_FRAMES = 10


def bench_render(roster: Mapping[str, FighterDef], *, frames: int = 200) -> dict[str, float]:
    director = SCENES["shield"](roster)
    view, presentation = director.view, director.presentation
    target = OffscreenTarget(roster, SIZE)
    try:
        with target.ctx:
            return _measure(target, view, presentation, frames)
    finally:
        target.release()


def _measure(
    target: OffscreenTarget, view: MatchView, presentation: Presentation, frames: int
) -> dict[str, float]:
    ctx = target.ctx

    def full() -> None:
        target.fbo.use()
        target.renderer.draw(view, SIZE, presentation)

    rig = camera_target(view)
    # The very same triangles, posed, in world space: same count, same screen coverage.
    data = target.renderer.world_triangles(view)
    program = load_program(ctx, "flat")
    vao = ctx.vertex_array(
        program, [(ctx.buffer(data.tobytes()), "3f 3f", "in_position", "in_color")]
    )
    look = glm.lookAt(glm.vec3(*rig.eye), glm.vec3(*rig.target), glm.vec3(0.0, 1.0, 0.0))
    proj = glm.perspective(glm.radians(38.0), SIZE[0] / SIZE[1], 0.1, 60.0)
    Uniforms(program, "shaders/flat.glsl")["u_view_proj"] = proj * look

    def baseline() -> None:
        target.fbo.use()
        ctx.viewport = (0, 0, *SIZE)
        ctx.clear(0.5, 0.6, 0.8, 1.0, depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        vao.render(moderngl.TRIANGLES)

    full_s, baseline_s = _interleaved(ctx, full, baseline, frames)
    frame = spread(full_s, 1e3)
    return {
        "frame_ms": frame["p50"],
        "frame_p99_ms": frame["p99"],
        "frame_max_ms": frame["max"],
        "baseline_ms": spread(baseline_s, 1e3)["p50"],
        "triangles": float(len(data) // 3),
    }


def _interleaved(
    ctx: moderngl.Context, a: Callable[[], None], b: Callable[[], None], frames: int
) -> tuple[list[float], list[float]]:
    """Seconds per frame of each, measured in alternation so drift in the machine hits
    both alike."""
    times: tuple[list[float], list[float]] = ([], [])
    for i in range(WARMUP_FRAMES + frames):
        for which, draw in enumerate((a, b)):
            start = time.perf_counter()
            draw()
            ctx.finish()
            if i >= WARMUP_FRAMES:
                times[which].append(time.perf_counter() - start)
    return times
