"""Time-over goes by health alone: more health (as a share of the maximum) wins, exactly
equal is a draw, whoever attacked; a drawn round is a round for both, so a match that
keeps drawing still ends."""

from __future__ import annotations

import pytest

from game.sim import events as ev
from game.sim.components import Health
from game.sim.fighters import FighterDef
from game.sim.inputs import BACK, GUARD, KICK, PUNCH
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


def test_one_blocked_attack_and_a_walk_back_does_not_win_on_time(
    roster: dict[str, FighterDef],
) -> None:
    """Every blow blocked, health equal at time-over: a draw each round, whoever
    attacked (before, the side that attacked won), and two draws end the match drawn."""
    config = MatchConfig(round_seconds=3, rounds_to_win=2)
    state = new_game(roster, ("kiko", "kiko"), seed=3, config=config)
    events: list[ev.Event] = []
    while state.match.phase != "match_over":
        assert state.tick < 3000
        p1 = PUNCH if state.tick % 90 == 0 else BACK
        events += step(state, (p1, GUARD))
    assert not of_type(events, ev.Hit)
    assert state.match.attacks_started[0] > 0
    ends = of_type(events, ev.RoundEnd)
    assert [(e.winner, e.reason) for e in ends] == [("draw", "time"), ("draw", "time")]
    assert state.match.winner == "draw"


@pytest.mark.parametrize(
    ("p1", "p2"), [(PUNCH, PUNCH), (0, 0), (0, KICK), (PUNCH, 0), (PUNCH | KICK, GUARD)]
)
def test_equal_health_is_a_draw_whatever_was_started(
    roster: dict[str, FighterDef], p1: int, p2: int
) -> None:
    state = fight_state(roster, ("kiko", "kiko"), distance=2.0, config=MatchConfig(1))
    events = hold(state, p1, p2, 1) + hold(state, 0, 0, 60)
    assert not of_type(events, ev.Hit)
    assert [(e.winner, e.reason) for e in of_type(events, ev.RoundEnd)] == [("draw", "time")]
    assert state.match.wins == (1, 1)


@pytest.mark.parametrize(
    ("kiko_hp", "tetsu_hp", "winner"),
    [
        (56, 60, "p1"),  # 56 of 110 (50.9 %) beats 60 of 120 (50 %): the share, not the points
        (55, 60, "draw"),  # 50 % each, exactly
        (54, 59, "p2"),  # 49.1 % against 49.2 %
        (110, 119, "p1"),  # one point of damage taken decides it, however it was dealt
    ],
)
def test_more_health_as_a_share_wins_whatever_the_attacks(
    roster: dict[str, FighterDef], kiko_hp: int, tetsu_hp: int, winner: str
) -> None:
    state = fight_state(roster, ("kiko", "tetsu"), distance=2.0, config=MatchConfig(1))
    state.world.component(state.fighters[0], Health).hp = kiko_hp
    state.world.component(state.fighters[1], Health).hp = tetsu_hp
    # The side behind on health attacks over and over (all whiffs at this distance).
    loser_presses = (0, PUNCH) if winner == "p1" else (PUNCH, 0)
    events: list[ev.Event] = []
    for tick in range(70):
        events += hold(state, *(loser_presses if tick % 20 == 0 else (0, 0)), 1)
    assert not of_type(events, ev.Hit)
    assert [(e.winner, e.reason) for e in of_type(events, ev.RoundEnd)] == [(winner, "time")]


@pytest.mark.parametrize("rounds_to_win", [1, 2, 3, 5])
def test_a_match_that_always_draws_ends(roster: dict[str, FighterDef], rounds_to_win: int) -> None:
    """Nobody touches anybody: every round is a draw, a round for both, so after
    rounds_to_win rounds both have enough and the match is a draw."""
    config = MatchConfig(round_seconds=1, rounds_to_win=rounds_to_win)
    state = new_game(roster, ("kiko", "tetsu"), seed=5, config=config)
    events: list[ev.Event] = []
    while state.match.phase != "match_over":
        assert state.tick < 400 * rounds_to_win
        events += step(state, (PUNCH if state.tick % 30 == 0 else 0, GUARD))
    ends = of_type(events, ev.RoundEnd)
    assert [e.winner for e in ends] == ["draw"] * rounds_to_win
    assert state.match.wins == (rounds_to_win, rounds_to_win)
    assert of_type(events, ev.MatchEnd)[0].winner == "draw"


def test_a_draw_at_match_point_gives_the_leader_the_match(
    roster: dict[str, FighterDef],
) -> None:
    """Round 1 to p1 on health, then a draw: 2-1, p1's match (no endless extra round)."""
    config = MatchConfig(round_seconds=1, rounds_to_win=2)
    state = new_game(roster, ("kiko", "kiko"), seed=5, config=config)
    events: list[ev.Event] = []
    while state.match.phase != "match_over":
        assert state.tick < 1000
        if state.match.round == 1 and state.match.phase == "fight":
            state.world.component(state.fighters[1], Health).hp = 100
        events += step(state, (0, 0))
    assert [e.winner for e in of_type(events, ev.RoundEnd)] == ["p1", "draw"]
    assert state.match.wins == (2, 1)
    assert state.match.winner == "p1"


def test_the_count_starts_again_each_round(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, distance=2.0, config=MatchConfig(round_seconds=1))
    hold(state, PUNCH, 0, 1)
    assert state.match.attacks_started == (1, 0)
    while state.match.round == 1:
        step(state, (0, 0))
    assert state.match.attacks_started == (0, 0)
