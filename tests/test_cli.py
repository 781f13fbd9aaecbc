"""The command line: `python -m game COMMAND`, its JSON outputs and its error lines.

Commands run in-process through `game.cli.main` (fast, and capsys sees their output);
only `--help` runs in a subprocess, to check the `python -m game` entry itself.
"""

from __future__ import annotations

import gc
import json
import logging
import math
import os
import re
import signal
import subprocess
import sys
import warnings
from pathlib import Path
from typing import Any

import pytest

from game.cli import main
from game.paths import ROOT
from game.sim.fighters import FighterDef

JAB_TRACE = ["shock-trace", "--fighter", "kiko", "--move", "jab_punch"]
SIM_KEYS = {
    "ticks",
    "checksum",
    "winner",
    "rounds",
    "hits",
    "blocks",
    "shocks",
    "ring_outs",
    "sim_us_per_tick",
}


def _run(capsys: pytest.CaptureFixture[str], argv: list[str]) -> tuple[int, str, str]:
    try:
        code = main(argv)
    except SystemExit as done:  # argparse's own errors exit
        code = done.code if isinstance(done.code, int) else 2
    out, err = capsys.readouterr()
    return code, out, err


def _json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> Any:
    code, out, err = _run(capsys, argv)
    assert code == 0, err
    assert err == ""
    lines = out.strip().splitlines()
    assert len(lines) == 1, f"expected one JSON line, got {out!r}"
    return json.loads(lines[0])


def _is_number(value: object) -> bool:
    return (
        isinstance(value, int | float)
        and not isinstance(value, bool)
        and math.isfinite(float(value))
    )


def _is_int_pair(value: object) -> bool:
    return (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(v, int) and not isinstance(v, bool) for v in value)
    )


# -- the entry point ---------------------------------------------------------------------------


def test_python_m_game_help() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "game", "--help"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=30,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    assert "usage:" in proc.stdout
    for command in ("sim", "replay", "shock-trace", "bench"):
        assert command in proc.stdout


def test_no_command_without_a_display_says_so_in_one_line(tmp_path: Path) -> None:
    """`python -m game` opens the title screen; with no display it explains, no traceback."""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["XDG_CONFIG_HOME"] = str(tmp_path)
    result = subprocess.run(
        [sys.executable, "-m", "game"],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("chibi-shock: error: no display")
    assert "demo --headless" in lines[0]
    assert "Traceback" not in result.stderr


def test_root_is_the_repository() -> None:
    assert (ROOT / "game" / "__main__.py").is_file()
    assert Path(__file__).resolve().parent.parent == ROOT


# -- sim ---------------------------------------------------------------------------------------


def _check_sim_result(result: dict[str, Any]) -> None:
    assert set(result) == SIM_KEYS
    assert isinstance(result["ticks"], int) and not isinstance(result["ticks"], bool)
    assert isinstance(result["checksum"], str)
    assert re.fullmatch(r"[0-9a-f]{16}", result["checksum"]), result["checksum"]
    assert result["winner"] in ("p1", "p2", "draw", None)
    assert isinstance(result["rounds"], list)
    for row in result["rounds"]:
        assert isinstance(row, dict)
        assert set(row) == {"round", "winner", "reason", "ticks"}
        assert isinstance(row["round"], int)
        assert isinstance(row["ticks"], int)
        assert isinstance(row["reason"], str)
    for key in ("hits", "blocks", "shocks", "ring_outs"):
        assert _is_int_pair(result[key]), (key, result[key])
        assert all(v >= 0 for v in result[key])
    assert _is_number(result["sim_us_per_tick"])


def test_sim_output_shape(capsys: pytest.CaptureFixture[str]) -> None:
    result = _json(capsys, ["sim", "--ticks", "1500", "--seed", "3"])
    _check_sim_result(result)
    assert result["ticks"] == 1500


def test_sim_whole_match(capsys: pytest.CaptureFixture[str]) -> None:
    result = _json(capsys, ["sim", "--seed", "1"])
    _check_sim_result(result)
    assert result["winner"] in ("p1", "p2", "draw")
    rounds = result["rounds"]
    assert rounds
    assert [row["round"] for row in rounds] == list(range(1, len(rounds) + 1))
    for row in rounds:
        assert row["winner"] in ("p1", "p2", "draw")
        assert row["ticks"] > 0
    assert result["ticks"] >= sum(row["ticks"] for row in rounds)
    if result["winner"] != "draw":
        wins = sum(1 for row in rounds if row["winner"] == result["winner"])
        assert wins == 2  # the default rounds to win


def test_sim_same_seed_same_checksum(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["sim", "--ticks", "1500", "--seed", "7", "--p2", "cpu:hard"]
    first = _json(capsys, args)
    second = _json(capsys, args)
    first.pop("sim_us_per_tick")
    second.pop("sim_us_per_tick")
    assert first == second


def test_sim_different_seeds_different_checksums(capsys: pytest.CaptureFixture[str]) -> None:
    checksums = {
        _json(capsys, ["sim", "--ticks", "1500", "--seed", str(seed)])["checksum"]
        for seed in (1, 2, 3)
    }
    assert len(checksums) == 3


def test_sim_short_run_has_no_winner(capsys: pytest.CaptureFixture[str]) -> None:
    result = _json(capsys, ["sim", "--ticks", "100"])
    _check_sim_result(result)
    assert result["ticks"] == 100
    assert result["winner"] is None
    assert result["rounds"] == []


def test_sim_fighters_choice_matters(capsys: pytest.CaptureFixture[str]) -> None:
    a = _json(capsys, ["sim", "--ticks", "600", "--fighters", "kiko,tetsu"])
    b = _json(capsys, ["sim", "--ticks", "600", "--fighters", "tetsu,kiko"])
    assert a["checksum"] != b["checksum"]


# -- shock-trace -------------------------------------------------------------------------------


def test_shock_trace_list(
    capsys: pytest.CaptureFixture[str], shipped_roster: dict[str, FighterDef]
) -> None:
    """The command loads the shipped fighters itself: it lists every one of them."""
    result = _json(capsys, ["shock-trace", "--list", "--json"])
    assert set(result) == {"fighters"}
    fighters = result["fighters"]
    assert set(fighters) == set(shipped_roster)
    for fid, moves in fighters.items():
        assert isinstance(moves, list)
        assert all(isinstance(m, str) for m in moves)
        assert any("punch" in m for m in moves), fid
        assert any("kick" in m for m in moves), fid
        assert moves == [m.name for m in shipped_roster[fid].attacks]


def test_shock_trace_one_blow(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["shock-trace", "--fighter", "kiko", "--move", "jab_punch", "--from", "y"]
    result = _json(capsys, [*argv, "--ticks", "30", "--json"])
    params = result["params"]
    for key in ("k", "omega", "dt"):
        assert _is_number(params[key]), key
    assert params["dt"] == pytest.approx(1 / 60)
    assert params["omega"] > 0
    assert params["k"] > 0
    v0 = params["v0"]
    assert isinstance(v0, list) and len(v0) == 3
    assert all(_is_number(v) for v in v0)
    assert any(v != 0 for v in v0)
    scale = result["scale"]
    assert isinstance(scale, list) and len(scale) == 30
    for row in scale:
        assert isinstance(row, list) and len(row) == 3
        assert all(_is_number(v) for v in row)
    assert scale[0] == [1, 1, 1]
    # The blow shows on the following ticks: the head wobbles.
    assert any(row != [1, 1, 1] for row in scale[1:])


def test_shock_trace_from_top_squashes_y(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["shock-trace", "--fighter", "kiko", "--move", "jab_punch", "--from", "y"]
    scale = _json(capsys, [*argv, "--ticks", "10", "--json"])["scale"]
    assert scale[2][1] < 1.0  # squashed along the blow
    assert scale[2][0] > 1.0  # and bulged across it


def test_shock_trace_material_matters(capsys: pytest.CaptureFixture[str]) -> None:
    traces = {}
    for fid in ("bonbon", "kiko", "tetsu"):
        argv = ["shock-trace", "--fighter", fid, "--move", "jab_punch", "--ticks", "20"]
        traces[fid] = _json(capsys, [*argv, "--json"])
    omegas = {fid: t["params"]["omega"] for fid, t in traces.items()}
    assert len(set(omegas.values())) == 3
    assert len({json.dumps(t["scale"]) for t in traces.values()}) == 3


def test_shock_trace_rehit(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["shock-trace", "--fighter", "tetsu", "--move", "front_kick", "--ticks", "40"]
    once = _json(capsys, [*argv, "--json"])
    twice = _json(capsys, [*argv, "--rehit", "20", "--json"])
    assert twice["params"]["rehit"] == 20
    assert once["scale"][:20] == twice["scale"][:20]
    assert once["scale"][21:] != twice["scale"][21:]


# -- bad arguments -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "argv",
    [
        ["shock-trace", "--fighter", "nobody", "--move", "jab_punch", "--json"],
        ["shock-trace", "--fighter", "kiko", "--move", "no_such_move", "--json"],
        ["shock-trace", "--fighter", "kiko", "--move", "guard", "--json"],
        ["shock-trace", "--fighter", "kiko", "--json"],
        [*JAB_TRACE, "--ticks", "30", "--rehit", "0"],
        [*JAB_TRACE, "--ticks", "30", "--rehit", "30"],
        [*JAB_TRACE, "--ticks", "30", "--rehit", "-1"],
        [*JAB_TRACE, "--ticks", "0"],
        ["sim", "--fighters", "kiko"],
        ["sim", "--fighters", "kiko,tetsu,bonbon"],
        ["sim", "--fighters", "kiko,nobody"],
        ["sim", "--p1", "bogus"],
        ["sim", "--p2", "cpu:impossible"],
        ["sim", "--ticks", "0"],
        ["sim", "--ticks", "-5"],
        ["sim", "--rounds-to-win", "0"],
        ["sim", "--round-seconds", "0"],
        ["bench", "--json"],
        # argparse's own errors, on one line too
        ["sim", "--ticks", "abc"],
        ["sim", "--p1"],
        ["--bogus"],
        ["nosuch"],
        # every count has a maximum; the rules the same range as a replay's config
        ["sim", "--ticks", "432001"],
        ["sim", "--round-seconds", "3601"],
        ["sim", "--rounds-to-win", "100"],
        ["sim", "--seed", "-1"],
        ["sim", "--seed", str(1 << 64)],
        [*JAB_TRACE, "--ticks", "100000000"],
        ["bench", "--sim", "--ticks", "100000000"],
        # outputs that are not files, refused before any work
        ["render", "--scene", "idle", "--out", "."],
        ["render", "--scene", "idle", "--out", "/"],
        ["render", "--scene", "idle", "--out", ""],
        ["demo", "--seconds", "1", "--out", "."],
        ["demo", "--seconds", "1", "--out", "clip.mp3"],
        ["sim", "--ticks", "10", "--record", "/"],
    ],
)
def test_bad_arguments_give_one_error_line(
    capsys: pytest.CaptureFixture[str], argv: list[str]
) -> None:
    code, out, err = _run(capsys, argv)
    assert code == 2, (code, out, err)
    assert out == ""
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got {err!r}"
    assert lines[0].startswith("chibi-shock: error:"), lines[0]


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["shock-trace", "--fighter", "nobody", "--move", "jab_punch"], ["--fighter", "nobody"]),
        (["shock-trace", "--fighter", "kiko", "--move", "nope"], ["--move", "nope"]),
        (["shock-trace", "--fighter", "kiko", "--move", "jab_punch", "--rehit", "99"], ["--rehit"]),
        (["sim", "--fighters", "kiko"], ["--fighters"]),
        (["sim", "--p1", "bogus"], ["--p1", "bogus"]),
    ],
)
def test_error_lines_name_the_bad_argument(
    capsys: pytest.CaptureFixture[str], argv: list[str], words: list[str]
) -> None:
    code, _out, err = _run(capsys, argv)
    assert code == 2
    for word in words:
        assert word in err


def test_an_error_line_shortens_what_the_user_typed(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """A megabyte of fighter name makes a readable line, not a megabyte of one."""
    for argv in (
        ["sim", "--fighters", "a" * 1_000_000 + ",tetsu"],
        ["sim", "--p1", "pattern:" + "P" * 1_000_000],
        ["sim", "--ticks", "9" * 1_000],
    ):
        code, _out, err = _run(capsys, argv)
        assert code == 2 and len(err.splitlines()) == 1, err[:200]
        assert err.startswith("chibi-shock: error:") and len(err) < 500, err[:200]


def test_an_output_that_is_a_directory_is_refused_before_any_work(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    code, _out, err = _run(capsys, ["render", "--scene", "idle", "--out", str(tmp_path)])
    assert code == 2 and "is a directory" in err
    assert list(tmp_path.iterdir()) == []  # no temporary file left beside it


def test_bad_arguments_in_a_subprocess_show_no_traceback() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "game", "sim", "--p1", "bogus"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=30,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.startswith("chibi-shock: error:")
    assert len(proc.stderr.strip().splitlines()) == 1


# -- bench ---------------------------------------------------------------------------------------


def test_bench_sim_json(capsys: pytest.CaptureFixture[str]) -> None:
    result = _json(capsys, ["bench", "--sim", "--json", "--ticks", "300"])
    for key in ("fight_tick_us", "rollback_ms", "cpu_decision_us"):
        spread = result[key]
        assert set(spread) == {"p50", "p99", "max"}, key
        assert all(_is_number(v) for v in spread.values()), key
        assert 0 < spread["p50"] <= spread["p99"] <= spread["max"], key
    for key in ("save_us", "load_us", "checksum_us", "view_us"):
        assert _is_number(result[key]) and result[key] > 0, key
    assert result["fight_ticks"] > 0 and result["rollbacks"] > 0


def test_bench_audio_json(capsys: pytest.CaptureFixture[str]) -> None:
    result = _json(capsys, ["bench", "--audio", "--json"])
    spread = result["buffer_ms"]
    assert set(spread) == {"p50", "p99", "max"}
    assert 0 < spread["p50"] <= spread["p99"] <= spread["max"]
    assert result["buffer_frames"] == 960 and result["voices"] == 16


@pytest.mark.parametrize(
    ("argv", "quit_after", "size"),
    [
        (["--quit-after", "3", "demo"], 3.0, None),
        (["demo", "--quit-after", "4"], 4.0, None),
        (["--size", "800x450", "--quit-after", "2", "play"], 2.0, "800x450"),
        (["play", "--size", "640x360"], None, "640x360"),
        ([], None, None),
    ],
)
def test_window_options_count_before_or_after_the_command(
    argv: list[str], quit_after: float | None, size: str | None
) -> None:
    from game.cli import build_parser

    args = build_parser().parse_args(argv)
    assert args.quit_after == quit_after
    assert args.size == size


def test_demo_writes_the_attract_match_s_soundtrack_as_a_wav(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    import wave

    out = tmp_path / "track.wav"
    code, _, err = _run(capsys, ["demo", "--seconds", "3", "--out", str(out)])
    assert code == 0, err
    assert "wrote" in err
    with wave.open(str(out)) as wav:
        assert (wav.getnchannels(), wav.getframerate()) == (2, 48_000)
        assert wav.getnframes() == 3 * 48_000
        assert any(wav.readframes(wav.getnframes()))  # the bell and ROUND 1: not silence


def test_demo_out_implies_headless_and_seconds_alone_is_an_error(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    import game.render.demo

    calls: list[dict[str, Any]] = []

    def fake_render(*args: Any, **kwargs: Any) -> int:
        calls.append(kwargs)
        return 20

    monkeypatch.setattr(game.render.demo, "render_demo", fake_render)
    out = tmp_path / "x.gif"
    assert main(["demo", "--seconds", "1", "--out", str(out)]) == 0
    assert calls and calls[0]["seconds"] == 1.0 and calls[0]["out"] == out
    assert main(["demo", "--seconds", "1"]) == 2
    err = capsys.readouterr().err
    assert "--seconds is for a clip" in err and err.count("error") == 1


# -- issue 22: output paths checked before any work; the process left as it was -------------

OUTPUT_COMMANDS = [
    ["sim", "--ticks", "10", "--record", "{}"],
    ["render", "--scene", "idle", "--out", "{}"],
    ["demo", "--headless", "--seconds", "1", "--out", "{}"],
    ["--capture", "{}"],
    ["play", "--capture", "{}"],
    ["demo", "--capture", "{}"],
    ["replay", "{replay}", "--capture", "{}"],
    ["netplay", "host", "--headless", "--record", "{}"],
    ["netplay", "join", "127.0.0.1:7500", "--headless", "--record", "{}"],
    ["netplay", "watch", "127.0.0.1:7500", "--headless", "--record", "{}"],
]
BAD_OUTPUTS = {
    "a symlink to itself": ("loop.gif", "is a symlink loop"),
    "a link into a loop": ("into.gif", "is a symlink loop"),
    "a folder": ("folder", "is a directory"),
    "in no folder": ("missing/out.gif", "no such folder"),
    "a device": ("/dev/null", "is not a regular file"),
}


@pytest.mark.parametrize("case", sorted(BAD_OUTPUTS))
@pytest.mark.parametrize("argv", OUTPUT_COMMANDS, ids=lambda a: " ".join(a[:2]))
def test_every_output_path_is_checked_before_any_work(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    argv: list[str],
    case: str,
) -> None:
    """`sim --record L`, L a symlink to itself, was a 33-line traceback after the whole
    match had run: now every output flag is one line, exit 2, before the fighters load."""
    (tmp_path / "loop.gif").symlink_to("loop.gif")
    (tmp_path / "into.gif").symlink_to("loop.gif")
    (tmp_path / "folder").mkdir()
    name, words = BAD_OUTPUTS[case]
    out = name if name.startswith("/") else str(tmp_path / name)

    def no_work() -> None:
        raise AssertionError("work started before the output was checked")

    monkeypatch.setattr("game.cli._load_roster", no_work)
    monkeypatch.setattr("game.cli.load_replay", lambda path: no_work())
    filled = [a.replace("{replay}", str(tmp_path / "r.json")).replace("{}", out) for a in argv]
    code, out_text, err = _run(capsys, filled)
    assert (code, out_text) == (2, ""), (code, err)
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("chibi-shock: error: --"), err
    assert words in lines[0], lines[0]
    assert os.readlink(tmp_path / "loop.gif") == "loop.gif"


def test_an_unusable_desync_folder_is_refused_before_a_headless_match(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    data = tmp_path / "data"
    data.write_text("a file where the data folder would be")
    monkeypatch.setenv("XDG_DATA_HOME", str(data))
    code, _out, err = _run(capsys, ["netplay", "host", "--headless", "--port", "0"])
    assert code == 2 and err.startswith("chibi-shock: error: desync dumps: "), err
    assert "is not a folder" in err and len(err.splitlines()) == 1, err


def _process_state() -> tuple[object, ...]:
    root = logging.getLogger()
    handlers = tuple(signal.getsignal(s) for s in (signal.SIGTERM, signal.SIGHUP))
    return (
        handlers,
        tuple(warnings.filters),
        warnings.showwarning,
        tuple(root.handlers),
        root.level,
        gc.get_freeze_count(),
        gc.isenabled(),
    )


def test_an_in_process_call_leaves_the_process_as_it_was(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """`main` sets signal handlers, the warnings filter, logging and gc.freeze for the
    process; dozens of tests call it in-process and must not inherit them."""
    gc.unfreeze()  # (an earlier test may have run a window, which freezes what it holds)
    before = _process_state()
    for argv in (
        ["sim", "--ticks", "10", "--record", str(tmp_path / "m.json")],  # success
        ["sim", "--p1", "bogus"],  # one of our error lines
        ["sim", "--ticks", "x"],  # argparse's exit
        ["replay", str(tmp_path / "m.json"), "--headless"],
    ):
        _run(capsys, argv)
        assert _process_state() == before, argv


def test_a_read_only_output_folder_is_refused_before_any_work(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A folder whose permission bits say yes on a read-only file system (as /proc and
    /sys are): the match would have run and then failed to write."""
    import tempfile

    def read_only(*args: object, **kwargs: object) -> tuple[int, str]:
        raise OSError(30, "Read-only file system")

    def no_work() -> None:
        raise AssertionError("work started before the output was checked")

    monkeypatch.setattr(tempfile, "mkstemp", read_only)
    monkeypatch.setattr("game.cli._load_roster", no_work)
    code, out, err = _run(capsys, ["sim", "--record", str(tmp_path / "m.json")])
    assert (code, out) == (2, "") and len(err.splitlines()) == 1, err
    assert "--record:" in err and "Read-only file system" in err, err
