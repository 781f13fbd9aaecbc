"""The canonical byte encoding of game data: what checksums and digests are taken of.

A value is written with a one-byte type tag, so equal bytes mean equal values of equal
types and nothing else:

    N            None
    T / F        True / False
    I <int64>    an integer that fits in 64 signed bits (little-endian)
    J <n> <n bytes>  any other integer (two's complement, little-endian)
    D <float64>  a float's exact IEEE-754 bits (so -0.0 and 0.0 differ, NaN is its bits)
    S <n> <utf-8>    a string (n: 4 bytes, little-endian)
    E <value>    an Enum member, by its value (never its class name)
    L <n> items  a tuple or list
    M <n> (key, value)...   a dict, keys in sorted order
    R <n> (field name, value)...  a dataclass instance, fields in declaration order

Class names never appear: a record is its field names and values, so renaming or moving
a class changes no checksum, while changing any value, or a field's name, does.
"""

from __future__ import annotations

import dataclasses
import hashlib
import struct
from enum import Enum
from typing import Any

_INT64 = struct.Struct("<q")
_FLOAT64 = struct.Struct("<d")
_LENGTH = struct.Struct("<I")
_INT64_MIN, _INT64_MAX = -(1 << 63), (1 << 63) - 1


class EncodingError(TypeError):
    """A value of a type the canonical encoding does not know (a bug, not bad input)."""


def encode(value: object) -> bytes:
    out = bytearray()
    write(out, value)
    return bytes(out)


def digest(value: object, size: int = 8) -> str:
    """A hex BLAKE2b of the canonical encoding: equal values, equal digests, any machine."""
    return hashlib.blake2b(encode(value), digest_size=size).hexdigest()


def write(out: bytearray, value: object) -> None:
    """Append `value`'s canonical bytes to `out`."""
    # Ordered by how often game state holds them: floats and ints first.
    kind = type(value)
    if kind is float:
        out += b"D"
        out += _FLOAT64.pack(value)
    elif kind is int:
        _write_int(out, value)  # type: ignore[arg-type]
    elif kind is tuple or kind is list:
        items: Any = value
        out += b"L"
        out += _LENGTH.pack(len(items))
        for item in items:
            write(out, item)
    elif kind is bool:
        out += b"T" if value else b"F"
    elif value is None:
        out += b"N"
    elif kind is str:
        write_name(out, value)  # type: ignore[arg-type]
    elif isinstance(value, Enum):
        out += b"E"
        write(out, value.value)
    elif isinstance(value, dict):
        out += b"M"
        out += _LENGTH.pack(len(value))
        for key in sorted(value):
            write(out, key)
            write(out, value[key])
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        record = dataclasses.fields(value)
        out += b"R"
        out += _LENGTH.pack(len(record))
        for f in record:
            write_name(out, f.name)
            write(out, getattr(value, f.name))
    else:
        raise EncodingError(f"no canonical encoding for {kind.__name__} values")


def write_name(out: bytearray, text: str) -> None:
    data = text.encode("utf-8")
    out += b"S"
    out += _LENGTH.pack(len(data))
    out += data


def _write_int(out: bytearray, value: int) -> None:
    if _INT64_MIN <= value <= _INT64_MAX:
        out += b"I"
        out += _INT64.pack(value)
        return
    size = (value.bit_length() + 8) // 8
    out += b"J"
    out += _LENGTH.pack(size)
    out += value.to_bytes(size, "little", signed=True)
