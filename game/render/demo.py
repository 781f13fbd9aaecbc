"""`demo --headless`: a CPU-vs-CPU match rendered offscreen to an animated GIF."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path

from game.controllers import CpuController
from game.render.offscreen import OffscreenTarget, save_gif
from game.render.presentation import Presentation
from game.session import MatchSession
from game.sim.constants import TICK_HZ
from game.sim.fighters import FighterDef

GIF_FPS = 20  # GIF delays are in hundredths of a second: 20 fps is exact (5/100 s)


def render_demo(
    roster: Mapping[str, FighterDef],
    fighters: tuple[str, str],
    *,
    seconds: float,
    out: Path,
    size: tuple[int, int],
    seed: int,
    progress: Callable[[int, int], None],
) -> int:
    """Simulate at 60 Hz, keep every third tick as a frame; return the frame count."""
    target = OffscreenTarget(roster, size)
    session = MatchSession(roster, fighters, [CpuController(), CpuController()], seed=seed)
    presentation = Presentation()
    ticks = max(1, round(seconds * TICK_HZ))
    every = TICK_HZ // GIF_FPS
    frames = []
    try:
        for tick in range(ticks):
            session.advance()
            presentation.update(session.view, *session.drain_effects())
            if tick % every == 0:
                frames.append(target.frame(session.view, presentation).quantize(colors=255))
            if tick % every == 0 or tick == ticks - 1:
                progress(tick + 1, ticks)
    finally:
        target.release()
    save_gif(frames, out, 1000 // GIF_FPS)
    return len(frames)
