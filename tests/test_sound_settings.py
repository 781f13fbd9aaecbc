"""sound.toml: volumes per channel beside controls.toml, by the same rules (the first
run writes the defaults; a bad file is one warning naming the line and field, the
defaults play, the file is left as it was)."""

from __future__ import annotations

from pathlib import Path

import pytest

from game.app.sound_settings import (
    DEFAULT_PERCENT,
    Volumes,
    default_text,
    load_volumes,
    sound_path,
)
from game.audio.mixer import Mixer


def test_sound_settings_sit_beside_the_controls() -> None:
    path = sound_path({"XDG_CONFIG_HOME": "/some/config"})
    assert path == Path("/some/config") / "chibi-shock" / "sound.toml"


def test_first_run_writes_the_defaults(tmp_path: Path) -> None:
    path = tmp_path / "chibi-shock" / "sound.toml"
    volumes, warnings = load_volumes(path)
    assert warnings == [] and volumes == Volumes()
    assert path.read_text(encoding="utf-8") == default_text()
    again, warnings = load_volumes(path)  # and reads them back the same
    assert warnings == [] and again == volumes


def test_the_volumes_set_the_mixer(tmp_path: Path) -> None:
    path = tmp_path / "sound.toml"
    path.write_text("[volume]\nmaster = 50\nmusic = 0\n", encoding="utf-8")
    volumes, warnings = load_volumes(path)
    assert warnings == []
    assert volumes.of("master") == 50 and volumes.of("music") == 0
    assert volumes.of("effects") == DEFAULT_PERCENT["effects"]
    mixer = Mixer()
    volumes.apply(mixer)
    assert mixer.master == 0.5
    assert mixer.bus_gain == {"effects": 1.0, "voice": 1.0, "music": 0.0}


@pytest.mark.parametrize(
    ("text", "line", "words"),
    [
        ("[volume]\nmaster = 50\nvoice = 101\n", 3, "volume.voice: expected a whole percent"),
        ("[volume]\nmaster = -1\n", 2, "volume.master: expected a whole percent"),
        ('[volume]\neffects = "loud"\n', 2, "volume.effects: expected a whole percent"),
        ("[volume]\nmaster = true\n", 2, "expected a whole percent"),
        ("[volume]\nmaster = 50.5\n", 2, "expected a whole percent"),
        ("[volume]\ncowbell = 100\n", 2, "volume.cowbell: unknown channel"),
        ("[volumes]\nmaster = 10\n", 1, "volumes: unknown section"),
        ("[volume]\nmaster = \n", 2, "Invalid value"),
    ],
)
def test_a_bad_file_gives_the_defaults_and_one_warning(
    tmp_path: Path, text: str, line: int, words: str
) -> None:
    path = tmp_path / "sound.toml"
    path.write_text(text, encoding="utf-8")
    volumes, warnings = load_volumes(path)
    assert volumes == Volumes()
    assert len(warnings) == 1, warnings
    warning = warnings[0]
    assert warning.startswith(f"{path}: ") and f"line {line}" in warning, warning
    assert words in warning and "\n" not in warning, warning
    assert path.read_text(encoding="utf-8") == text  # untouched
