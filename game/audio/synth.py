"""The game's sounds, made from numbers: float32 mono clips at 48 kHz, peak 1.0 or less.

A blow is three parts: a transient (a few milliseconds of filtered noise: the contact),
a body (the struck head ringing) and a tail (its decay). The body comes from the same
material as the head's shock oscillation (the patent's hardness and viscosity):

- its pitch is `BODY_HZ_PER_HARDNESS_HZ` times the material's hardness (rubber 3 Hz ->
  165 Hz, wood 5 Hz -> 275 Hz, metal 8 Hz -> 440 Hz), a kick's a fifth lower;
- it rings with the material's half-life (`RING_PER_HALF_LIFE` of it), so jelly hums on,
  stone stops dead;
- its pitch bends with the head's own oscillation, e^(-kt) cos(wt) at the material's
  k and w, deeper the softer the material: a rubber head goes *boing*, a stone one
  *tok*;
- harder materials add the inharmonic partials of a struck bar (2.76 and 5.40 times the
  fundamental), so metal rings and wood knocks.

Everything is deterministic: the noise comes from a generator seeded per clip, so the
same numbers always make the same samples (tests compare soundtracks exactly).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from game.sim.fighters import Material

Clip = npt.NDArray[np.float32]

RATE = 48_000
TICK_FRAMES = RATE // 60  # one simulation tick of sound

BODY_HZ_PER_HARDNESS_HZ = 55.0
KICK_PITCH = 0.8
RING_PER_HALF_LIFE = 1.0
MIN_RING_S = 0.012
BAR_PARTIALS = (1.0, 2.76, 5.40)
ATTACK_S = 0.001  # a clip's fade-in: no click at its start


def _times(seconds: float) -> npt.NDArray[np.float64]:
    return np.arange(max(1, round(seconds * RATE)), dtype=np.float64) / RATE


def _decay(t: npt.NDArray[np.float64], half_life_s: float) -> npt.NDArray[np.float64]:
    return np.asarray(0.5 ** (t / half_life_s), dtype=np.float64)


def _noise(n: int, seed: int) -> npt.NDArray[np.float64]:
    return np.random.default_rng(seed).standard_normal(n)


def _lowpass(x: npt.NDArray[np.float64], cutoff_hz: float) -> npt.NDArray[np.float64]:
    """A one-pole low-pass (6 dB an octave), applied in the frequency domain."""
    n = len(x)
    size = 1 << (2 * n - 1).bit_length()
    spectrum = np.fft.rfft(x, size)
    f = np.fft.rfftfreq(size, 1.0 / RATE)
    return np.asarray(np.fft.irfft(spectrum / (1.0 + 1j * f / cutoff_hz), size)[:n])


def _finish(x: npt.NDArray[np.float64], peak: float) -> Clip:
    """Fade in over ATTACK_S, out over the last 5 ms, scale to `peak`."""
    x = x.copy()
    ramp = min(len(x), max(1, round(ATTACK_S * RATE)))
    x[:ramp] *= np.linspace(0.0, 1.0, ramp, endpoint=False)
    tail = min(len(x), round(0.005 * RATE))
    x[len(x) - tail :] *= np.linspace(1.0, 0.0, tail)
    top = float(np.abs(x).max())
    if top > 0.0:
        x *= peak / top
    return x.astype(np.float32)


def body_hz(material: Material, *, kick: bool = False) -> float:
    """The pitch a head of this material rings at when struck."""
    return BODY_HZ_PER_HARDNESS_HZ * material.hardness_hz * (KICK_PITCH if kick else 1.0)


def ring_half_life_s(material: Material, *, heavy: bool = False) -> float:
    return max(MIN_RING_S, material.half_life_ms / 1000.0 * RING_PER_HALF_LIFE) * (
        1.5 if heavy else 1.0
    )


def _ring(material: Material, *, kick: bool, heavy: bool) -> npt.NDArray[np.float64]:
    """The struck head: a bent, decaying tone with the bar's partials for hard heads."""
    half_life = ring_half_life_s(material, heavy=heavy)
    t = _times(min(2.5, 9.0 * half_life + 0.03))
    w = 2.0 * math.pi * material.hardness_hz
    k = math.log(2.0) / (material.half_life_ms / 1000.0)
    # The head's own oscillation bends the pitch: softer heads bend further.
    depth = 0.45 * min(1.0, 2.5 / material.hardness_hz)
    bend = 1.0 + depth * np.exp(-k * t) * np.cos(w * t)
    hard = min(1.0, max(0.0, (material.hardness_hz - 2.0) / 7.0))
    f0 = body_hz(material, kick=kick)
    out = np.zeros_like(t)
    for i, ratio in enumerate(BAR_PARTIALS):
        amp = 1.0 if i == 0 else hard * (0.55 if i == 1 else 0.3)
        if amp <= 0.0:
            continue
        phase = 2.0 * math.pi * np.cumsum(f0 * ratio * bend) / RATE
        out += amp * np.sin(phase) * _decay(t, half_life / ratio)
    return out


def _transient(seconds: float, cutoff_hz: float, seed: int) -> npt.NDArray[np.float64]:
    t = _times(seconds)
    return _lowpass(_noise(len(t), seed), cutoff_hz) * _decay(t, seconds / 4.0)


def _thump(hz: float, half_life_s: float, seconds: float) -> npt.NDArray[np.float64]:
    t = _times(seconds)
    # A falling pitch (a drum's): starts an octave up, settles on `hz`.
    f = hz * (1.0 + np.exp(-t / 0.02))
    return np.sin(2.0 * math.pi * np.cumsum(f) / RATE) * _decay(t, half_life_s)


def _mix(*parts: tuple[npt.NDArray[np.float64], float]) -> npt.NDArray[np.float64]:
    n = max(len(p) for p, _ in parts)
    out = np.zeros(n)
    for part, gain in parts:
        out[: len(part)] += gain * part / max(1e-9, float(np.abs(part).max()))
    return out


def hit(material: Material, *, kick: bool, heavy: bool) -> Clip:
    """A blow landing on a head of `material`: kicks lower and fuller, knockdowns with a
    deep thump under them."""
    seed = round(material.hardness_hz * 1000) + (7 if kick else 0) + (13 if heavy else 0)
    parts = [
        (_transient(0.006 if kick else 0.004, 5000.0 if kick else 7000.0, seed), 0.8),
        (_ring(material, kick=kick, heavy=heavy), 1.0),
    ]
    if kick or heavy:
        parts.append((_thump(70.0 if heavy else 95.0, 0.07 if heavy else 0.04, 0.35), 0.7))
    return _finish(_mix(*parts), 0.95 if heavy else 0.8 if kick else 0.7)


def ko(material: Material) -> Clip:
    """Under the last blow of a round (which plays its own hit): a long low boom, the head
    ringing on, and a noisy tail."""
    t = _times(1.4)
    tail = _lowpass(_noise(len(t), 99), 900.0) * _decay(t, 0.25)
    boom = _thump(50.0, 0.3, 1.4)
    ring = _ring(material, kick=True, heavy=True)
    return _finish(_mix((boom, 1.0), (ring, 0.5), (tail, 0.25)), 0.9)


def whoosh(*, kick: bool, heavy: bool) -> Clip:
    """An attack cutting the air: band-passed noise swelling to the blow and away; kicks
    lower and longer than punches, heavy blows lower and longer still."""
    seconds = (0.22 if kick else 0.15) * (1.35 if heavy else 1.0)
    t = _times(seconds)
    low, high = (500.0, 1600.0) if kick else (900.0, 3200.0)
    if heavy:
        low, high = low * 0.7, high * 0.7
    noise = _noise(len(t), 23 + (1 if kick else 0) + (2 if heavy else 0))
    band = _lowpass(noise, high) - _lowpass(noise, low)
    swell = np.sin(np.pi * np.minimum(1.0, t / seconds) ** 0.7) ** 2
    return _finish(band * swell, 0.3 if heavy else 0.22)


def block() -> Clip:
    """The mesh shield stopping a blow: a short, bright electric buzz, quieter than a hit."""
    t = _times(0.14)
    buzz = np.sign(np.sin(2.0 * math.pi * 880.0 * t)) * 0.5 + np.sin(2.0 * math.pi * 1320.0 * t)
    fizz = _lowpass(_noise(len(t), 3), 9000.0)
    return _finish(_mix((buzz * _decay(t, 0.025), 1.0), (fizz * _decay(t, 0.012), 0.4)), 0.45)


def grab() -> Clip:
    """A throw taking hold: a dull cloth-and-body whump."""
    t = _times(0.18)
    body = _lowpass(_noise(len(t), 5), 600.0) * _decay(t, 0.03)
    return _finish(_mix((body, 1.0), (_thump(120.0, 0.03, 0.18), 0.6)), 0.6)


def escape() -> Clip:
    """A throw broken: a quick slap of hands."""
    return _finish(_transient(0.02, 4000.0, 11), 0.55)


def fall(material: Material) -> Clip:
    """A fighter hitting the floor: a deep thud and its head knocking once."""
    t = _times(0.5)
    dust = _lowpass(_noise(len(t), 17), 1200.0) * _decay(t, 0.05)
    knock = _ring(material, kick=True, heavy=False)
    return _finish(_mix((_thump(60.0, 0.07, 0.5), 1.0), (dust, 0.5), (knock, 0.35)), 0.85)


def jump() -> Clip:
    """Off the floor: a scuff of the feet and a short spring rising in pitch."""
    t = _times(0.16)
    f = 260.0 * (1.0 + 1.2 * t / 0.16)
    spring = np.sin(2.0 * math.pi * np.cumsum(f) / RATE) * _decay(t, 0.04)
    scuff = _transient(0.03, 3000.0, 29)
    return _finish(_mix((scuff, 0.8), (spring, 0.5)), 0.3)


def landing() -> Clip:
    """Feet back on the floor after a jump: a soft thump."""
    return _finish(
        _mix((_thump(90.0, 0.025, 0.15), 1.0), (_transient(0.01, 2000.0, 19), 0.3)), 0.35
    )


def ring_out() -> Clip:
    """Over the edge: a falling whistle, then a far-off thud."""
    t = _times(0.7)
    f = 1400.0 * np.exp(-t * 2.3)
    whistle = np.sin(2.0 * math.pi * np.cumsum(f) / RATE) * np.minimum(1.0, t / 0.03)
    out = np.zeros(len(t) + round(0.35 * RATE))
    out[: len(t)] += 0.6 * whistle
    thud = _thump(55.0, 0.08, 0.35)
    out[len(t) : len(t) + len(thud)] += thud
    return _finish(out, 0.8)


def bell(strikes: int) -> Clip:
    """The ring bell: `strikes` dings a fifth of a second apart (1 round start, 2 fight,
    3 round over)."""
    t = _times(1.2)
    ding = np.zeros_like(t)
    for ratio, amp, half_life in (
        (1.0, 1.0, 0.35),
        (2.0, 0.5, 0.2),
        (2.76, 0.4, 0.12),
        (5.4, 0.2, 0.05),
    ):
        ding += amp * np.sin(2.0 * math.pi * 660.0 * ratio * t) * _decay(t, half_life)
    gap = round(0.2 * RATE)
    out = np.zeros(len(t) + gap * (strikes - 1))
    for i in range(strikes):
        out[i * gap : i * gap + len(t)] += ding
    return _finish(out, 0.6)


def _notes(notes: tuple[tuple[float, float], ...], *, bright: float) -> npt.NDArray[np.float64]:
    """Short tones one after another: (Hz, seconds) each, with a touch of the octave."""
    parts = []
    for hz, seconds in notes:
        t = _times(seconds)
        tone = np.sin(2.0 * math.pi * hz * t) + bright * np.sin(4.0 * math.pi * hz * t)
        parts.append(tone * _decay(t, seconds / 2.5))
    return np.concatenate(parts)


def menu(kind: str) -> Clip:
    """The menus' sounds: `move` (a blip), `confirm` (a rising pair), `back` (a falling
    pair), `pick` (the select screen's bright stab), `pause` (a falling three-note sting)."""
    if kind == "move":
        return _finish(_notes(((1200.0, 0.035),), bright=0.2), 0.25)
    if kind == "confirm":
        return _finish(_notes(((880.0, 0.06), (1320.0, 0.09)), bright=0.3), 0.3)
    if kind == "back":
        return _finish(_notes(((990.0, 0.06), (660.0, 0.09)), bright=0.3), 0.28)
    if kind == "pick":
        t = _times(0.35)
        chord = sum(np.sin(2.0 * math.pi * hz * t) for hz in (440.0, 554.4, 659.3, 880.0))
        return _finish(np.asarray(chord) * _decay(t, 0.08), 0.4)
    if kind == "pause":
        return _finish(_notes(((880.0, 0.08), (659.3, 0.08), (440.0, 0.2)), bright=0.4), 0.35)
    raise ValueError(f"no menu sound {kind!r}")
