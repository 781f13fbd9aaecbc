"""What the overlay shows: health bars, names, timer, round wins and the big messages.

Everything it says comes from the `MatchView` (health, timer, wins, the banner's words and
tone), so a replay or a re-simulated frame shows exactly the same words. This module only
lays them out and picks the colours.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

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
# A P1 / P2 marker: its size, and its gap above the head's highest point (at 720 lines).
MARKER_SIZE_PX = 30
MARKER_GAP_PX = 10
# The timer's text size, and the room kept for it (its width either side of the centre).
TIMER_SIZE_PX = 64
TIMER_HALF_WIDTH_PX = 48
NAME_SIZE_PX = 30
Box = tuple[float, float, float, float]  # x, y (top left), width, height, in pixels


class HeadSpot(NamedTuple):
    """A head on screen, in pixels from the top left: its highest point (a cherry's
    stem, an antenna's tip, a hat's crown) and how far it reaches left and right."""

    x: int
    y: int
    left: int
    right: int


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


def _bar_x(player: int, width: int, unit: float) -> float:
    """The left end of player's health bar: player 1's on the left, player 2's mirrored."""
    margin, bar_w = 40 * unit, width * 0.36
    return margin if player == 0 else width - margin - bar_w


def _pip_x(player: int, i: int, x: float, bar_w: float, unit: float) -> float:
    """The left of round win `i`'s square under player's bar, from its inner end."""
    return x + (bar_w - 22 * unit * (i + 1)) if player == 0 else x + 22 * unit * i


def hud_boxes(
    view: MatchView, width: int, height: int, measure: Callable[[str, float], float]
) -> tuple[Box, ...]:
    """Where `draw_hud` draws, as `measure` (the atlas's) sizes text: each bar in its
    frame, each name, each round win square, the timer. A P1 / P2 marker is kept off
    them."""
    unit = height / 720.0
    bar_w, bar_h, top = width * 0.36, BAR_HEIGHT_PX * unit, BAR_TOP_PX * unit
    boxes: list[Box] = []
    for player, fighter in enumerate(view.fighters):
        x = _bar_x(player, width, unit)
        # The bar in its frame, and the strip above it up to the frame's top edge.
        boxes.append((x - 3 * unit, 0.0, bar_w + 6 * unit, top + bar_h + 3 * unit))
        name_w = measure(fighter.name.upper(), NAME_SIZE_PX * unit)
        name_x = x if player == 0 else x + bar_w - name_w
        boxes.append((name_x, top + bar_h + 8 * unit, name_w, NAME_SIZE_PX * unit * 1.15))
        for i in range(view.rounds_to_win):
            pip = _pip_x(player, i, x, bar_w, unit)
            boxes.append((pip, top + bar_h + 14 * unit, 16 * unit, 16 * unit))
    boxes.append(
        (
            width / 2.0 - TIMER_HALF_WIDTH_PX * unit,
            top - 10 * unit,
            2 * TIMER_HALF_WIDTH_PX * unit,
            TIMER_SIZE_PX * unit * 1.15,
        )
    )
    return tuple(boxes)


def _overlaps(a: Box, b: Box) -> bool:
    return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]


def draw_hud(batch: OverlayBatch, view: MatchView, width: int, height: int) -> None:
    unit = height / 720.0
    bar_w, bar_h = width * 0.36, BAR_HEIGHT_PX * unit
    top = BAR_TOP_PX * unit
    for player, fighter in enumerate(view.fighters):
        share = fighter.health / fighter.max_health
        x = _bar_x(player, width, unit)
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
        batch.text(name, name_x, top + bar_h + 8 * unit, NAME_SIZE_PX * unit, WHITE, align=align)
        wins = view.wins[player]
        for i in range(view.rounds_to_win):
            cx = _pip_x(player, i, x, bar_w, unit)
            color = GOLD if i < wins else (0.2, 0.2, 0.25, 0.9)
            batch.box(cx, top + bar_h + 14 * unit, 16 * unit, 16 * unit, color)
    seconds = view.timer_seconds
    batch.text(
        f"{seconds:02d}", width / 2.0, top - 10 * unit, TIMER_SIZE_PX * unit, WHITE, align="center"
    )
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
    batch: OverlayBatch,
    view: MatchView,
    spots: tuple[HeadSpot | None, ...],
    width: int,
    height: int,
) -> None:
    """P1 / P2 by each fighter's head, in the player's colour; `spots[i]` is where player
    i's head is on screen (None: not in view). Over the head's highest point, moved
    sideways by up to its width to keep off the HUD (bars, names, round wins, timer);
    where a head stands up among the bars, beside the head at the height of its top
    (player 1 on the left, player 2 on the right, else the other side); else left out:
    never on a head, nor among the bars."""
    unit = height / 720.0
    size = MARKER_SIZE_PX * unit
    gap = MARKER_GAP_PX * unit
    taken = hud_boxes(view, width, height, batch.atlas.measure)
    for player, spot in enumerate(spots):
        if spot is None:
            continue
        label = f"P{player + 1}"
        w = batch.atlas.measure(label, size)
        above = (spot.x - w / 2.0, spot.y - gap - size)
        shifts = sorted(
            {0.0}
            | {
                shift
                for hud in taken
                if _overlaps((*above, w, size), hud)
                for shift in (hud[0] - (above[0] + w), hud[0] + hud[2] - above[0])
                if abs(shift) <= w
            },
            key=abs,
        )
        beside = [spot.left - gap - w, spot.right + gap]  # left of the head, right of it
        if player == 1:
            beside.reverse()
        tries = [(above[0] + shift, above[1]) for shift in shifts]
        tries += [(left, float(spot.y)) for left in beside]  # its top level with the head's
        for left, top in tries:
            on_screen = top >= 0 and left >= 0 and left + w <= width
            if on_screen and not any(_overlaps((left, top, w, size), hud) for hud in taken):
                batch.text(label, left + w / 2.0, top, size, PLAYER_COLORS[player], align="center")
                break
