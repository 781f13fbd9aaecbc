"""The rollback protocol's messages, packed with `struct`: small, fixed layouts, checked
field by field on the way in.

Every datagram starts with a header: the magic b"CS", the protocol version and the
message type. `decode` accepts exactly the layouts below and raises `ProtocolError` for
anything else (too short, too long, a foreign or future packet, a count out of range,
buttons outside the 8 the game has), so whatever a packet holds, the worst it can do is
be counted and dropped.

- `Inputs`: this side's inputs from `first_tick` on (1 to `MAX_INPUTS`: every one the
  peer has not acknowledged, so a lost packet is covered by the next, not resent), and
  `ack`, the last tick of the peer's inputs received in order (-1: none yet).
- `Quality`: how far ahead this side runs (frames, averaged) and a timestamp to echo;
  `QualityReply` echoes it, for the round-trip time.
- `Checksum`: the state checksum of a *confirmed* tick, for desync detection.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

from game.sim.inputs import ALL_BUTTONS

MAGIC = b"CS"
VERSION = 1
MAX_INPUTS = 64  # GGPO's redundancy: up to 64 unacknowledged ticks a packet
MAX_TICK = (1 << 31) - 1

_HEADER = struct.Struct("<2sBB")
_INPUTS = struct.Struct("<IiB")  # first tick, ack, count; then count bytes of buttons
_QUALITY = struct.Struct("<bI")  # frame advantage, timestamp (ms)
_QUALITY_REPLY = struct.Struct("<I")
_CHECKSUM = struct.Struct("<IQ")

INPUTS, QUALITY, QUALITY_REPLY, CHECKSUM = 1, 2, 3, 4


class ProtocolError(ValueError):
    """A datagram that is not one of ours, or not a well-formed one."""


@dataclass(frozen=True)
class Inputs:
    first_tick: int
    buttons: tuple[int, ...]
    ack: int


@dataclass(frozen=True)
class Quality:
    frame_advantage: int
    timestamp_ms: int


@dataclass(frozen=True)
class QualityReply:
    timestamp_ms: int


@dataclass(frozen=True)
class Checksum:
    tick: int
    value: int


Message = Inputs | Quality | QualityReply | Checksum


def encode(message: Message) -> bytes:
    if isinstance(message, Inputs):
        count = len(message.buttons)
        if not 1 <= count <= MAX_INPUTS:
            raise ValueError(f"{count} inputs in one packet (1 to {MAX_INPUTS})")
        body = _INPUTS.pack(message.first_tick, message.ack, count) + bytes(message.buttons)
        return _HEADER.pack(MAGIC, VERSION, INPUTS) + body
    if isinstance(message, Quality):
        body = _QUALITY.pack(message.frame_advantage, message.timestamp_ms & 0xFFFFFFFF)
        return _HEADER.pack(MAGIC, VERSION, QUALITY) + body
    if isinstance(message, QualityReply):
        body = _QUALITY_REPLY.pack(message.timestamp_ms & 0xFFFFFFFF)
        return _HEADER.pack(MAGIC, VERSION, QUALITY_REPLY) + body
    return _HEADER.pack(MAGIC, VERSION, CHECKSUM) + _CHECKSUM.pack(message.tick, message.value)


def decode(data: bytes) -> Message:
    if len(data) < _HEADER.size:
        raise ProtocolError(f"{len(data)} bytes: shorter than a header")
    magic, version, kind = _HEADER.unpack_from(data)
    if magic != MAGIC:
        raise ProtocolError("not a Chibi Shock packet")
    if version != VERSION:
        raise ProtocolError(f"protocol version {version}, this game speaks {VERSION}")
    body = data[_HEADER.size :]
    if kind == INPUTS:
        if len(body) < _INPUTS.size:
            raise ProtocolError("inputs: truncated header")
        first, ack, count = _INPUTS.unpack_from(body)
        buttons = body[_INPUTS.size :]
        if not 1 <= count <= MAX_INPUTS or len(buttons) != count:
            raise ProtocolError(f"inputs: {len(buttons)} bytes for a count of {count}")
        if first > MAX_TICK or not -1 <= ack <= MAX_TICK or first + count > MAX_TICK:
            raise ProtocolError("inputs: tick out of range")
        if any(b & ~ALL_BUTTONS for b in buttons):
            raise ProtocolError("inputs: unknown buttons")
        return Inputs(first, tuple(buttons), ack)
    if kind == QUALITY:
        _exact(body, _QUALITY, "quality")
        advantage, stamp = _QUALITY.unpack(body)
        return Quality(advantage, stamp)
    if kind == QUALITY_REPLY:
        _exact(body, _QUALITY_REPLY, "quality reply")
        return QualityReply(_QUALITY_REPLY.unpack(body)[0])
    if kind == CHECKSUM:
        _exact(body, _CHECKSUM, "checksum")
        tick, value = _CHECKSUM.unpack(body)
        if tick > MAX_TICK:
            raise ProtocolError("checksum: tick out of range")
        return Checksum(tick, value)
    raise ProtocolError(f"unknown message type {kind}")


def _exact(body: bytes, layout: struct.Struct, name: str) -> None:
    if len(body) != layout.size:
        raise ProtocolError(f"{name}: {len(body)} bytes, expected {layout.size}")
