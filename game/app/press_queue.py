"""Presses and releases queued between frames and handed to the 60 Hz ticks in order, so
that every press counts however slow the frames are.

The window reads its devices once per tick, but a frame can take longer than a tick: a
slow frame runs several ticks in a row, and everything the keyboard did during it
arrives at once. Read as a snapshot, two taps inside that frame would be one (or none).
Queued, each tick takes the events in the order they happened until one would change a
control that already changed this tick; that one and everything after it wait for the
next tick. So a press and its release inside one tick are a press for that tick (the
release is the next tick's), a second press carries on to the tick after its release
(the simulation and the menus see a press as a control down that was up, so a tap takes
two ticks: down, then up), and the order of different controls is kept (down, then
forward + punch stays a motion).

The simulation never sees any of this: it gets one bitmask per tick, as ever.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Hashable

# Events waiting past this many (a device mashed faster than ticks can take it) are
# merged into the state at once, oldest first: the queue never falls further behind.
MAX_PENDING = 32


class ControlQueue:
    """One device's controls (keys, or a pad's buttons by name): pushed as they change,
    taken a tick at a time; `is_down` answers for the tick last taken."""

    def __init__(self) -> None:
        self._events: deque[tuple[Hashable, bool]] = deque()
        self._down: set[Hashable] = set()

    def push(self, control: Hashable, down: bool) -> None:
        self._events.append((control, down))

    def tick(self) -> None:
        """Take this tick's events (see the module docstring)."""
        while len(self._events) > MAX_PENDING:
            self._apply(*self._events.popleft())
        changed: set[Hashable] = set()
        while self._events:
            control, down = self._events[0]
            if (control in self._down) != down:
                if control in changed:
                    return  # its second change this tick: the next tick's
                changed.add(control)
                self._apply(control, down)
            self._events.popleft()

    def is_down(self, control: Hashable) -> bool:
        return control in self._down

    def clear(self) -> None:
        """Nothing held, nothing waiting (a pad pulled out)."""
        self._events.clear()
        self._down.clear()

    def _apply(self, control: Hashable, down: bool) -> None:
        if down:
            self._down.add(control)
        else:
            self._down.discard(control)
