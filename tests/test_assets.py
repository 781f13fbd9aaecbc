"""Fighter and move-set files: the shipped ones load, and bad ones fail with one clear line.

Every bad file must raise exactly one `AssetError` whose message is a single line naming
the file at fault and the field (`assets/fighters/kiko.toml: body.health: ...`), never a
traceback from deep inside the loader. The files a test corrupts are copies of the fixture
roster's (tests/fixtures/), so that the text they edit stays put when the shipped fighters
are tuned; the tests at the end check the shipped files themselves (`shipped_roster`).
"""

from __future__ import annotations

import re
import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest

from game.paths import FIGHTERS_DIR
from game.sim.fighters import (
    REQUIRED_MOVES,
    FighterDef,
    Level,
    Limb,
    load_fighter,
    load_roster,
)
from game.sim.kinds import ActionKind
from game.sim.tables import AssetError
from tests import fixtures


@dataclass
class Assets:
    """A private copy of the fixture kiko.toml and standard.toml that a test may corrupt
    (the poses come from the fixture roster, untouched)."""

    fighter: Path
    moveset_dir: Path
    moveset: Path

    def edit_fighter(self, old: str, new: str) -> None:
        _replace_once(self.fighter, old, new)

    def edit_moveset(self, old: str, new: str) -> None:
        _replace_once(self.moveset, old, new)

    def load(self) -> FighterDef:
        return load_fighter(
            self.fighter, moveset_dir=self.moveset_dir, poses_dir=fixtures.POSES_DIR
        )

    def error(self) -> str:
        """Load, expecting one AssetError; return its message (checked to be one line)."""
        with pytest.raises(AssetError) as info:
            self.load()
        return _checked_message(info.value)


def _replace_once(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf-8")
    assert text.count(old) == 1, f"{old!r} must occur exactly once in {path}"
    path.write_text(text.replace(old, new), encoding="utf-8")


def _checked_message(exc: AssetError) -> str:
    msg = str(exc)
    assert msg, "an AssetError must say what is wrong"
    assert "\n" not in msg, f"the message must be one line, got {msg!r}"
    # One error, not a chain: the loader's own exceptions must not show through.
    assert exc.__cause__ is None
    assert exc.__context__ is None or exc.__suppress_context__
    return msg


def _section(text: str, header: str) -> str:
    """The lines of one `[header]` section (up to the next section header)."""
    start = text.index(f"[{header}]")
    end = text.find("\n[", start + 1)
    return text[start : end if end != -1 else len(text)]


@pytest.fixture
def assets(tmp_path: Path) -> Assets:
    fighters = tmp_path / "fighters"
    fighters.mkdir()
    fighter = fighters / "kiko.toml"
    shutil.copyfile(fixtures.FIGHTERS_DIR / "kiko.toml", fighter)
    movesets, moveset = fixtures.copy_moveset(tmp_path)
    return Assets(fighter=fighter, moveset_dir=movesets, moveset=moveset)


# -- the copies themselves are good ---------------------------------------------------------


def test_untouched_copy_loads(assets: Assets) -> None:
    fighter = assets.load()
    assert fighter.id == "kiko"
    assert fighter.source == assets.fighter
    # The fighter file's override applies on top of the move set.
    assert fighter.moves["roundhouse_kick"].attack.damage == 15


# -- missing and unreadable files -----------------------------------------------------------


def test_missing_fighter_file(assets: Assets) -> None:
    missing = assets.fighter.with_name("nobody.toml")
    with pytest.raises(AssetError) as info:
        load_fighter(missing, moveset_dir=assets.moveset_dir)
    msg = _checked_message(info.value)
    assert str(missing) in msg
    assert "not found" in msg


def test_truncated_fighter_file_is_not_valid_toml(assets: Assets) -> None:
    text = assets.fighter.read_text(encoding="utf-8")
    # Cut in the middle of a value, as a half-written file would be.
    cut = text.index("hip_height_m = 0.") + len("hip_height_m = 0.")
    assets.fighter.write_text(text[:cut], encoding="utf-8")
    msg = assets.error()
    assert str(assets.fighter) in msg
    assert "not valid TOML" in msg


def test_truncated_fighter_file_cut_in_half(assets: Assets) -> None:
    data = assets.fighter.read_bytes()
    assets.fighter.write_bytes(data[: len(data) // 2])
    msg = assets.error()
    assert str(assets.fighter) in msg


def test_truncated_moveset_file_names_the_moveset(assets: Assets) -> None:
    text = assets.moveset.read_text(encoding="utf-8")
    cut = text.index('command = "F+P"') + len('command = "F+')
    assets.moveset.write_text(text[:cut], encoding="utf-8")
    msg = assets.error()
    assert str(assets.moveset) in msg
    assert "not valid TOML" in msg


def test_fighter_file_that_is_not_text(assets: Assets) -> None:
    # Not UTF-8 at all (a PNG saved over the file): still one AssetError, not a
    # UnicodeDecodeError from inside tomllib.
    assets.fighter.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\xff\xfe")
    msg = assets.error()
    assert str(assets.fighter) in msg


def test_moveset_file_that_is_not_text(assets: Assets) -> None:
    assets.moveset.write_bytes(b"\xff\xfe[\x00m\x00o\x00v\x00e\x00s\x00]\x00")
    msg = assets.error()
    assert str(assets.moveset) in msg


def test_missing_moveset_file(assets: Assets) -> None:
    assets.edit_fighter('moveset = "standard"', 'moveset = "standrad"')
    msg = assets.error()
    assert str(assets.moveset_dir / "standrad.toml") in msg
    assert "not found" in msg


def test_moveset_dir_without_the_moveset(assets: Assets) -> None:
    assets.moveset.unlink()
    msg = assets.error()
    assert str(assets.moveset) in msg
    assert "not found" in msg


# -- bad fields in the fighter file ---------------------------------------------------------


def test_missing_required_field(assets: Assets) -> None:
    assets.edit_fighter("hardness_hz = 5.0\n", "")
    msg = assets.error()
    assert str(assets.fighter) in msg
    assert "material.hardness_hz" in msg
    assert "missing" in msg


def test_missing_required_table(assets: Assets) -> None:
    text = assets.fighter.read_text(encoding="utf-8")
    assets.fighter.write_text(text.replace(_section(text, "shield.crouch"), ""), encoding="utf-8")
    msg = assets.error()
    assert str(assets.fighter) in msg
    assert "shield.crouch" in msg
    assert "missing" in msg


def test_wrong_type_string_instead_of_number(assets: Assets) -> None:
    assets.edit_fighter("health = 110", 'health = "100"')
    msg = assets.error()
    assert str(assets.fighter) in msg
    assert "body.health" in msg
    assert '"100"' in msg


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ("health = 110", "health = 110.5", "body.health"),
        ("health = 110", "health = true", "body.health"),
        ("health = 110", "health = 0", "body.health"),
        ("hardness_hz = 5.0", 'hardness_hz = "5"', "material.hardness_hz"),
        ("hardness_hz = 5.0", "hardness_hz = nan", "material.hardness_hz"),
        ("hardness_hz = 5.0", "hardness_hz = -5.0", "material.hardness_hz"),
        ("half_life_ms = 87", "half_life_ms = [87]", "material.half_life_ms"),
        ('name = "wood"', "name = 3", "material.name"),
        ("push_radius_m = 0.28", "push_radius_m = 0", "body.push_radius_m"),
        ("head_radius_m = 0.27", 'head_radius_m = "big"', "skeleton.head_radius_m"),
        ("thigh_m = 0.18", "thigh_m = 0.5", "skeleton.thigh_m"),
    ],
)
def test_bad_values_in_fighter_file(assets: Assets, old: str, new: str, field: str) -> None:
    assets.edit_fighter(old, new)
    msg = assets.error()
    assert str(assets.fighter) in msg
    assert field in msg


def test_unknown_field_next_to_the_right_one(assets: Assets) -> None:
    assets.edit_fighter("health = 110\n", "health = 110\nhelth = 100\n")
    msg = assets.error()
    assert str(assets.fighter) in msg
    assert "body.helth" in msg
    assert "unknown field" in msg


def test_misspelt_required_field(assets: Assets) -> None:
    # The typo leaves the real field unset: the message must point at it.
    assets.edit_fighter("health = 110", "helth = 110")
    msg = assets.error()
    assert str(assets.fighter) in msg
    assert "body.health" in msg


def test_misspelt_optional_field_is_not_silently_ignored(assets: Assets) -> None:
    # volume_keeping has a default: a typo must not fall back to it without a word.
    assets.edit_fighter("half_life_ms = 87", "half_life_ms = 87\nvolume_keepin = true")
    msg = assets.error()
    assert str(assets.fighter) in msg
    assert "material.volume_keepin" in msg
    assert "unknown field" in msg


def test_unknown_top_level_field(assets: Assets) -> None:
    assets.edit_fighter('moveset = "standard"', 'moveset = "standard"\nmovset = "standard"')
    msg = assets.error()
    assert str(assets.fighter) in msg
    assert "movset" in msg
    assert "unknown field" in msg


# -- bad fields in the move set: the move set's file is named --------------------------------


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ("damage = 5\nhitstun_frames = 12", 'damage = "5"\nhitstun_frames = 12', "damage"),
        (
            "startup_frames = 4\nactive_frames = 2",
            "startup_frames = 4.0\nactive_frames = 2",
            "startup",
        ),
        ('command = "F+P"', 'command = "F+X"', "command"),
        ('command = "F+P"', 'command = "F"', "command"),
        ("shock_peak_pct = 12", "shock_peak_pct = 80", "shock_peak_pct"),
        ("lunge_m = 0.05", "lunge = 0.05", "lunge"),
        ('kind = "attack"\ncommand = "P"', 'kind = "atack"\ncommand = "P"', "kind"),
        ('command = "P"\nlimb = "punch"', 'command = "P"\nlimb = "elbow"', "jab_punch.limb"),
        ('command = "P"\nlimb = "punch"', 'command = "P"', "jab_punch.limb"),
        (
            'limb = "punch"\nlevel = "high"\nstartup_frames = 4',
            'limb = "punch"\nlevel = "head"\nstartup_frames = 4',
            "jab_punch.level",
        ),
        (
            'limb = "punch"\nlevel = "high"\nstartup_frames = 4',
            'limb = "punch"\nstartup_frames = 4',
            "jab_punch.level",
        ),
        (
            "blow = [0.0, 0.0, 1.0]\nshock_peak_pct = 12",
            "blow = [0, 0, 0]\nshock_peak_pct = 12",
            "blow",
        ),
    ],
)
def test_bad_value_in_moveset_names_the_moveset(
    assets: Assets, old: str, new: str, field: str
) -> None:
    assets.edit_moveset(old, new)
    msg = assets.error()
    assert str(assets.moveset) in msg
    assert str(assets.fighter) not in msg
    assert "moves." in msg
    assert field in msg


def test_bad_value_in_moveset_names_the_move(assets: Assets) -> None:
    assets.edit_moveset("damage = 5\nhitstun_frames = 12", 'damage = "5"\nhitstun_frames = 12')
    msg = assets.error()
    assert str(assets.moveset) in msg
    assert "moves.jab_punch.damage" in msg


def test_hitbox_frames_outside_active_window(assets: Assets) -> None:
    # hook_punch: startup 9, active 3, so its hitboxes may live on frames 10..12 only.
    assets.edit_moveset("frames = [11, 12]", "frames = [12, 13]")
    msg = assets.error()
    assert str(assets.moveset) in msg
    assert "moves.hook_punch.hitboxes[0].frames" in msg
    assert "[12, 13]" in msg


def test_hitbox_frames_before_active_window(assets: Assets) -> None:
    assets.edit_moveset("frames = [11, 12]", "frames = [9, 10]")
    msg = assets.error()
    assert str(assets.moveset) in msg
    assert "moves.hook_punch.hitboxes[0].frames" in msg


def test_hitbox_frames_reversed(assets: Assets) -> None:
    assets.edit_moveset("frames = [11, 12]", "frames = [12, 11]")
    msg = assets.error()
    assert str(assets.moveset) in msg
    assert "moves.hook_punch.hitboxes[0].frames" in msg


def test_duplicate_command_inside_moveset_names_the_moveset(assets: Assets) -> None:
    # Both moves come from the move set, so the move set is the file to fix.
    assets.edit_moveset('command = "B+P"', 'command = "F+P"')
    msg = assets.error()
    assert "F+P" in msg
    assert "hook_punch" in msg
    assert "straight_punch" in msg
    assert str(assets.moveset) in msg


def test_duplicate_command_from_fighter_override(assets: Assets) -> None:
    # kiko's roundhouse_kick override takes the standing kick's command.
    assets.edit_fighter("[moves.roundhouse_kick]\n", '[moves.roundhouse_kick]\ncommand = "K"\n')
    msg = assets.error()
    assert str(assets.fighter) in msg
    assert "moves.roundhouse_kick.command" in msg
    assert "front_kick" in msg


def test_duplicate_command_from_added_move(assets: Assets) -> None:
    text = assets.fighter.read_text(encoding="utf-8")
    extra = _section(assets.moveset.read_text(encoding="utf-8"), "moves.low_kick")
    extra = extra.replace("[moves.low_kick]", "[moves.sweep_kick]")
    assets.fighter.write_text(text + "\n" + extra, encoding="utf-8")
    msg = assets.error()
    assert str(assets.fighter) in msg
    assert "D+K" in msg
    assert "low_kick" in msg
    assert "sweep_kick" in msg


def test_added_move_with_a_new_command_loads(assets: Assets) -> None:
    # The positive control for the test above: a fresh command is fine.
    text = assets.fighter.read_text(encoding="utf-8")
    extra = _section(assets.moveset.read_text(encoding="utf-8"), "moves.low_kick")
    extra = extra.replace("[moves.low_kick]", "[moves.sweep_kick]")
    extra = extra.replace('command = "D+K"', 'command = "B+P+K"\npose = "low_kick"')
    assets.fighter.write_text(text + "\n" + extra, encoding="utf-8")
    fighter = assets.load()
    assert fighter.commands[(False, "B", 0b110000)] == "sweep_kick"


def test_required_move_missing(assets: Assets) -> None:
    text = assets.moveset.read_text(encoding="utf-8")
    guard = _section(text, "moves.guard")
    assets.moveset.write_text(text.replace(guard, ""), encoding="utf-8")
    msg = assets.error()
    assert "moves.guard" in msg
    assert "missing" in msg
    assert str(assets.fighter) in msg or str(assets.moveset) in msg


def test_required_move_of_the_wrong_kind(assets: Assets) -> None:
    assets.edit_fighter(
        "[moves.roundhouse_kick]\n", '[moves.guard]\nkind = "crouch"\n\n[moves.roundhouse_kick]\n'
    )
    msg = assets.error()
    assert str(assets.fighter) in msg
    assert "moves.guard" in msg


# -- bad overrides in the fighter file: the fighter's file is named --------------------------


@pytest.mark.parametrize(
    ("override", "field"),
    [
        ("damage = -3", "moves.roundhouse_kick.damage"),
        ('damage = "15"', "moves.roundhouse_kick.damage"),
        ("damag = 15", "moves.roundhouse_kick.damag"),
        # Pushes the move set's hitbox frames [14, 15] out of the active window.
        ("startup_frames = 20", "moves.roundhouse_kick.hitboxes[0].frames"),
        ('stance = "sitting"', "moves.roundhouse_kick.stance"),
    ],
)
def test_bad_override_names_the_fighter_file(assets: Assets, override: str, field: str) -> None:
    assets.edit_fighter("damage = 15", override)
    msg = assets.error()
    assert str(assets.fighter) in msg
    assert str(assets.moveset) not in msg
    assert field in msg


def test_good_override_applies(assets: Assets) -> None:
    assets.edit_fighter("damage = 15", "damage = 21\nshock_peak_pct = 30")
    fighter = assets.load()
    assert fighter.moves["roundhouse_kick"].attack.damage == 21
    # Everything else still comes from the move set.
    assert fighter.moves["roundhouse_kick"].attack.startup_frames == 12
    assert fighter.moves["jab_punch"].attack.damage == 5


def test_roster_reads_its_move_sets_and_poses_from_the_folders_given(tmp_path: Path) -> None:
    """`load_roster(dir, moveset_dir=..., poses_dir=...)` reads every file from the folders
    given (the fixture roster depends on it): a changed idle pose in the copy shows."""
    for folder in ("fighters", "movesets", "poses"):
        shutil.copytree(fixtures.FIXTURES_DIR / folder, tmp_path / folder)
    _replace_once(
        tmp_path / "poses" / "standard.toml",
        "[[idle.keys]]\nat = 0\nhips = [0.0, -0.02, 0.0]",
        "[[idle.keys]]\nat = 0\nhips = [0.0, -0.12, 0.0]",
    )
    dirs = {"moveset_dir": tmp_path / "movesets", "poses_dir": tmp_path / "poses"}
    copy = load_roster(tmp_path / "fighters", **dirs)
    original = fixtures.load_fixture_roster()
    assert list(copy) == list(original)
    for fid in original:
        assert copy[fid].source == tmp_path / "fighters" / f"{fid}.toml"
        assert copy[fid].digest != original[fid].digest
        lowered = copy[fid].joints("idle", 0)["hips"].translation[1]
        assert lowered == pytest.approx(
            original[fid].joints("idle", 0)["hips"].translation[1] - 0.1
        )
    # Without the poses folder, the move set's poses are looked for there, and missed.
    with pytest.raises(AssetError, match=re.escape(str(tmp_path / "standard.toml"))):
        load_roster(tmp_path / "fighters", moveset_dir=tmp_path / "movesets", poses_dir=tmp_path)


# -- the shipped fighters --------------------------------------------------------------------


def test_shipped_roster_loads() -> None:
    roster = load_roster()
    assert len(roster) >= 3
    assert set(roster) == {p.stem for p in FIGHTERS_DIR.glob("*.toml")}
    for fid, fighter in roster.items():
        assert fighter.id == fid
        assert fighter.name
        assert fighter.source == FIGHTERS_DIR / f"{fid}.toml"


def test_shipped_roster_fixture_matches_load_roster(
    shipped_roster: dict[str, FighterDef],
) -> None:
    fresh = load_roster()
    assert list(shipped_roster) == list(fresh)
    assert [f.digest for f in shipped_roster.values()] == [f.digest for f in fresh.values()]
    assert all(f.source.parent == FIGHTERS_DIR for f in shipped_roster.values())


def test_roster_fixture_is_the_fixture_roster(roster: dict[str, FighterDef]) -> None:
    """Rules tests play the frozen copies in tests/fixtures/, with the shipped ids."""
    assert list(roster) == ["bonbon", "kiko", "tetsu"]
    for fid, fighter in roster.items():
        assert fighter.id == fid
        assert fighter.source == fixtures.FIGHTERS_DIR / f"{fid}.toml"


def test_shipped_fighters_have_the_required_moves(shipped_roster: dict[str, FighterDef]) -> None:
    for fid, fighter in shipped_roster.items():
        for name, kind in REQUIRED_MOVES.items():
            assert name in fighter.moves, f"{fid} lacks {name}"
            assert fighter.moves[name].kind == kind, f"{fid}: {name} is not a {kind}"
        for name in ("walk_forward", "walk_back", "crouch", "jump", "guard", "crouch_guard"):
            assert fighter.moves[name].command is not None, f"{fid}: {name} has no command"
        assert fighter.moves["walk_forward"].walk.speed_per_tick > 0
        assert fighter.moves["walk_back"].walk.speed_per_tick < 0
        assert fighter.moves["crouch"].stance == "crouch"
        assert fighter.moves["crouch_guard"].stance == "crouch"
        assert fighter.moves["jump"].jump.rise_per_tick > 0


def test_shipped_fighters_have_every_kind_of_attack(shipped_roster: dict[str, FighterDef]) -> None:
    for fid, fighter in shipped_roster.items():
        moves = fighter.attacks
        attacks = [m.attack for m in moves]
        assert any(a.limb is Limb.PUNCH for a in attacks), f"{fid} has no punch"
        assert any(a.limb is Limb.KICK for a in attacks), f"{fid} has no kick"
        low = [m for m in moves if m.attack.low_m < 0.3 and not (m.command and m.command.air)]
        assert low, f"{fid} has no low attack"
        air = [m for m in moves if m.command is not None and m.command.air]
        assert air, f"{fid} has no jumping attack"
        assert all(m.stance == "air" for m in air)
        overhead = [a for a in attacks if -a.blow[1] > max(abs(a.blow[0]), abs(a.blow[2]))]
        assert overhead, f"{fid} has no overhead (blow mostly -y)"
        hook = [a for a in attacks if abs(a.blow[0]) > max(abs(a.blow[1]), abs(a.blow[2]))]
        assert hook, f"{fid} has no hook or roundhouse (blow mostly x)"
        straight = [a for a in attacks if a.blow[2] > max(abs(a.blow[0]), abs(a.blow[1]))]
        assert straight, f"{fid} has no straight (blow mostly +z)"
        assert any(a.knockdown for a in attacks), f"{fid} has no knockdown move"
        assert {a.level for a in attacks} == set(Level), f"{fid} lacks an attack level"
        assert fighter.moves["axe_kick"].attack.level is Level.MID, "the overhead is a mid"
        for m in moves:
            a = m.attack
            assert a.hitboxes, f"{fid}: {m.name} has no hitbox"
            length = sum(c * c for c in a.blow) ** 0.5
            assert length == pytest.approx(1.0), f"{fid}: {m.name} blow is not a unit vector"
            for box in a.hitboxes:
                assert a.first_active <= box.first_frame <= box.last_frame <= a.last_active


def test_shipped_commands_are_unique(shipped_roster: dict[str, FighterDef]) -> None:
    for fid, fighter in shipped_roster.items():
        with_command = [m for m in fighter.moves.values() if m.command is not None]
        # Each in its context: from neutral (ground or air), after a string's move,
        # getting up, or held on from the move it varies.
        keys = {
            (
                m.follows.after
                if m.follows
                else "getting up"
                if m.rising or m.kind is ActionKind.GETUP
                else f"held {m.hold.of}"
                if m.hold
                else m.command.air,
                m.command.text,
            )
            for m in with_command
        }
        assert len(keys) == len(with_command), f"{fid} has two moves on one command"
        indexed = len(fighter.commands) + len(fighter.follow_ups) + len(fighter.getups)
        indexed += len(fighter.motions) + len(fighter.holds)
        assert indexed == len(with_command)


def test_shipped_materials_differ(shipped_roster: dict[str, FighterDef]) -> None:
    materials = [f.material for f in shipped_roster.values()]
    hardness = [m.hardness_hz for m in materials]
    assert len(set(hardness)) == len(hardness), f"two fighters share a hardness: {hardness}"
    assert len({m.name for m in materials}) == len(materials)
    # The shock law follows the material: harder heads ring faster.
    by_hardness = sorted(shipped_roster.values(), key=lambda f: f.material.hardness_hz)
    omegas = [f.law.omega for f in by_hardness]
    assert omegas == sorted(omegas)
    assert len(set(omegas)) == len(omegas)


def test_shipped_digests_differ(shipped_roster: dict[str, FighterDef]) -> None:
    digests = [f.digest for f in shipped_roster.values()]
    assert len(set(digests)) == len(digests)
    assert all(len(d) == 16 for d in digests)
