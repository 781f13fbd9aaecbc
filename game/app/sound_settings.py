"""Sound volumes: `sound.toml` beside controls.toml, read by the same rules (the first
run writes the defaults; a file that cannot be used is one warning naming the line and
the field, the defaults play and the file is left as it was). The SOUND screen writes it
when the player changes a volume there.

    [volume]      # percent, 0 to 100
    master = 80
    effects = 100
    voice = 100
    music = 70
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from game.app import settings
from game.app.settings import BadField
from game.audio.mixer import BUSES, Mixer
from game.files import atomic_write

CHANNELS = ("master", *BUSES)
DEFAULT_PERCENT = {"master": 80, "effects": 100, "voice": 100, "music": 70}


@dataclass(frozen=True)
class Volumes:
    """Percent per channel: master, effects, voice, music."""

    percent: tuple[tuple[str, int], ...] = tuple(DEFAULT_PERCENT.items())

    def of(self, channel: str) -> int:
        return dict(self.percent)[channel]

    def changed(self, channel: str, percent: int) -> Volumes:
        """These volumes with `channel` at `percent` (kept within 0-100)."""
        value = max(0, min(100, percent))
        return Volumes(tuple((c, value if c == channel else p) for c, p in self.percent))

    def apply(self, mixer: Mixer) -> None:
        mixer.master = self.of("master") / 100.0
        for bus in BUSES:
            mixer.bus_gain[bus] = self.of(bus) / 100.0


def sound_path(environ: dict[str, str] | os._Environ[str] = os.environ) -> Path:
    return settings.config_path("sound.toml", environ)


def default_text(volumes: Volumes | None = None) -> str:
    """The file's text for `volumes` (the defaults if None)."""
    volumes = volumes if volumes is not None else Volumes()
    lines = [
        "# Chibi Shock sound volumes, in percent (0 to 100). M mutes while playing.",
        "",
        "[volume]",
    ]
    lines += [f"{channel} = {volumes.of(channel)}" for channel in CHANNELS]
    return "\n".join(lines) + "\n"


def save_volumes(path: Path, volumes: Volumes) -> None:
    """What the SOUND screen set, written whole (atomic_write). Raises OSError."""
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, default_text(volumes).encode("utf-8"))


def load_volumes(path: Path) -> tuple[Volumes, list[str]]:
    found = settings.read(path, default_text(), what="volumes", noun="sound settings")
    if found.data is None:
        return Volumes(), [found.warning] if found.warning else []
    try:
        return _parse(found.data), []
    except BadField as bad:
        return Volumes(), [bad.warning(path, found.text, "volumes")]


def _parse(data: dict[str, object]) -> Volumes:
    for section in data:
        if section != "volume":
            raise BadField(section, "", "unknown section (volume)")
    table = data.get("volume", {})
    if not isinstance(table, dict):
        raise BadField("volume", "", "expected a table")
    percent = dict(DEFAULT_PERCENT)
    for channel, value in table.items():
        if channel not in CHANNELS:
            raise BadField("volume", channel, f"unknown channel (one of {', '.join(CHANNELS)})")
        if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= 100:
            raise BadField("volume", channel, "expected a whole percent from 0 to 100")
        percent[channel] = value
    return Volumes(tuple((c, percent[c]) for c in CHANNELS))
