"""The sync test finds what online play cannot survive: a step that depends on something
outside the saved state, and an effect that re-simulation would fire again."""

from __future__ import annotations

from collections.abc import Mapping

import pytest

import game.session
from game.controllers import CpuController
from game.net.synctest import sync_test
from game.sim.components import Health
from game.sim.fighters import FighterDef


def _run(roster: Mapping[str, FighterDef], distance: int = 4) -> object:
    return sync_test(
        roster,
        ("kiko", "tetsu"),
        [CpuController("6"), CpuController("4")],
        ticks=400,
        distance=distance,
        seed=3,
    )


def test_a_sound_simulation_passes(roster: Mapping[str, FighterDef]) -> None:
    result = _run(roster)
    assert result.mismatch_tick is None and result.effects_replayed == 0  # type: ignore[attr-defined]
    assert result.rollbacks == 400 - 4 + 1  # type: ignore[attr-defined]


def test_state_kept_outside_the_snapshot_is_caught(
    roster: Mapping[str, FighterDef], monkeypatch: pytest.MonkeyPatch
) -> None:
    real_step = game.session.step
    calls = [0]

    def leaky_step(state, tick_input, commands=()):  # type: ignore[no-untyped-def]
        events = real_step(state, tick_input, commands)
        calls[0] += 1  # a counter no snapshot holds, leaking into the state
        if calls[0] % 97 == 0:
            state.world.component(state.fighters[0], Health).hp -= 1
        return events

    monkeypatch.setattr(game.session, "step", leaky_step)
    result = _run(roster)
    assert result.mismatch_tick is not None  # type: ignore[attr-defined]
    assert result.mismatch_tick < 120  # type: ignore[attr-defined]
