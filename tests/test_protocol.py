"""The rollback protocol's messages: exact round trips, and nothing a datagram holds can
raise anything but ProtocolError (random bytes, truncations, mutations of good ones,
with the CRC left as it was or made to fit the mutation)."""

from __future__ import annotations

import dataclasses
import struct
import zlib

import pytest
from hypothesis import given
from hypothesis import strategies as st

from game.net import protocol as p
from game.sim.inputs import ALL_BUTTONS
from game.sim.state import MatchConfig

SYNC = p.Sync(
    nonce=0xDEADBEEF,
    role=p.HOST,
    delay=2,
    seed=2**64 - 1,
    config=MatchConfig(round_seconds=45, rounds_to_win=3, kids=2),
    limit=600,
    data_digest=b"12345678",
    encoding_digest=b"abcdefgh",
    version="0.1.0",
    fighter="tetsu",
    label="cpu:4",
)
GOOD: list[p.Message] = [
    p.Inputs(0, (0,), -1),
    p.Inputs(1234, tuple(range(64)), 1200),
    p.Inputs(p.MAX_TICK - 64, (ALL_BUTTONS,) * 64, p.MAX_TICK),
    p.Quality(-8, 123456, 7),
    p.Quality(127, 0, 2**32 - 1),
    p.QualityReply(4_000_000_000),
    p.Checksum(3600, 0xFFFF_FFFF_FFFF_FFFF),
    SYNC,
    p.SyncReply(17),
    p.Bye(),
    p.Bye(p.NO_FIGHTER),
    p.Watch(5, b"12345678", b"abcdefgh", "0.1.0"),
    p.WatchSetup(5, 2**63, MatchConfig(rounds_to_win=5), 0, 0xFEED, ("a", "b"), ("human", "cpu:4")),
    p.Confirmed(1_000_000, ((0, ALL_BUTTONS), (ALL_BUTTONS, 0)) * 32),
    p.WatchAck(-1),
    p.Cookie(0xFFFF_FFFF, b"\x00\xffcookie"),
    p.Desynced(360, 0xFFFF_FFFF_FFFF_FFFF, 0),
    p.Bye(p.BUSY),
    p.Bye(p.TOO_SLOW),
]
GOOD += [
    dataclasses.replace(SYNC, cookie=b"87654321"),
    p.Watch(5, b"12345678", b"abcdefgh", "0.1.0", b"\x01" * 8),
]


def frame(kind: int, body: bytes, *, version: int = p.VERSION, token: int = 0) -> bytes:
    """A datagram around `body`, with a CRC that fits."""
    data = struct.pack("<2sBBI", b"CS", version, kind, token) + body
    return data + struct.pack("<I", zlib.crc32(data))


def body_of(message: p.Message) -> bytes:
    return p.encode(message)[8:-4]


@pytest.mark.parametrize("message", GOOD)
def test_each_message_round_trips(message: p.Message) -> None:
    data = p.encode(message, token=0xCAFE)
    assert data[:2] == b"CS" and data[2] == p.VERSION
    assert p.decode(data) == (0xCAFE, message)


@pytest.mark.parametrize(
    ("data", "words"),
    [
        (b"", "shorter than a header"),
        (b"XX" + bytes(12), "not a Chibi Shock packet"),
        (frame(1, b"", version=p.VERSION + 1), f"protocol version {p.VERSION + 1}"),
        (frame(14, b""), "unknown message type 14"),
        (frame(12, b"\x00" * 11), "cookie: 11 bytes, expected 12"),
        (frame(13, b"\xff" * 20), "desynced: tick out of range"),
        (frame(10, b"\x00\x00\x00\x00\x02\x00\x00\x00"), "3 bytes for a count of 2"),
        (frame(11, b"\xfe\xff\xff\xff"), "watch ack: tick out of range"),
        (frame(8, body_of(GOOD[11]) + b"!"), "bytes after the texts"),
        (p.encode(GOOD[0])[:-1] + b"\x00", "the CRC does not match"),
        (frame(1, b"\x00\x00"), "truncated"),
        (frame(1, body_of(GOOD[1])[:-1]), "63 bytes for a count of 64"),
        (frame(1, body_of(GOOD[1]) + b"\x00"), "65 bytes for a count of 64"),
        (frame(1, bytes(4) + b"\xff\xff\xff\xff" + b"\x00"), "0 bytes for a count of 0"),
        (frame(1, bytes(4) + b"\xfe\xff\xff\xff" + b"\x01\x00"), "tick out of range"),
        (frame(1, b"\xff\xff\xff\xff" + bytes(4) + b"\x01\x00"), "tick out of range"),
        (frame(2, body_of(GOOD[3])[:-1]), "quality: 8 bytes, expected 9"),
        (frame(4, body_of(GOOD[6]) + b"\x00"), "checksum: 13 bytes"),
        (frame(5, body_of(SYNC)[:-1]), "a truncated or oversized text"),
        (frame(5, body_of(SYNC) + b"\x00"), "bytes after the texts"),
        (frame(5, body_of(SYNC).replace(b"tetsu", b"te su")), "not printable ASCII"),
        (frame(5, body_of(SYNC)[:4] + b"\x02" + body_of(SYNC)[5:]), "role 2"),
        (frame(5, body_of(SYNC)[:5] + b"\x05" + body_of(SYNC)[6:]), "input delay 5"),
        (frame(5, body_of(SYNC)[:14] + b"\x00\x00" + body_of(SYNC)[16:]), "round_seconds"),
        (
            frame(5, body_of(SYNC)[:18] + struct.pack("<d", float("nan")) + body_of(SYNC)[26:]),
            "ring_half",
        ),
        (frame(7, b""), "bye: 0 bytes"),
        (frame(7, b"\x09"), "unknown reason"),
    ],
)
def test_malformed_packets_are_refused_with_a_reason(data: bytes, words: str) -> None:
    with pytest.raises(p.ProtocolError, match=words):
        p.decode(data)


def test_another_protocol_version_is_told_apart() -> None:
    with pytest.raises(p.ForeignVersion) as caught:
        p.decode(frame(p.INPUTS, body_of(GOOD[0]), version=p.VERSION + 1))
    assert caught.value.version == p.VERSION + 1
    assert caught.value.kind == p.INPUTS


def test_a_damaged_version_byte_is_damage_not_another_version() -> None:
    """The CRC is checked first: one flipped bit in a genuine packet's version byte must
    not end a handshake with "the other side runs a different version"."""
    data = bytearray(p.encode(GOOD[0], 7))
    data[2] ^= 0x04
    with pytest.raises(p.ProtocolError, match="CRC") as caught:
        p.decode(bytes(data))
    assert not isinstance(caught.value, p.ForeignVersion)


def test_a_packet_never_carries_more_than_64_inputs() -> None:
    with pytest.raises(ValueError, match="65 inputs"):
        p.encode(p.Inputs(0, (0,) * 65, -1))
    with pytest.raises(p.ProtocolError):
        p.decode(frame(p.INPUTS, bytes(4) + b"\xff\xff\xff\xff" + bytes([65]) + bytes(65)))


def _checked(data: bytes) -> None:
    try:
        token, message = p.decode(data)
    except p.ProtocolError:
        return
    assert p.encode(message, token) == data  # anything accepted is canonical


@given(st.binary(max_size=200))
def test_random_bytes_only_ever_fail_as_protocol_errors(data: bytes) -> None:
    _checked(data)
    _checked(frame(data[0] if data else 0, data[1:]))  # with a header and CRC that fit


@given(st.sampled_from(GOOD), st.integers(0, 120), st.integers(0, 255), st.integers(0, 80))
def test_mutated_packets_only_ever_fail_as_protocol_errors(
    message: p.Message, at: int, value: int, cut: int
) -> None:
    data = bytearray(p.encode(message))
    changed = at < len(data) and data[at] != value
    if at < len(data):
        data[at] = value
    mutated = bytes(data[: max(0, len(data) - cut % 8)])
    if changed or cut % 8:
        with pytest.raises(p.ProtocolError):  # the CRC catches every one-byte change
            p.decode(mutated)
    body = bytearray(body_of(message))
    if at < len(body):
        body[at] = value
    _checked(frame(p.encode(message)[3], bytes(body[: max(0, len(body) - cut % 8)])))
