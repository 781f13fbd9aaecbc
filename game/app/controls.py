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
import re
import stat
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import glfw

from game.files import atomic_write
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
    base = environ.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base) / "chibi-shock" / "controls.toml"


def default_text() -> str:
    lines = [
        "# Chibi Shock controls. Keys are glfw key names without KEY_ (W, LEFT, KP_1,",
        "# LEFT_SHIFT...); gamepad buttons: a, b, x, y, left_bumper, right_bumper, back,",
        "# start, guide. Each action takes a list; left/right are screen directions.",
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


# The controls file is a page of text; anything bigger is not one.
MAX_CONTROLS_BYTES = 64 << 10


def load_bindings(path: Path) -> tuple[Bindings, list[str]]:
    """The bindings in `path` and any warnings; writes the defaults if there is no file.

    Any problem gives the defaults and one warning naming the file, line and field; the
    file is then left exactly as it was.
    """
    if not path.exists():  # (a dangling symlink too: the file it names is written)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            atomic_write(path, default_text().encode("utf-8"))
        except OSError as exc:
            return default_bindings(), [f"{path}: cannot write the default controls: {exc}"]
        return default_bindings(), []
    try:
        if not stat.S_ISREG(path.stat().st_mode):
            # A FIFO could block forever, a device never end.
            return default_bindings(), [f"{path}: not a regular file; using the defaults"]
        with path.open("rb") as f:
            raw = f.read(MAX_CONTROLS_BYTES + 1)
    except OSError as exc:
        return default_bindings(), [f"{path}: cannot read ({exc.strerror}); using the defaults"]
    if len(raw) > MAX_CONTROLS_BYTES:
        return default_bindings(), [
            f"{path}: larger than {MAX_CONTROLS_BYTES >> 10} KiB, not a controls file; "
            "using the defaults"
        ]
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        bad_line = raw[: exc.start].count(b"\n") + 1
        return default_bindings(), [
            f"{path}: line {bad_line}: not UTF-8 text; using the default controls"
        ]
    try:
        data = tomllib.loads(text)
    except RecursionError:
        return default_bindings(), [f"{path}: nested too deep; using the default controls"]
    except tomllib.TOMLDecodeError as exc:
        message = str(exc)
        if "end of document" in message:
            # A file cut short: the trouble is on its last line.
            message += f" (line {max(1, len(text.splitlines()))})"
        return default_bindings(), [f"{path}: {message}; using the default controls"]
    try:
        return _parse(data, text), []
    except _BadField as bad:
        line = _line_of(text, bad.section, bad.key)
        where = f"line {line}: " if line else ""
        return default_bindings(), [
            f"{path}: {where}{bad.field}: {bad.message}; using the default controls"
        ]


class _BadField(Exception):
    def __init__(self, section: str, key: str, message: str) -> None:
        super().__init__(message)
        self.section, self.key, self.message = section, key, message
        self.field = f"{section}.{key}" if key else section


def _parse(data: dict[str, object], text: str) -> Bindings:
    defaults = default_bindings()
    keyboard = data.get("keyboard", {})
    if not isinstance(keyboard, dict):
        raise _BadField("keyboard", "", "expected a table")
    for name in keyboard:
        if name not in ("p1", "p2"):
            raise _BadField(f"keyboard.{name}", "", "unknown player (p1 or p2)")
    keys = []
    names = []
    for index, player in enumerate(("p1", "p2")):
        table = keyboard.get(player, {})
        section = f"keyboard.{player}"
        if not isinstance(table, dict):
            raise _BadField(section, "", "expected a table")
        codes = dict(defaults.keys[index])
        labels = dict(DEFAULT_KEYS[index])
        for action, value in table.items():
            if action not in ACTIONS:
                raise _BadField(section, action, f"unknown action (one of {', '.join(ACTIONS)})")
            values = _names(section, action, value)
            resolved = []
            for key in values:
                code = key_code(key)
                if code is None:
                    raise _BadField(section, action, f"unknown key {clip(key)!r}")
                resolved.append(code)
            codes[action] = tuple(resolved)
            labels[action] = tuple(v.upper() for v in values)
        keys.append(codes)
        names.append(labels)
    pad_table = data.get("gamepad", {})
    if not isinstance(pad_table, dict):
        raise _BadField("gamepad", "", "expected a table")
    pad = dict(defaults.pad)
    for action, value in pad_table.items():
        if action not in PAD_ACTIONS:
            raise _BadField("gamepad", action, f"unknown action (one of {', '.join(PAD_ACTIONS)})")
        buttons = []
        for button in _names("gamepad", action, value):
            if button.lower() not in PAD_BUTTONS:
                raise _BadField("gamepad", action, f"unknown button {clip(button)!r}")
            buttons.append(PAD_BUTTONS[button.lower()])
        pad[action] = tuple(buttons)
    for section in data:
        if section not in ("keyboard", "gamepad"):
            raise _BadField(section, "", "unknown section (keyboard.p1, keyboard.p2, gamepad)")
    return Bindings((keys[0], keys[1]), pad, (names[0], names[1]))


def _names(section: str, action: str, value: object) -> list[str]:
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise _BadField(section, action, 'expected a list of names, like ["W"]')
    return [str(v) for v in value]


def _line_of(text: str, section: str, key: str) -> int | None:
    """The line of `key` inside `[section]` (or of the section header), 1-based."""
    current = ""
    header = re.compile(r"^\s*\[([^\]]+)\]\s*(#.*)?$")
    for number, line in enumerate(text.splitlines(), start=1):
        m = header.match(line)
        if m:
            current = m.group(1).strip()
            if current == section and not key:
                return number
            continue
        if key and current == section and re.match(rf"^\s*{re.escape(key)}\s*=", line):
            return number
    return None
