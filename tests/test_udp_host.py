"""A host on a real UDP socket (127.0.0.1), on a virtual clock: it lets go of a guest
that goes silent in the handshake and takes the next one; a guest of another protocol
version is told so, and the host says so too."""

from __future__ import annotations

from collections.abc import Mapping

from game.cli_netplay import _is_guest
from game.net import protocol as p
from game.net.handshake import FORGET_AFTER_MS, Handshake
from game.net.udp import UdpTransport, open_socket
from game.sim.fighters import FighterDef

FRAME_MS = 1000.0 / 60.0


def _host(roster: Mapping[str, FighterDef], now: list[float]) -> tuple[UdpTransport, Handshake]:
    transport = UdpTransport(open_socket(0, "127.0.0.1"), accept=_is_guest)
    shake = Handshake(
        transport,
        lambda: now[0],
        roster,
        role=p.HOST,
        fighter="kiko",
        label="host",
        delay=2,
        forget_peer=lambda: setattr(transport, "peer", None),
    )
    return transport, shake


def _guest(
    roster: Mapping[str, FighterDef], now: list[float], port: int, fighter: str
) -> tuple[UdpTransport, Handshake]:
    transport = UdpTransport(open_socket(0, "127.0.0.1"), peer=("127.0.0.1", port))
    shake = Handshake(
        transport, lambda: now[0], roster, role=p.GUEST, fighter=fighter, label="g", delay=2
    )
    return transport, shake


def test_a_guest_gone_quiet_in_the_handshake_is_let_go(roster: Mapping[str, FighterDef]) -> None:
    now = [0.0]
    host_side, host = _host(roster, now)
    port = host_side.sock.getsockname()[1]
    first_side, first = _guest(roster, now, port, "tetsu")
    second_side, second = _guest(roster, now, port, "bonbon")
    try:
        first.poll()  # one Sync, then it is gone (a crash, a pulled cable)
        for _ in range(10):
            host.poll()
            now[0] += FRAME_MS
        assert host_side.peer == first_side.sock.getsockname()
        ticks = 0
        while not (host.done and second.done) and ticks < 2000:
            host.poll()
            second.poll()
            now[0] += FRAME_MS
            ticks += 1
        assert host.done and second.done
        assert ticks * FRAME_MS > FORGET_AFTER_MS  # it waited for the first to come back
        assert host_side.peer == second_side.sock.getsockname()
        assert host.setup().fighters == ("kiko", "bonbon")
    finally:
        for side in (host_side, first_side, second_side):
            side.close()


def test_a_guest_of_another_version_is_told_and_the_host_says_so(
    roster: Mapping[str, FighterDef],
) -> None:
    import struct
    import zlib

    now = [0.0]
    host_side, host = _host(roster, now)
    port = host_side.sock.getsockname()[1]
    guest_side = UdpTransport(open_socket(0, "127.0.0.1"), peer=("127.0.0.1", port))
    try:
        data = struct.pack("<2sBBI", b"CS", p.VERSION + 1, p.SYNC, 0) + b"a newer layout"
        guest_side.send(data + struct.pack("<I", zlib.crc32(data)))
        for _ in range(10):
            host.poll()
            now[0] += FRAME_MS
        assert host.failure is not None and "different version" in host.failure
        told = [p.decode(d)[1] for d in _drain(guest_side)]
        assert p.Bye(p.DIFFERENT_VERSION) in told
    finally:
        host_side.close()
        guest_side.close()


def _drain(transport: UdpTransport) -> list[bytes]:
    import time

    got: list[bytes] = []
    for _ in range(20):
        got += transport.receive()
        time.sleep(0.005)
    return got
