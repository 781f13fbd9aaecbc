"""The sound device: miniaudio pulls blocks from the mixer on its own thread.

`open_output(mixer)` opens the default playback device at 48 kHz stereo float with a
~20 ms buffer and returns it, or returns a `SilentOutput` after one warning line naming
what failed (no device, as on CI or a server; no miniaudio installed): the game then runs
silent and nothing else changes. The C library's own complaints (ALSA prints a screenful
when there is no card) are kept off the terminal while the device opens.

Either way the game calls `advance(frames)` once a tick. A device ignores it (its own
thread pulls the mixer in real time); the silent output pulls that many frames itself
and drops them, so the mixer's voices end on the game's clock as they would on a card:
with nothing pulling, every voice would stay busy for ever and each new cue would have to
steal one.
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
from collections.abc import Generator, Iterator
from typing import Any

from game.audio.mixer import Mixer
from game.audio.synth import RATE

log = logging.getLogger(__name__)

BUFFER_MS = 20


class Output:
    """An open playback device fed by `mixer`; `close()` stops it."""

    def __init__(self, device: Any, mixer: Mixer) -> None:
        self._device = device
        self.mixer = mixer
        self.name = str(getattr(device, "backend", "audio device"))
        stream = _stream(mixer)
        next(stream)
        device.start(stream)

    def advance(self, frames: int) -> None:
        """Nothing: the device's thread pulls the mixer in real time."""

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self._device.close()


class SilentOutput:
    """No device (or sound off): the game's clock pulls the mixer, and what it mixes is
    dropped."""

    name = "silent"

    def __init__(self, mixer: Mixer) -> None:
        self.mixer = mixer

    def advance(self, frames: int) -> None:
        """`frames` of sound played nowhere: voices move on and end as on a device."""
        if frames > 0:
            self.mixer.render(frames)

    def close(self) -> None:
        pass


def _stream(mixer: Mixer) -> Generator[bytes, int, None]:
    """miniaudio's pull protocol: it sends how many frames it wants, we yield them."""
    frames = yield b""
    while True:
        frames = yield mixer.render(frames).tobytes()


@contextlib.contextmanager
def _quiet_stderr() -> Iterator[None]:
    """Send file descriptor 2 to /dev/null for a while (C libraries write there)."""
    try:
        fd = sys.stderr.fileno()
    except (AttributeError, OSError, ValueError):
        yield
        return
    sys.stderr.flush()
    saved = os.dup(fd)
    try:
        with open(os.devnull, "w", encoding="utf-8") as null:
            os.dup2(null.fileno(), fd)
            yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)


def open_output(mixer: Mixer, *, null_device: bool = False) -> Output | SilentOutput:
    """The default playback device, or with `null_device` miniaudio's null backend (it
    pulls in real time and plays nowhere: the tests' device); without one, silence
    (`SilentOutput`)."""
    try:
        import miniaudio  # type: ignore[import-untyped]  # noqa: PLC0415 (silent without it)
    except ImportError:
        log.warning("sound: the miniaudio package is not installed; playing silent")
        return SilentOutput(mixer)
    try:
        with _quiet_stderr():
            device = miniaudio.PlaybackDevice(
                output_format=miniaudio.SampleFormat.FLOAT32,
                nchannels=2,
                sample_rate=RATE,
                buffersize_msec=BUFFER_MS,
                app_name="Chibi Shock",
                backends=[miniaudio.Backend.NULL] if null_device else None,
            )
            return Output(device, mixer)
    except Exception as error:  # miniaudio raises its own error kinds, and OSError
        log.warning("sound: no playback device (%s); playing silent", _reason(error))
        return SilentOutput(mixer)


def _reason(error: Exception) -> str:
    """miniaudio's errors carry (message, code): say the message."""
    first = error.args[0] if error.args else error
    return str(first) if str(first) else type(error).__name__
