"""Checked reading of TOML tables: every bad value names its file and field.

A designer who mistypes a field name or gives a string where a number belongs gets one
line, `assets/fighters/kiko.toml: moves.jab_punch.startup_frames: expected an integer
>= 0, got "5"`, never a traceback from deep inside the game.
"""

from __future__ import annotations

import math
import re
import stat
import tomllib
from pathlib import Path
from typing import Any


class AssetError(ValueError):
    """A fighter, move set or config file that cannot be used, with file and field."""


# Every asset file is far under this; a bigger one is refused before it is read whole.
MAX_TOML_BYTES = 1 << 20
# Every count a file gives (frames above all) is at most this unless its field says
# otherwise: five seconds of ticks, far more than any move, pose or stun needs.
MAX_COUNT = 300
# Every list or table of tables (moves, poses, keys, hitboxes) holds at most this many:
# loading, and the CPU's reach tables, stay quick whatever a file says.
MAX_ITEMS = 64
# Every number a file gives is finite and within +-this unless its field says otherwise.
MAX_MAGNITUDE = 100.0


def load_toml(path: Path) -> dict[str, Any]:
    """A TOML file's tables: a regular file (never a FIFO or a device, which could
    block or never end) of at most MAX_TOML_BYTES, UTF-8, nested no deeper than the
    parser can go; anything else one AssetError naming the file."""
    try:
        if not stat.S_ISREG(path.stat().st_mode):
            raise AssetError(f"{path}: not a regular file")
        with path.open("rb") as f:
            data = f.read(MAX_TOML_BYTES + 1)
    except FileNotFoundError:
        raise AssetError(f"{path}: file not found") from None
    except OSError as exc:
        raise AssetError(f"{path}: cannot read: {exc.strerror}") from None
    if len(data) > MAX_TOML_BYTES:
        raise AssetError(f"{path}: larger than {MAX_TOML_BYTES >> 10} KiB: not an asset file")
    try:
        return tomllib.loads(data.decode("utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise AssetError(f"{path}: not valid TOML: {clip(str(exc), 200)}") from None
    except UnicodeDecodeError:
        raise AssetError(f"{path}: not valid TOML (not UTF-8 text)") from None
    except RecursionError:
        raise AssetError(f"{path}: not valid TOML (nested too deep)") from None
    except ValueError:  # an integer past Python's digit limit (4,300)
        raise AssetError(f"{path}: not valid TOML (a number too long)") from None


class Table:
    """One TOML table being read, remembering where it is for error messages."""

    def __init__(self, source: Path, where: str, data: object) -> None:
        self.source = source
        self.where = where
        if not isinstance(data, dict):
            raise self._error("", f"expected a table, got {_show(data)}")
        self.data: dict[str, Any] = data
        self._read: set[str] = set()

    def field_name(self, key: str) -> str:
        return f"{self.where}.{key}" if self.where else key

    def _error(self, key: str, message: str) -> AssetError:
        field = self.field_name(key) if key else (self.where or "(top level)")
        return AssetError(f"{self.source}: {clip(field, FIELD_CHARS)}: {message}")

    def error(self, key: str, message: str) -> AssetError:
        return self._error(key, message)

    def has(self, key: str) -> bool:
        return key in self.data

    def _get(self, key: str, default: object) -> object:
        self._read.add(key)
        if key in self.data:
            return self.data[key]
        if default is _REQUIRED:
            raise self._error(key, "missing")
        return default

    def integer(
        self, key: str, *, minimum: int = 0, maximum: int = MAX_COUNT, default: object = None
    ) -> int:
        value = self._get(key, _REQUIRED if default is None else default)
        if isinstance(value, bool) or not isinstance(value, int) or not minimum <= value <= maximum:
            raise self._error(
                key, f"expected an integer from {minimum} to {maximum}, got {_show(value)}"
            )
        return value

    def number(
        self,
        key: str,
        *,
        minimum: float | None = None,
        maximum: float | None = None,
        positive: bool = False,
        default: object = None,
    ) -> float:
        value = self._get(key, _REQUIRED if default is None else default)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self._error(key, f"expected a number, got {_show(value)}")
        number = float(value)
        if not math.isfinite(number):
            raise self._error(key, f"expected a finite number, got {_show(value)}")
        if positive and number <= 0.0:
            raise self._error(key, f"expected a number > 0, got {_show(value)}")
        low = -MAX_MAGNITUDE if minimum is None else minimum
        high = MAX_MAGNITUDE if maximum is None else maximum
        if number < low:
            raise self._error(key, f"expected a number >= {low:g}, got {_show(value)}")
        if number > high:
            raise self._error(key, f"expected a number <= {high:g}, got {_show(value)}")
        return number

    def name(self, key: str, *, default: object = None) -> str:
        """A name that becomes a file name (a move set, a pose library, a model): letters,
        digits, `_`, `-` and `.`, never a path, so a file cannot reach outside its folder."""
        value = self.string(key, default=default)
        if not _NAME.fullmatch(value) or value.startswith("."):
            raise self._error(
                key, f"expected a plain file name (letters, digits, _ - .), got {_show(value)}"
            )
        return value

    def string(self, key: str, *, choices: tuple[str, ...] = (), default: object = None) -> str:
        value = self._get(key, _REQUIRED if default is None else default)
        if not isinstance(value, str) or not value:
            raise self._error(key, f"expected a non-empty string, got {_show(value)}")
        if choices and value not in choices:
            raise self._error(key, f"expected one of {', '.join(choices)}, got {_show(value)}")
        return value

    def boolean(self, key: str, *, default: object = None) -> bool:
        value = self._get(key, _REQUIRED if default is None else default)
        if not isinstance(value, bool):
            raise self._error(key, f"expected true or false, got {_show(value)}")
        return value

    def vec3(
        self, key: str, *, default: object = None, limit: float = MAX_MAGNITUDE
    ) -> tuple[float, float, float]:
        """Three finite numbers, each within +-`limit`."""
        value = self._get(key, _REQUIRED if default is None else default)
        if (
            not isinstance(value, list)
            or len(value) != 3
            or any(isinstance(v, bool) or not isinstance(v, int | float) for v in value)
            or not all(-limit <= float(v) <= limit for v in value)  # (False for NaN)
        ):
            raise self._error(
                key, f"expected [x, y, z] finite numbers within +-{limit:g}, got {_show(value)}"
            )
        x, y, z = (float(v) for v in value)
        return (x, y, z)

    def vec2(self, key: str) -> tuple[float, float]:
        value = self._get(key, _REQUIRED)
        if (
            not isinstance(value, list)
            or len(value) != 2
            or any(isinstance(v, bool) or not isinstance(v, int | float) for v in value)
            or not all(-MAX_MAGNITUDE <= float(v) <= MAX_MAGNITUDE for v in value)
        ):
            raise self._error(key, f"expected [x, z] finite numbers, got {_show(value)}")
        return (float(value[0]), float(value[1]))

    def int_pair(self, key: str) -> tuple[int, int]:
        value = self._get(key, _REQUIRED)
        if (
            not isinstance(value, list)
            or len(value) != 2
            or any(isinstance(v, bool) or not isinstance(v, int) for v in value)
            or not all(0 <= v <= MAX_COUNT for v in value)
        ):
            raise self._error(
                key, f"expected [first, last] integers from 0 to {MAX_COUNT}, got {_show(value)}"
            )
        return (value[0], value[1])

    def table(self, key: str, *, required: bool = True) -> Table:
        value = self._get(key, _REQUIRED if required else {})
        if not isinstance(value, dict):
            raise self._error(key, f"expected a table, got {_show(value)}")
        return Table(self.source, self.field_name(key), value)

    def table_list(self, key: str, *, maximum: int = MAX_ITEMS) -> list[Table]:
        value = self._get(key, _REQUIRED)
        if not isinstance(value, list) or not value or len(value) > maximum:
            raise self._error(key, f"expected a list of 1 to {maximum} tables, got {_show(value)}")
        return [Table(self.source, f"{self.field_name(key)}[{i}]", v) for i, v in enumerate(value)]

    def subtables(self, *, maximum: int = MAX_ITEMS) -> list[tuple[str, Table]]:
        """Every key of this table as a sub-table, in file order; at most `maximum`."""
        if len(self.data) > maximum:
            raise self._error("", f"more than {maximum} entries ({len(self.data)})")
        return [(key, self.table(key)) for key in list(self.data)]

    def finish(self) -> None:
        """Reject keys nobody read: a typo must not silently fall back to a default."""
        for key in self.data:
            if key not in self._read:
                raise self._error(key, "unknown field")


_NAME = re.compile(r"[A-Za-z0-9_.-]{1,64}")


class _Required:
    pass


_REQUIRED = _Required()


def _show(value: object) -> str:
    if isinstance(value, str):
        return f'"{clip(value)}"'
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return "a list" if len(value) > 6 else clip(repr(value))
    return clip(repr(value))


CLIP_CHARS = 60
# A field's dotted name is a file's own key: clipped only past this.
FIELD_CHARS = 160


# An error or warning line longer than this is cut in the middle (file names, flags and
# reasons stay readable; the user input in it is clipped where it is quoted).
LINE_CHARS = 400


def one_line(message: str, limit: int = LINE_CHARS) -> str:
    """A message made one terminal line, as every error and warning the player sees is:
    line breaks and other white space runs become one space, any other control character
    (an escape sequence) is escaped, and past `limit` characters the middle is cut."""
    line = " ".join(message.split())
    if not line.isprintable():
        line = "".join(c if c.isprintable() else repr(c)[1:-1] for c in line)
    if len(line) > limit:
        half = limit // 2 - 10
        line = f"{line[:half]} ... {line[-half:]}"
    return line


def clip(text: str, limit: int = CLIP_CHARS) -> str:
    """User input made fit for an error line: control characters escaped (a newline in a
    value never breaks the line) and at most `limit` characters of it, the cut said (a
    1 MB fighter name makes a readable line, not a 1 MB one)."""
    if not text.isprintable():
        text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)
    if len(text) <= limit:
        return text
    return f"{text[: limit - 20]}...({len(text)} characters)"
