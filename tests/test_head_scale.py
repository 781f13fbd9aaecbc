"""The drawn head is scaled by exactly S' = scale(S) along each of its own axes.

One head, alone, on a 128x128 framebuffer, through the renderer's own fighter pass
(`Renderer.joint_matrices` folds S' into the head joint, the fighter shader applies it)
and an orthographic camera looking along one of the head's axes, centred on the head's
origin. The head's silhouette (every pixel not the clear colour) is measured per axis as
its two edges, in pixels from that centre: with S set, each edge must lie within a pixel
of S' times where it lies with S = 0 (so the size is S' times the rest size, and the
scale is about the head's centre). Break the head scale anywhere on that path (a swapped
axis, S instead of S', the scale dropped or applied about another point) and this fails.

Only the head joint's triangles are drawn (`HeadOnlyRenderer`): the body below would
merge with the head's outline. The frame's own camera is a perspective one that follows
the fight, so the test draws the fighter pass alone (`_draw_fighter`) with its own view.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import moderngl
import numpy as np
import pytest
from pyglm import glm

from game.render.model import FighterModel
from game.render.renderer import DrawOptions, Renderer, _place
from game.sim import shock
from game.sim.components import Shock, Vec3
from game.sim.fighters import FighterDef
from game.sim.skeleton import JOINT_INDEX
from game.sim.state import new_game
from game.sim.view import FighterView, extract

SIZE = 128
HALF_VIEW_M = 0.5  # the view spans 1 m: 128 px per metre
CLEAR = (1.0, 0.0, 1.0)  # magenta: no lit fighter colour is exactly this
NO_FOG = (1000.0, 2000.0)
HEAD = JOINT_INDEX["head"]
# View rotations from the head's axes: screen x, screen y, and towards the camera.
FRONT = glm.mat4(1.0)  # along -Z: screen x = head X, screen y = head Y
SIDE = glm.mat4(  # along +X: screen x = head Z, screen y = head Y (columns given)
    0.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0
)


class HeadOnlyRenderer(Renderer):
    """The real renderer, drawing only the triangles whose vertices ride the head joint."""

    def __init__(self, ctx: moderngl.Context, roster: dict[str, FighterDef]) -> None:
        super().__init__(ctx, roster)
        self._heads: dict[str, tuple[moderngl.VertexArray, FighterModel]] = {}

    def model(
        self, fighter: FighterDef, palette: int = 0
    ) -> tuple[moderngl.VertexArray, FighterModel]:
        if fighter.id not in self._heads:
            _, model = super().model(fighter, palette)
            triangles = model.indices.reshape(-1, 3)
            on_head = (model.vertices[triangles, 9].round() == HEAD).all(axis=1)
            assert on_head.any(), f"{fighter.id}: no triangles on the head joint"
            vbo = self.ctx.buffer(model.vertices.tobytes())
            ibo = self.ctx.buffer(np.ascontiguousarray(triangles[on_head]).tobytes())
            vao = self.ctx.vertex_array(
                self.fighter_program,
                [(vbo, "3f 3f 3f 1f", "in_position", "in_normal", "in_color", "in_joint")],
                index_buffer=ibo,
                index_element_size=4,
            )
            self._heads[fighter.id] = (vao, model)
        return self._heads[fighter.id]


@pytest.fixture(scope="module")
def head_renderer(gl_context: Any, shipped_roster: dict[str, FighterDef]) -> Iterator[Any]:
    with gl_context:
        renderer = HeadOnlyRenderer(gl_context, shipped_roster)
        fbo = gl_context.framebuffer(
            color_attachments=[gl_context.renderbuffer((SIZE, SIZE), 4)],
            depth_attachment=gl_context.depth_renderbuffer((SIZE, SIZE)),
        )
    yield renderer, fbo
    with gl_context:
        fbo.release()


def head_world(renderer: Renderer, fighter: FighterView) -> glm.mat4:
    """The head joint's rigid placement in the world (no S'), from the renderer's own
    matrices: the fighter's place times the posed head joint."""
    joints, _ = renderer.joint_matrices(fighter, 1.0, DrawOptions(shock_scale=False))
    column_major = joints[HEAD]  # rows of this array are the matrix's columns
    head = glm.mat4(*(float(v) for v in column_major.reshape(-1)))
    return _place(fighter) * head


def silhouette(renderer: Renderer, fbo: Any, fighter: FighterView, turn: glm.mat4) -> np.ndarray:
    """The struck fighter's head seen along one of its own axes: a mask, row 0 at the top."""
    ctx = renderer.ctx
    view = turn * glm.inverse(head_world(renderer, fighter))
    proj = glm.ortho(-HALF_VIEW_M, HALF_VIEW_M, -HALF_VIEW_M, HALF_VIEW_M, -5.0, 5.0)
    eye = glm.vec3(glm.inverse(view) * glm.vec4(0.0, 0.0, 3.0, 1.0))
    fbo.use()
    ctx.viewport = (0, 0, SIZE, SIZE)
    ctx.clear(*CLEAR, 1.0, depth=1.0)
    ctx.enable(moderngl.DEPTH_TEST)
    renderer._draw_fighter(fighter, _place(fighter), proj * view, eye, NO_FOG, 1.0, DrawOptions())
    pixels = np.frombuffer(fbo.read(components=3, alignment=1), dtype=np.uint8)
    image = pixels.reshape(SIZE, SIZE, 3)[::-1]
    mask: np.ndarray = (image != np.array([255, 0, 255], dtype=np.uint8)).any(axis=2)
    return mask


Edges = tuple[float, float]


def edges(mask: np.ndarray) -> tuple[Edges, Edges]:
    """Per screen axis (x, y up): the silhouette's two edges in pixels from the view's
    centre (the head's origin), taken at the outer sides of the outermost drawn pixels."""
    ys, xs = np.nonzero(mask)
    assert len(xs) > 0, "nothing drawn"
    # The head fits inside the view: no side was reached, or an edge would be cut.
    assert xs.min() > 0 and ys.min() > 0 and xs.max() < SIZE - 1 and ys.max() < SIZE - 1
    c = SIZE / 2
    return (xs.min() - c, xs.max() + 1 - c), (c - ys.max() - 1, c - ys.min())


def struck(shipped_roster: dict[str, FighterDef], s: Vec3) -> FighterView:
    """The view of a fighter whose head's oscillator stands at S = `s`."""
    state = new_game(shipped_roster, ("kiko", "bonbon"), seed=1)
    state.world.component(state.fighters[1], Shock).s = s
    return extract(state).fighters[1]


def measure(renderer: Renderer, fbo: Any, fighter: FighterView) -> tuple[Edges, Edges, Edges]:
    """The head's edges along its own X, Y and Z axes (Y seen in both views, agreeing)."""
    x, y = edges(silhouette(renderer, fbo, fighter, FRONT))
    z, y_side = edges(silhouette(renderer, fbo, fighter, SIDE))
    assert y == y_side, (y, y_side)
    return x, y, z


@pytest.mark.parametrize(
    "s", [(0.3, -0.2, 0.1), (-0.25, 0.35, -0.15)], ids=["wide-flat-deep", "tall-thin"]
)
def test_drawn_head_is_s_prime_times_the_rest_head_on_each_axis(
    head_renderer: Any, shipped_roster: dict[str, FighterDef], s: Vec3
) -> None:
    renderer, fbo = head_renderer
    rest = measure(renderer, fbo, struck(shipped_roster, (0.0, 0.0, 0.0)))
    scaled = measure(renderer, fbo, struck(shipped_roster, s))
    expected = shock.scale(s)
    assert expected == pytest.approx((1.0 + s[0], 1.0 + s[1], 1.0 + s[2]))  # no clamping
    for axis, name in enumerate("XYZ"):
        (lo0, hi0), (lo, hi) = rest[axis], scaled[axis]
        assert hi0 - lo0 > 60, (name, rest)  # a real head, not a speck
        k = expected[axis]
        # Each edge within a pixel of S' times its rest place (rasterising rounds each).
        assert abs(lo - k * lo0) <= 1.0 and abs(hi - k * hi0) <= 1.0, (
            f"head {name}: edges {lo:.0f}..{hi:.0f} px, expected S'={k:.2f} x "
            f"({lo0:.0f}..{hi0:.0f}) = {k * lo0:.1f}..{k * hi0:.1f} px"
        )
        # So the size is S' times the rest size, within the two edges' pixels.
        assert (hi - lo) / (hi0 - lo0) == pytest.approx(k, abs=2.0 / (hi0 - lo0)), name


def test_rest_head_is_as_large_as_its_model(
    head_renderer: Any, shipped_roster: dict[str, FighterDef]
) -> None:
    """With S = 0 the silhouette's edges are the model's own head vertices' extremes, at
    128 px a metre: the camera and the measure are right, so the ratios above are ratios
    of true sizes about the head's true centre."""
    renderer, fbo = head_renderer
    _, model = renderer.model(shipped_roster["bonbon"])
    head = model.vertices[model.vertices[:, 9].round() == HEAD, :3]
    px_per_m = SIZE / (2 * HALF_VIEW_M)
    rest = measure(renderer, fbo, struck(shipped_roster, (0.0, 0.0, 0.0)))
    for axis, name in enumerate("XYZ"):
        lo, hi = rest[axis]
        assert lo == pytest.approx(head[:, axis].min() * px_per_m, abs=1.0), name
        assert hi == pytest.approx(head[:, axis].max() * px_per_m, abs=1.0), name
