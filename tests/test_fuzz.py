"""The fuzz suite (issue 9): generated hostile inputs for every kind of file the game reads
(replays, fighter, move set and pose files, the controls file) and for the command line.

Each input either fails the way bad input must (a ReplayError or AssetError naming the
file, on one line; a command's exit status 2 with one `chibi-shock: error:` line; the
controls' defaults with one warning) or works and gives sane output; never a traceback,
a hang or unbounded time (each example is timed). The worst cases found are kept as
plain regression tests beside the code they hit (test_hostile_assets.py, test_replay.py,
test_cli.py, test_app_input.py).

Profiles (tests/conftest.py): `ci` (the default: 25 examples a test, the same every run)
and `long` (1,500 a test): `CHIBI_FUZZ=long .venv/bin/python -m pytest tests/test_fuzz.py`.
"""

from __future__ import annotations

import json
import math
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from game.app.controls import default_bindings, load_bindings
from game.app.sound_settings import CHANNELS, Volumes, load_volumes
from game.cli import main
from game.controllers import CpuController
from game.replay import ReplayError, check_fighters, load_replay, save_replay
from game.runner import run_match
from game.session import MatchSession, replay_session
from game.sim.components import Transform
from game.sim.fighters import FighterDef, load_fighter
from game.sim.tables import LINE_CHARS, AssetError
from tests.fixtures import FIGHTERS_DIR, MOVESETS_DIR, POSES_DIR, load_fixture_roster

# Seconds one example may take at most (a hang or a runaway load fails it).
EXAMPLE_SECONDS = 10.0

JSON_VALUES = st.recursive(
    st.none()
    | st.booleans()
    | st.integers()
    | st.floats()
    | st.sampled_from([10**400, -(10**30), 1e308, -1e308, 5e-324])
    | st.text(max_size=12),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=10,
)


def _one_line(message: str, path: Path) -> None:
    assert "\n" not in message and str(path) in message, message
    assert len(message) < 1000, message[:200]


# -- replays ---------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def fixture_roster() -> dict[str, FighterDef]:
    return load_fixture_roster()


@pytest.fixture(scope="module")
def recorded(fixture_roster: dict[str, FighterDef], tmp_path_factory: Any) -> dict[str, Any]:
    session = MatchSession(
        fixture_roster,
        ("kiko", "tetsu"),
        [CpuController("normal"), CpuController("hard")],
        seed=5,
        views=False,
    )
    run_match(session, max_ticks=120)
    path = tmp_path_factory.mktemp("replay") / "good.json"
    save_replay(path, session.to_replay())
    data: dict[str, Any] = json.loads(path.read_text())
    return data


REPLAY_KEYS = [
    "format",
    "version",
    "seed",
    "fighters",
    "fighter_digests",
    "derived_digests",
    "config",
    "players",
    "ticks",
    "inputs",
    "commands",
    "checksum",
    "extra",
]
CONFIG_KEYS = ["round_seconds", "rounds_to_win", "ring_half_size_m", "extra"]


def _try_replay(path: Path, roster: dict[str, FighterDef]) -> None:
    began = time.perf_counter()
    try:
        replay = load_replay(path)
        check_fighters(path, replay, roster)
    except ReplayError as exc:
        _one_line(str(exc), path)
        return
    finally:
        assert time.perf_counter() - began < EXAMPLE_SECONDS
    session = replay_session(replay, roster, views=False)
    run = run_match(session, max_ticks=len(replay.inputs), until_over=False)
    assert isinstance(run.summary()["checksum"], str)


@given(
    edits=st.lists(
        st.tuples(
            st.sampled_from(REPLAY_KEYS),
            st.sampled_from(["replace", "delete", "config"]),
            st.sampled_from(CONFIG_KEYS),
            JSON_VALUES,
        ),
        min_size=1,
        max_size=3,
    )
)
def test_fuzz_replay_fields(
    edits: list[tuple[str, str, str, Any]],
    recorded: dict[str, Any],
    fixture_roster: dict[str, FighterDef],
) -> None:
    data = json.loads(json.dumps(recorded))
    for key, action, sub, value in edits:
        if action == "delete":
            data.pop(key, None)
        elif action == "config" and isinstance(data.get("config"), dict):
            data["config"][sub] = value
        else:
            data[key] = value
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "fuzzed.json"
        path.write_text(json.dumps(data, allow_nan=True))
        _try_replay(path, fixture_roster)


@given(raw=st.binary(max_size=2000) | st.text(max_size=2000).map(str.encode))
def test_fuzz_replay_bytes(raw: bytes, fixture_roster: dict[str, FighterDef]) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "fuzzed.json"
        path.write_bytes(raw)
        _try_replay(path, fixture_roster)


@given(cut=st.integers(min_value=0, max_value=10_000), junk=st.binary(max_size=8))
def test_fuzz_replay_truncated(
    cut: int, junk: bytes, recorded: dict[str, Any], fixture_roster: dict[str, FighterDef]
) -> None:
    text = json.dumps(recorded).encode()
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "cut.json"
        path.write_bytes(text[: cut % (len(text) + 1)] + junk)
        _try_replay(path, fixture_roster)


# -- asset files -----------------------------------------------------------------------------


def _toml_float(value: float) -> str:
    if math.isnan(value):
        return "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return repr(value)


TOML_VALUES = st.one_of(
    st.integers().map(str),
    st.floats().map(_toml_float),
    st.sampled_from(
        [
            "nan",
            "inf",
            "-inf",
            "1e308",
            "-1e308",
            "5e-324",
            "0",
            "-1",
            "9" * 30,
            '""',
            '"/etc/passwd"',
            '"../../x"',
            "[]",
            "[nan, 0, 0]",
            "[1e308, 0.0, 0.0]",
            "[0, 0, 0]",
            "[1, 2]",
            "{}",
            "true",
            "[" * 200 + "]" * 200,
        ]
    ),
    st.text(max_size=10).map(json.dumps),
)
ASSET_FILES = {
    "fighter": ("fighters", "kiko.toml"),
    "moveset": ("movesets", "standard.toml"),
    "poses": ("poses", "standard.toml"),
}


def _mutate(text: str, line: int, action: str, value: str) -> str:
    lines = text.splitlines()
    settable = [i for i, t in enumerate(lines) if " = " in t and not t.lstrip().startswith("#")]
    i = settable[line % len(settable)]
    key = lines[i].split(" = ", 1)[0]
    if action == "set":
        lines[i] = f"{key} = {value}"
    elif action == "delete":
        del lines[i]
    else:
        lines.insert(i, f"{key.strip()}_extra = {value}")
    return "\n".join(lines) + "\n"


def _try_fighter(folders: dict[str, Path], roster: dict[str, FighterDef], target: Path) -> None:
    began = time.perf_counter()
    try:
        fighter = load_fighter(
            folders["fighters"] / "kiko.toml",
            moveset_dir=folders["movesets"],
            poses_dir=folders["poses"],
        )
    except AssetError as exc:
        assert time.perf_counter() - began < EXAMPLE_SECONDS
        message = str(exc)
        assert "\n" not in message and len(message) < 1000, message[:200]
        assert "toml" in message, message  # names a file
        return
    assert time.perf_counter() - began < EXAMPLE_SECONDS
    # It loaded: a short CPU match with it plays, and everything stays finite.
    fighters = {"kiko": fighter, "tetsu": roster["tetsu"]}
    session = MatchSession(
        fighters, ("kiko", "tetsu"), [CpuController("8"), CpuController("8")], seed=1, views=False
    )
    run_match(session, max_ticks=240)
    for entity in session.state.fighters:
        t = session.state.world.component(entity, Transform)
        assert all(math.isfinite(v) for v in (t.x, t.y, t.z)), (target, t)
    assert time.perf_counter() - began < EXAMPLE_SECONDS


@given(
    which=st.sampled_from(sorted(ASSET_FILES)),
    line=st.integers(min_value=0),
    action=st.sampled_from(["set", "set", "set", "delete", "insert"]),
    value=TOML_VALUES,
)
def test_fuzz_asset_files(
    which: str, line: int, action: str, value: str, fixture_roster: dict[str, FighterDef]
) -> None:
    with tempfile.TemporaryDirectory() as folder:
        folders = {}
        for name, source in (
            ("fighters", FIGHTERS_DIR),
            ("movesets", MOVESETS_DIR),
            ("poses", POSES_DIR),
        ):
            folders[name] = Path(folder) / name
            shutil.copytree(source, folders[name])
        sub, file_name = ASSET_FILES[which]
        target = folders[sub] / file_name
        target.write_text(_mutate(target.read_text(), line, action, value))
        _try_fighter(folders, fixture_roster, target)


# -- the controls file -----------------------------------------------------------------------


@given(raw=st.binary(max_size=3000) | st.text(max_size=3000).map(str.encode))
def test_fuzz_controls_file(raw: bytes) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "controls.toml"
        path.write_bytes(raw)
        began = time.perf_counter()
        bindings, warnings = load_bindings(path)
        assert time.perf_counter() - began < EXAMPLE_SECONDS
        assert len(warnings) <= 1
        if warnings:
            assert bindings == default_bindings()
            assert str(path) in warnings[0] and "\n" not in warnings[0], warnings
            assert warnings[0].isprintable() and len(warnings[0]) <= LINE_CHARS, warnings
        assert path.read_bytes() == raw  # never rewritten


SOUND_LINES = st.lists(
    st.sampled_from(["[volume]", "[volume.x]", "master", "music", '"a\\nb"', "=", " "])
    | st.integers().map(str)
    | st.sampled_from(["9" * 5000, "0x" + "f" * 5000, "1e999", "nan", '"\\u001b[2J"'])
    | st.text(max_size=20),
    max_size=12,
).map(lambda parts: " ".join(parts).replace("] ", "]\n").encode())


@given(raw=SOUND_LINES | st.binary(max_size=3000))
@example(raw=b"[volume]\nmaster = " + b"9" * 5000)  # issue 22's cases, always tried
@example(raw=b'[volume]\n"a\\nb\\u001b[2J" = 1\n')
@example(raw=b'[volume]\n"' + b"k" * 60_000 + b'" = 1\n')
def test_fuzz_sound_file(raw: bytes) -> None:
    """sound.toml by the same reader: the volumes or the defaults with one line."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "sound.toml"
        path.write_bytes(raw)
        began = time.perf_counter()
        volumes, warnings = load_volumes(path)
        assert time.perf_counter() - began < EXAMPLE_SECONDS
        assert len(warnings) <= 1
        if warnings:
            assert volumes == Volumes()
            assert warnings[0].startswith(str(path)), warnings
            assert warnings[0].isprintable() and len(warnings[0]) <= LINE_CHARS, warnings
        assert all(0 <= volumes.of(c) <= 100 for c in CHANNELS)
        assert path.read_bytes() == raw  # never rewritten


# -- the command line ------------------------------------------------------------------------

WEIRD_TEXT = st.one_of(
    st.text(max_size=30),
    st.sampled_from(["", "-1", "0", "1e400", "nan", "9" * 5000, "x" * 100_000, "/", "."]),
    st.integers(min_value=-(10**20), max_value=10**20).map(str),
)
SMALL_TICKS = st.integers(min_value=-5, max_value=200).map(str) | WEIRD_TEXT
FLAGS = {
    "sim": {
        "--ticks": SMALL_TICKS,
        "--seed": WEIRD_TEXT,
        "--p1": st.sampled_from(["cpu", "idle", "cpu:8", "pattern:P*2,.*8", "pattern:"])
        | WEIRD_TEXT,
        "--p2": WEIRD_TEXT,
        "--fighters": st.sampled_from(["kiko,tetsu", "kiko", "kiko,kiko,kiko"]) | WEIRD_TEXT,
        "--round-seconds": WEIRD_TEXT,
        "--rounds-to-win": WEIRD_TEXT,
    },
    "shock-trace": {
        "--fighter": st.sampled_from(["kiko", "tetsu"]) | WEIRD_TEXT,
        "--move": st.sampled_from(["jab_punch", "guard"]) | WEIRD_TEXT,
        "--from": st.sampled_from(["x", "y", "z"]) | WEIRD_TEXT,
        "--ticks": SMALL_TICKS,
        "--rehit": SMALL_TICKS,
    },
    "replay": {"--headless": st.just(None)},
}


@st.composite
def command_lines(draw: Any) -> list[str]:
    command = draw(st.sampled_from(sorted(FLAGS)))
    argv = [command]
    if command == "replay":
        argv.append(draw(WEIRD_TEXT | st.just("/dev/zero")))
    for flag in draw(st.lists(st.sampled_from(sorted(FLAGS[command])), max_size=4)):
        value = draw(FLAGS[command][flag])
        argv += [flag] if value is None else [flag, value]
    if draw(st.booleans()):
        argv.insert(draw(st.integers(0, len(argv))), draw(WEIRD_TEXT))
    return argv


@given(argv=command_lines())
def test_fuzz_command_line(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    began = time.perf_counter()
    try:
        code = main(argv)
    except SystemExit as done:  # argparse
        code = done.code if isinstance(done.code, int) else 2
    out, err = capsys.readouterr()
    assert time.perf_counter() - began < 30.0, argv
    assert "Traceback" not in err
    if code == 0:
        lines = out.strip().splitlines()
        assert len(lines) == 1 and isinstance(json.loads(lines[0]), dict | list), out[:200]
    else:
        assert code in (1, 2), (code, err[:200])
        lines = err.strip().splitlines()
        assert lines and all(line.startswith("chibi-shock: ") for line in lines), err[:300]
        assert lines[-1].startswith("chibi-shock: error:"), err[:300]
        assert len(err) < 1500, err[:300]
