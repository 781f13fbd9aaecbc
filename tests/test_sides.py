"""Who plays a side, as the command line says it: one parser (`runner.controller_for`) for
every command, looping button patterns, and `play` taking the same values as `sim`."""

from __future__ import annotations

import json
import re
from collections.abc import Mapping

import pytest

from game import cli
from game.controllers import CpuController, IdleController, PatternController, parse_pattern
from game.runner import controller_for
from game.sim import inputs
from game.sim.fighters import FighterDef
from game.sim.state import new_game


def test_patterns_parse_to_button_sets_and_tick_counts() -> None:
    assert parse_pattern("G*1") == ((inputs.GUARD, 1),)
    assert parse_pattern("P*2,.*8") == ((inputs.PUNCH, 2), (0, 8))
    assert parse_pattern("DK*2,D*12") == ((inputs.DOWN | inputs.KICK, 2), (inputs.DOWN, 12))
    assert parse_pattern("UF*10,K*2,.*30") == (
        (inputs.UP | inputs.FORWARD, 10),
        (inputs.KICK, 2),
        (0, 30),
    )
    assert parse_pattern("BPG*3") == ((inputs.BACK | inputs.PUNCH | inputs.GUARD, 3),)


@pytest.mark.parametrize(
    "text", ["", "P", "P*", "*3", "P*0", "P*-1", "P*x", "X*2", "p*2", "P*2,", "P*2,,K*1", ".P*2"]
)
def test_bad_patterns_say_what_is_wrong(text: str) -> None:
    with pytest.raises(ValueError, match=r"\S"):
        parse_pattern(text)


def test_a_pattern_loops_from_the_first_tick(roster: Mapping[str, FighterDef]) -> None:
    side = PatternController.looping("P*2,.*3")
    assert side.label == "pattern:P*2,.*3"
    state = new_game(roster, ("kiko", "tetsu"), seed=1)
    seen = []
    for tick in range(12):
        state.tick = tick
        seen.append(side.buttons(state, 0))
    p = inputs.PUNCH
    assert seen == [p, p, 0, 0, 0, p, p, 0, 0, 0, p, p]


def test_one_parser_for_every_side_value() -> None:
    assert controller_for("cpu") == CpuController("normal")
    assert controller_for("cpu:hard") == CpuController("hard")
    assert controller_for("cpu:1").label == "cpu:1"
    assert controller_for("cpu:8").label == "cpu:8"
    assert isinstance(controller_for("idle"), IdleController)
    assert controller_for("pattern:G*1").label == "pattern:G*1"
    for bad, words in (
        ("cpu:9", "no CPU level '9'"),
        ("cpu:", "no CPU level ''"),
        ("pattern:Q*1", "bad pattern 'Q*1'"),
        ("keyboard", "expected cpu"),
        ("bogus", "expected cpu"),
    ):
        with pytest.raises(ValueError, match=re.escape(words)):
            controller_for(bad)


def test_sim_takes_patterns_and_every_level(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["sim", "--ticks", "900", "--seed", "5", "--p1", "pattern:G*1", "--p2", "cpu:8"]
    assert cli.main(args) == 0
    guarded = json.loads(capsys.readouterr().out)
    assert guarded["hits"][1] == 0  # a held guard blocks everything (until levels land)
    for level in ("1", "5", "easy"):
        assert cli.main(["sim", "--ticks", "300", "--p1", f"cpu:{level}", "--p2", "idle"]) == 0
        assert json.loads(capsys.readouterr().out)["ticks"] == 300


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["sim", "--p1", "pattern:P*x"], ["--p1", "P*x"]),
        (["sim", "--p2", "pattern:"], ["--p2", "pattern"]),
        (["sim", "--p2", "cpu:9"], ["--p2", "'9'"]),
        (["play", "--p1", "bogus"], ["--p1", "bogus"]),
        (["play", "--p2", "pattern:Z*2"], ["--p2", "Z"]),
        (["play", "--cpu-level", "9"], ["--cpu-level", "'9'"]),
    ],
)
def test_a_bad_side_is_one_line_naming_the_flag(
    capsys: pytest.CaptureFixture[str], argv: list[str], words: list[str]
) -> None:
    assert cli.main(argv) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert captured.out == "" and len(lines) == 1, captured.err
    assert lines[0].startswith("chibi-shock: error:")
    for word in words:
        assert word in lines[0]


def test_play_takes_what_sim_takes(roster: dict[str, FighterDef]) -> None:
    """`play` keeps keyboard and gamepad and takes every value of `sim` too."""
    keyboard, cpu = cli.play_sides("keyboard", "cpu", "hard", "kiko,tetsu", roster)
    assert not keyboard.cpu and keyboard.device == 0
    assert cpu.cpu and cpu.controller is None
    from game.app.flow import LEVEL_NAMES, Flow

    assert LEVEL_NAMES[cpu.level] == "6 hard"
    pad, five = cli.play_sides("gamepad", "cpu:5", "normal", "kiko,tetsu", roster)
    assert not pad.cpu and pad.device == 2
    assert five.cpu and LEVEL_NAMES[five.level] == "5"
    idle, pattern = cli.play_sides("idle", "pattern:P*2,.*8", "normal", "kiko,kiko", roster)
    assert idle.cpu and isinstance(idle.controller, IdleController)
    assert pattern.cpu and pattern.controller is not None
    assert pattern.controller.label == "pattern:P*2,.*8"
    flow = Flow(roster)
    flow.start_match([idle, pattern])
    assert flow.session is not None
    labels = tuple(c.label for c in flow.session.controllers)
    assert labels == ("idle", "pattern:P*2,.*8")
