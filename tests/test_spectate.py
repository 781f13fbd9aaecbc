"""Spectators on real sockets over 127.0.0.1, on a virtual clock: one that comes after
the match has ended still gets all of it and watches to the end (the host keeps it alive
while it catches up), sees the very same match, and junk from it changes nothing."""

from __future__ import annotations

import random
from collections.abc import Mapping

from hypothesis import given
from hypothesis import strategies as st

from game.controllers import CpuController
from game.net import protocol as p
from game.net.handshake import Handshake, Setup
from game.net.spectate import DONE, Spectator, SpectatorHub
from game.net.udp import UdpTransport, open_socket
from game.runner import run_match
from game.session import MatchSession
from game.sim.fighters import FighterDef
from game.sim.state import MatchConfig, checksum

FRAME_MS = 1000.0 / 60.0


def test_a_late_spectator_watches_the_whole_match_to_its_end(
    roster: Mapping[str, FighterDef],
) -> None:
    # Long enough that catching up (two ticks a frame) takes more than the 5 s after
    # which a silent host is taken for gone.
    config = MatchConfig(round_seconds=12, rounds_to_win=1)
    played = MatchSession(
        roster, ("kiko", "tetsu"), [CpuController("6"), CpuController("4")], seed=9, config=config
    )
    run_match(played, max_ticks=5000)
    assert played.over
    now = [0.0]
    host_side = UdpTransport(open_socket(0, "127.0.0.1"))
    hub = SpectatorHub(host_side.send_to, lambda: now[0], roster)
    host_side.others = hub.take
    setup = Setup(9, config, ("kiko", "tetsu"), ("cpu:6", "cpu:4"), (2, 2), 0, 0xBEEF)
    hub.start(played, setup)
    watch_side = UdpTransport(
        open_socket(0, "127.0.0.1"), peer=("127.0.0.1", host_side.sock.getsockname()[1])
    )
    spectator = Spectator(watch_side, lambda: now[0], roster, views=False)
    rng = random.Random(1)
    try:
        for _ in range(20_000):
            host_side.receive()
            hub.serve()
            spectator.frame()
            # Junk at the host from the spectator's address: counted, nothing else.
            watch_side.send(rng.randbytes(rng.randrange(40)))
            now[0] += FRAME_MS
            if spectator.status not in ("watching", "asking"):
                break
    finally:
        host_side.close()
        watch_side.close()
    assert spectator.status == DONE, spectator.failure
    seen = spectator.session
    assert seen is not None
    assert seen.inputs == played.inputs and checksum(seen.state) == checksum(played.state)
    assert seen.to_replay() == played.to_replay()  # the spectator's replay is the players'
    assert hub.dropped > 100
    assert spectator.waits == 0  # it never waited: everything was there to catch up on


class _Inbox:
    """A transport whose arrivals a test sets, and which keeps what is sent."""

    def __init__(self) -> None:
        self.arrivals: list[bytes] = []
        self.sent: list[bytes] = []

    def send(self, data: bytes) -> None:
        self.sent.append(data)

    def receive(self) -> list[bytes]:
        got, self.arrivals = self.arrivals, []
        return got


@given(st.lists(st.binary(max_size=120), max_size=8), st.integers(0, 255), st.integers(0, 60))
def test_junk_at_a_handshake_a_hub_or_a_spectator_never_raises(
    roster: Mapping[str, FighterDef], junk: list[bytes], kind: int, token: int
) -> None:
    # Random bytes, and the same bytes framed as a well-formed header of every type
    # with a CRC that fits (so the body decoders see them too).
    framed = [_frame(kind % 12 + 1, data, token) for data in junk]
    inbox = _Inbox()
    shake = Handshake(inbox, lambda: 0.0, roster, role=p.HOST, fighter="kiko", label="x", delay=2)
    inbox.arrivals = junk + framed
    shake.poll()
    hub = SpectatorHub(lambda data, address: None, lambda: 0.0, roster)
    for data in junk + framed:
        hub.take(data, ("10.0.0.1", 9))
    spectator = Spectator(_Inbox(), lambda: 0.0, roster, views=False)
    spectator.transport.arrivals = junk + framed  # type: ignore[attr-defined]
    spectator.frame()
    assert spectator.session is None  # nothing in junk is the host's answer to its nonce


def _frame(kind: int, body: bytes, token: int) -> bytes:
    import struct
    import zlib

    data = struct.pack("<2sBBI", b"CS", p.VERSION, kind, token) + body
    return data + struct.pack("<I", zlib.crc32(data))


def test_spectators_are_told_when_the_host_ends_it(roster: Mapping[str, FighterDef]) -> None:
    """A match cut short (or a host leaving): `close()` tells every spectator, which
    shows what it has, then says the host left."""
    played = MatchSession(roster, ("kiko", "tetsu"), [CpuController("6"), CpuController("4")])
    run_match(played, max_ticks=200, until_over=False)
    now = [0.0]
    host_side = UdpTransport(open_socket(0, "127.0.0.1"))
    hub = SpectatorHub(host_side.send_to, lambda: now[0], roster)
    host_side.others = hub.take
    hub.start(played, Setup(0, MatchConfig(), ("kiko", "tetsu"), ("a", "b"), (2, 2), 0, 0x51))
    port = host_side.sock.getsockname()[1]
    watch_side = UdpTransport(open_socket(0, "127.0.0.1"), peer=("127.0.0.1", port))
    spectator = Spectator(watch_side, lambda: now[0], roster, views=False)
    try:
        for _ in range(60):
            host_side.receive()
            hub.serve()
            spectator.frame()
            now[0] += FRAME_MS
        assert spectator.status == "watching"
        hub.close()
        shown = spectator.session.tick if spectator.session else 0
        for _ in range(300):
            spectator.frame()
            now[0] += FRAME_MS
    finally:
        host_side.close()
        watch_side.close()
    assert spectator.status == "gone" and spectator.failure == "the host left"
    assert spectator.dropped == 0  # the host's three Byes were heard, not counted as junk
    # What had arrived was shown to its end first, not cut off at the Bye.
    assert spectator.session is not None and shown < spectator.session.tick == 200
