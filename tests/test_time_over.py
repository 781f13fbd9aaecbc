"""Time-over with equal health: a draw only if both sides fought (started an attack)."""

from __future__ import annotations

from game.sim import events as ev
from game.sim.fighters import FighterDef
from game.sim.inputs import GUARD, KICK, PUNCH
from game.sim.state import MatchConfig, new_game
from game.sim.step import step
from tests.scenario import fight_state, hold, of_type


def test_a_new_attack_counts_once_and_a_combo_turning_into_another_does_not(
    roster: dict[str, FighterDef],
) -> None:
    state = fight_state(roster, distance=2.0)
    assert state.match.attacks_started == (0, 0)
    hold(state, PUNCH, 0, 1)
    hold(state, 0, 0, 30)
    assert state.match.attacks_started == (1, 0)
    # P, then P+K a tick later: the jab turns into the double palm, still one attack.
    hold(state, PUNCH, 0, 1)
    hold(state, PUNCH | KICK, 0, 1)
    hold(state, 0, 0, 60)
    assert state.match.attacks_started == (2, 0)
    hold(state, 0, KICK, 1)
    assert state.match.attacks_started == (2, 1)


def test_holding_guard_for_the_whole_round_loses_to_a_side_that_attacked(
    roster: dict[str, FighterDef],
) -> None:
    """Every blow blocked, health equal at time-over: the side that only guarded loses."""
    config = MatchConfig(round_seconds=3, rounds_to_win=2)
    state = new_game(roster, ("kiko", "kiko"), seed=3, config=config)
    events: list[ev.Event] = []
    while state.match.phase != "match_over":
        assert state.tick < 3000
        p1 = PUNCH if state.tick % 40 == 0 else 0
        events += step(state, (p1, GUARD))
    assert not of_type(events, ev.Hit)
    ends = of_type(events, ev.RoundEnd)
    assert [(e.winner, e.reason) for e in ends] == [("p1", "time"), ("p1", "time")]
    assert state.match.winner == "p1"


def test_equal_health_is_a_draw_when_both_attacked_or_neither_did(
    roster: dict[str, FighterDef],
) -> None:
    for p1, p2, winner in ((PUNCH, PUNCH, "draw"), (0, 0, "draw"), (0, KICK, "p2")):
        state = fight_state(roster, ("kiko", "kiko"), distance=2.0, config=MatchConfig(1))
        events = hold(state, p1, p2, 1) + hold(state, 0, 0, 60)
        assert not of_type(events, ev.Hit)
        assert [(e.winner, e.reason) for e in of_type(events, ev.RoundEnd)] == [(winner, "time")]


def test_the_count_starts_again_each_round(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, distance=2.0, config=MatchConfig(round_seconds=1))
    hold(state, PUNCH, 0, 1)
    assert state.match.attacks_started == (1, 0)
    while state.match.round == 1:
        step(state, (0, 0))
    assert state.match.attacks_started == (0, 0)
