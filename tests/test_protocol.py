"""The rollback protocol's messages: exact round trips, and nothing a datagram holds can
raise anything but ProtocolError (random bytes, truncations, mutations of good ones)."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from game.net import protocol as p
from game.sim.inputs import ALL_BUTTONS

GOOD = [
    p.Inputs(0, (0,), -1),
    p.Inputs(1234, tuple(range(64)), 1200),
    p.Inputs(p.MAX_TICK - 64, (ALL_BUTTONS,) * 64, p.MAX_TICK),
    p.Quality(-8, 123456),
    p.Quality(127, 0),
    p.QualityReply(4_000_000_000),
    p.Checksum(3600, 0xFFFF_FFFF_FFFF_FFFF),
]


@pytest.mark.parametrize("message", GOOD)
def test_each_message_round_trips(message: p.Message) -> None:
    data = p.encode(message)
    assert data[:2] == b"CS" and data[2] == p.VERSION
    assert p.decode(data) == message


@pytest.mark.parametrize(
    ("data", "words"),
    [
        (b"", "shorter than a header"),
        (b"XX\x01\x01" + bytes(9), "not a Chibi Shock packet"),
        (b"CS\x02\x01" + bytes(9), "protocol version 2"),
        (b"CS\x01\x09", "unknown message type 9"),
        (b"CS\x01\x01\x00\x00", "truncated"),
        (p.encode(GOOD[1])[:-1], "63 bytes for a count of 64"),
        (p.encode(GOOD[1]) + b"\x00", "65 bytes for a count of 64"),
        (b"CS\x01\x01" + bytes(4) + b"\xff\xff\xff\xff" + b"\x00", "0 bytes for a count of 0"),
        (b"CS\x01\x01" + bytes(4) + b"\xfe\xff\xff\xff" + b"\x01\x00", "tick out of range"),
        (b"CS\x01\x01" + b"\xff\xff\xff\xff" + bytes(4) + b"\x01\x00", "tick out of range"),
        (p.encode(GOOD[3])[:-1], "quality: 4 bytes, expected 5"),
        (p.encode(GOOD[6]) + b"\x00", "checksum: 13 bytes"),
    ],
)
def test_malformed_packets_are_refused_with_a_reason(data: bytes, words: str) -> None:
    with pytest.raises(p.ProtocolError, match=words):
        p.decode(data)


def test_a_packet_never_carries_more_than_64_inputs() -> None:
    with pytest.raises(ValueError, match="65 inputs"):
        p.encode(p.Inputs(0, (0,) * 65, -1))
    header = b"CS\x01\x01" + bytes(4) + b"\xff\xff\xff\xff" + bytes([65])
    with pytest.raises(p.ProtocolError):
        p.decode(header + bytes(65))


def _checked(data: bytes) -> None:
    try:
        message = p.decode(data)
    except p.ProtocolError:
        return
    assert p.encode(message) == data  # anything accepted is canonical


@given(st.binary(max_size=200))
def test_random_bytes_only_ever_fail_as_protocol_errors(data: bytes) -> None:
    _checked(data)


@given(st.sampled_from(GOOD), st.integers(0, 80), st.integers(0, 255), st.integers(0, 80))
def test_mutated_packets_only_ever_fail_as_protocol_errors(
    message: p.Message, at: int, value: int, cut: int
) -> None:
    data = bytearray(p.encode(message))
    if at < len(data):
        data[at] = value
    _checked(bytes(data[: max(0, len(data) - cut % 8)]))
