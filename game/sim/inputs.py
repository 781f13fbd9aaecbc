"""Player input as the simulation sees it: one small immutable bitmask per player per tick.

The patent's controls [0016]: a stick and three buttons (kick, punch, guard), plus Start.
Directions are relative to the fighter's facing (forward = towards the opponent), so a
replay or a CPU policy never needs to know which side of the screen a fighter stands on.
The front end converts device left/right to back/forward before the tick.
"""

from __future__ import annotations

from enum import IntFlag

from game.sim.tables import clip


class Buttons(IntFlag):
    """Bits of one player's input for one tick."""

    NONE = 0
    UP = 1 << 0
    DOWN = 1 << 1
    BACK = 1 << 2
    FORWARD = 1 << 3
    PUNCH = 1 << 4
    KICK = 1 << 5
    GUARD = 1 << 6
    START = 1 << 7


# The simulation works on plain ints (IntFlag arithmetic is slow in a 60 Hz loop).
UP = int(Buttons.UP)
DOWN = int(Buttons.DOWN)
BACK = int(Buttons.BACK)
FORWARD = int(Buttons.FORWARD)
PUNCH = int(Buttons.PUNCH)
KICK = int(Buttons.KICK)
GUARD = int(Buttons.GUARD)
START = int(Buttons.START)
ATTACKS = PUNCH | KICK
DIRECTIONS = UP | DOWN | BACK | FORWARD
# The stick's directions in the order `Controls.stick_ticks` keeps them.
STICK_BITS = (UP, DOWN, BACK, FORWARD)
ALL_BUTTONS = (1 << 8) - 1

# One tick's input for both players: (player 1, player 2).
TickInput = tuple[int, int]
NEUTRAL: TickInput = (0, 0)


# A button pattern as the command line and the fighter files write it (`P*2,.*8`): steps
# of a button set and how many ticks it is held: letters U D B F (directions, relative to
# facing) and P K G, or `.` for nothing, then `*TICKS`.
PATTERN_LETTERS = {
    "U": UP,
    "D": DOWN,
    "B": BACK,
    "F": FORWARD,
    "P": PUNCH,
    "K": KICK,
    "G": GUARD,
}
MAX_PATTERN_STEPS = 256
MAX_STEP_TICKS = 100_000


def parse_pattern(text: str) -> tuple[tuple[int, int], ...]:
    """`DK*2,D*12` -> ((DOWN | KICK, 2), (DOWN, 12)). Raises ValueError saying what is wrong."""
    parts = text.split(",")
    if not text or len(parts) > MAX_PATTERN_STEPS:
        raise ValueError(
            f"expected 1 to {MAX_PATTERN_STEPS} steps like P*2,.*8, got {clip(text)!r}"
        )
    steps = []
    for part in parts:
        letters, star, count = part.partition("*")
        if not star or not letters or not count.isdecimal():
            raise ValueError(f"step {clip(part)!r}: expected BUTTONS*TICKS like P*2 or .*8")
        ticks = int(count)
        if not 1 <= ticks <= MAX_STEP_TICKS:
            raise ValueError(f"step {clip(part)!r}: ticks must be 1 to {MAX_STEP_TICKS}")
        buttons = 0
        if letters != ".":
            for letter in letters:
                if letter not in PATTERN_LETTERS:
                    raise ValueError(
                        f"step {clip(part)!r}: {letter!r} is not a button (use U D B F P K G, "
                        "or . for nothing)"
                    )
                buttons |= PATTERN_LETTERS[letter]
        steps.append((buttons, ticks))
    return tuple(steps)
