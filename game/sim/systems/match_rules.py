"""The match rules: the round intro, the timer, KO, ring-out and time-over, round wins,
the next round and the match's end (always: a drawn round is a round for both). The RNG
advances here, once a tick.
"""

from __future__ import annotations

from game.sim.components import Health, Transform
from game.sim.constants import ROUND_INTRO_TICKS, ROUND_OVER_TICKS
from game.sim.events import Event, Fight, MatchEnd, RingOut, RoundEnd, RoundStart
from game.sim.inputs import TickInput
from game.sim.rng import advance as advance_rng
from game.sim.state import DRAW, PLAYER_NAMES, GameState, RoundResult, start_round
from game.sim.systems.motion import in_ring


def apply_match_rules(state: GameState, tick_input: TickInput, events: list[Event]) -> None:
    match = state.match
    match.phase_ticks += 1
    if match.phase == "intro":
        if match.phase_ticks == 1:
            events.append(RoundStart(state.tick, match.round))
        if match.phase_ticks >= ROUND_INTRO_TICKS:
            match.phase = "fight"
            match.phase_ticks = 0
            events.append(Fight(state.tick, match.round))
    elif match.phase == "fight":
        match.timer_ticks -= 1
        _judge_round(state, events)
    elif match.phase == "round_over" and match.phase_ticks >= ROUND_OVER_TICKS:
        if match.winner is not None:
            match.phase = "match_over"
            match.phase_ticks = 0
            events.append(MatchEnd(state.tick, match.winner))
        else:
            match.round += 1
            start_round(state)
    state.rng = advance_rng(state.rng)


def time_over_winner(healths: list[Health]) -> str:
    """More health, as a share of each fighter's maximum (compared exactly, in integers),
    wins; exactly equal is a draw. Nothing else counts: not the damage dealt, not who
    attacked, so a round cannot be won by one blow blocked and a walk back, nor by
    holding guard (as in Virtua Fighter)."""
    left = healths[0].hp * healths[1].max_hp
    right = healths[1].hp * healths[0].max_hp
    if left == right:
        return DRAW
    return PLAYER_NAMES[0 if left > right else 1]


def _judge_round(state: GameState, events: list[Event]) -> None:
    world = state.world
    match = state.match
    half = state.config.ring_half_size_m
    healths = [world.component(e, Health) for e in state.fighters]
    # The ring-out rule is motion's: out once the centre is past the edge.
    out = [not in_ring(world.component(e, Transform), half) for e in state.fighters]
    ko = [h.hp <= 0 for h in healths]
    winner: str
    if ko[0] or ko[1]:
        reason = "double_ko" if ko[0] and ko[1] else "ko"
        winner = DRAW if reason == "double_ko" else PLAYER_NAMES[1 if ko[0] else 0]
    elif out[0] or out[1]:
        reason = "ring_out"
        for player in (0, 1):
            if out[player]:
                events.append(RingOut(state.tick, player))
        winner = DRAW if out[0] and out[1] else PLAYER_NAMES[1 if out[0] else 0]
    elif match.timer_ticks <= 0:
        reason = "time"
        winner = time_over_winner(healths)
    else:
        return
    fought = state.config.round_ticks - match.timer_ticks
    match.results = (*match.results, RoundResult(match.round, winner, reason, fought))
    # A drawn round (time-over at equal health, a double KO, both out) is a round for
    # both, as in Virtua Fighter. So every round gives somebody a win and a match ends
    # within 2 * rounds_to_win - 1 rounds, however often it draws; both reaching
    # rounds_to_win together (a draw at match point for both) is a drawn match.
    w1, w2 = match.wins
    if winner in (DRAW, PLAYER_NAMES[0]):
        w1 += 1
    if winner in (DRAW, PLAYER_NAMES[1]):
        w2 += 1
    match.wins = (w1, w2)
    need = state.config.rounds_to_win
    if w1 >= need or w2 >= need:
        match.winner = DRAW if w1 == w2 else PLAYER_NAMES[0 if w1 > w2 else 1]
    match.phase = "round_over"
    match.phase_ticks = 0
    events.append(RoundEnd(state.tick, match.round, winner, reason))
