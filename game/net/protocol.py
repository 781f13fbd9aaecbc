"""The rollback protocol's messages, packed with `struct`: small, fixed layouts, checked
field by field on the way in.

Every datagram starts with a header: the magic b"CS", the protocol version, the
message type and the session token (a random number the host draws for the match: a
packet of another match, an earlier one on the same ports, is not this one's), and ends
with a CRC-32 of everything before it (a packet damaged on the way is dropped, not
believed). `decode` accepts exactly the layouts below and raises `ProtocolError` for
anything else (too short, too long, a foreign or future packet, a bad CRC, a count out
of range, buttons outside the 8 the game has), so whatever a packet holds, the worst it
can do is be counted and dropped.

- `Inputs`: this side's inputs from `first_tick` on (1 to `MAX_INPUTS`: every one the
  peer has not acknowledged, so a lost packet is covered by the next, not resent), and
  `ack`, the last tick of the peer's inputs received in order (-1: none yet).
- `Quality`: how far ahead this side runs (frames), a timestamp to echo and its number;
  `QualityReply` echoes it, for the round-trip time.
- `Checksum`: the state checksum of a *confirmed* tick, for desync detection.
- `Sync`: the handshake's request, a fresh random nonce each time, and what the two sides
  must agree on before a match (the game version, the digests of the fighter data and
  of the state encoding) and what each side brings to it (its fighter, who plays it;
  the host also the match's seed and rules, which win), and the host's cookie once it
  has one (zeros before). `SyncReply` echoes the nonce.
- `Cookie`: a host's answer to a `Sync` or a `Watch` from an address that has not shown
  yet that it receives there (DTLS's HelloVerifyRequest): the request's nonce and a
  cookie of that address, smaller than the request; only a request that echoes it
  takes a slot (`game.net.cookie`).
- `Watch`: a spectator asks the host to watch (with its version, digests and cookie);
  `WatchSetup` answers with the match (seed, rules, fighters, who plays them), then
  `Confirmed` carries confirmed input pairs only (a spectator never predicts), up to 64
  ticks from the spectator's last `WatchAck`, so loss is covered as for the players.
- `Desynced`: the checksums of a tick differ (this side's, and the one it received): the
  other side stops with DESYNC too, whichever direction was wrong.
- `Bye`: this side is leaving (the match ends for the other at once, not after 5 s),
  or refuses the match, and why (`LEAVING` ... `TOO_SLOW`).

A packet with our magic but another protocol version raises `ForeignVersion` (with its
message type), so the handshake can say "the other side runs a different version"
rather than time out. What every version keeps, so that this can be told: the header's
magic, version and type bytes, and the CRC-32 trailer, checked first (a packet damaged
on the way is dropped, whatever its version byte says).
"""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass

from game.sim.inputs import ALL_BUTTONS
from game.sim.state import CONFIG_RANGES, MatchConfig

MAGIC = b"CS"
VERSION = 2  # 2: the host's cookie (Sync, Watch, Cookie), Desynced, more refusals
MAX_INPUTS = 64  # GGPO's redundancy: up to 64 unacknowledged ticks a packet
MAX_TICK = (1 << 31) - 1
MAX_DELAY = 4  # input delay, ticks

_HEADER = struct.Struct("<2sBBI")  # magic, version, type, session token
_CRC = struct.Struct("<I")
_INPUTS = struct.Struct("<IiB")  # first tick, ack, count; then count bytes of buttons
_QUALITY = struct.Struct("<bII")  # frame advantage, timestamp (ms), report number
_QUALITY_REPLY = struct.Struct("<I")
_CHECKSUM = struct.Struct("<IQ")
# nonce, role, input delay, seed, round seconds, rounds to win, kids, ring half size, the
# tick limit (0: none), the fighter data digest, the state encoding digest, the host's
# cookie (zeros: none yet); then three short strings (version, fighter, label), each a
# length byte and that many printable ASCII bytes.
_SYNC = struct.Struct("<IBBQHBBdI8s8s8s")
_SYNC_REPLY = struct.Struct("<I")
MAX_TEXT = 32
HOST, GUEST = 0, 1

INPUTS, QUALITY, QUALITY_REPLY, CHECKSUM, SYNC, SYNC_REPLY, BYE = 1, 2, 3, 4, 5, 6, 7
WATCH, WATCH_SETUP, CONFIRMED, WATCH_ACK, COOKIE, DESYNCED = 8, 9, 10, 11, 12, 13
# nonce, data digest, encoding digest, the host's cookie (zeros: none yet); then the version
_WATCH = struct.Struct("<I8s8s8s")
_COOKIE = struct.Struct("<I8s")  # the request's nonce, the cookie
_DESYNCED = struct.Struct("<IQQ")  # tick, this side's checksum, the one it received
COOKIE_BYTES = 8
NO_COOKIE = bytes(COOKIE_BYTES)
# nonce, seed, round seconds, rounds to win, kids, ring half size, tick limit, the match's
# session token; then four texts: the fighters and who plays them.
_WATCH_SETUP = struct.Struct("<IQHBBdII")
_CONFIRMED = struct.Struct("<IB")  # first tick, count; then count pairs of button bytes
_WATCH_ACK = struct.Struct("<i")


class ProtocolError(ValueError):
    """A datagram that is not one of ours, or not a well-formed one."""


class ForeignVersion(ProtocolError):
    """One of our packets, from a game that speaks another protocol version."""

    def __init__(self, version: int, kind: int) -> None:
        super().__init__(f"protocol version {version}, this game speaks {VERSION}")
        self.version = version
        self.kind = kind  # its message type (a guest's Sync, a spectator's Watch...)


@dataclass(frozen=True)
class Inputs:
    first_tick: int
    buttons: tuple[int, ...]
    ack: int


@dataclass(frozen=True)
class Quality:
    frame_advantage: int
    timestamp_ms: int
    number: int = 0  # reports are numbered: a gap is a lost packet (the loss figure)


@dataclass(frozen=True)
class QualityReply:
    timestamp_ms: int


@dataclass(frozen=True)
class Checksum:
    tick: int
    value: int


@dataclass(frozen=True)
class Sync:
    nonce: int
    role: int  # HOST (plays p1, its seed and rules win) or GUEST (p2)
    delay: int  # this side's input delay, ticks
    seed: int
    config: MatchConfig
    limit: int  # the match stops at this tick (0: when it is over); the host's wins
    data_digest: bytes  # 8 bytes: every fighter's files and what loading derived
    encoding_digest: bytes  # 8 bytes: the checksum of a fresh match's state
    version: str
    fighter: str
    label: str
    cookie: bytes = NO_COOKIE  # the host's, echoed (8 bytes)


@dataclass(frozen=True)
class SyncReply:
    nonce: int


# Why a side sends `Bye`: it leaves, the handshake found the two games differ, or the
# host cannot take this one (it plays a match already, it has all the spectators it
# serves, the handshake took too long).
LEAVING, DIFFERENT_VERSION, DIFFERENT_DATA, DIFFERENT_ENCODING, SAME_ROLE, NO_FIGHTER = range(6)
BUSY, FULL, TOO_SLOW = 6, 7, 8


@dataclass(frozen=True)
class Bye:
    reason: int = LEAVING


@dataclass(frozen=True)
class Watch:
    nonce: int
    data_digest: bytes
    encoding_digest: bytes
    version: str
    cookie: bytes = NO_COOKIE


@dataclass(frozen=True)
class Cookie:
    nonce: int  # the request's, echoed
    cookie: bytes  # 8 bytes: the host's proof of the address it sent it to


@dataclass(frozen=True)
class Desynced:
    tick: int
    checksum: int  # the sender's at `tick`
    theirs: int  # what reached the sender as the other side's


@dataclass(frozen=True)
class WatchSetup:
    nonce: int  # the Watch's, echoed
    seed: int
    config: MatchConfig
    limit: int  # 0: none
    token: int  # the match's: a spectator's packets carry it from now on
    fighters: tuple[str, str]
    labels: tuple[str, str]


@dataclass(frozen=True)
class Confirmed:
    first_tick: int
    pairs: tuple[tuple[int, int], ...]


@dataclass(frozen=True)
class WatchAck:
    tick: int  # the last confirmed tick the spectator has (-1: none)


Message = (
    Inputs
    | Quality
    | QualityReply
    | Checksum
    | Sync
    | SyncReply
    | Bye
    | Watch
    | WatchSetup
    | Confirmed
    | WatchAck
    | Cookie
    | Desynced
)


def encode(message: Message, token: int = 0) -> bytes:
    """The datagram of `message` in the session `token` (0: none agreed yet)."""
    kind, body = _body(message)
    data = _HEADER.pack(MAGIC, VERSION, kind, token) + body
    return data + _CRC.pack(zlib.crc32(data))


def _body(message: Message) -> tuple[int, bytes]:
    if isinstance(message, Inputs):
        count = len(message.buttons)
        if not 1 <= count <= MAX_INPUTS:
            raise ValueError(f"{count} inputs in one packet (1 to {MAX_INPUTS})")
        body = _INPUTS.pack(message.first_tick, message.ack, count) + bytes(message.buttons)
        return INPUTS, body
    if isinstance(message, Quality):
        body = _QUALITY.pack(
            message.frame_advantage, message.timestamp_ms & 0xFFFFFFFF, message.number & 0xFFFFFFFF
        )
        return QUALITY, body
    if isinstance(message, QualityReply):
        body = _QUALITY_REPLY.pack(message.timestamp_ms & 0xFFFFFFFF)
        return QUALITY_REPLY, body
    if isinstance(message, Checksum):
        body = _CHECKSUM.pack(message.tick, message.value)
        return CHECKSUM, body
    if isinstance(message, Sync):
        body = _SYNC.pack(
            message.nonce,
            message.role,
            message.delay,
            message.seed,
            *_rule_values(message.config),
            message.limit,
            message.data_digest,
            message.encoding_digest,
            message.cookie,
        )
        return SYNC, body + _pack_texts(message.version, message.fighter, message.label)
    if isinstance(message, SyncReply):
        return SYNC_REPLY, _SYNC_REPLY.pack(message.nonce)
    if isinstance(message, Watch):
        body = _WATCH.pack(
            message.nonce, message.data_digest, message.encoding_digest, message.cookie
        )
        return WATCH, body + _pack_texts(message.version)
    if isinstance(message, WatchSetup):
        body = _WATCH_SETUP.pack(
            message.nonce,
            message.seed,
            *_rule_values(message.config),
            message.limit,
            message.token,
        )
        return WATCH_SETUP, body + _pack_texts(*message.fighters, *message.labels)
    if isinstance(message, Confirmed):
        count = len(message.pairs)
        if not 1 <= count <= MAX_INPUTS:
            raise ValueError(f"{count} input pairs in one packet (1 to {MAX_INPUTS})")
        flat = bytes(b for pair in message.pairs for b in pair)
        return CONFIRMED, _CONFIRMED.pack(message.first_tick, count) + flat
    if isinstance(message, WatchAck):
        return WATCH_ACK, _WATCH_ACK.pack(message.tick)
    if isinstance(message, Cookie):
        return COOKIE, _COOKIE.pack(message.nonce, message.cookie)
    if isinstance(message, Desynced):
        return DESYNCED, _DESYNCED.pack(message.tick, message.checksum, message.theirs)
    return BYE, bytes([message.reason])


def _pack_texts(*texts: str) -> bytes:
    """Short texts, each a length byte and 1 to MAX_TEXT printable ASCII bytes."""
    out = b""
    for text in texts:
        raw = text.encode("ascii")
        if not 1 <= len(raw) <= MAX_TEXT:
            raise ValueError(f"{text!r}: 1 to {MAX_TEXT} characters")
        out += bytes([len(raw)]) + raw
    return out


def _unpack_texts(body: bytes, at: int, count: int, name: str) -> list[str]:
    """`count` texts from `at` to the very end of `body`."""
    texts: list[str] = []
    for _ in range(count):
        size = body[at] if at < len(body) else 0
        raw = body[at + 1 : at + 1 + size]
        if not 1 <= size <= MAX_TEXT or len(raw) != size:
            raise ProtocolError(f"{name}: a truncated or oversized text")
        if not all(0x21 <= b <= 0x7E for b in raw):
            raise ProtocolError(f"{name}: a text that is not printable ASCII")
        texts.append(raw.decode("ascii"))
        at += 1 + size
    if at != len(body):
        raise ProtocolError(f"{name}: {len(body) - at} bytes after the texts")
    return texts


def _rule_values(c: MatchConfig) -> tuple[int, int, int, float]:
    """A match's rules in the order the layouts carry them (`_rules` reads them back)."""
    return c.round_seconds, c.rounds_to_win, c.kids, c.ring_half_size_m


def _rules(name: str, seconds: int, rounds: int, kids: int, ring: float) -> MatchConfig:
    values = {"round_seconds": seconds, "rounds_to_win": rounds, "ring_half_size_m": ring}
    for field_name, value in (*values.items(), ("kids", kids)):
        low, high = CONFIG_RANGES[field_name]
        if not low <= value <= high:  # (False for NaN)
            raise ProtocolError(f"{name}: {field_name} out of range")
    return MatchConfig(
        round_seconds=seconds, rounds_to_win=rounds, ring_half_size_m=ring, kids=kids
    )


def decode(data: bytes) -> tuple[int, Message]:
    """(session token, message) of a datagram; ProtocolError for anything else."""
    if len(data) < _HEADER.size + _CRC.size:
        raise ProtocolError(f"{len(data)} bytes: shorter than a header")
    magic, version, kind, token = _HEADER.unpack_from(data)
    if magic != MAGIC:
        raise ProtocolError("not a Chibi Shock packet")
    if _CRC.unpack_from(data, len(data) - _CRC.size)[0] != zlib.crc32(data[: -_CRC.size]):
        raise ProtocolError("damaged: the CRC does not match")
    if version != VERSION:
        raise ForeignVersion(version, kind)
    return token, _message(kind, data[_HEADER.size : -_CRC.size])


def _message(kind: int, body: bytes) -> Message:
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
        advantage, stamp, number = _QUALITY.unpack(body)
        return Quality(advantage, stamp, number)
    if kind == QUALITY_REPLY:
        _exact(body, _QUALITY_REPLY, "quality reply")
        return QualityReply(_QUALITY_REPLY.unpack(body)[0])
    if kind == CHECKSUM:
        _exact(body, _CHECKSUM, "checksum")
        tick, value = _CHECKSUM.unpack(body)
        if tick > MAX_TICK:
            raise ProtocolError("checksum: tick out of range")
        return Checksum(tick, value)
    if kind == SYNC:
        return _decode_sync(body)
    if kind == SYNC_REPLY:
        _exact(body, _SYNC_REPLY, "sync reply")
        return SyncReply(_SYNC_REPLY.unpack(body)[0])
    if kind == BYE:
        if len(body) != 1 or body[0] > TOO_SLOW:
            raise ProtocolError(f"bye: {len(body)} bytes, or an unknown reason")
        return Bye(body[0])
    if kind == WATCH:
        if len(body) < _WATCH.size:
            raise ProtocolError("watch: truncated")
        nonce, data, encoding, cookie = _WATCH.unpack_from(body)
        (version,) = _unpack_texts(body, _WATCH.size, 1, "watch")
        return Watch(nonce, data, encoding, version, cookie)
    if kind == WATCH_SETUP:
        if len(body) < _WATCH_SETUP.size:
            raise ProtocolError("watch setup: truncated")
        nonce, seed, seconds, rounds, kids, ring, limit, token = _WATCH_SETUP.unpack_from(body)
        config = _rules("watch setup", seconds, rounds, kids, ring)
        if limit > MAX_TICK:
            raise ProtocolError("watch setup: tick limit out of range")
        a, b, la, lb = _unpack_texts(body, _WATCH_SETUP.size, 4, "watch setup")
        return WatchSetup(nonce, seed, config, limit, token, (a, b), (la, lb))
    if kind == CONFIRMED:
        if len(body) < _CONFIRMED.size:
            raise ProtocolError("confirmed: truncated header")
        first, count = _CONFIRMED.unpack_from(body)
        flat = body[_CONFIRMED.size :]
        if not 1 <= count <= MAX_INPUTS or len(flat) != 2 * count:
            raise ProtocolError(f"confirmed: {len(flat)} bytes for a count of {count}")
        if first + count > MAX_TICK:
            raise ProtocolError("confirmed: tick out of range")
        if any(b & ~ALL_BUTTONS for b in flat):
            raise ProtocolError("confirmed: unknown buttons")
        return Confirmed(first, tuple(zip(flat[::2], flat[1::2], strict=True)))
    if kind == WATCH_ACK:
        _exact(body, _WATCH_ACK, "watch ack")
        (tick,) = _WATCH_ACK.unpack(body)
        if tick < -1:
            raise ProtocolError("watch ack: tick out of range")
        return WatchAck(tick)
    if kind == COOKIE:
        _exact(body, _COOKIE, "cookie")
        nonce, cookie = _COOKIE.unpack(body)
        return Cookie(nonce, cookie)
    if kind == DESYNCED:
        _exact(body, _DESYNCED, "desynced")
        tick, mine, theirs = _DESYNCED.unpack(body)
        if tick > MAX_TICK:
            raise ProtocolError("desynced: tick out of range")
        return Desynced(tick, mine, theirs)
    raise ProtocolError(f"unknown message type {kind}")


def _decode_sync(body: bytes) -> Sync:
    if len(body) < _SYNC.size:
        raise ProtocolError("sync: truncated")
    nonce, role, delay, seed, seconds, rounds, kids, ring, limit, data, encoding, cookie = (
        _SYNC.unpack_from(body)
    )
    if role not in (HOST, GUEST):
        raise ProtocolError(f"sync: role {role}")
    if delay > MAX_DELAY:
        raise ProtocolError(f"sync: input delay {delay} (0 to {MAX_DELAY})")
    config = _rules("sync", seconds, rounds, kids, ring)
    texts = _unpack_texts(body, _SYNC.size, 3, "sync")
    if limit > MAX_TICK:
        raise ProtocolError("sync: tick limit out of range")
    return Sync(
        nonce,
        role,
        delay,
        seed,
        config,
        limit,
        data,
        encoding,
        texts[0],
        texts[1],
        texts[2],
        cookie,
    )


def _exact(body: bytes, layout: struct.Struct, name: str) -> None:
    if len(body) != layout.size:
        raise ProtocolError(f"{name}: {len(body)} bytes, expected {layout.size}")
