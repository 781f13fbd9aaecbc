"""What the overlay shows: health bars, names, timer, round wins and the big messages.

Everything it says comes from the `MatchView` (health, timer, wins, the banner's words and
tone), so a replay or a re-simulated frame shows exactly the same words. This module only
lays them out and picks the colours.
"""

from __future__ import annotations

from game.render.overlay import Color, OverlayBatch
from game.sim import view as match_view
from game.sim.view import MatchView

WHITE: Color = (1.0, 1.0, 1.0, 1.0)
GOLD: Color = (1.0, 0.84, 0.2, 1.0)
RED: Color = (0.92, 0.16, 0.18, 1.0)
# The health bars' top and height (at 720 lines).
BAR_TOP_PX = 34
BAR_HEIGHT_PX = 26
# The big banner's top, as a share of the frame's height: below the fighters' feet.
BANNER_TOP = 0.79
# The highest a P1 / P2 marker goes (at 720 lines): just under the HUD.
MARKER_TOP_PX = 100
# Who is who: player 1 red, player 2 blue (their markers, their shields).
PLAYER_COLORS: tuple[Color, Color] = ((1.0, 0.32, 0.26, 1.0), (0.3, 0.6, 1.0, 1.0))
BAR_BACK: Color = (0.08, 0.06, 0.1, 0.85)
BAR_LOST: Color = (0.75, 0.1, 0.1, 1.0)
BAR_HEALTH: Color = (0.98, 0.82, 0.18, 1.0)
BAR_LOW: Color = (1.0, 0.45, 0.15, 1.0)
TONE_COLORS: dict[str, Color] = {
    match_view.WHITE: WHITE,
    match_view.GOLD: GOLD,
    match_view.RED: RED,
}


def draw_hud(batch: OverlayBatch, view: MatchView, width: int, height: int) -> None:
    unit = height / 720.0
    margin = 40 * unit
    bar_w, bar_h = width * 0.36, BAR_HEIGHT_PX * unit
    top = BAR_TOP_PX * unit
    for player, fighter in enumerate(view.fighters):
        share = fighter.health / fighter.max_health
        x = margin if player == 0 else width - margin - bar_w
        batch.box(x - 3 * unit, top - 3 * unit, bar_w + 6 * unit, bar_h + 6 * unit, BAR_BACK)
        batch.box(x, top, bar_w, bar_h, BAR_LOST)
        fill = bar_w * share
        # What is left stays anchored at the outer edge (the screen's side) and shrinks
        # towards the timer, as in Street Fighter, Tekken and Virtua Fighter.
        fx = x if player == 0 else x + bar_w - fill
        batch.box(fx, top, fill, bar_h, BAR_LOW if share < 0.3 else BAR_HEALTH)
        align = "left" if player == 0 else "right"
        name_x = x if player == 0 else x + bar_w
        name = fighter.name.upper()
        batch.text(name, name_x, top + bar_h + 8 * unit, 30 * unit, WHITE, align=align)
        wins = view.wins[player]
        for i in range(view.rounds_to_win):
            cx = x + (bar_w - 22 * unit * (i + 1)) if player == 0 else x + 22 * unit * i
            color = GOLD if i < wins else (0.2, 0.2, 0.25, 0.9)
            batch.box(cx, top + bar_h + 14 * unit, 16 * unit, 16 * unit, color)
    seconds = view.timer_seconds
    batch.text(f"{seconds:02d}", width / 2.0, top - 10 * unit, 64 * unit, WHITE, align="center")
    message, color = banner(view)
    if message:
        # In the floor band below the fighters' feet, where it hides neither head.
        size = 88 * unit if len(message) < 10 else 68 * unit
        batch.text(
            message,
            width / 2.0,
            height * BANNER_TOP,
            size,
            color,
            align="center",
            shadow=(0.15, 0.0, 0.05, 0.9),
        )


def hud_key(view: MatchView, width: int, height: int) -> tuple[object, ...]:
    """Everything `draw_hud` reads: equal keys, identical overlays."""
    return (
        width,
        height,
        tuple(f.name for f in view.fighters),
        tuple((f.health, f.max_health) for f in view.fighters),
        view.wins,
        view.rounds_to_win,
        view.timer_seconds,
        banner(view),
    )


def banner(view: MatchView) -> tuple[str, Color]:
    """The big message of this moment ("" for none), in its tone's colour."""
    return view.banner, TONE_COLORS[view.banner_tone]


def draw_captions(
    batch: OverlayBatch, captions: tuple[tuple[str, int, float], ...], width: int, height: int
) -> None:
    """Each (word, player, alpha) under that player's health bar and name, in the
    player's colour: what a throw did (THROW, ESCAPE!)."""
    unit = height / 720.0
    margin = 40 * unit
    y = (BAR_TOP_PX + BAR_HEIGHT_PX + 52) * unit  # under the name
    for text, player, alpha in captions:
        r, g, b, _ = PLAYER_COLORS[player]
        x = margin if player == 0 else width - margin
        batch.text(
            text,
            x,
            y,
            40 * unit,
            (r, g, b, alpha),
            align="left" if player == 0 else "right",
            shadow=(0.0, 0.0, 0.0, 0.8 * alpha),
        )


def draw_markers(
    batch: OverlayBatch, spots: tuple[tuple[float, float] | None, ...], height: int
) -> None:
    """P1 / P2 over each fighter's head, in the player's colour; `spots[i]` is where
    player i's head top is on screen (pixels from the top left), None when not in view."""
    unit = height / 720.0
    for player, spot in enumerate(spots):
        if spot is None:
            continue
        x, y = spot
        size = 30 * unit
        top = y - size - 10 * unit
        if top < MARKER_TOP_PX * unit:
            continue  # a head up by the health bars: no marker among them, nor on the head
        batch.text(f"P{player + 1}", x, top, size, PLAYER_COLORS[player], align="center")
