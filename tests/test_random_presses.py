"""Seeded random presses (`random:SEED`): a pure function of the seed and the tick that
holds a button set 3 to 24 ticks, then another, and never reads the clock."""

from __future__ import annotations

import time
from collections.abc import Mapping
from pathlib import Path

import pytest

from game import random_presses
from game.controllers import RandomController
from game.random_presses import MAX_HOLD_TICKS, MIN_HOLD_TICKS, RandomPresses
from game.runner import controller_for, run_match
from game.session import MatchSession
from game.sim import inputs
from game.sim.fighters import FighterDef
from game.sim.state import MatchConfig
from tests.test_imports import FORBIDDEN, imported_modules

TICKS = 3000


def holds(presses: list[int]) -> list[int]:
    """How long each run of one button set lasts."""
    runs: list[int] = []
    for i, buttons in enumerate(presses):
        if i and buttons == presses[i - 1]:
            runs[-1] += 1
        else:
            runs.append(1)
    return runs


def test_the_same_seed_presses_the_same_whatever_is_asked_first() -> None:
    first = RandomPresses(7)
    forward = [first(t) for t in range(TICKS)]
    # A fresh one asked backwards (as a rollback asks older ticks) agrees.
    later = RandomPresses(7)
    backward = [later(t) for t in reversed(range(TICKS))][::-1]
    assert forward == backward
    assert forward == list(map(RandomController(7).presses, range(TICKS)))


def test_each_set_is_held_3_to_24_ticks_then_another() -> None:
    for seed in range(20):
        of_seed = RandomPresses(seed)
        presses = [of_seed(t) for t in range(TICKS)]
        runs = holds(presses)[:-1]  # the last run is cut short by the end of the sample
        assert min(runs) >= MIN_HOLD_TICKS
        assert max(runs) <= MAX_HOLD_TICKS
        # Directions a stick can give (never up and down, back and forward together).
        for buttons in presses:
            assert buttons & inputs.ALL_BUTTONS == buttons
            assert buttons & (inputs.UP | inputs.DOWN) != inputs.UP | inputs.DOWN
            assert buttons & (inputs.BACK | inputs.FORWARD) != inputs.BACK | inputs.FORWARD
            assert not buttons & inputs.START


def test_different_seeds_press_differently() -> None:
    seen = {tuple(map(RandomPresses(seed), range(600))) for seed in range(10)}
    assert len(seen) == 10
    # Punch, kick, guard and moving all come up.
    presses = list(map(RandomPresses(3), range(TICKS)))
    for bit in (inputs.PUNCH, inputs.KICK, inputs.GUARD, inputs.FORWARD, inputs.BACK):
        assert any(b & bit for b in presses)


def test_it_never_reads_the_clock(monkeypatch: pytest.MonkeyPatch) -> None:
    def no_clock() -> float:
        raise AssertionError("random presses read the clock")

    for name in ("time", "monotonic", "perf_counter", "time_ns", "monotonic_ns"):
        monkeypatch.setattr(time, name, no_clock)
    assert [RandomPresses(11)(t) for t in range(200)] == [RandomPresses(11)(t) for t in range(200)]
    source = Path(random_presses.__file__)
    assert not imported_modules(source) & FORBIDDEN, sorted(imported_modules(source) & FORBIDDEN)


def test_a_random_side_plays_a_match_again_the_same(roster: Mapping[str, FighterDef]) -> None:
    side = controller_for("random:7")
    assert side == RandomController(7)
    assert side.label == "random:7"
    for bad in ("random:", "random:x", "random:-1", f"random:{1 << 64}", "random:" + "9" * 30):
        with pytest.raises(ValueError, match="random: expected a seed"):
            controller_for(bad)

    def play() -> tuple[object, ...]:
        controllers = [controller_for("random:7"), controller_for("cpu:1")]
        config = MatchConfig(round_seconds=5, rounds_to_win=1)
        session = MatchSession(roster, ("kiko", "tetsu"), controllers, seed=1, config=config)
        run = run_match(session, max_ticks=2000)
        return run.inputs

    first = play()
    assert first == play()
    assert len(first) > 300
    assert [p1 for p1, _ in first] == list(map(RandomPresses(7), range(len(first))))
