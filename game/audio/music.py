"""The music: two short loops written as step patterns and played by a tiny sequencer
over our own synth voices (a drum kit, a bass, a lead, a pad).

A track is a tempo, a key's scale and patterns of 16 steps a bar: one character a step,
`x` a hit for the drums, a scale degree (1-9) for the bass and lead, `.` a rest. It is
rendered once, as one clip, and loops without a seam: the tails that run past the end
are folded back onto the start.

- `title`: 100 bpm, A minor pentatonic, soft pad and a slow lead: the menus.
- `match`: 132 bpm, the same key, four-on-the-floor kick, a driving bass, a lead in
  answer phrases: the fight.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from game.audio.synth import RATE, Clip

Wave = npt.NDArray[np.float64]

A_MINOR_PENTATONIC = (0, 3, 5, 7, 10, 12, 15, 17, 19)  # semitones over A
ROOT_HZ = 110.0  # A2


@dataclass(frozen=True)
class Track:
    bpm: float
    bars: int
    kick: str
    snare: str
    hat: str
    bass: str
    lead: str
    pad: tuple[int, ...]  # one chord root (scale degree) a bar
    gain: float


def _degree_hz(degree: int, octave: int) -> float:
    semis = A_MINOR_PENTATONIC[degree - 1]
    return float(ROOT_HZ * 2.0 ** (octave + semis / 12.0))


def _env(n: int, attack_s: float, half_life_s: float) -> Wave:
    t = np.arange(n) / RATE
    return np.minimum(1.0, t / max(attack_s, 1e-4)) * 0.5 ** (t / half_life_s)


def _kick(n: int) -> Wave:
    t = np.arange(n) / RATE
    f = 50.0 + 90.0 * np.exp(-t / 0.03)
    return np.sin(2 * math.pi * np.cumsum(f) / RATE) * 0.5 ** (t / 0.08)


def _snare(n: int, rng: np.random.Generator) -> Wave:
    t = np.arange(n) / RATE
    tone = np.sin(2 * math.pi * 185.0 * t) * 0.5 ** (t / 0.03)
    noise = rng.standard_normal(n) * 0.5 ** (t / 0.05)
    return 0.5 * tone + 0.5 * noise


def _hat(n: int, rng: np.random.Generator) -> Wave:
    t = np.arange(n) / RATE
    noise = rng.standard_normal(n)
    bright = np.diff(noise, prepend=0.0)  # a first difference: high frequencies
    return bright * 0.5 ** (t / 0.012)


def _bass(n: int, hz: float) -> Wave:
    t = np.arange(n) / RATE
    tone = sum(np.sin(2 * math.pi * hz * k * t) / k for k in (1, 2, 3, 4))
    return np.asarray(tone) * _env(n, 0.004, 0.12)


def _lead(n: int, hz: float) -> Wave:
    t = np.arange(n) / RATE
    vibrato = 1.0 + 0.006 * np.sin(2 * math.pi * 5.5 * t) * np.minimum(1.0, t / 0.15)
    phase = 2 * math.pi * np.cumsum(hz * vibrato) / RATE
    tone = sum(np.sin(k * phase) / k for k in (1, 3, 5))  # squarish: odd harmonics
    return np.asarray(tone) * _env(n, 0.01, 0.25)


def _pad(n: int, root: int) -> Wave:
    t = np.arange(n) / RATE
    out = np.zeros(n)
    for degree in (root, root + 2, root + 4):
        hz = _degree_hz(min(degree, 9), 1)
        out += np.sin(2 * math.pi * hz * t) + 0.3 * np.sin(2 * math.pi * hz * 2.003 * t)
    swell = np.minimum(1.0, t / 0.4) * np.minimum(1.0, (n / RATE - t) / 0.4)
    return np.asarray(out * swell / 3.0)


def _drum(name: str, rng: np.random.Generator) -> Wave:
    if name == "kick":
        return 0.9 * _kick(round(0.3 * RATE))
    if name == "snare":
        return 0.45 * _snare(round(0.25 * RATE), rng)
    return 0.12 * _hat(round(0.06 * RATE), rng)


def render(track: Track) -> Clip:
    """The whole loop as one clip, its overhang folded onto its start."""
    step_s = 60.0 / track.bpm / 4.0
    steps = 16 * track.bars
    length = round(steps * step_s * RATE)
    out = np.zeros(length + RATE)  # a second of overhang, folded back below
    rng = np.random.default_rng(42)
    for pattern, name in ((track.kick, "kick"), (track.snare, "snare"), (track.hat, "hat")):
        for i in range(steps):
            if pattern[i % len(pattern)] == "x":
                start = round(i * step_s * RATE)
                hit = _drum(name, rng)
                out[start : start + len(hit)] += hit
    for pattern, octave, voice, level in (
        (track.bass, 0, _bass, 0.35),
        (track.lead, 2, _lead, 0.16),
    ):
        for i in range(steps):
            symbol = pattern[i % len(pattern)]
            if symbol.isdigit():
                start = round(i * step_s * RATE)
                note = voice(round(0.5 * RATE), _degree_hz(int(symbol), octave))
                out[start : start + len(note)] += level * note
    bar = round(16 * step_s * RATE)
    for b in range(track.bars):
        chord = 0.08 * _pad(bar, track.pad[b % len(track.pad)])
        out[b * bar : b * bar + len(chord)] += chord
    looped = out[:length].copy()
    looped[: len(out) - length] += out[length:]
    peak = float(np.abs(looped).max())
    return (looped * (track.gain / peak)).astype(np.float32)


TITLE = Track(
    bpm=100,
    bars=4,
    kick="x.......x.......",
    snare="....x.......x...",
    hat="..x...x...x...x.",
    bass="1.......1...5...3.......3...2...4.......4...5...5.......5...4...",
    lead="5...4...3...2...1...........2.3.4...5...6...5.....4.3...........",
    pad=(1, 3, 4, 5),
    gain=0.5,
)

MATCH = Track(
    bpm=132,
    bars=4,
    kick="x...x...x...x...",
    snare="....x.......x..x",
    hat="x.xxx.xxx.xxx.xx",
    bass="1.1.5.1.1.1.4.5.3.3.7.3.3.3.2.3.4.4.8.4.4.4.5.4.5.5.9.5.5.4.3.2.",
    lead="5.6.5...3.2.1...............5.6.8.6.5...3.5.....................",
    pad=(1, 3, 4, 5),
    gain=0.55,
)


def tracks() -> dict[str, Clip]:
    return {"title": render(TITLE), "match": render(MATCH)}
