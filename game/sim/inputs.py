"""Player input as the simulation sees it: one small immutable bitmask per player per tick.

The patent's controls [0016]: a stick and three buttons (kick, punch, guard), plus Start.
Directions are relative to the fighter's facing (forward = towards the opponent), so a
replay or a CPU policy never needs to know which side of the screen a fighter stands on.
The front end converts device left/right to back/forward before the tick.
"""

from __future__ import annotations

from enum import IntFlag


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
