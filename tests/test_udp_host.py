"""A host on a real UDP socket (127.0.0.1), on a virtual clock: it lets go of a guest
that goes silent in the handshake and takes the next one; a guest of another protocol
version is told so, and the host says so too."""

from __future__ import annotations

import struct
import zlib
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
    now = [0.0]
    host_side, host = _host(roster, now)
    port = host_side.sock.getsockname()[1]
    guest_side = UdpTransport(open_socket(0, "127.0.0.1"), peer=("127.0.0.1", port))
    try:
        guest_side.send(_newer(p.SYNC))
        for _ in range(10):
            host.poll()
            now[0] += FRAME_MS
        assert host.failure is not None and "different version" in host.failure
        told = [p.decode(d)[1] for d in _drain(guest_side)]
        assert p.Bye(p.DIFFERENT_VERSION) in told
    finally:
        host_side.close()
        guest_side.close()


def test_a_spectator_of_another_version_is_told_and_takes_no_guest_slot(
    roster: Mapping[str, FighterDef],
) -> None:
    """A Watch in another protocol version, at a host waiting for its guest: the hub
    tells that spectator (a Bye in this version, which it names as another version),
    and the guest that comes next still plays."""
    from game.net.spectate import Spectator, SpectatorHub

    now = [0.0]
    host_side, host = _host(roster, now)
    hub = SpectatorHub(host_side.send_to, lambda: now[0], roster)
    host_side.others = hub.take
    port = host_side.sock.getsockname()[1]
    watch_side = UdpTransport(open_socket(0, "127.0.0.1"), peer=("127.0.0.1", port))
    guest_side, guest = _guest(roster, now, port, "tetsu")
    try:
        watch_side.send(_newer(p.WATCH))
        for _ in range(10):
            host.poll()
            now[0] += FRAME_MS
        assert host_side.peer is None and host.failure is None
        told = _drain(watch_side)
        assert [p.decode(d)[1] for d in told] == [p.Bye(p.DIFFERENT_VERSION)]
        # What the spectator of that other version makes of it (as this one would of a
        # newer host's Bye): it names the other version.
        inbox = _Inbox([_newer(p.BYE, told[0][8:-4])])
        spectator = Spectator(inbox, lambda: now[0], roster, views=False)
        spectator.frame()
        assert spectator.status == "refused"
        assert spectator.failure == (
            f"the host runs a different version of Chibi Shock (it speaks protocol "
            f"{p.VERSION + 1}, this game {p.VERSION})"
        )
        while not (host.done and guest.done) and now[0] < 10_000:
            host.poll()
            guest.poll()
            now[0] += FRAME_MS
        assert host.done and host_side.peer == guest_side.sock.getsockname()
    finally:
        for side in (host_side, watch_side, guest_side):
            side.close()


def _newer(kind: int, body: bytes = b"a newer layout") -> bytes:
    """A packet as a game one protocol version on would frame it (CRC and all)."""
    data = struct.pack("<2sBBI", b"CS", p.VERSION + 1, kind, 0) + body
    return data + struct.pack("<I", zlib.crc32(data))


class _Inbox:
    def __init__(self, arrivals: list[bytes]) -> None:
        self.arrivals = arrivals

    def send(self, data: bytes) -> None:
        pass

    def receive(self) -> list[bytes]:
        got, self.arrivals = self.arrivals, []
        return got


def _drain(transport: UdpTransport) -> list[bytes]:
    import time

    got: list[bytes] = []
    for _ in range(20):
        got += transport.receive()
        time.sleep(0.005)
    return got


def test_a_window_joins_and_watches_from_the_port_given(
    roster: Mapping[str, FighterDef],
) -> None:
    """`netplay join/watch --port P` in the window: its socket is on P (a forwarded port)."""
    import socket

    from game.cli import _local_port, build_parser
    from game.cli_netplay import net_hooks

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("", 0))
        port = probe.getsockname()[1]
    for mode in ("join", "watch"):
        args = build_parser().parse_args(["netplay", mode, "127.0.0.1:7500", "--port", str(port)])
        transport = net_hooks(roster, local_port=_local_port(args)).join("127.0.0.1:7500")
        assert isinstance(transport, UdpTransport)
        try:
            assert transport.sock.getsockname()[1] == port
        finally:
            transport.close()
