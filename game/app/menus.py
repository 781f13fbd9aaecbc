"""The menus' items and the cursor rules every screen shares (the flow's screens and
its online screens both use them), and the next match's seed."""

from __future__ import annotations

from game.app.devices import NO_PRESS, MenuPress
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
ONLINE_ITEMS = ("HOST", "JOIN", "WATCH", "BACK")
# START in an online match: a menu over it; the match runs on (the other side plays).
ONLINE_PAUSE_ITEMS = ("RESUME", "LEAVE MATCH")
RESULTS_AFTER_TICKS = 2 * TICK_HZ  # the match-over banner shows this long first
# A menu that follows the match (results) answers only once every control has been let go
# and this many ticks have passed: a punch still held, or mashed, as the match ends must
# not pick REMATCH.
MENU_AFTER_MATCH_TICKS = 20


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
    if press.up:
        return (cursor - 1) % count
    if press.down:
        return (cursor + 1) % count
    return cursor


def next_seed(seed: int) -> int:
    """The seed of the next match: one on, wrapping inside the 64 bits seeds have."""
    return (seed + 1) % (1 << 64)
