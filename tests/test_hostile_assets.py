"""Hostile asset files: each of issue 9's cases is one AssetError naming the file and the
field, found quickly; none reaches the simulation or the renderer.

Each case edits one copy of the fixture fighter, move set or pose library (text
replacements, so the rest of the file stays valid) and loads it with the game's loader.
"""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import pytest

from game.sim.fighters import load_fighter
from game.sim.tables import AssetError
from tests.fixtures import FIGHTERS_DIR, MOVESETS_DIR, POSES_DIR


def _copy(tmp_path: Path) -> dict[str, Path]:
    folders = {}
    for name, source in (
        ("fighters", FIGHTERS_DIR),
        ("movesets", MOVESETS_DIR),
        ("poses", POSES_DIR),
    ):
        folders[name] = tmp_path / name
        shutil.copytree(source, folders[name])
    return folders


def _load(folders: dict[str, Path]) -> None:
    load_fighter(
        folders["fighters"] / "kiko.toml",
        moveset_dir=folders["movesets"],
        poses_dir=folders["poses"],
    )


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, (path, old)
    path.write_text(text.replace(old, new, 1))


# (which file, text to replace, replacement, words the error line must hold)
CASES = [
    ("fighters", "half_life_ms = ", "half_life_ms = 5e-324 #", ["half_life_ms"]),
    ("fighters", "push_radius_m = ", "push_radius_m = 1e308 #", ["push_radius_m"]),
    ("fighters", "knockdown_rise_mps = ", "knockdown_rise_mps = 1e308 #", ["knockdown_rise_mps"]),
    ("fighters", "health = ", "health = 10000000000 #", ["health"]),
    ("fighters", 'moveset = "standard"', 'moveset = "/etc/passwd"', ["moveset", "plain file name"]),
    ("fighters", 'moveset = "standard"', 'moveset = "../../x"', ["moveset"]),
    ("movesets", 'poses = "standard"', 'poses = "/etc/hosts"', ["poses", "plain file name"]),
    ("movesets", "active_frames = 2", "active_frames = 5000000", ["active_frames"]),
    ("movesets", "startup_frames = 4", "startup_frames = 99999", ["startup_frames"]),
    ("movesets", "blow = [0.0, 0.0, 1.0]", "blow = [inf, 0.0, 0.0]", ["blow", "finite"]),
    ("movesets", "blow = [0.0, 0.0, 1.0]", "blow = [nan, 0.0, 1.0]", ["blow", "finite"]),
    ("movesets", "rise_mps = 4.5", "rise_mps = 1e308", ["rise_mps"]),
    ("movesets", "speed_mps = 1.5", "speed_mps = -1e308", ["speed_mps"]),
    ("movesets", "damage = 5", "damage = 9999999999999999999", ["damage"]),
    ("movesets", "radius_m = 0.09", "radius_m = 1e300", ["radius_m"]),
    # Found by the fuzz suite: a newline in a value broke the error line in two.
    ("fighters", 'moveset = "standard"', 'moveset = "a\\nb"', ["moveset", "a\\nb"]),
    ("movesets", 'command = "P"', 'command = "P\\n"', ["command", "P\\n"]),
    ("fighters", "health = ", '"bad\\nkey" = 1\nhealth = ', ["bad\\nkey", "unknown field"]),
]


@pytest.mark.parametrize(("where", "old", "new", "words"), CASES)
def test_a_hostile_value_is_one_line_naming_file_and_field(
    tmp_path: Path, where: str, old: str, new: str, words: list[str]
) -> None:
    folders = _copy(tmp_path)
    target = {
        "fighters": folders["fighters"] / "kiko.toml",
        "movesets": folders["movesets"] / "standard.toml",
        "poses": folders["poses"] / "standard.toml",
    }[where]
    _edit(target, old, new)
    began = time.perf_counter()
    with pytest.raises(AssetError) as caught:
        _load(folders)
    assert time.perf_counter() - began < 5.0
    message = str(caught.value)
    assert "\n" not in message and str(target) in message, message
    for word in words:
        assert word in message, message


def test_a_nan_or_infinite_offset_or_pose_angle_is_refused(tmp_path: Path) -> None:
    folders = _copy(tmp_path)
    moveset = folders["movesets"] / "standard.toml"
    text = moveset.read_text()
    assert "offset = [" in text
    start = text.index("offset = [")
    end = text.index("]", start)
    moveset.write_text(text[:start] + "offset = [nan, 0.0, 0.0" + text[end:])
    with pytest.raises(AssetError, match="offset"):
        _load(folders)
    folders = _copy(tmp_path / "again")
    poses = folders["poses"] / "standard.toml"
    lines = poses.read_text().splitlines()
    for i, line in enumerate(lines):
        name, _, value = line.partition(" = [")
        if value and name.strip() not in ("hips",) and not line.startswith("#"):
            lines[i] = f"{name} = [inf, 0.0, 0.0]"
            break
    poses.write_text("\n".join(lines) + "\n")
    with pytest.raises(AssetError, match="finite"):
        _load(folders)


def test_deep_nesting_a_fifo_a_device_or_a_huge_file_is_refused(tmp_path: Path) -> None:
    import os

    folders = _copy(tmp_path)
    fighter = folders["fighters"] / "kiko.toml"
    fighter.write_text("x = " + "[" * 5000 + "]" * 5000 + "\n")
    with pytest.raises(AssetError, match=r"nested too deep"):
        _load(folders)
    fighter.unlink()
    os.mkfifo(fighter)
    with pytest.raises(AssetError, match="not a regular file"):
        _load(folders)
    fighter.unlink()
    fighter.symlink_to("/dev/zero")
    with pytest.raises(AssetError, match="not a regular file"):
        _load(folders)
    fighter.unlink()
    fighter.write_text("# padding\n" * 200_000)
    with pytest.raises(AssetError, match="larger than"):
        _load(folders)
    fighter.unlink()
    fighter.write_text("x = " + "9" * 5000 + "\n")  # past Python's integer digit limit
    with pytest.raises(AssetError, match="a number too long"):
        _load(folders)
    fighter.unlink()
    fighter.symlink_to(fighter.name)  # a symlink to itself
    with pytest.raises(AssetError, match="cannot read"):
        _load(folders)


def test_too_many_moves_or_hitboxes_are_refused(tmp_path: Path) -> None:
    """Loading and the CPU's reach tables stay quick whatever a file holds: at most 64
    moves, 64 hitboxes a move."""
    folders = _copy(tmp_path)
    moveset = folders["movesets"] / "standard.toml"
    extra = "".join(f'\n[moves.extra_{i}]\nkind = "crouch"\n' for i in range(60))
    moveset.write_text(moveset.read_text() + extra)
    with pytest.raises(AssetError, match="more than 64 entries"):
        _load(folders)
    folders = _copy(tmp_path / "again")
    moveset = folders["movesets"] / "standard.toml"
    box = '{ joint = "fist_r", radius_m = 0.09 }'
    _edit(
        moveset,
        f"hitboxes = [{box}]",
        "hitboxes = [" + ", ".join([box] * 65) + "]",
    )
    with pytest.raises(AssetError, match="1 to 64 tables"):
        _load(folders)
