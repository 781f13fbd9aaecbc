"""A match's soundtrack rendered without a device: one tick of sound per tick of play.

`Soundtrack` follows a match session as the window does (after each tick: drain the
event log, update the cues, mix a tick's worth of samples) and keeps the samples, for
tests and clips written to disk; `bench_mixer` times the mixer for `bench --audio`.
"""

from __future__ import annotations

import io
import time
import wave
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import numpy.typing as npt

from game.audio.cues import SoundBank, SoundCues
from game.audio.mixer import Mixer
from game.audio.synth import RATE, TICK_FRAMES
from game.controllers import CpuController
from game.files import atomic_write
from game.session import MatchSession
from game.sim.constants import TICK_HZ
from game.sim.fighters import FighterDef


class Soundtrack:
    def __init__(self, session: MatchSession, cues: SoundCues | None = None) -> None:
        self.session = session
        self.cues = cues if cues is not None else SoundCues(session.roster, Mixer())
        self.blocks: list[npt.NDArray[np.float32]] = []

    @property
    def mixer(self) -> Mixer:
        return self.cues.mixer

    def follow(self) -> None:
        """After the session took a tick (or a rollback and re-simulation): cue what its
        event log says, then mix one tick of sound."""
        session = self.session
        self.cues.update(session.tick, session.view, *session.drain_effects())
        self.blocks.append(self.mixer.render(TICK_FRAMES))

    def samples(self) -> npt.NDArray[np.float32]:
        if not self.blocks:
            return np.zeros((0, 2), dtype=np.float32)
        return np.concatenate(self.blocks)


def wav_bytes(samples: npt.NDArray[np.float32]) -> bytes:
    """16-bit stereo PCM at RATE in a WAV container."""
    pcm = (np.clip(samples, -1.0, 1.0) * 32767.0).round().astype("<i2")
    buffer = io.BytesIO()
    with wave.open(buffer, "wb") as out:
        out.setnchannels(2)
        out.setsampwidth(2)
        out.setframerate(RATE)
        out.writeframes(pcm.tobytes())
    return buffer.getvalue()


def write_wav(path: Path, samples: npt.NDArray[np.float32]) -> None:
    atomic_write(path, wav_bytes(samples))


def demo_session(
    roster: Mapping[str, FighterDef], fighters: tuple[str, str], seed: int
) -> MatchSession:
    """The attract match: CPU against CPU (the same seed, the same match)."""
    return MatchSession(roster, fighters, [CpuController(), CpuController()], seed=seed)


def stream_demo_wav(
    roster: Mapping[str, FighterDef],
    fighters: tuple[str, str],
    *,
    seconds: float,
    seed: int,
    path: Path,
) -> None:
    """The attract match's soundtrack (`demo --out FILE.wav`, and the MP4's), written to
    `path` a tick at a time: memory stays flat however long."""
    session = demo_session(roster, fighters, seed)
    cues = SoundCues(roster, Mixer())
    with wave.open(str(path), "wb") as out:
        out.setnchannels(2)
        out.setsampwidth(2)
        out.setframerate(RATE)
        for _ in range(max(1, round(seconds * TICK_HZ))):
            session.advance()
            cues.update(session.tick, session.view, *session.drain_effects())
            block = cues.mixer.render(TICK_FRAMES)
            out.writeframes((np.clip(block, -1.0, 1.0) * 32767.0).round().astype("<i2").tobytes())


def bench_mixer(roster: Mapping[str, FighterDef], *, buffers: int = 2000) -> dict[str, object]:
    """`bench --audio`: the mixer's cost for one 20 ms buffer (960 frames) with every voice
    playing (each fighter's hit clips, restarted as they end) and the limiter at work."""
    bank = SoundBank(roster)
    clips = [bank.of(fid, name) for fid in roster for name in ("heavy", "ko", "fall")]
    mixer = Mixer()
    frames = RATE // 50
    seconds: list[float] = []
    clock = time.perf_counter
    for n in range(buffers):
        while len(mixer.voices) < mixer.voice_count:
            i = n + len(mixer.voices)
            mixer.play((n, i), clips[i % len(clips)], gain=1.0, pan=(i % 5 - 2) / 2)
        start = clock()
        mixer.render(frames)
        seconds.append(clock() - start)
    ordered = sorted(seconds)
    return {
        "buffer_ms": {
            "p50": round(ordered[len(ordered) // 2] * 1e3, 4),
            "p99": round(ordered[min(len(ordered) - 1, int(len(ordered) * 0.99))] * 1e3, 4),
            "max": round(ordered[-1] * 1e3, 4),
        },
        "buffer_frames": frames,
        "voices": mixer.voice_count,
        "buffers": buffers,
    }
