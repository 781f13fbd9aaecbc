"""Control bindings: keyboard keys for two players and gamepad buttons, from a TOML file.

The file lives at `$XDG_CONFIG_HOME/chibi-shock/controls.toml` (or
`~/.config/chibi-shock/controls.toml`). The first run writes it with the defaults. A file
that cannot be used is never rewritten: the game warns, naming the line and the field,
and plays with the defaults.

Keys are named as glfw names them without the `KEY_` prefix (`W`, `LEFT`, `KP_4`,
`LEFT_SHIFT`, `SEMICOLON`...). Gamepad buttons use glfw's standard gamepad layout names:
`a`, `b`, `x`, `y`, `left_bumper`, `right_bumper`, `back`, `start`, `guide`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import glfw

from game.app import settings
from game.app.settings import BadField
from game.sim.tables import clip

ACTIONS = ("up", "down", "left", "right", "punch", "kick", "guard", "start")
PAD_ACTIONS = ("punch", "kick", "guard", "start")
PAD_BUTTONS = {
    "a": glfw.GAMEPAD_BUTTON_A,
    "b": glfw.GAMEPAD_BUTTON_B,
    "x": glfw.GAMEPAD_BUTTON_X,
    "y": glfw.GAMEPAD_BUTTON_Y,
    "left_bumper": glfw.GAMEPAD_BUTTON_LEFT_BUMPER,
    "right_bumper": glfw.GAMEPAD_BUTTON_RIGHT_BUMPER,
    "back": glfw.GAMEPAD_BUTTON_BACK,
    "start": glfw.GAMEPAD_BUTTON_START,
    "guide": glfw.GAMEPAD_BUTTON_GUIDE,
}

# Keys the window keeps for itself (README, Controls): they never reach a menu or a
# fighter, so no action may be bound to one. Alt+Enter (fullscreen too) is Enter with Alt:
# Enter alone stays a menu key.
WINDOW_KEYS = {
    "F11": "fullscreen",
    "M": "sound on / off",
    "F1": "the network panel",
}
WINDOW_KEY_CODES = {getattr(glfw, f"KEY_{name}"): what for name, what in WINDOW_KEYS.items()}

DEFAULT_KEYS: tuple[dict[str, tuple[str, ...]], dict[str, tuple[str, ...]]] = (
    {
        "up": ("W",),
        "down": ("S",),
        "left": ("A",),
        "right": ("D",),
        "punch": ("F",),
        "kick": ("G",),
        "guard": ("H",),
        "start": ("ESCAPE",),
    },
    {
        "up": ("UP",),
        "down": ("DOWN",),
        "left": ("LEFT",),
        "right": ("RIGHT",),
        "punch": ("KP_1", "J"),
        "kick": ("KP_2", "K"),
        "guard": ("KP_3", "L"),
        "start": ("BACKSPACE",),
    },
)
DEFAULT_PAD: dict[str, tuple[str, ...]] = {
    "punch": ("x",),
    "kick": ("a",),
    "guard": ("b", "right_bumper"),
    "start": ("start",),
}


@dataclass(frozen=True)
class Bindings:
    """Per player, action -> glfw key codes; for every pad, action -> button indices."""

    keys: tuple[dict[str, tuple[int, ...]], dict[str, tuple[int, ...]]]
    pad: dict[str, tuple[int, ...]]
    key_names: tuple[dict[str, tuple[str, ...]], dict[str, tuple[str, ...]]] = field(
        default=DEFAULT_KEYS
    )


def key_code(name: str) -> int | None:
    code = getattr(glfw, f"KEY_{name.upper()}", None)
    return code if isinstance(code, int) and code >= 0 else None


def default_bindings() -> Bindings:
    keys = tuple(
        {action: tuple(_code(k) for k in names) for action, names in player.items()}
        for player in DEFAULT_KEYS
    )
    pad = {action: tuple(PAD_BUTTONS[b] for b in names) for action, names in DEFAULT_PAD.items()}
    return Bindings((keys[0], keys[1]), pad)


def _code(name: str) -> int:
    code = key_code(name)
    assert code is not None, name
    return code


def controls_path(environ: dict[str, str] | os._Environ[str] = os.environ) -> Path:
    return settings.config_path("controls.toml", environ)


def default_text() -> str:
    lines = [
        "# Chibi Shock controls. Keys are glfw key names without KEY_ (W, LEFT, KP_1,",
        "# LEFT_SHIFT...); gamepad buttons: a, b, x, y, left_bumper, right_bumper, back,",
        "# start, guide. Each action takes a list; left/right are screen directions.",
        "# F11 (and Alt+Enter), M and F1 are the window's own keys (fullscreen, sound",
        "# on / off, the network panel): no action can have one.",
        "",
    ]
    for player, names in zip(("p1", "p2"), DEFAULT_KEYS, strict=True):
        lines.append(f"[keyboard.{player}]")
        lines += [f"{a} = {_toml_list(names[a])}" for a in ACTIONS]
        lines.append("")
    lines.append("[gamepad]")
    lines += [f"{a} = {_toml_list(DEFAULT_PAD[a])}" for a in PAD_ACTIONS]
    return "\n".join(lines) + "\n"


def _toml_list(names: tuple[str, ...]) -> str:
    return "[" + ", ".join(f'"{n}"' for n in names) + "]"


def load_bindings(path: Path) -> tuple[Bindings, list[str]]:
    """The bindings in `path` and any warnings; writes the defaults if there is no file.

    Any problem gives the defaults and one warning naming the file, line and field; the
    file is then left exactly as it was.
    """
    found = settings.read(path, default_text(), what="controls", noun="controls")
    if found.data is None:
        return default_bindings(), [found.warning] if found.warning else []
    try:
        return _parse(found.data, found.text), []
    except BadField as bad:
        return default_bindings(), [bad.warning(path, found.text, "controls")]


def _parse(data: dict[str, object], text: str) -> Bindings:
    defaults = default_bindings()
    keyboard = data.get("keyboard", {})
    if not isinstance(keyboard, dict):
        raise BadField("keyboard", "", "expected a table")
    for name in keyboard:
        if name not in ("p1", "p2"):
            raise BadField(f"keyboard.{name}", "", "unknown player (p1 or p2)")
    keys = []
    names = []
    for index, player in enumerate(("p1", "p2")):
        table = keyboard.get(player, {})
        section = f"keyboard.{player}"
        if not isinstance(table, dict):
            raise BadField(section, "", "expected a table")
        codes = dict(defaults.keys[index])
        labels = dict(DEFAULT_KEYS[index])
        for action, value in table.items():
            if action not in ACTIONS:
                raise BadField(section, action, f"unknown action (one of {', '.join(ACTIONS)})")
            values = _names(section, action, value)
            resolved = []
            for key in values:
                code = key_code(key)
                if code is None:
                    raise BadField(section, action, f"unknown key {clip(key)!r}")
                if code in WINDOW_KEY_CODES:
                    raise BadField(
                        section,
                        action,
                        f"{key.upper()} is the window's key for {WINDOW_KEY_CODES[code]} "
                        f"(keys kept by the window: {', '.join(WINDOW_KEYS)})",
                    )
                resolved.append(code)
            codes[action] = tuple(resolved)
            labels[action] = tuple(v.upper() for v in values)
        keys.append(codes)
        names.append(labels)
    pad_table = data.get("gamepad", {})
    if not isinstance(pad_table, dict):
        raise BadField("gamepad", "", "expected a table")
    pad = dict(defaults.pad)
    for action, value in pad_table.items():
        if action not in PAD_ACTIONS:
            raise BadField("gamepad", action, f"unknown action (one of {', '.join(PAD_ACTIONS)})")
        buttons = []
        for button in _names("gamepad", action, value):
            if button.lower() not in PAD_BUTTONS:
                raise BadField("gamepad", action, f"unknown button {clip(button)!r}")
            buttons.append(PAD_BUTTONS[button.lower()])
        pad[action] = tuple(buttons)
    for section in data:
        if section not in ("keyboard", "gamepad"):
            raise BadField(section, "", "unknown section (keyboard.p1, keyboard.p2, gamepad)")
    return Bindings((keys[0], keys[1]), pad, (names[0], names[1]))


def _names(section: str, action: str, value: object) -> list[str]:
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise BadField(section, action, 'expected a list of names, like ["W"]')
    return [str(v) for v in value]
