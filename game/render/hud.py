"""What the overlay says: health bars, names, timer, round wins and the big messages.

All of it is read from the simulation state (phase, timer, results), so a replay or a
re-simulated frame shows exactly the same words.
"""

from __future__ import annotations

import math

from game.render.overlay import Color, OverlayBatch
from game.sim.components import Health
from game.sim.constants import ROUND_INTRO_TICKS, TICK_HZ
from game.sim.state import DRAW, PLAYER_NAMES, GameState

WHITE: Color = (1.0, 1.0, 1.0, 1.0)
GOLD: Color = (1.0, 0.84, 0.2, 1.0)
RED: Color = (0.92, 0.16, 0.18, 1.0)
BAR_BACK: Color = (0.08, 0.06, 0.1, 0.85)
BAR_LOST: Color = (0.75, 0.1, 0.1, 1.0)
BAR_HEALTH: Color = (0.98, 0.82, 0.18, 1.0)
BAR_LOW: Color = (1.0, 0.45, 0.15, 1.0)
FIGHT_SHOWN_TICKS = 45
WINNER_AFTER_TICKS = 70


def draw_hud(batch: OverlayBatch, state: GameState, width: int, height: int) -> None:
    unit = height / 720.0
    margin = 40 * unit
    bar_w, bar_h = width * 0.36, 26 * unit
    top = 34 * unit
    names = [state.fighter_def(e).name.upper() for e in state.fighters]
    for player, entity in enumerate(state.fighters):
        health = state.world.component(entity, Health)
        share = health.hp / health.max_hp
        x = margin if player == 0 else width - margin - bar_w
        batch.box(x - 3 * unit, top - 3 * unit, bar_w + 6 * unit, bar_h + 6 * unit, BAR_BACK)
        batch.box(x, top, bar_w, bar_h, BAR_LOST)
        fill = bar_w * share
        # Player 1's bar drains towards the centre from the left, player 2's from the right.
        fx = x + bar_w - fill if player == 0 else x
        batch.box(fx, top, fill, bar_h, BAR_LOW if share < 0.3 else BAR_HEALTH)
        align = "left" if player == 0 else "right"
        name_x = x if player == 0 else x + bar_w
        batch.text(names[player], name_x, top + bar_h + 8 * unit, 30 * unit, WHITE, align=align)
        wins = state.match.wins[player]
        for i in range(state.config.rounds_to_win):
            cx = x + (bar_w - 22 * unit * (i + 1)) if player == 0 else x + 22 * unit * i
            color = GOLD if i < wins else (0.2, 0.2, 0.25, 0.9)
            batch.box(cx, top + bar_h + 14 * unit, 16 * unit, 16 * unit, color)
    seconds = math.ceil(max(0, state.match.timer_ticks) / TICK_HZ)
    batch.text(f"{seconds:02d}", width / 2.0, top - 10 * unit, 64 * unit, WHITE, align="center")
    message, color = banner(state)
    if message:
        size = 120 * unit if len(message) < 10 else 84 * unit
        batch.text(
            message,
            width / 2.0,
            height * 0.2,
            size,
            color,
            align="center",
            shadow=(0.15, 0.0, 0.05, 0.9),
        )


def hud_key(state: GameState, width: int, height: int) -> tuple[object, ...]:
    """Everything `draw_hud` reads: equal keys, identical overlays."""
    healths = tuple(
        (h.hp, h.max_hp) for h in (state.world.component(e, Health) for e in state.fighters)
    )
    seconds = math.ceil(max(0, state.match.timer_ticks) / TICK_HZ)
    names = tuple(state.fighter_def(e).name for e in state.fighters)
    return (
        width,
        height,
        names,
        healths,
        state.match.wins,
        state.config.rounds_to_win,
        seconds,
        banner(state),
    )


def banner(state: GameState) -> tuple[str, Color]:
    """The big message of this moment, if any."""
    match = state.match
    names = [state.fighter_def(e).name.upper() for e in state.fighters]
    if match.phase == "intro":
        if match.phase_ticks < ROUND_INTRO_TICKS * 0.6:
            final = match.round == 2 * state.config.rounds_to_win - 1
            return ("FINAL ROUND" if final else f"ROUND {match.round}"), WHITE
        return "FIGHT!", GOLD
    if match.phase == "fight":
        fought = state.config.round_ticks - match.timer_ticks
        return ("FIGHT!", GOLD) if fought < FIGHT_SHOWN_TICKS else ("", WHITE)
    if match.phase == "round_over" and match.results:
        result = match.results[-1]
        if match.phase_ticks < WINNER_AFTER_TICKS:
            messages: dict[str, tuple[str, Color]] = {
                "ko": ("K.O.", RED),
                "double_ko": ("DOUBLE K.O.", RED),
                "ring_out": ("RING OUT", GOLD),
                "time": ("TIME", WHITE),
            }
            return messages[result.reason]
        if result.winner == DRAW:
            return "DRAW", WHITE
        return f"{names[PLAYER_NAMES.index(result.winner)]} WINS", GOLD
    if match.phase == "match_over":
        if match.winner == DRAW or match.winner is None:
            return "DRAW GAME", WHITE
        return f"{names[PLAYER_NAMES.index(match.winner)]} WINS THE MATCH", GOLD
    return "", WHITE
