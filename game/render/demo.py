"""`demo --headless`: a CPU-vs-CPU match rendered offscreen to an animated GIF, or to an
MP4 video with its soundtrack."""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path

from game.controllers import CpuController
from game.files import atomic_write_with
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


VIDEO_FPS = 30  # every second tick


def render_demo_video(
    roster: Mapping[str, FighterDef],
    fighters: tuple[str, str],
    *,
    seconds: float,
    out: Path,
    size: tuple[int, int],
    seed: int,
    progress: Callable[[int, int], None],
) -> int:
    """The attract match as an H.264 MP4 with its soundtrack, through imageio-ffmpeg (which
    ships its own ffmpeg). Two passes over the same seeded match: the sound first,
    streamed to a WAV a tick at a time, then the frames, streamed to the encoder one at a
    time, so memory stays flat however long the clip. Written whole or not at all."""
    import imageio_ffmpeg  # type: ignore[import-untyped]  # noqa: PLC0415 (only for video)

    from game.audio.offline import demo_session, stream_demo_wav  # noqa: PLC0415

    ticks = max(1, round(seconds * TICK_HZ))
    every = TICK_HZ // VIDEO_FPS
    frames = 0
    with tempfile.TemporaryDirectory() as work:
        sound = Path(work) / "sound.wav"
        stream_demo_wav(roster, fighters, seconds=seconds, seed=seed, path=sound)

        def encode(tmp: Path) -> None:
            nonlocal frames
            target = OffscreenTarget(roster, size)
            session = demo_session(roster, fighters, seed)
            presentation = Presentation()
            writer = imageio_ffmpeg.write_frames(
                str(tmp),
                size,
                fps=VIDEO_FPS,
                codec="libx264",
                audio_path=str(sound),
                audio_codec="aac",
                macro_block_size=2,  # yuv420p wants even sizes; 16:9 ones are
                ffmpeg_log_level="error",
                output_params=["-shortest"],
            )
            writer.send(None)  # start the encoder
            try:
                for tick in range(ticks):
                    session.advance()
                    presentation.update(session.view, *session.drain_effects())
                    if tick % every == 0:
                        image = target.frame(session.view, presentation).convert("RGB")
                        writer.send(image.tobytes())
                        frames += 1
                        progress(tick + 1, ticks)
                progress(ticks, ticks)
            finally:
                writer.close()
                target.release()

        atomic_write_with(out, encode)
    return frames
