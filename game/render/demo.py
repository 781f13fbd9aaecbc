"""`demo --headless`: a CPU-vs-CPU match rendered offscreen to an animated GIF."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path

from game.render.offscreen import OffscreenTarget, save_gif
from game.render.presentation import Presentation
from game.runner import cpu_controller
from game.sim.constants import TICK_HZ
from game.sim.fighters import FighterDef
from game.sim.state import new_game
from game.sim.step import step
from game.sim.view import extract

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
    state = new_game(roster, fighters, seed=seed)
    presentation = Presentation()
    cpu = cpu_controller("normal")
    ticks = max(1, round(seconds * TICK_HZ))
    every = TICK_HZ // GIF_FPS
    frames = []
    try:
        for tick in range(ticks):
            events = step(state, (cpu(state, 0), cpu(state, 1)))
            view = extract(state)
            presentation.update(view, events, ())
            if tick % every == 0:
                frames.append(target.frame(view, presentation).quantize(colors=255))
            if tick % every == 0 or tick == ticks - 1:
                progress(tick + 1, ticks)
    finally:
        target.release()
    save_gif(frames, out, 1000 // GIF_FPS)
    return len(frames)
