"""Build the announcer's lines: speech from espeak-ng, made to sound like a game.

Run `.venv/bin/python scripts/build_sounds.py` after changing a line or adding a fighter
(the winner lines name every fighter in assets/fighters/). It needs espeak-ng
(`apt-get install -y espeak-ng`); the game does not: the WAV files it writes to
assets/sounds/announcer/ are committed, as the models are.

Each line is spoken slowly and low by espeak-ng's English voice, then in numpy:
resampled to 48 kHz a fifth lower (a bigger voice), driven into soft saturation (a
shouted, hot microphone), squeezed by a compressor, given a short arena echo (three
taps, 70-190 ms) and normalised to -3 dBFS. The same text always gives the same file.
"""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
import tempfile
import wave
from pathlib import Path

import numpy as np
import numpy.typing as npt

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from game.audio.clips import ANNOUNCER_DIR, RATE  # noqa: E402
from game.sim.fighters import load_roster  # noqa: E402

LINES = {
    "round_1": "Round one",
    "round_2": "Round two",
    "round_3": "Round three",
    "round_4": "Round four",
    "final_round": "Final round",
    "fight": "Fight!",
    "ko": "K O!",
    "double_ko": "Double K O!",
    "time": "Time!",
    "ring_out": "Ring out!",
    "draw": "Draw!",
}
PITCH = 0.8  # a fifth-ish lower: played back slower from a higher rate
PEAK = 10.0 ** (-3.0 / 20.0)

Samples = npt.NDArray[np.float64]


def speak(text: str, work: Path) -> tuple[Samples, int]:
    out = work / "line.wav"
    subprocess.run(
        ["espeak-ng", "-v", "en-us", "-s", "125", "-p", "35", "-a", "180", "-w", str(out), text],
        check=True,
    )
    with wave.open(str(out)) as wav:
        rate = wav.getframerate()
        data = np.frombuffer(wav.readframes(wav.getnframes()), dtype="<i2")
    return data.astype(np.float64) / 32768.0, rate


def process(voice: Samples, rate: int) -> Samples:
    # Resample: read the voice `PITCH` times as fast as RATE would (lower and longer).
    duration = len(voice) / rate / PITCH
    t = np.arange(int(duration * RATE)) / RATE
    x = np.interp(t * PITCH * rate, np.arange(len(voice)), voice)
    # Hot microphone: soft saturation, then a compressor (a 10 ms envelope, 3:1 above
    # -18 dB).
    x = np.tanh(x * 3.0) / math.tanh(3.0)
    window = int(0.01 * RATE)
    envelope = np.sqrt(np.convolve(x * x, np.ones(window) / window, mode="same")) + 1e-9
    threshold = 10.0 ** (-18.0 / 20.0)
    over = np.maximum(envelope / threshold, 1.0)
    x = x * over ** (1.0 / 3.0 - 1.0)
    # The arena: three echoes.
    out = np.zeros(len(x) + int(0.4 * RATE))
    out[: len(x)] += x
    for delay_s, gain in ((0.07, 0.35), (0.13, 0.22), (0.19, 0.12)):
        d = int(delay_s * RATE)
        out[d : d + len(x)] += gain * x
    # Trim the silence espeak leaves, keep 30 ms either side, fade the ends.
    loud = np.flatnonzero(np.abs(out) > 0.01 * np.abs(out).max())
    pad = int(0.03 * RATE)
    out = out[max(0, loud[0] - pad) : loud[-1] + pad]
    ramp = int(0.005 * RATE)
    out[:ramp] *= np.linspace(0.0, 1.0, ramp)
    out[-ramp:] *= np.linspace(1.0, 0.0, ramp)
    return np.asarray(out * (PEAK / np.abs(out).max()))


def write(path: Path, samples: Samples) -> None:
    pcm = (samples * 32767.0).round().astype("<i2")
    with wave.open(str(path), "wb") as wav:
        wav.setnchannels(1)
        wav.setsampwidth(2)
        wav.setframerate(RATE)
        wav.writeframes(pcm.tobytes())


def main() -> int:
    if shutil.which("espeak-ng") is None:
        print("build_sounds: espeak-ng is not installed (apt-get install -y espeak-ng)")
        return 1
    lines = dict(LINES)
    for fighter_id, fighter in load_roster().items():
        lines[f"wins_{fighter_id}"] = f"{fighter.name} wins!"
    ANNOUNCER_DIR.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for name, text in lines.items():
            voice, rate = speak(text, Path(tmp))
            samples = process(voice, rate)
            write(ANNOUNCER_DIR / f"{name}.wav", samples)
            print(f"{name}.wav  {len(samples) / RATE:.2f} s  {text!r}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
