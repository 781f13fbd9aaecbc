"""The late push: with the round's clock low and time-over not its round (behind on
health, or level with a fighter walking away), the CPU walks in and strikes instead of
waiting (`cpu.presses_late`). Played on the fixture roster."""

from __future__ import annotations

from collections.abc import Mapping

import pytest

from game.sim import events as ev
from game.sim.components import Action, Health, Transform
from game.sim.constants import TICK_HZ
from game.sim.cpu import LATE_TICKS, LEVELS, cpu_input, presses_late
from game.sim.fighters import FighterDef
from game.sim.geometry import floor_distance
from game.sim.inputs import BACK
from game.sim.kinds import WALK
from game.sim.rng import seed_state
from game.sim.state import GameState
from game.sim.step import step
from tests.scenario import fight_state

Roster = Mapping[str, FighterDef]


def _late(roster: Roster, seed: int, behind_by: int, seconds_left: int = 8) -> GameState:
    """Kiko (the CPU, p1) and Tetsu (walking back, p2) 2.5 m apart, `seconds_left` on
    the clock, Kiko `behind_by` points of health down (0: level, both full)."""
    state = fight_state(roster, ("kiko", "tetsu"), 2.5)
    state.rng = seed_state(seed)
    state.match.timer_ticks = seconds_left * TICK_HZ
    state.world.component(state.fighters[0], Health).hp -= behind_by
    return state


def _play_out(state: GameState, level: str) -> tuple[float, int, int]:
    """The round played to its end, p2 holding back (the pattern `B*1`): the nearest the
    two came, the attacks the CPU started and those that touched (hit or blocked)."""
    nearest = 99.0
    touched = 0
    while state.match.phase == "fight":
        events = step(state, (cpu_input(state, 0, LEVELS[level]), BACK))
        touched += sum(isinstance(e, ev.Hit | ev.Block) and e.attacker == 0 for e in events)
        t1, t2 = (state.world.component(f, Transform) for f in state.fighters)
        nearest = min(nearest, floor_distance(t1.x, t1.z, t2.x, t2.z))
    return nearest, state.match.attacks_started[0], touched


@pytest.mark.parametrize("level", ["4", "5", "6", "7", "8"])
@pytest.mark.parametrize("behind_by", [10, 0])
def test_a_cpu_that_would_not_win_on_time_closes_in_and_strikes(
    roster: Roster, level: str, behind_by: int
) -> None:
    """Behind on health (or level) with 8 s left, against a fighter walking back: it
    walks after it and attacks before time-over, in every seed."""
    for seed in range(3):
        state = _late(roster, seed, behind_by)
        nearest, started, touched = _play_out(state, level)
        assert nearest < 1.0, (seed, nearest)
        assert started >= 1 and touched >= 1, (seed, started, touched)


def test_ahead_or_early_it_does_not_press(roster: Roster) -> None:
    """The push is for a round time-over would not give it: ahead on health, or with
    more than LATE_TICKS left, never; behind, level 8 always, level 1 not always."""
    walking_back = Action("walk_back", WALK)
    for seed in range(20):
        ahead = _late(roster, seed, -10)
        assert not presses_late(ahead, 0, LEVELS["8"], walking_back, True, 0.0)
        early = _late(roster, seed, 10, seconds_left=LATE_TICKS // TICK_HZ + 1)
        assert not presses_late(early, 0, LEVELS["8"], walking_back, True, 0.0)
    behind = _late(roster, 0, 10)
    rolls = [i / 20 for i in range(20)]
    assert all(presses_late(behind, 0, LEVELS["8"], walking_back, True, r) for r in rolls)
    assert not all(presses_late(behind, 0, LEVELS["1"], walking_back, True, r) for r in rolls)


def test_level_on_health_it_presses_a_fighter_walking_away(roster: Roster) -> None:
    """Level on health late on, a draw is no win: against a fighter it sees walking back
    it presses in (level 8 in every window, level 1 in some), against one standing or
    walking in it has no need to (the fight comes to it)."""
    state = _late(roster, 0, 0)
    rolls = [i / 20 for i in range(20)]
    back = Action("walk_back", WALK, frame=30)
    for level in ("4", "8"):
        assert all(presses_late(state, 0, LEVELS[level], back, True, r) for r in rolls[:8])
    assert all(presses_late(state, 0, LEVELS["8"], back, True, r) for r in rolls)
    low = sum(presses_late(state, 0, LEVELS["1"], back, True, r) for r in rolls)
    assert 0 < low < len(rolls) / 2
    # Not yet seen walking (younger than its reaction), standing, or walking in: no push.
    assert not presses_late(state, 0, LEVELS["8"], back, False, 0.0)
    assert not presses_late(state, 0, LEVELS["8"], Action(), True, 0.0)
    forward = Action("walk_forward", WALK, frame=30)
    assert not presses_late(state, 0, LEVELS["8"], forward, True, 0.0)
