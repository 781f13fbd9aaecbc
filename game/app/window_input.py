"""Everything the window's devices do between frames, handed to the flow a tick at a time.

Keys arrive as glfw key callbacks: each goes into the queue of the keyboard half that
binds it (`press_queue.ControlQueue`), so two taps inside one slow frame are two presses
on two ticks, and one player mashing never holds the other's keys back. Gamepads are
polled (glfw has no gamepad callbacks): every poll, once a frame and before every tick,
queues the changes it sees, so a press one poll saw and the next found let go still
reaches a tick.

The window's own keys (F11 and Alt+Enter: fullscreen; M: sound on / off; F1: the
network panel; `controls.WINDOW_KEYS`) are answered here and go no further: not into a
keyboard half, not into the address field, not as the "any key" that ends the attract
mode. Their releases are dropped too.

It reads no glfw state itself (the gamepad query is passed in), so tests drive it with
scripted key events and pads exactly as the window does with real ones.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import fields

import glfw

from game.app.controls import Bindings
from game.app.devices import MENU_CONFIRM_KEYS, Gamepad, GamepadState, KeyboardHalf, Pad
from game.app.flow import Flow
from game.app.press_queue import ControlQueue

GAMEPAD_SLOTS = 16  # glfw.JOYSTICK_1 .. JOYSTICK_16; device index = 2 + jid
# Keys the flow hears by name (the JOIN address field, F1's network panel).
NAMED_KEYS = {
    glfw.KEY_BACKSPACE: "backspace",
    glfw.KEY_ENTER: "enter",
    glfw.KEY_KP_ENTER: "enter",
    glfw.KEY_ESCAPE: "escape",
    glfw.KEY_F1: "f1",
}
# What the flow hears by name from the typed list (`Flow.key_named`): those keys, and M's
# mute (which the flow ignores while an address is typed: there M is a letter).
MUTE = "mute"
NAMED_ITEMS = frozenset({*NAMED_KEYS.values(), MUTE})
PAD_FIELDS = tuple(f.name for f in fields(Pad))


def window_command(key: int, mods: int) -> str | None:
    """What the window itself does with a key pressed: "fullscreen", "mute", "panel"
    (F1, the flow's network panel), or None: the key is the game's. These are the keys
    of `controls.WINDOW_KEYS`, which no binding may take."""
    if key == glfw.KEY_F11 or (key == glfw.KEY_ENTER and mods & glfw.MOD_ALT):
        return "fullscreen"
    if key == glfw.KEY_M:
        return "mute"
    if key == glfw.KEY_F1:
        return "panel"
    return None


class PolledPad:
    """A gamepad read at every poll, its changes queued for the ticks."""

    def __init__(self, device: Gamepad) -> None:
        self.device = device
        self._queue = ControlQueue()
        self._seen: Pad | None = None  # what the last poll read (None: absent)

    def poll(self) -> None:
        pad = self.device.read()
        if pad is None:
            self._queue.clear()
        else:
            before = self._seen or Pad()
            for name in PAD_FIELDS:
                down = getattr(pad, name)
                if down != getattr(before, name):
                    self._queue.push(name, down)
        self._seen = pad

    def read(self) -> Pad | None:
        """This tick's controls (None while the pad is unplugged)."""
        if self._seen is None:
            return None
        self._queue.tick()
        return Pad(**{name: self._queue.is_down(name) for name in PAD_FIELDS})


class WindowInput:
    """The two keyboard halves and every gamepad slot, fed by the window's callbacks and
    polls, read once per tick."""

    def __init__(
        self,
        bindings: Bindings,
        gamepad_state: Callable[[int], GamepadState | None],
        slots: int = GAMEPAD_SLOTS,
    ) -> None:
        keys = bindings.keys
        self._queues = (ControlQueue(), ControlQueue())
        self._codes = (
            {c for codes in keys[0].values() for c in codes} | set(MENU_CONFIRM_KEYS),
            {c for codes in keys[1].values() for c in codes},
        )
        self.keyboard = [
            KeyboardHalf(
                "keyboard (player 1 keys)", self._queues[0].is_down, keys[0], MENU_CONFIRM_KEYS
            ),
            KeyboardHalf("keyboard (player 2 keys)", self._queues[1].is_down, keys[1]),
        ]
        self.gamepads = [
            PolledPad(Gamepad(jid, f"gamepad {jid + 1}", gamepad_state, bindings.pad))
            for jid in range(slots)
        ]
        # Characters and named keys typed since the last tick (the address field).
        self.typed: list[str] = []
        # Some key other than the window's went down since the last tick (bound or not).
        self.any_key = False
        self._kept: set[int] = set()  # window keys held down: their releases go nowhere

    def key(self, key: int, action: int, mods: int) -> str | None:
        """The key callback. Returns the window's command for a window key (see
        `window_command`), which then reaches nothing else."""
        if action == glfw.REPEAT:
            if key == glfw.KEY_BACKSPACE:
                self.typed.append("backspace")  # held: it rubs out, as in any text field
            return None
        if action == glfw.RELEASE:
            if key in self._kept:
                self._kept.discard(key)
                return None
            self._push(key, False)
            return None
        command = window_command(key, mods)
        if command is not None:
            self._kept.add(key)
            if command == "panel":
                self.typed.append(NAMED_KEYS[key])
            elif command == "mute":
                self.typed.append(MUTE)  # the flow's: it says SOUND OFF / ON
            return command
        self.any_key = True
        named = NAMED_KEYS.get(key)
        if named is not None:
            self.typed.append(named)
        self._push(key, True)
        return None

    def char(self, codepoint: int) -> None:
        """The char callback: text for the address field."""
        self.typed.append(chr(codepoint))

    def poll(self) -> None:
        """Read every gamepad (after glfw.poll_events, every frame and before every tick)."""
        for pad in self.gamepads:
            pad.poll()

    def read_pads(self) -> list[Pad | None]:
        """This tick's controls: device 0 and 1, the two keyboard halves; 2 + n, gamepad
        n (None if absent)."""
        for queue in self._queues:
            queue.tick()
        pads: list[Pad | None] = [k.read() for k in self.keyboard]
        pads.extend(p.read() for p in self.gamepads)
        return pads

    def take_typed(self) -> list[str]:
        typed, self.typed = self.typed, []
        return typed

    def hand_typing(self, flow: Flow) -> None:
        """What was typed since the last tick, to the flow: named keys by name, the rest
        as text (the JOIN address)."""
        for item in self.take_typed():
            if item in NAMED_ITEMS:
                flow.key_named(item)
            else:
                flow.type_text(item)

    def take_any_key(self) -> bool:
        any_key, self.any_key = self.any_key, False
        return any_key

    def _push(self, key: int, down: bool) -> None:
        for codes, queue in zip(self._codes, self._queues, strict=True):
            if key in codes:
                queue.push(key, down)
