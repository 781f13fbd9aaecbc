"""Random presses: a seeded stand-in for a person mashing the pad, as a side value
(`random:SEED`).

It holds a button set (a direction, buttons, both, or nothing) for 3 to 24 ticks (50 to
400 ms), then another, never the same set twice in a row. What it holds is a pure
function of the seed and the tick, like the simulation's RNG (`game.sim.rng.draw`): no
`random` module, no clock, no memory, so a rollback, a replay or a re-run asks the same
tick and gets the same buttons.

Time is cut into windows of WINDOW_TICKS; each window is tiled with holds drawn from
(seed, window), so finding the hold under a tick looks at its window and the last hold
of the one before (a new window's first set must differ from it), never further back.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from game.sim.inputs import BACK, DOWN, FORWARD, GUARD, KICK, PUNCH, UP
from game.sim.rng import draw, seed_state

MIN_HOLD_TICKS = 3  # 50 ms at 60 Hz
MAX_HOLD_TICKS = 24  # 400 ms
WINDOW_TICKS = 60  # longer than two of the longest holds: every window holds two or more
# What a hand on a stick and three buttons holds, with a weight each: mostly one thing
# at a time, sometimes a direction with a button, sometimes nothing.
DIRECTION_WEIGHTS: tuple[tuple[int, int], ...] = (
    (0, 8),
    (FORWARD, 5),
    (BACK, 4),
    (DOWN, 3),
    (UP, 2),
    (DOWN | FORWARD, 1),
    (DOWN | BACK, 1),
    (UP | FORWARD, 1),
    (UP | BACK, 1),
)
BUTTON_WEIGHTS: tuple[tuple[int, int], ...] = (
    (0, 6),
    (PUNCH, 5),
    (KICK, 5),
    (GUARD, 3),
    (PUNCH | KICK, 1),
    (PUNCH | GUARD, 1),
    (KICK | GUARD, 1),
)
# Salts naming what a draw is for.
_LENGTH, _DIRECTION, _BUTTONS = 1, 2, 3
# Redraws of a set that equals a neighbour's before giving up on chance; with these
# weights two draws in a row match about 1 time in 9, so 16 tries all matching is
# (1/9)^16: never. The fallback below still keeps the rule.
_TRIES = 16
_MEMO_WINDOWS = 8


def _weighted(table: tuple[tuple[int, int], ...], u: float) -> int:
    total = sum(w for _, w in table)
    at = u * total
    for value, weight in table:
        if at < weight:
            return value
        at -= weight
    return table[-1][0]


@dataclass(frozen=True)
class RandomPresses:
    """The buttons held at a tick for one seed: `RandomPresses(7)(tick)`."""

    seed: int
    # The windows worked out lately, by number: a memo of a pure function (what it holds
    # is what `window_holds` returns), so that a match asks for each window once; kept
    # small, as a rollback goes back at most a few windows.
    _memo: dict[int, tuple[tuple[int, int], ...]] = field(
        default_factory=dict, compare=False, repr=False
    )

    def __call__(self, tick: int) -> int:
        window, at = divmod(tick, WINDOW_TICKS)
        holds = self._memo.get(window)
        if holds is None:
            if len(self._memo) >= _MEMO_WINDOWS:
                self._memo.clear()
            holds = self._memo[window] = self.window_holds(window)
        for buttons, ticks in holds:
            if at < ticks:
                return buttons
            at -= ticks
        raise AssertionError("unreachable: a window's holds tile it")

    def lengths(self, window: int) -> tuple[int, ...]:
        """The window's hold lengths: each 3 to 24 ticks, together WINDOW_TICKS."""
        state = seed_state(self.seed)
        left = WINDOW_TICKS
        out: list[int] = []
        while left > MAX_HOLD_TICKS:
            # Leave at least one short hold's worth for the rest.
            top = min(MAX_HOLD_TICKS, left - MIN_HOLD_TICKS)
            span = top - MIN_HOLD_TICKS + 1
            length = MIN_HOLD_TICKS + int(draw(state, _LENGTH, window, len(out)) * span)
            out.append(length)
            left -= length
        out.append(left)
        return tuple(out)

    def raw_set(self, window: int, hold: int, attempt: int) -> int:
        state = seed_state(self.seed)
        direction = _weighted(DIRECTION_WEIGHTS, draw(state, _DIRECTION, window, hold, attempt))
        buttons = _weighted(BUTTON_WEIGHTS, draw(state, _BUTTONS, window, hold, attempt))
        return direction | buttons

    def window_holds(self, window: int) -> tuple[tuple[int, int], ...]:
        """(buttons, ticks) for each hold of the window. The last hold's set is drawn
        first, free; the others each avoid the one before and (the second-last) the
        last, the first avoids the previous window's last: so no two holds in a row hold
        the same set, and no window depends on more than the one before it."""
        lengths = self.lengths(window)
        n = len(lengths)
        last = self.raw_set(window, n - 1, 0)
        before = self.raw_set(window - 1, len(self.lengths(window - 1)) - 1, 0) if window else -1
        sets: list[int] = []
        for hold in range(n - 1):
            avoid = {before, last} if hold == n - 2 else {before}
            chosen = next(
                (
                    s
                    for s in (self.raw_set(window, hold, a) for a in range(_TRIES))
                    if s not in avoid
                ),
                None,
            )
            if chosen is None:  # never in practice: the first of a few fixed sets
                chosen = next(s for s in (0, PUNCH, KICK) if s not in avoid)
            sets.append(chosen)
            before = chosen
        sets.append(last)
        return tuple(zip(sets, lengths, strict=True))
