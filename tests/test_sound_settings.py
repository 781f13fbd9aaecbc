"""sound.toml: volumes per channel beside controls.toml, by the same rules (the first
run writes the defaults; a bad file is one warning naming the line and field, the
defaults play, the file is left as it was)."""

from __future__ import annotations

import logging
import os
from pathlib import Path

import pytest

from game.app.controls import default_bindings, load_bindings
from game.app.sound_settings import (
    DEFAULT_PERCENT,
    Volumes,
    default_text,
    load_volumes,
    sound_path,
)
from game.audio.mixer import Mixer
from game.cli import process_settings
from game.sim.tables import LINE_CHARS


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


# -- issue 22: every settings file through the same bounded reader, one line each -------------

LOADERS = {
    "sound.toml": (load_volumes, Volumes(), "[volume]\n", "master"),
    "controls.toml": (load_bindings, default_bindings(), "[keyboard.p1]\n", "up"),
}
HOSTILE = {
    "a 5,000-digit integer": lambda key: f"{key} = {'1' * 5000}\n",
    "a key holding a newline": lambda key: '"two\\nlines" = 1\n',
    "a key holding an escape sequence": lambda key: '"\\u001b[2J\\u001b[31mred" = 1\n',
    "a 60,000-character key": lambda key: f'"{"k" * 60_000}" = 1\n',
    "a 60,000-character bare key": lambda key: f"{'k' * 60_000} = 1\n",
}


def _is_one_line(warning: str) -> bool:
    return warning.isprintable() and len(warning) <= LINE_CHARS


@pytest.mark.parametrize("name", sorted(LOADERS))
@pytest.mark.parametrize("case", sorted(HOSTILE))
def test_a_hostile_settings_file_is_one_clipped_escaped_warning_and_the_defaults(
    tmp_path: Path, name: str, case: str
) -> None:
    load, defaults, section, key = LOADERS[name]
    path = tmp_path / name
    raw = (section + HOSTILE[case](key)).encode("utf-8")
    path.write_bytes(raw)
    found, warnings = load(path)  # type: ignore[operator]
    assert found == defaults
    assert len(warnings) == 1 and _is_one_line(warnings[0]), warnings
    assert warnings[0].startswith(f"{path}: "), warnings
    assert path.read_bytes() == raw  # untouched


@pytest.mark.parametrize("name", sorted(LOADERS))
def test_a_settings_file_that_is_a_symlink_to_itself_is_one_warning(
    tmp_path: Path, name: str
) -> None:
    """It was a 40-line traceback (`Path.resolve`'s RuntimeError) and no game."""
    load, defaults, _, _ = LOADERS[name]
    path = tmp_path / name
    path.symlink_to(name)
    found, warnings = load(path)  # type: ignore[operator]
    assert found == defaults
    assert len(warnings) == 1 and _is_one_line(warnings[0]), warnings
    assert "cannot read" in warnings[0] and "symbolic links" in warnings[0], warnings
    assert path.is_symlink() and os.readlink(path) == name  # left as it was
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]


def test_the_command_line_prints_every_warning_as_one_escaped_clipped_line(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Whatever a warning carries (a device's reason, a file's key), the entry point's
    logging prints one line per warning, as error lines are."""
    with process_settings():
        logging.getLogger("game.test").warning("%s", "a\nb \x1b[2J " + "x" * 60_000)
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("chibi-shock: a b \\x1b[2J xxx"), lines
    assert lines[0].isprintable() and len(lines[0]) <= len("chibi-shock: ") + LINE_CHARS
