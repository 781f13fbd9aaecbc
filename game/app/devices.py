"""Input devices: a keyboard half or a gamepad, read once per tick into a `Pad` snapshot.

Readers take the raw query as a function (`is_key_down(code)`, `gamepad_state(jid)`), so
the same code runs on glfw in the game and on scripted fakes in the tests. `to_buttons`
turns screen directions into the simulation's facing-relative bitmask: the camera always
shows player 1 on the left, so for player 1 right is forward and for player 2 left is.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields
from typing import Protocol

import glfw

from game.sim import inputs

STICK_DEADZONE = 0.5


@dataclass(frozen=True, slots=True)
class Pad:
    """One device's controls this tick, in screen directions."""

    up: bool = False
    down: bool = False
    left: bool = False
    right: bool = False
    punch: bool = False
    kick: bool = False
    guard: bool = False
    start: bool = False
    # Menus only (Enter or Space on the keyboard): confirms as punch does, never fights.
    confirm: bool = False

    def any(self) -> bool:
        return any(getattr(self, name) for name in PAD_CONTROLS)


# Keys that confirm in menus besides punch, read with player 1's half of the keyboard.
MENU_CONFIRM_KEYS = (glfw.KEY_ENTER, glfw.KEY_KP_ENTER, glfw.KEY_SPACE)
PAD_CONTROLS = tuple(f.name for f in fields(Pad))
NEUTRAL_PAD = Pad()


class GamepadState(Protocol):
    buttons: Sequence[int]
    axes: Sequence[float]


class KeyboardHalf:
    """One player's keys on the shared keyboard."""

    def __init__(
        self,
        name: str,
        is_down: Callable[[int], bool],
        keys: dict[str, tuple[int, ...]],
        confirm_keys: tuple[int, ...] = (),
    ) -> None:
        self.name = name
        self._is_down = is_down
        self._keys = keys
        self._confirm_keys = confirm_keys

    def read(self) -> Pad:
        def held(action: str) -> bool:
            return any(self._is_down(code) for code in self._keys.get(action, ()))

        return Pad(
            held("up"),
            held("down"),
            held("left"),
            held("right"),
            held("punch"),
            held("kick"),
            held("guard"),
            held("start"),
            any(self._is_down(code) for code in self._confirm_keys),
        )


class Gamepad:
    """A joystick glfw maps as a gamepad (its SDL GameControllerDB mappings)."""

    def __init__(
        self,
        jid: int,
        name: str,
        state: Callable[[int], GamepadState | None],
        buttons: dict[str, tuple[int, ...]],
    ) -> None:
        self.jid = jid
        self.name = name
        self._state = state
        self._buttons = buttons

    def read(self) -> Pad | None:
        state = self._state(self.jid)
        if state is None:
            return None
        b = state.buttons
        axes = state.axes

        def pressed(index: int) -> bool:
            return index < len(b) and bool(b[index])

        def any_of(action: str) -> bool:
            return any(pressed(i) for i in self._buttons.get(action, ()))

        x = axes[glfw.GAMEPAD_AXIS_LEFT_X] if len(axes) > glfw.GAMEPAD_AXIS_LEFT_X else 0.0
        y = axes[glfw.GAMEPAD_AXIS_LEFT_Y] if len(axes) > glfw.GAMEPAD_AXIS_LEFT_Y else 0.0
        return Pad(
            up=pressed(glfw.GAMEPAD_BUTTON_DPAD_UP) or y < -STICK_DEADZONE,
            down=pressed(glfw.GAMEPAD_BUTTON_DPAD_DOWN) or y > STICK_DEADZONE,
            left=pressed(glfw.GAMEPAD_BUTTON_DPAD_LEFT) or x < -STICK_DEADZONE,
            right=pressed(glfw.GAMEPAD_BUTTON_DPAD_RIGHT) or x > STICK_DEADZONE,
            punch=any_of("punch"),
            kick=any_of("kick"),
            guard=any_of("guard"),
            start=any_of("start"),
        )


def to_buttons(pad: Pad, player: int) -> int:
    """Screen directions to the simulation's bitmask (forward = towards the opponent)."""
    forward, back = (pad.right, pad.left) if player == 0 else (pad.left, pad.right)
    bits = 0
    if pad.up:
        bits |= inputs.UP
    if pad.down:
        bits |= inputs.DOWN
    if forward and not back:
        bits |= inputs.FORWARD
    if back and not forward:
        bits |= inputs.BACK
    if pad.punch:
        bits |= inputs.PUNCH
    if pad.kick:
        bits |= inputs.KICK
    if pad.guard:
        bits |= inputs.GUARD
    if pad.start:
        bits |= inputs.START
    return bits


@dataclass(frozen=True, slots=True)
class MenuPress:
    """What a device newly pressed this tick, for menus (edges, not holds)."""

    up: bool = False
    down: bool = False
    left: bool = False
    right: bool = False
    confirm: bool = False
    back: bool = False
    start: bool = False

    def any(self) -> bool:
        return any(getattr(self, name) for name in MENU_CONTROLS)


MENU_CONTROLS = tuple(f.name for f in fields(MenuPress))
NO_PRESS = MenuPress()


def menu_press(now: Pad, before: Pad) -> MenuPress:
    """Punch (or Enter / Space) confirms, kick goes back, start is start (pause, join)."""

    def edge(a: bool, b: bool) -> bool:
        return a and not b

    return MenuPress(
        up=edge(now.up, before.up),
        down=edge(now.down, before.down),
        left=edge(now.left, before.left),
        right=edge(now.right, before.right),
        confirm=edge(now.punch or now.confirm, before.punch or before.confirm),
        back=edge(now.kick, before.kick),
        start=edge(now.start, before.start),
    )


def newly_pressed(now: Pad, before: Pad) -> bool:
    """Did any control go down this tick (guard included)?"""
    return any(getattr(now, name) and not getattr(before, name) for name in PAD_CONTROLS)
