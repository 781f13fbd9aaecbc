"""Sound files the game reads: the announcer's lines (built by scripts/build_sounds.py).

`load_wav(path)` is the one loader: at most `MAX_BYTES` read, a RIFF/WAVE of 16-bit PCM,
mono, at 48 kHz, at most `MAX_SECONDS` long; anything else is a `ClipError` of one line
naming the file. `announcer()` loads every line it finds; a line missing or broken is
one warning naming its file, and that line stays silent (sound never stops a match).
"""

from __future__ import annotations

import io
import logging
import wave
from pathlib import Path

import numpy as np

from game.audio.synth import RATE, Clip
from game.paths import ASSETS_DIR

log = logging.getLogger(__name__)

ANNOUNCER_DIR = ASSETS_DIR / "sounds" / "announcer"
MAX_BYTES = 2 << 20
MAX_SECONDS = 10.0


class ClipError(ValueError):
    """A sound file that cannot be used: one line naming it."""


def load_wav(path: Path) -> Clip:
    try:
        with path.open("rb") as f:
            data = f.read(MAX_BYTES + 1)
    except OSError as error:
        raise ClipError(f"{path}: cannot read ({error.strerror or error})") from None
    if len(data) > MAX_BYTES:
        raise ClipError(f"{path}: larger than {MAX_BYTES >> 20} MiB: not a voice line")
    try:
        with wave.open(io.BytesIO(data)) as wav:
            shape = (wav.getnchannels(), wav.getsampwidth(), wav.getframerate())
            frames = wav.getnframes()
            if shape != (1, 2, RATE):
                raise ClipError(
                    f"{path}: {shape[0]} channel(s), {8 * shape[1]}-bit, {shape[2]} Hz; "
                    f"expected mono 16-bit PCM at {RATE} Hz"
                )
            if frames > MAX_SECONDS * RATE:
                raise ClipError(f"{path}: {frames / RATE:.1f} s, longer than {MAX_SECONDS} s")
            raw = wav.readframes(frames)
    except (wave.Error, EOFError) as error:
        raise ClipError(f"{path}: not a WAV file ({error})") from None
    if len(raw) != 2 * frames or frames == 0:
        raise ClipError(f"{path}: truncated ({len(raw) // 2} of {frames} samples)")
    return (np.frombuffer(raw, dtype="<i2").astype(np.float32) / 32768.0).astype(np.float32)


def announcer(folder: Path = ANNOUNCER_DIR) -> dict[str, Clip]:
    """Every announcer line in `folder`, by name (`fight`, `ko`, `wins_kiko`, ...)."""
    lines: dict[str, Clip] = {}
    if not folder.is_dir():
        log.warning("sound: no announcer lines in %s; the announcer is silent", folder)
        return lines
    for path in sorted(folder.glob("*.wav")):
        try:
            lines[path.stem] = load_wav(path)
        except ClipError as error:
            log.warning("sound: %s; that line is silent", error)
    return lines
