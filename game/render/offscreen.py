"""Drawing frames without a window: an EGL context, a framebuffer, PNG files."""

from __future__ import annotations

import io
from collections.abc import Mapping
from pathlib import Path

import moderngl
from PIL import Image

from game.files import atomic_write
from game.render.gl import create_offscreen_context
from game.render.presentation import Presentation
from game.render.renderer import DEFAULT_OPTIONS, DrawOptions, Renderer
from game.sim.fighters import FighterDef
from game.sim.view import MatchView


class OffscreenTarget:
    """A renderer drawing into an offscreen colour + depth framebuffer of a fixed size.

    Every GL call it makes runs with its own context current and restores the caller's
    afterwards, so several targets (a test's and a command's) can live in one process.
    A context it created itself, it releases with `release()`.
    """

    def __init__(
        self,
        roster: Mapping[str, FighterDef],
        size: tuple[int, int],
        ctx: moderngl.Context | None = None,
    ) -> None:
        self._owns_context = ctx is None
        self.ctx = ctx or create_offscreen_context()
        self.size = size
        with self.ctx:
            self.renderer = Renderer(self.ctx, roster)
            self.fbo = self.ctx.framebuffer(
                color_attachments=[self.ctx.renderbuffer(size, 4)],
                depth_attachment=self.ctx.depth_renderbuffer(size),
            )

    def frame(
        self,
        view: MatchView,
        presentation: Presentation | None = None,
        options: DrawOptions = DEFAULT_OPTIONS,
        alpha: float = 1.0,
        previous: MatchView | None = None,
    ) -> Image.Image:
        """`view` drawn (`alpha` of the way from `previous`, if given) as an RGB image."""
        with self.ctx:
            self.fbo.use()
            self.renderer.draw(
                view, self.size, presentation, options, alpha=alpha, previous=previous
            )
            data = self.fbo.read(components=3, alignment=1)
        image = Image.frombytes("RGB", self.size, data)
        return image.transpose(Image.Transpose.FLIP_TOP_BOTTOM)

    def release(self) -> None:
        with self.ctx:
            self.fbo.release()
        if self._owns_context:
            self.ctx.release()


def save_png(image: Image.Image, path: Path) -> None:
    """Write atomically (`files.atomic_write`), so a failed write leaves no half image."""
    data = io.BytesIO()
    image.save(data, format="PNG")
    atomic_write(path, data.getvalue())
