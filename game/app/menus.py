"""The menus' items and the cursor rules every screen shares (the flow's screens and
its online screens both use them): the cursor stops at a menu's ends (no wrap-around
onto QUIT), a held direction repeats, leaving is asked twice (YES / NO). And the next
match's seed."""

from __future__ import annotations

import dataclasses

from game.app.devices import NO_PRESS, MenuPress, Pad
from game.sim.constants import TICK_HZ

TITLE_ITEMS = (
    "1P VS CPU",
    "2P VERSUS",
    "WATCH",
    "ONLINE",
    "REPLAYS",
    "CONTROLS",
    "SOUND",
    "QUIT",
)
PAUSE_ITEMS = ("RESUME", "RESTART ROUND", "CONTROLS", "SOUND", "QUIT TO TITLE")
RESULT_ITEMS = ("REMATCH", "SAVE REPLAY", "CHARACTER SELECT", "TITLE")
WATCH_RESULT_ITEMS = ("SAVE REPLAY", "TITLE")  # a spectator's: only the players rematch
# Online, once the other side has gone: no one to rematch or pick fighters with.
ALONE_RESULT_ITEMS = ("SAVE REPLAY", "TITLE")
# The items that leave (a match, or the game) ask first: "are you sure", NO chosen.
LEAVING_ITEMS = frozenset({"QUIT", "QUIT TO TITLE", "LEAVE MATCH"})
CONFIRM_ITEMS = ("YES", "NO")
CONFIRM_NO = CONFIRM_ITEMS.index("NO")
CONFIRM_QUESTIONS = {
    "QUIT": "QUIT THE GAME?",
    "QUIT TO TITLE": "QUIT THE MATCH?",
    "LEAVE MATCH": "LEAVE THE MATCH?",
}
ONLINE_ITEMS = ("HOST", "JOIN", "WATCH", "BACK")
# START in an online match: a menu over it; the match runs on (the other side plays).
ONLINE_PAUSE_ITEMS = ("RESUME", "LEAVE MATCH")
RESULTS_AFTER_TICKS = 2 * TICK_HZ  # the match-over banner shows this long first
# A menu that follows the match (results) answers only once every control has been let go
# and this many ticks have passed: a punch still held, or mashed, as the match ends must
# not pick REMATCH.
MENU_AFTER_MATCH_TICKS = 20
# A direction held in a menu moves the cursor again after this many ticks (400 ms), then
# every REPEAT_EVERY_TICKS (100 ms).
REPEAT_AFTER_TICKS = 24
REPEAT_EVERY_TICKS = 6
DIRECTIONS = ("up", "down", "left", "right")


def first_press(presses: list[MenuPress]) -> MenuPress:
    """Menus answer to any device: the first that pressed something this tick."""
    for p in presses:
        if p.any():
            return p
    return NO_PRESS


def device_of(presses: list[MenuPress]) -> int:
    """The device that pressed something this tick (0 if none did)."""
    for i, p in enumerate(presses):
        if p.any():
            return i
    return 0


def move_cursor(cursor: int, press: MenuPress, count: int) -> int:
    """Up / down one item, stopping at the first and the last (no wrap-around: up on
    the first item must not land on the last, QUIT)."""
    if press.up:
        return max(0, cursor - 1)
    if press.down:
        return min(count - 1, cursor + 1)
    return cursor


def held_ticks(held: tuple[int, ...], pad: Pad) -> tuple[int, ...]:
    """How many ticks each of DIRECTIONS has been held, this tick included (0: up)."""
    return tuple(
        count + 1 if getattr(pad, name) else 0 for count, name in zip(held, DIRECTIONS, strict=True)
    )


def with_repeats(press: MenuPress, held: tuple[int, ...]) -> MenuPress:
    """`press` plus the directions held long enough to repeat this tick: REPEAT_AFTER_TICKS
    after they went down, then every REPEAT_EVERY_TICKS."""
    repeats = {
        name: True
        for name, count in zip(DIRECTIONS, held, strict=True)
        if count > REPEAT_AFTER_TICKS and (count - 1 - REPEAT_AFTER_TICKS) % REPEAT_EVERY_TICKS == 0
    }
    return dataclasses.replace(press, **repeats) if repeats else press


def answer_confirm(answer: int, press: MenuPress) -> tuple[int, bool | None]:
    """One tick of an "are you sure" (YES / NO, `answer` the one chosen): the answer
    moved (left / up: YES, right / down: NO), and True (YES), False (NO) or None (not
    answered yet). Kick and start say NO: only a confirm press says YES."""
    if press.back or press.start:
        return CONFIRM_NO, False
    if press.left or press.up:
        answer = CONFIRM_ITEMS.index("YES")
    elif press.right or press.down:
        answer = CONFIRM_NO
    if press.confirm:
        return answer, answer != CONFIRM_NO
    return answer, None


def next_seed(seed: int) -> int:
    """The seed of the next match: one on, wrapping inside the 64 bits seeds have."""
    return (seed + 1) % (1 << 64)
