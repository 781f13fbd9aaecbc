"""The text overlay: a glyph atlas rasterised with Pillow, and quads for text and boxes.

The font is Pillow's own scalable default (`ImageFont.load_default(size=...)`, a
TrueType face Pillow ships inside the package), so no font file is needed and none
differs between machines. Text is laid out in pixels from the top-left corner of the
frame; `OverlayBatch` collects quads and draws them in one call.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from dataclasses import dataclass, field

import moderngl
import numpy as np
from PIL import Image, ImageDraw, ImageFont

from game.render.gl import RenderError, Uniforms, load_program

ATLAS_FONT_PX = 64
ATLAS_SIZE = 1024
FIRST_CHAR, LAST_CHAR = 32, 126
Color = tuple[float, float, float, float]


@dataclass(frozen=True)
class Glyph:
    u0: float
    v0: float
    u1: float
    v1: float
    width: float  # in atlas pixels
    height: float
    offset_x: float
    offset_y: float
    advance: float


class GlyphAtlas:
    """ASCII glyphs at ATLAS_FONT_PX in one single-channel texture, plus a solid texel."""

    def __init__(self, ctx: moderngl.Context) -> None:
        font = ImageFont.load_default(size=ATLAS_FONT_PX)
        if not isinstance(font, ImageFont.FreeTypeFont):
            raise RenderError(
                "Pillow has no scalable default font (needs Pillow >= 10.1 with FreeType)"
            )
        image = Image.new("L", (ATLAS_SIZE, ATLAS_SIZE), 0)
        draw = ImageDraw.Draw(image)
        self.glyphs: dict[str, Glyph] = {}
        x, y, row_height, pad = 4.0, 4.0, 0.0, 4.0
        # A solid white block for boxes (health bars), sampled at its centre.
        draw.rectangle((0, 0, 3, 3), fill=255)
        self.solid_uv = (1.5 / ATLAS_SIZE, 1.5 / ATLAS_SIZE)
        ascent, _ = font.getmetrics()
        self.line_height = float(ATLAS_FONT_PX) * 1.15
        self.ascent = float(ascent)
        for code in range(FIRST_CHAR, LAST_CHAR + 1):
            char = chr(code)
            left, top, right, bottom = font.getbbox(char)
            w, h = right - left, bottom - top
            advance = font.getlength(char)
            if x + w + pad > ATLAS_SIZE:
                x, y, row_height = 4.0, y + row_height + pad, 0.0
            if w > 0 and h > 0:
                draw.text((x - left, y - top), char, font=font, fill=255)
            self.glyphs[char] = Glyph(
                x / ATLAS_SIZE,
                y / ATLAS_SIZE,
                (x + w) / ATLAS_SIZE,
                (y + h) / ATLAS_SIZE,
                float(w),
                float(h),
                float(left),
                float(top),
                float(advance),
            )
            x += w + pad
            row_height = max(row_height, h)
        self.texture = ctx.texture(image.size, 1, image.tobytes())
        self.texture.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        self.texture.build_mipmaps()

    def measure(self, text: str, size_px: float) -> float:
        scale = size_px / ATLAS_FONT_PX
        return sum(self.glyphs.get(c, self.glyphs["?"]).advance for c in text) * scale


@dataclass
class OverlayBatch:
    """Quads for one frame's overlay: text and solid boxes, drawn in order."""

    atlas: GlyphAtlas
    rows: list[list[float]] = field(default_factory=list)

    def box(self, x: float, y: float, w: float, h: float, color: Color) -> None:
        u, v = self.atlas.solid_uv
        self._quad(x, y, x + w, y + h, u, v, u, v, color)

    def text(
        self,
        text: str,
        x: float,
        y: float,
        size_px: float,
        color: Color,
        *,
        align: str = "left",
        shadow: Color | None = (0.0, 0.0, 0.0, 0.75),
    ) -> float:
        """Draw `text` with its top at y; returns its width. align: left, center, right."""
        width = self.atlas.measure(text, size_px)
        if align == "center":
            x -= width / 2.0
        elif align == "right":
            x -= width
        if shadow is not None:
            offset = max(1.0, size_px / 16.0)
            self._glyphs(text, x + offset, y + offset, size_px, shadow)
        self._glyphs(text, x, y, size_px, color)
        return width

    def _glyphs(self, text: str, x: float, y: float, size_px: float, color: Color) -> None:
        scale = size_px / ATLAS_FONT_PX
        pen = x
        for char in text:
            g = self.atlas.glyphs.get(char, self.atlas.glyphs["?"])
            if g.width > 0:
                x0 = pen + g.offset_x * scale
                y0 = y + g.offset_y * scale
                self._quad(
                    x0,
                    y0,
                    x0 + g.width * scale,
                    y0 + g.height * scale,
                    g.u0,
                    g.v0,
                    g.u1,
                    g.v1,
                    color,
                )
            pen += g.advance * scale

    def _quad(
        self,
        x0: float,
        y0: float,
        x1: float,
        y1: float,
        u0: float,
        v0: float,
        u1: float,
        v1: float,
        color: Color,
    ) -> None:
        r, g, b, a = color
        for px, py, pu, pv in (
            (x0, y0, u0, v0),
            (x1, y0, u1, v0),
            (x1, y1, u1, v1),
            (x0, y0, u0, v0),
            (x1, y1, u1, v1),
            (x0, y1, u0, v1),
        ):
            self.rows.append([px, py, pu, pv, r, g, b, a])


class OverlayRenderer:
    def __init__(self, ctx: moderngl.Context, atlas: GlyphAtlas | None = None) -> None:
        self.ctx = ctx
        self.atlas = atlas or GlyphAtlas(ctx)
        self.program = load_program(ctx, "overlay")
        self.uniforms = Uniforms(self.program, "shaders/overlay.glsl")
        self.buffer = ctx.buffer(reserve=4 * 8 * 6 * 4096, dynamic=True)
        self.vao = ctx.vertex_array(
            self.program, [(self.buffer, "2f 2f 4f", "in_position", "in_uv", "in_color")]
        )
        self._key: Hashable = None
        self._count = 0

    def batch(self) -> OverlayBatch:
        return OverlayBatch(self.atlas)

    def draw(
        self, key: Hashable, build: Callable[[OverlayBatch], None], width: int, height: int
    ) -> None:
        """Draw the overlay `build` lays out; when `key` (all it depends on) is the same
        as last frame's, the quads already in the buffer are drawn again as they are."""
        if key != self._key:
            batch = self.batch()
            build(batch)
            data = np.asarray(batch.rows, dtype=np.float32).reshape(-1, 8)
            if data.nbytes > self.buffer.size:
                self.buffer.orphan(data.nbytes)
            if len(data):
                self.buffer.write(data.tobytes())
            self._key, self._count = key, len(data)
        if not self._count:
            return
        self.uniforms["u_screen"] = (float(width), float(height))
        self.atlas.texture.use(0)
        self.uniforms["u_atlas"] = 0
        self.ctx.disable(moderngl.DEPTH_TEST)
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self.vao.render(moderngl.TRIANGLES, vertices=self._count)
        self.ctx.disable(moderngl.BLEND)
