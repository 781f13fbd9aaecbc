"""Checked reading of TOML tables: every bad value names its file and field.

A designer who mistypes a field name or gives a string where a number belongs gets one
line, `assets/fighters/kiko.toml: moves.jab_punch.startup_frames: expected an integer
>= 0, got "5"`, never a traceback from deep inside the game.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any


class AssetError(ValueError):
    """A fighter, move set or config file that cannot be used, with file and field."""


def load_toml(path: Path) -> dict[str, Any]:
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise AssetError(f"{path}: file not found") from None
    except tomllib.TOMLDecodeError as exc:
        raise AssetError(f"{path}: not valid TOML: {exc}") from None
    except UnicodeDecodeError:
        raise AssetError(f"{path}: not valid TOML (not UTF-8 text)") from None
    except OSError as exc:
        raise AssetError(f"{path}: cannot read: {exc.strerror}") from None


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
        return AssetError(f"{self.source}: {field}: {message}")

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

    def integer(self, key: str, *, minimum: int = 0, default: object = None) -> int:
        value = self._get(key, _REQUIRED if default is None else default)
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            raise self._error(key, f"expected an integer >= {minimum}, got {_show(value)}")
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
        if minimum is not None and number < minimum:
            raise self._error(key, f"expected a number >= {minimum}, got {_show(value)}")
        if maximum is not None and number > maximum:
            raise self._error(key, f"expected a number <= {maximum}, got {_show(value)}")
        return number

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

    def vec3(self, key: str, *, default: object = None) -> tuple[float, float, float]:
        value = self._get(key, _REQUIRED if default is None else default)
        if (
            not isinstance(value, list)
            or len(value) != 3
            or any(isinstance(v, bool) or not isinstance(v, int | float) for v in value)
        ):
            raise self._error(key, f"expected [x, y, z] numbers, got {_show(value)}")
        x, y, z = (float(v) for v in value)
        return (x, y, z)

    def vec2(self, key: str) -> tuple[float, float]:
        value = self._get(key, _REQUIRED)
        if (
            not isinstance(value, list)
            or len(value) != 2
            or any(isinstance(v, bool) or not isinstance(v, int | float) for v in value)
            or not all(math.isfinite(float(v)) for v in value)
        ):
            raise self._error(key, f"expected [x, z] numbers, got {_show(value)}")
        return (float(value[0]), float(value[1]))

    def int_pair(self, key: str) -> tuple[int, int]:
        value = self._get(key, _REQUIRED)
        if (
            not isinstance(value, list)
            or len(value) != 2
            or any(isinstance(v, bool) or not isinstance(v, int) for v in value)
        ):
            raise self._error(key, f"expected [first, last] integers, got {_show(value)}")
        return (value[0], value[1])

    def table(self, key: str, *, required: bool = True) -> Table:
        value = self._get(key, _REQUIRED if required else {})
        if not isinstance(value, dict):
            raise self._error(key, f"expected a table, got {_show(value)}")
        return Table(self.source, self.field_name(key), value)

    def table_list(self, key: str) -> list[Table]:
        value = self._get(key, _REQUIRED)
        if not isinstance(value, list) or not value:
            raise self._error(key, f"expected a non-empty list of tables, got {_show(value)}")
        return [Table(self.source, f"{self.field_name(key)}[{i}]", v) for i, v in enumerate(value)]

    def subtables(self) -> list[tuple[str, Table]]:
        """Every key of this table as a sub-table, in file order."""
        return [(key, self.table(key)) for key in list(self.data)]

    def finish(self) -> None:
        """Reject keys nobody read: a typo must not silently fall back to a default."""
        for key in self.data:
            if key not in self._read:
                raise self._error(key, "unknown field")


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


def clip(text: str, limit: int = CLIP_CHARS) -> str:
    """User input shortened for an error line: at most `limit` characters of it, the
    cut said (a 1 MB fighter name makes a readable line, not a 1 MB one)."""
    if len(text) <= limit:
        return text
    return f"{text[: limit - 20]}...({len(text)} characters)"
