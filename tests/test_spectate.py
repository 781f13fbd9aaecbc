"""Spectators on real sockets over 127.0.0.1, on a virtual clock: one that comes after
the match has ended still gets all of it and watches to the end (the host keeps it alive
while it catches up), sees the very same match, and junk from it changes nothing."""

from __future__ import annotations

import dataclasses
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
    framed = [_frame(kind % 13 + 1, data, token) for data in junk]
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


class _Fake:
    """A raw socket at the host, as a fake spectator: it sends Watch packets, counts
    the bytes both ways, and (`echoes`) sends the host's cookie back but never acks."""

    def __init__(self, port: int, roster: Mapping[str, FighterDef], *, echoes: bool) -> None:
        import socket

        from game import __version__
        from game.net.handshake import data_digest, encoding_digest

        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.setblocking(False)
        self.to = ("127.0.0.1", port)
        self.echoes = echoes
        self.watch = p.Watch(5, data_digest(roster), encoding_digest(roster), __version__)
        self.sent = self.received = 0
        self.messages: list[p.Message] = []

    def ask(self) -> None:
        data = p.encode(self.watch)
        self.sock.sendto(data, self.to)
        self.sent += len(data)

    def take(self) -> None:
        while True:
            try:
                data = self.sock.recv(2048)
            except BlockingIOError:
                return
            self.received += len(data)
            message = p.decode(data)[1]
            self.messages.append(message)
            if isinstance(message, p.Cookie) and self.echoes:
                self.watch = dataclasses.replace(self.watch, cookie=message.cookie)

    def close(self) -> None:
        self.sock.close()


def _hub_serving(
    roster: Mapping[str, FighterDef], now: list[float], ticks: int = 600
) -> tuple[UdpTransport, SpectatorHub, int]:
    """A host's hub on a real socket, serving a match `ticks` in (every tick confirmed)."""
    played = MatchSession(roster, ("kiko", "tetsu"), [CpuController("6"), CpuController("4")])
    run_match(played, max_ticks=ticks, until_over=False)
    host_side = UdpTransport(open_socket(0, "127.0.0.1"))
    hub = SpectatorHub(host_side.send_to, lambda: now[0], roster)
    host_side.others = hub.take
    hub.start(played, Setup(0, MatchConfig(), ("kiko", "tetsu"), ("a", "b"), (2, 2), 0, 0x5EE))
    return host_side, hub, int(host_side.sock.getsockname()[1])


def test_spectators_that_never_acknowledge_get_back_at_most_three_times_what_they_sent(
    roster: Mapping[str, FighterDef],
) -> None:
    """Eight fake spectators for 25 s: four that never echo the cookie (a spoofed source
    cannot: it never sees it) and four that do but never acknowledge, three of those
    asking every 5 s, one every 200 ms. None gets back more than 3x its bytes; one that
    never echoes, no more than it sent."""
    import time

    now = [0.0]
    host_side, hub, port = _hub_serving(roster, now)
    fakes = [_Fake(port, roster, echoes=i >= 4) for i in range(8)]
    every = [5000.0] * 7 + [200.0]
    try:
        asked = [-1e9] * 8
        while now[0] < 25_000:
            for i, fake in enumerate(fakes):
                if now[0] - asked[i] >= every[i]:
                    fake.ask()
                    asked[i] = now[0]
            time.sleep(0.0005)
            host_side.receive()
            hub.serve()
            for fake in fakes:
                fake.take()
            now[0] += FRAME_MS
    finally:
        host_side.close()
        for fake in fakes:
            fake.close()
    for fake in fakes:
        assert fake.sent > 0
        assert fake.received <= (3 if fake.echoes else 1) * fake.sent, (fake.sent, fake.received)
    assert any(isinstance(m, p.WatchSetup) for m in fakes[-1].messages)  # it was answered
    assert not any(isinstance(m, p.Confirmed) for f in fakes for m in f.messages)
    total_in, total_out = sum(f.sent for f in fakes), sum(f.received for f in fakes)
    assert total_out <= 3 * total_in


def test_the_ninth_spectator_is_told_the_host_has_eight(roster: Mapping[str, FighterDef]) -> None:
    import time

    now = [0.0]
    host_side, hub, port = _hub_serving(roster, now, ticks=300)
    sides = [UdpTransport(open_socket(0, "127.0.0.1"), peer=("127.0.0.1", port)) for _ in range(9)]
    spectators = [Spectator(s, lambda: now[0], roster, views=False) for s in sides]
    try:
        for _ in range(40):  # the first eight: watching
            for spectator in spectators[:8]:
                spectator.frame()
            time.sleep(0.0005)
            host_side.receive()
            hub.serve()
            now[0] += FRAME_MS
        assert [s.status for s in spectators[:8]] == ["watching"] * 8
        ninth = spectators[8]
        for _ in range(40):
            for spectator in spectators:
                spectator.frame()
            time.sleep(0.0005)
            host_side.receive()
            hub.serve()
            now[0] += FRAME_MS
    finally:
        host_side.close()
        for side in sides:
            side.close()
    assert ninth.status == "refused" and ninth.failure == "the host has 8 spectators"
    assert [s.status for s in spectators[:8]] == ["watching"] * 8


def test_a_hostile_host_flooding_confirmed_inputs_cannot_grow_a_spectator(
    roster: Mapping[str, FighterDef],
) -> None:
    """2,500 Confirmed packets of 64 new ticks each in one frame (160,000 ticks): the
    spectator keeps no tick past the longest match its rules allow, two bytes a tick."""
    import tracemalloc

    from game.net.spectate import longest_match

    for config, limit in (
        (MatchConfig(round_seconds=60, rounds_to_win=2), 0),
        (MatchConfig(), 900),
    ):
        inbox = _Inbox()
        spectator = Spectator(inbox, lambda: 0.0, roster, views=False)
        spectator.frame()
        ask = p.decode(inbox.sent[0])[1]
        assert isinstance(ask, p.Watch)
        setup = p.WatchSetup(ask.nonce, 0, config, limit, 0x77, ("kiko", "tetsu"), ("a", "b"))
        inbox.arrivals = [p.encode(setup, 0x77)]
        spectator.frame()
        assert spectator.status == "watching"
        bound = longest_match(config, limit or None)
        assert bound == (limit or 3 * (90 + 60 * 60 + 150 + 2) + 2)
        tracemalloc.start()
        before = tracemalloc.get_traced_memory()[0]
        inbox.arrivals = [
            p.encode(p.Confirmed(first, ((1, 2),) * 64), 0x77) for first in range(0, 160_000, 64)
        ]
        spectator.frame()
        grown = tracemalloc.get_traced_memory()[0] - before
        tracemalloc.stop()
        assert spectator.received == bound
        assert grown < 4 * bound + 20_000, grown  # two bytes a tick (and a bytearray's slack)
        assert spectator.dropped == 2500 - (bound + 63) // 64
