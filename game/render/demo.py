"""`demo --headless`: a CPU-vs-CPU match rendered offscreen to an animated GIF, or to an
MP4 video with its soundtrack.

Both go through imageio-ffmpeg (which ships its own ffmpeg), frame by frame: a frame is
drawn, handed to the encoder and dropped, so memory stays flat however long the clip
(holding a minute of frames for Pillow's GIF writer took ~680 MB). The MP4's sound is
mixed first, a tick at a time, into a temporary WAV, from a second run of the same
seeded match. The file is written whole or not at all.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path

from game.files import atomic_write_with
from game.render.offscreen import OffscreenTarget
from game.render.presentation import Presentation
from game.sim.constants import TICK_HZ
from game.sim.fighters import FighterDef

GIF_FPS = 20  # GIF delays are in hundredths of a second: 20 fps is exact (5/100 s)
VIDEO_FPS = 30  # every second tick
# Each GIF frame gets its own 255-colour palette, as Pillow's per-frame quantize did.
GIF_FILTER = "split[a][b];[a]palettegen=stats_mode=single:max_colors=255[p];[b][p]paletteuse=new=1"


def render_demo(
    roster: Mapping[str, FighterDef],
    fighters: tuple[str, str],
    *,
    seconds: float,
    out: Path,
    size: tuple[int, int],
    seed: int,
    progress: Callable[[int, int], None],
    video: bool = False,
) -> int:
    """Simulate at 60 Hz and encode every third tick as a GIF frame, or with `video`
    every second tick as H.264 with the AAC soundtrack; return the frame count."""
    import imageio_ffmpeg  # type: ignore[import-untyped]  # noqa: PLC0415 (only for clips)

    from game.audio.offline import demo_session, stream_demo_wav  # noqa: PLC0415

    ticks = max(1, round(seconds * TICK_HZ))
    every = TICK_HZ // (VIDEO_FPS if video else GIF_FPS)
    frames = 0
    with tempfile.TemporaryDirectory() as work:
        sound = Path(work) / "sound.wav"
        # (`-f`: the file ffmpeg writes is atomic_write's temporary, named `.tmp`.)
        if video:
            stream_demo_wav(roster, fighters, seconds=seconds, seed=seed, path=sound)
            settings = {
                "fps": VIDEO_FPS,
                "codec": "libx264",
                "audio_path": str(sound),
                "audio_codec": "aac",
                "output_params": ["-shortest", "-f", "mp4"],
            }
        else:
            settings = {
                "fps": GIF_FPS,
                "codec": "gif",
                "pix_fmt_out": "pal8",
                "output_params": ["-filter_complex", GIF_FILTER, "-loop", "0", "-f", "gif"],
            }

        def encode(tmp: Path) -> None:
            nonlocal frames
            target = OffscreenTarget(roster, size)
            session = demo_session(roster, fighters, seed)
            presentation = Presentation()
            writer = imageio_ffmpeg.write_frames(
                str(tmp),
                size,
                macro_block_size=2,  # yuv420p wants even sizes; 16:9 ones are
                ffmpeg_log_level="error",
                **settings,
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
                    if tick % every == 0 or tick == ticks - 1:
                        progress(tick + 1, ticks)
            finally:
                writer.close()
                target.release()

        atomic_write_with(out, encode)
    return frames
