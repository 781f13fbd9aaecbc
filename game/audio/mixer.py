"""A small numpy mixer: 48 kHz stereo, a fixed number of voices, a limiter.

`play` starts a clip on a voice (with its key, gain, pan and how far into the clip to
start), `stop` fades a keyed voice out over a few milliseconds, `render(frames)` mixes
the next `frames` samples as a (frames, 2) float32 array. The device's thread calls
`render` while the game's thread calls `play` and `stop`: a lock keeps them apart, held
only while voices are added, removed or mixed.

The limiter keeps every sample at or under the ceiling (-1 dBFS): its gain drops at once
to whatever the loudest sample needs and recovers linearly over `RELEASE_S`. Computed
per block without a loop over samples: g[n] = min over m <= n of (need[m] + (n - m) r),
a running minimum.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Hashable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from game.audio.synth import RATE, Clip

CEILING = 10.0 ** (-1.0 / 20.0)  # -1 dBFS
RELEASE_S = 0.25
FADE_S = 0.004  # a cancelled cue's fade-out
VOICES = 16
DUCK = 0.35  # the music's level while the announcer speaks
DUCK_S = 0.08  # how fast it goes down and comes back
BUSES = ("effects", "voice", "music")

Block = npt.NDArray[np.float32]


# eq=False: voices are compared (and removed) by identity. Two voices may share a key (a
# new match repeats its events' keys from tick 0) and a clip is a numpy array, which has
# no single truth value: a compared dataclass would compare the clips.
@dataclass(eq=False)
class Voice:
    key: Hashable
    clip: Clip
    position: int
    left: float
    right: float
    bus: str
    fade_left: int = -1  # frames of fade-out still to go; -1 = not fading
    fade_total: int = 1  # the whole fade's frames (the ramp runs fade_left / fade_total)
    loop: bool = False  # music: from its end straight back to its start
    group: str = ""  # who started it (the match's cues: "cues"), to stop them all at once


def pan_gains(gain: float, pan: float) -> tuple[float, float]:
    """Constant-power pan: -1 hard left, 0 centre, +1 hard right."""
    angle = (max(-1.0, min(1.0, pan)) + 1.0) * math.pi / 4.0
    return gain * math.cos(angle), gain * math.sin(angle)


class Mixer:
    def __init__(self, voices: int = VOICES, rate: int = RATE) -> None:
        self.rate = rate
        self.voice_count = voices
        self.voices: list[Voice] = []
        self.master = 1.0
        self.bus_gain = dict.fromkeys(BUSES, 1.0)
        self.muted = False
        self._limit = 1.0  # the limiter's gain at the end of the last block
        self._release = 1.0 / (RELEASE_S * rate)
        self._fade = max(1, round(FADE_S * rate))
        self._duck = 1.0  # the music bus's ducking at the end of the last block
        self._lock = threading.Lock()

    # -- from the game's thread ---------------------------------------------------------

    def play(
        self,
        key: Hashable,
        clip: Clip,
        *,
        gain: float = 1.0,
        pan: float = 0.0,
        offset: int = 0,
        bus: str = "effects",
        loop: bool = False,
        group: str = "",
    ) -> bool:
        """Start `clip` `offset` frames in (a cue confirmed late joins where it would be;
        a negative offset starts it that many frames from now). False if the offset is
        past its end. With every voice busy, the one nearest its end gives way."""
        if offset >= len(clip):
            return False
        left, right = pan_gains(gain, pan)
        voice = Voice(key, clip, offset, left, right, bus, loop=loop, group=group)
        with self._lock:
            if len(self.voices) >= self.voice_count:
                # Never the music: it never nears an end.
                short = [v for v in self.voices if not v.loop] or self.voices
                gone = min(short, key=lambda v: len(v.clip) - v.position)
                self.voices = [v for v in self.voices if v is not gone]
            self.voices.append(voice)
        return True

    def stop(self, key: Hashable, fade_s: float = FADE_S) -> None:
        """Fade out (over `fade_s`) every voice playing `key`."""
        frames = max(1, round(fade_s * self.rate))
        with self._lock:
            for voice in self.voices:
                if voice.key == key and voice.fade_left < 0:
                    voice.fade_left = voice.fade_total = frames

    def stop_prefix(self, key: tuple[object, ...]) -> None:
        """Fade out the voice keyed `key` and those keyed by `key` plus more (an event's
        further parts)."""
        n = len(key)
        with self._lock:
            for voice in self.voices:
                k = voice.key
                ours = k == key or (isinstance(k, tuple) and len(k) > n and k[:n] == key)
                if ours and voice.fade_left < 0:
                    voice.fade_left = voice.fade_total = self._fade

    def stop_group(self, group: str) -> None:
        """Fade out every voice started with `group` (a new match: the last one's cues)."""
        with self._lock:
            for voice in self.voices:
                if voice.group == group and voice.fade_left < 0:
                    voice.fade_left = voice.fade_total = self._fade

    def playing(self, key: Hashable) -> bool:
        with self._lock:
            return any(v.key == key and v.fade_left < 0 for v in self.voices)

    # -- from the device's thread (or a test, offline) ---------------------------------

    def render(self, frames: int) -> Block:
        out = np.zeros((frames, 2), dtype=np.float32)
        with self._lock:
            speaking = any(v.bus == "voice" and v.position >= 0 for v in self.voices)
            duck = self._duck_ramp(frames, DUCK if speaking else 1.0)
            kept = []
            for voice in self.voices:
                if self._mix_voice(voice, out, duck if voice.bus == "music" else None):
                    kept.append(voice)
            self.voices = kept
        gain = 0.0 if self.muted else self.master
        if gain != 1.0:
            out *= gain
        return self._limited(out)

    def _duck_ramp(self, frames: int, target: float) -> Block:
        """The music's gain over this block, moving towards `target` at DUCK_S a step."""
        step = (1.0 - DUCK) / (DUCK_S * self.rate)
        change = np.arange(1, frames + 1, dtype=np.float64) * step
        if target < self._duck:
            ramp = np.maximum(target, self._duck - change)
        else:
            ramp = np.minimum(target, self._duck + change)
        self._duck = float(ramp[-1])
        return ramp.astype(np.float32)

    def _mix_voice(self, voice: Voice, out: Block, duck: Block | None = None) -> bool:
        """Add `voice`'s next samples to `out` (the music's times `duck`); False when it
        has ended."""
        frames = len(out)
        if voice.loop and voice.position >= len(voice.clip):
            voice.position = 0  # it ended on the last block's last sample
        if voice.loop and voice.position >= 0 and voice.position + frames > len(voice.clip):
            # Round the end of a loop: this block in two parts, the end and the start.
            first = len(voice.clip) - voice.position
            alive = self._mix_voice(voice, out[:first], None if duck is None else duck[:first])
            if not alive:
                return False
            voice.position = 0
            rest = None if duck is None else duck[first:]
            return self._mix_voice(voice, out[first:], rest)
        if voice.position < 0:  # not started yet
            wait = -voice.position
            if voice.fade_left >= 0:
                return False  # stopped before it began
            if wait >= frames:
                voice.position += frames
                return True
            voice.position = 0
            return self._mix_voice(voice, out[wait:], None if duck is None else duck[wait:])
        n = min(frames, len(voice.clip) - voice.position)
        if voice.fade_left >= 0:
            n = min(n, voice.fade_left)
        if n <= 0:
            return False
        samples = voice.clip[voice.position : voice.position + n]
        bus = self.bus_gain.get(voice.bus, 1.0)
        if voice.fade_left >= 0:
            left = voice.fade_left - np.arange(n, dtype=np.float32)
            samples = (samples * (left / np.float32(voice.fade_total))).astype(np.float32)
            voice.fade_left -= n
        if duck is not None:
            samples = (samples * duck[:n]).astype(np.float32)
        out[:n, 0] += samples * (voice.left * bus)
        out[:n, 1] += samples * (voice.right * bus)
        voice.position += n
        if voice.fade_left == 0:
            return False
        return voice.loop or voice.position < len(voice.clip)

    def _limited(self, out: Block) -> Block:
        loud = np.abs(out).max(axis=1)
        if self._limit >= 1.0 and float(loud.max(initial=0.0)) <= CEILING:
            return out
        # A hair under the ceiling, so rounding to float32 cannot lift a sample over it.
        need = np.minimum(1.0, CEILING * 0.999 / np.maximum(loud, 1e-12))
        steps = np.arange(1, len(out) + 1, dtype=np.float64) * self._release
        # g[n] = min(limit + (n + 1) r, min over m <= n of need[m] + (n - m) r), at most 1.
        running = np.minimum.accumulate(need - steps) + steps
        gain = np.minimum(np.minimum(running, self._limit + steps), 1.0)
        self._limit = float(gain[-1])
        return (out * gain[:, None].astype(np.float32)).astype(np.float32)
