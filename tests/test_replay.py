"""Replay files: a recorded match plays back to the same result, and bad files are refused.

Recording and playback go through the command line in-process (`game.cli.main`), as a
player would use them; a bad file gives exit status 2 (1 for a checksum mismatch) and one
line on stderr naming the file.
"""

from __future__ import annotations

import json
import os
import re
import time
from pathlib import Path
from typing import Any

import pytest

import game.files
import game.replay
from game.cli import main
from game.replay import (
    FORMAT,
    VERSION,
    Replay,
    ReplayError,
    derived_digest,
    load_replay,
    save_replay,
)
from game.sim.fighters import FighterDef
from game.sim.state import MatchConfig

RESULT_KEYS = ("ticks", "checksum", "winner", "rounds", "hits", "blocks", "shocks", "ring_outs")


def _run(capsys: pytest.CaptureFixture[str], argv: list[str]) -> tuple[int, str, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def _record(capsys: pytest.CaptureFixture[str], path: Path, *extra: str) -> dict[str, Any]:
    code, out, err = _run(capsys, ["sim", *extra, "--record", str(path)])
    assert code == 0, err
    assert err == ""
    lines = out.strip().splitlines()
    assert len(lines) == 1, "sim prints one JSON object"
    result: dict[str, Any] = json.loads(lines[0])
    return result


def _replay(capsys: pytest.CaptureFixture[str], path: Path) -> tuple[int, str, str]:
    return _run(capsys, ["replay", str(path), "--headless"])


def _one_error_line(err: str, path: Path) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got {err!r}"
    line = lines[0]
    assert line.startswith("chibi-shock: error:"), line
    assert str(path) in line, f"the message must name the file: {line!r}"
    assert "Traceback" not in err
    return line


def _refused(capsys: pytest.CaptureFixture[str], path: Path) -> str:
    """Replay `path`, expecting exit status 2, nothing on stdout and one stderr line."""
    code, out, err = _replay(capsys, path)
    assert code == 2, (code, out, err)
    assert out == ""
    return _one_error_line(err, path)


def _edit(path: Path, change: Any) -> None:
    data = json.loads(path.read_text(encoding="utf-8"))
    change(data)
    path.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")


@pytest.fixture
def recorded(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> Path:
    path = tmp_path / "match.json"
    _record(capsys, path, "--ticks", "1500", "--seed", "3", "--p1", "cpu", "--p2", "cpu:hard")
    return path


# -- round trip ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "args",
    [
        ["--ticks", "1500", "--seed", "3", "--p1", "cpu", "--p2", "cpu:hard"],
        # A whole match (stopped by its end, not by --ticks), with rounds and a winner.
        ["--seed", "1", "--fighters", "kiko,bonbon", "--p1", "cpu:easy", "--p2", "cpu:hard"],
        ["--ticks", "400", "--seed", "9", "--p1", "idle", "--p2", "cpu", "--round-seconds", "5"],
        # Kids mode: the showcase the rules play from three presses replays the same.
        ["--ticks", "900", "--p1", "pattern:P*2,.*6", "--p2", "cpu:1", "--kids", "p1"],
    ],
)
def test_replay_round_trip(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str]
) -> None:
    path = tmp_path / "match.json"
    live = _record(capsys, path, *args)
    code, out, err = _replay(capsys, path)
    assert code == 0, err
    assert err == ""
    lines = out.strip().splitlines()
    assert len(lines) == 1
    played = json.loads(lines[0])
    for key in RESULT_KEYS:
        assert played[key] == live[key], key
    assert set(played) == set(live)


def test_full_match_replay_has_rounds_and_a_winner(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Guards the round-trip test above against comparing two empty results.
    path = tmp_path / "match.json"
    live = _record(capsys, path, "--seed", "1")
    assert live["winner"] in ("p1", "p2", "draw")
    assert live["rounds"]
    assert sum(live["hits"]) > 0
    data = json.loads(path.read_text(encoding="utf-8"))
    assert data["ticks"] == live["ticks"]
    assert data["checksum"] == live["checksum"]
    assert data["seed"] == 1


def test_replay_is_repeatable(recorded: Path, capsys: pytest.CaptureFixture[str]) -> None:
    first = _replay(capsys, recorded)
    second = _replay(capsys, recorded)
    assert first[0] == second[0] == 0
    a, b = json.loads(first[1]), json.loads(second[1])
    assert {k: a[k] for k in RESULT_KEYS} == {k: b[k] for k in RESULT_KEYS}


def test_replay_in_the_window_without_a_display_is_refused(
    recorded: Path, capsys: pytest.CaptureFixture[str], no_display: None
) -> None:
    """`replay FILE` plays in the window; with no display (on any machine: the test removes
    it) it says so in one line and exits 2."""
    code, out, err = _run(capsys, ["replay", str(recorded)])
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("chibi-shock: error: no display"), lines[0]


# -- the file format -------------------------------------------------------------------------


def test_replay_file_is_documented_json(recorded: Path) -> None:
    raw = recorded.read_bytes()
    assert not raw.startswith(b"\x80"), "a replay must not be a pickle"
    data = json.loads(raw.decode("utf-8"))
    assert data["format"] == "chibi-shock-replay" == FORMAT
    assert data["version"] == 2 == VERSION
    assert isinstance(data["seed"], int)
    assert data["seed"] == 3
    assert data["fighters"] == ["bonbon", "tetsu"]
    assert len(data["fighter_digests"]) == 2
    assert all(isinstance(d, str) for d in data["fighter_digests"])
    assert data["players"] == ["cpu:normal", "cpu:hard"]
    assert data["ticks"] == 1500
    assert re.fullmatch(r"[0-9a-f]*", data["inputs"])
    assert len(data["inputs"]) == 4 * data["ticks"]
    assert re.fullmatch(r"[0-9a-f]{16}", data["checksum"])
    assert set(data["config"]) == {"round_seconds", "rounds_to_win", "ring_half_size_m", "kids"}
    # Every key in the file is one the module's documentation describes.
    doc = game.replay.__doc__ or ""
    documented = set(re.findall(r'"(\w+)":', doc))
    assert set(data) <= documented, set(data) - documented
    assert set(data["config"]) <= documented


def test_replay_digests_match_the_roster(
    recorded: Path, shipped_roster: dict[str, FighterDef]
) -> None:
    data = json.loads(recorded.read_text(encoding="utf-8"))
    assert data["fighter_digests"] == [shipped_roster[f].digest for f in data["fighters"]]


def _sample_replay(shipped_roster: dict[str, FighterDef], ticks: int = 10) -> Replay:
    inputs = tuple((i % 256, (i * 7) % 256) for i in range(ticks))
    return Replay(
        seed=5,
        fighters=("kiko", "tetsu"),
        fighter_digests=(shipped_roster["kiko"].digest, shipped_roster["tetsu"].digest),
        derived_digests=(
            derived_digest(shipped_roster["kiko"]),
            derived_digest(shipped_roster["tetsu"]),
        ),
        config=MatchConfig(round_seconds=20, rounds_to_win=3),
        players=("human", "cpu:easy"),
        inputs=inputs,
        commands=((3, "restart_round"),),
        checksum="0123456789abcdef",
    )


def test_save_then_load_gives_the_same_replay(
    tmp_path: Path, shipped_roster: dict[str, FighterDef]
) -> None:
    replay = _sample_replay(shipped_roster, ticks=300)
    path = tmp_path / "sample.json"
    save_replay(path, replay)
    assert load_replay(path) == replay


def test_save_leaves_no_temporary_file(
    tmp_path: Path, shipped_roster: dict[str, FighterDef]
) -> None:
    path = tmp_path / "sample.json"
    save_replay(path, _sample_replay(shipped_roster))
    assert os.listdir(tmp_path) == ["sample.json"]
    # Overwriting replaces the file whole, again without leftovers.
    longer = _sample_replay(shipped_roster, ticks=50)
    save_replay(path, longer)
    assert os.listdir(tmp_path) == ["sample.json"]
    assert load_replay(path) == longer


def test_save_into_missing_directory_raises(
    tmp_path: Path, shipped_roster: dict[str, FighterDef]
) -> None:
    path = tmp_path / "no" / "such" / "dir" / "sample.json"
    with pytest.raises(ReplayError) as info:
        save_replay(path, _sample_replay(shipped_roster))
    msg = str(info.value)
    assert str(path) in msg
    assert "\n" not in msg
    assert os.listdir(tmp_path) == []


def test_failed_save_removes_its_temporary_file(
    tmp_path: Path, shipped_roster: dict[str, FighterDef]
) -> None:
    # The target is a directory: the final rename fails after the temp file was written.
    target = tmp_path / "taken"
    target.mkdir()
    with pytest.raises(ReplayError) as info:
        save_replay(target, _sample_replay(shipped_roster))
    assert str(target) in str(info.value)
    assert os.listdir(tmp_path) == ["taken"]
    assert os.listdir(target) == []


def test_failed_save_keeps_the_old_file(
    tmp_path: Path, shipped_roster: dict[str, FighterDef], monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "sample.json"
    save_replay(path, _sample_replay(shipped_roster))
    before = path.read_bytes()

    def failing_replace(src: object, dst: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(game.files.os, "replace", failing_replace)
    with pytest.raises(ReplayError) as info:
        save_replay(path, _sample_replay(shipped_roster, ticks=40))
    assert str(path) in str(info.value)
    assert path.read_bytes() == before
    assert os.listdir(tmp_path) == ["sample.json"]


def test_record_into_missing_directory_is_an_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "missing" / "match.json"
    code, _out, err = _run(capsys, ["sim", "--ticks", "50", "--record", str(path)])
    assert code == 2
    _one_error_line(err, path)
    assert os.listdir(tmp_path) == []


# -- bad files ---------------------------------------------------------------------------------


def test_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    line = _refused(capsys, tmp_path / "nothing.json")
    assert "not found" in line


def test_truncated_file(recorded: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = recorded.read_bytes()
    recorded.write_bytes(data[: len(data) // 2])
    line = _refused(capsys, recorded)
    assert "truncated" in line or "corrupt" in line


def test_empty_file(recorded: Path, capsys: pytest.CaptureFixture[str]) -> None:
    recorded.write_bytes(b"")
    line = _refused(capsys, recorded)
    assert "truncated" in line or "corrupt" in line


def test_wrong_version(recorded: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _edit(recorded, lambda d: d.update(version=99))
    line = _refused(capsys, recorded)
    assert "version" in line
    assert "99" in line


def test_missing_version(recorded: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _edit(recorded, lambda d: d.pop("version"))
    line = _refused(capsys, recorded)
    assert "version" in line


@pytest.mark.parametrize(
    "content",
    [
        b"\x00\x01\x02\xff\xfe\xfd garbage \x80\x81",
        b"\x80\x04\x95\x10\x00\x00\x00\x00\x00\x00\x00}\x94.",  # a pickle
        b"this is not json at all\n",
    ],
)
def test_garbage_file(recorded: Path, capsys: pytest.CaptureFixture[str], content: bytes) -> None:
    recorded.write_bytes(content)
    _refused(capsys, recorded)


@pytest.mark.parametrize("value", ["chibi-shock-replay-v2", "something-else", None, 1])
def test_wrong_format(recorded: Path, capsys: pytest.CaptureFixture[str], value: object) -> None:
    _edit(recorded, lambda d: d.update(format=value))
    line = _refused(capsys, recorded)
    assert "format" in line or "replay" in line


@pytest.mark.parametrize("content", ["[]", "42", '"chibi-shock-replay"', "{}"])
def test_json_that_is_not_a_replay(
    recorded: Path, capsys: pytest.CaptureFixture[str], content: str
) -> None:
    recorded.write_text(content, encoding="utf-8")
    _refused(capsys, recorded)


def test_inputs_shortened(recorded: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _edit(recorded, lambda d: d.update(inputs=d["inputs"][:-40]))
    line = _refused(capsys, recorded)
    assert "inputs" in line
    assert "1500" in line


def test_inputs_cut_mid_tick(recorded: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _edit(recorded, lambda d: d.update(inputs=d["inputs"][:-1]))
    line = _refused(capsys, recorded)
    assert "inputs" in line


def test_inputs_not_hex(recorded: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _edit(recorded, lambda d: d.update(inputs="zz" + d["inputs"][2:]))
    line = _refused(capsys, recorded)
    assert "inputs" in line


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("seed", "3"),
        ("seed", True),
        ("seed", -1),  # issue 22: these played on to "checksum mismatch", exit 1
        ("seed", 2**64),
        ("seed", 10**40),
        ("ticks", "1500"),
        ("fighters", ["bonbon"]),
        ("fighters", "bonbon,tetsu"),
        ("fighter_digests", [1, 2]),
        ("players", None),
        ("config", {"round_seconds": 30}),
        ("config", []),
        ("checksum", 12),
    ],
)
def test_bad_field(
    recorded: Path, capsys: pytest.CaptureFixture[str], key: str, value: object
) -> None:
    _edit(recorded, lambda d: d.update({key: value}))
    line = _refused(capsys, recorded)
    assert key in line


@pytest.mark.parametrize("key", ["seed", "fighters", "ticks", "inputs", "checksum", "config"])
def test_missing_field(recorded: Path, capsys: pytest.CaptureFixture[str], key: str) -> None:
    _edit(recorded, lambda d: d.pop(key))
    line = _refused(capsys, recorded)
    assert key in line


def test_fighter_digest_changed(recorded: Path, capsys: pytest.CaptureFixture[str]) -> None:
    def change(data: dict[str, Any]) -> None:
        data["fighter_digests"][1] = "0" * 16

    _edit(recorded, change)
    line = _refused(capsys, recorded)
    assert "fighter_digests" in line
    assert "tetsu" in line


def test_unknown_fighter(recorded: Path, capsys: pytest.CaptureFixture[str]) -> None:
    def change(data: dict[str, Any]) -> None:
        data["fighters"][0] = "nobody"

    _edit(recorded, change)
    line = _refused(capsys, recorded)
    assert "nobody" in line


def _idle_recording(path: Path, capsys: pytest.CaptureFixture[str]) -> dict[str, Any]:
    return _record(capsys, path, "--ticks", "600", "--p1", "idle", "--p2", "idle")


def test_tampered_inputs_give_checksum_mismatch(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "idle.json"
    live = _idle_recording(path, capsys)
    tick = 300  # well after the round intro: p1 is free to act
    data = json.loads(path.read_text(encoding="utf-8"))
    assert data["inputs"][4 * tick : 4 * tick + 4] == "0000"

    # One byte: p1 presses forward + punch on one tick. The file stays well formed.
    def change(d: dict[str, Any]) -> None:
        d["inputs"] = d["inputs"][: 4 * tick] + "18" + d["inputs"][4 * tick + 2 :]

    _edit(path, change)
    assert len(load_replay(path).inputs) == 600
    code, out, err = _replay(capsys, path)
    assert code == 1, (code, out, err)
    played = json.loads(out)
    assert played["ticks"] == 600
    assert played["checksum"] != live["checksum"]
    line = _one_error_line(err, path)
    assert "checksum mismatch" in line
    assert live["checksum"] in line
    assert played["checksum"] in line


def test_tampered_checksum_gives_checksum_mismatch(
    recorded: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _edit(recorded, lambda d: d.update(checksum="f" * 16))
    code, out, err = _replay(capsys, recorded)
    assert code == 1
    assert json.loads(out)["ticks"] == 1500
    assert "checksum mismatch" in _one_error_line(err, recorded)


def test_consistently_shortened_replay_gives_checksum_mismatch(
    recorded: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Ticks and inputs cut together: well formed, but no longer the recorded match.
    def change(d: dict[str, Any]) -> None:
        d["ticks"] -= 100
        d["inputs"] = d["inputs"][:-400]

    _edit(recorded, change)
    code, out, err = _replay(capsys, recorded)
    assert code == 1
    assert json.loads(out)["ticks"] == 1400
    assert "checksum mismatch" in _one_error_line(err, recorded)


def test_load_replay_errors_are_replay_errors(tmp_path: Path) -> None:
    path = tmp_path / "bad.json"
    path.write_text('{"format": "chibi-shock-replay", "version": 1}', encoding="utf-8")
    with pytest.raises(ReplayError) as info:
        load_replay(path)
    assert str(path) in str(info.value)
    assert "\n" not in str(info.value)


def _tampered(tmp_path: Path, recorded: Path, change: Any) -> Path:
    data = json.loads(recorded.read_text(encoding="utf-8"))
    change(data)
    path = tmp_path / "tampered.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda d: d["config"].update(round_seconds="30"), "config.round_seconds: expected"),
        (lambda d: d["config"].update(round_seconds=0), "config.round_seconds: 0 is outside"),
        (lambda d: d["config"].update(rounds_to_win=True), "config.rounds_to_win: expected"),
        (lambda d: d["config"].update(rounds_to_win=2.9), "config.rounds_to_win: expected"),
        (lambda d: d["config"].update(ring_half_size_m=-1e308), "ring_half_size_m: -1e+308"),
        (lambda d: d["config"].pop("ring_half_size_m"), "config.ring_half_size_m: missing"),
        (lambda d: d.update(commands=[[3, []]]), "commands[0]: expected"),
        (lambda d: d.update(commands=[[3, "restart_round", 1]]), "commands[0]: expected"),
        (lambda d: d.update(ticks=-4, inputs=""), "ticks: -4 is outside 0..432000"),
        (lambda d: d.update(ticks=432_001), "ticks: 432001 is outside 0..432000"),
        (lambda d: d.update(inputs=d["inputs"][:4] + "  " + d["inputs"][6:]), "not hexadecimal"),
        # Issue 22: every field in its stated range, not only the ticks and the rules.
        (lambda d: d.update(seed=-1), "seed: -1 is outside 0..2^64 - 1"),
        (lambda d: d.update(seed=2**64), "seed: 18446744073709551616 is outside"),
        (lambda d: d.update(seed=10**40), "seed: 10000000000000000000000000000000000000000 is"),
        (lambda d: d.update(checksum="f" * 17), "checksum: expected 16 hex digits"),
        (lambda d: d.update(checksum="\x1b[2J" + "0" * 11), "checksum: expected 16 hex digits"),
        (lambda d: d["fighter_digests"].__setitem__(0, "z" * 16), "fighter_digests: expected"),
        (lambda d: d["derived_digests"].__setitem__(1, "0" * 4000), "derived_digests: expected"),
        (lambda d: d.update(commands=[[0, "restart_round"]] * 5), "commands[4]: more than 4"),
        (
            lambda d: d.update(commands=[[t % 1500, "restart_round"] for t in range(10_001)]),
            "commands: 10001 commands, more than a match logs (10000)",
        ),
    ],
)
def test_bad_values_in_a_replay_are_one_line(
    tmp_path: Path, recorded: Path, change: Any, message: str
) -> None:
    with pytest.raises(ReplayError, match=re.escape(message)):
        load_replay(_tampered(tmp_path, recorded, change))


def test_a_replay_of_150_000_commands_at_one_tick_is_refused_at_once(
    tmp_path: Path, recorded: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Issue 22: 3.3 MB (under the 4 MiB cap) of `[0, "restart_round"]` ran for minutes
    (the command log was rebuilt a tuple per command); now the loader's caps refuse it."""
    path = _tampered(
        tmp_path, recorded, lambda d: d.update(commands=[[0, "restart_round"]] * 150_000)
    )
    assert 3 << 20 < path.stat().st_size < game.replay.MAX_BYTES
    began = time.perf_counter()
    line = _refused(capsys, path)
    assert time.perf_counter() - began < 10.0
    assert "commands: 150000 commands, more than a match logs (10000)" in line


def test_upper_case_hex_digests_and_checksum_replay_as_their_lower_case(
    tmp_path: Path, recorded: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Hex is hex in either case: an upper-cased checksum once failed as 'not
    deterministic' (exit 1), upper-cased digests as 'the fighter has changed'."""

    def shout(data: dict[str, Any]) -> None:
        data["checksum"] = data["checksum"].upper()
        for name in ("fighter_digests", "derived_digests"):
            data[name] = [d.upper() for d in data[name]]

    code, _, err = _replay(capsys, _tampered(tmp_path, recorded, shout))
    assert code == 0, err


def test_the_command_log_is_linear_in_the_commands() -> None:
    """20,000 commands at one tick took 2.4 s (a tuple rebuilt per command); now a few ms."""
    replay = Replay(
        seed=0,
        fighters=("a", "b"),
        fighter_digests=("0" * 16, "0" * 16),
        derived_digests=("0" * 16, "0" * 16),
        config=MatchConfig(),
        players=("idle", "idle"),
        inputs=((0, 0),) * 10,
        commands=((3, "restart_round"),) * 20_000 + ((1, "restart_round"),),
        checksum="0" * 16,
    )
    began = time.perf_counter()
    log = replay.command_log()
    assert time.perf_counter() - began < 0.5
    assert log == {3: ("restart_round",) * 20_000, 1: ("restart_round",)}


def test_a_nan_ring_or_deep_nesting_or_a_fifo_is_refused(tmp_path: Path, recorded: Path) -> None:
    text = recorded.read_text(encoding="utf-8")
    nan = tmp_path / "nan.json"
    nan.write_text(re.sub(r'"ring_half_size_m": [0-9.]+', '"ring_half_size_m": NaN', text))
    with pytest.raises(ReplayError, match="ring_half_size_m: nan is outside"):
        load_replay(nan)
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 200_000 + "]" * 200_000, encoding="utf-8")
    with pytest.raises(ReplayError, match="nested too deep"):
        load_replay(deep)
    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    with pytest.raises(ReplayError, match="not a regular file"):
        load_replay(fifo)
    with pytest.raises(ReplayError, match="not a regular file"):
        load_replay(Path("/dev/zero"))


def test_a_saved_replay_keeps_the_files_mode_or_gets_the_usual_one(
    tmp_path: Path, shipped_roster: dict[str, FighterDef]
) -> None:
    path = tmp_path / "sample.json"
    save_replay(path, _sample_replay(shipped_roster))
    mask = os.umask(0)
    os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~mask  # not mkstemp's 0600
    path.chmod(0o640)
    save_replay(path, _sample_replay(shipped_roster, ticks=30))
    assert path.stat().st_mode & 0o777 == 0o640


@pytest.mark.parametrize("blocker", ["a file", "a symlink loop", "a loop above it"])
def test_the_game_s_replay_folder_blocked_is_a_replay_error(
    tmp_path: Path, shipped_roster: dict[str, FighterDef], blocker: str
) -> None:
    """SAVE REPLAY in the window shows `COULD NOT SAVE: ...` for a ReplayError; a
    symlink loop or a file where the folder goes raised something else (a crash)."""
    from game.app.replays import ReplayStore

    folder = tmp_path / "replays"
    if blocker == "a file":
        folder.write_text("in the way")
    elif blocker == "a symlink loop":
        folder.symlink_to("replays")
    else:
        (tmp_path / "up").symlink_to("up")
        folder = tmp_path / "up" / "replays"
    with pytest.raises(ReplayError, match="cannot write"):
        ReplayStore(folder).save(_sample_replay(shipped_roster), ("A", "B"), "p1")
