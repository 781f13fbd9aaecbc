"""A host on a real UDP socket (127.0.0.1), on a virtual clock: it lets go of a guest
that goes silent in the handshake and takes the next one; a guest of another protocol
version is told so, and the host says so too; nothing a stranger sends stops it or
takes its slot (a cookie proves the guest's address), a guest that never completes the
handshake holds the slot a few seconds at most, and a guest that comes while a match
is on is told the host is already playing."""

from __future__ import annotations

import dataclasses
import socket
import struct
import zlib
from collections.abc import Mapping

from game.net import protocol as p
from game.net.door import BAR_MS, GuestDoor
from game.net.handshake import COMPLETE_WITHIN_MS, FORGET_AFTER_MS, Handshake
from game.net.udp import UdpTransport, open_socket
from game.sim.fighters import FighterDef

FRAME_MS = 1000.0 / 60.0


def _host(roster: Mapping[str, FighterDef], now: list[float]) -> tuple[UdpTransport, Handshake]:
    transport = UdpTransport(open_socket(0, "127.0.0.1"), door=GuestDoor(lambda: now[0]))
    shake = Handshake(
        transport,
        lambda: now[0],
        roster,
        role=p.HOST,
        fighter="kiko",
        label="host",
        delay=2,
        forget_peer=transport.forget,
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
        # A Sync, the host's cookie, the Sync again with it: let in. Then it is gone (a
        # crash, a pulled cable).
        for _ in range(10):
            first.poll()
            host.poll()
            _settle()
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
    real_side, real = _guest(roster, now, port, "tetsu")
    try:
        guest_side.send(_newer(p.SYNC))
        for _ in range(10):
            host.poll()
            now[0] += FRAME_MS
        # It goes on hosting, and says whom it turned away.
        assert host.failure is None and host_side.peer is None
        assert host_side.door is not None
        assert host_side.door.turned_away == (
            f"a guest of another version of Chibi Shock (it speaks protocol {p.VERSION + 1}, "
            f"this game {p.VERSION})"
        )
        told = [p.decode(d)[1] for d in _drain(guest_side)]
        assert p.Bye(p.DIFFERENT_VERSION) in told
        _through(host, real, now)
        assert host_side.peer == real_side.sock.getsockname()
    finally:
        for side in (host_side, guest_side, real_side):
            side.close()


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


def _settle() -> None:
    """Let datagrams on 127.0.0.1 land (the loopback delivers at once; a yield is all)."""
    import time

    time.sleep(0.0005)


def _through(host: Handshake, guest: Handshake, now: list[float], ms: float = 10_000) -> None:
    """Both handshakes polled a frame at a time until through (or `ms` of the clock)."""
    end = now[0] + ms
    while not (host.done and guest.done) and now[0] < end:
        host.poll()
        guest.poll()
        _settle()
        now[0] += FRAME_MS
    assert host.done and guest.done, (host.failure, guest.failure, host.turned_away)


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


STRANGER_IP = "127.0.0.2"  # (all of 127.0.0.0/8 is this machine's loopback)


class _Stranger:
    """A raw socket at the host: it sends what the test writes, and keeps what comes. It
    is another machine than the real guest's (127.0.0.2: the host bars machines)."""

    def __init__(self, port: int, machine: str = STRANGER_IP) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind((machine, 0))
        self.sock.setblocking(False)
        self.to = ("127.0.0.1", port)
        self.sent = 0
        self.got: list[bytes] = []

    @property
    def address(self) -> tuple[str, int]:
        host, port = self.sock.getsockname()
        return (str(host), int(port))

    def send(self, data: bytes) -> None:
        self.sock.sendto(data, self.to)
        self.sent += len(data)

    def take(self) -> list[p.Message]:
        """What came since the last call, decoded."""
        return [p.decode(d)[1] for d in self.take_raw()]

    def take_raw(self) -> list[bytes]:
        """What came since the last call, as it came."""
        new: list[bytes] = []
        while True:
            try:
                new.append(self.sock.recv(2048))
            except BlockingIOError:
                break
        self.got += new
        return new

    def close(self) -> None:
        self.sock.close()


def _guest_sync(roster: Mapping[str, FighterDef], nonce: int = 7) -> p.Sync:
    """A guest's Sync as a real one of this game sends it (no cookie yet)."""
    shake = Handshake(
        _Inbox([]), lambda: 0.0, roster, role=p.GUEST, fighter="tetsu", label="g", delay=2
    )
    return dataclasses.replace(shake.mine, nonce=nonce)


def _twelve(version: int) -> bytes:
    """The smallest Sync-looking datagram: a header of `version`, no body, its CRC."""
    data = struct.pack("<2sBBI", b"CS", version, p.SYNC, 0)
    return data + struct.pack("<I", zlib.crc32(data))


def _poll(shake: Handshake, now: list[float], frames: int = 6) -> None:
    for _ in range(frames):
        _settle()
        shake.poll()
        now[0] += FRAME_MS


def test_nothing_a_stranger_sends_stops_a_host_or_takes_its_slot(
    roster: Mapping[str, FighterDef],
) -> None:
    """The 12-byte Sync of another protocol version (and of this one, cut short), Syncs
    of another game version, fighter data, state encoding or role, and of a fighter this
    game lacks: each is answered (no larger than itself) and the host goes on hosting;
    a real guest then plays."""
    now = [0.0]
    host_side, host = _host(roster, now)
    port = host_side.sock.getsockname()[1]
    strangers: list[_Stranger] = []
    real_side, real = _guest(roster, now, port, "bonbon")
    try:
        first = _Stranger(port)
        strangers.append(first)
        for version in (p.VERSION - 1, p.VERSION, p.VERSION + 1, 0, 255):
            first.send(_twelve(version))
        _poll(host, now)
        assert host.failure is None and host_side.peer is None
        assert first.take() == []  # a Bye (13 bytes) would be more than was sent
        good = _guest_sync(roster)
        cases = [
            ({"version": "9.9.9"}, p.DIFFERENT_VERSION),
            ({"data_digest": b"\x00" * 8}, p.DIFFERENT_DATA),
            ({"encoding_digest": b"\x00" * 8}, p.DIFFERENT_ENCODING),
            ({"fighter": "nobody"}, p.NO_FIGHTER),
            ({"role": p.HOST}, p.SAME_ROLE),
        ]
        for i, (change, reason) in enumerate(cases):
            # Each from a machine of its own: one let go keeps its machine out a while.
            stranger = _Stranger(port, f"127.0.0.{10 + i}")
            strangers.append(stranger)
            sync = dataclasses.replace(good, **change)
            request = p.encode(sync)
            stranger.send(request)
            _poll(host, now)
            (answer,) = stranger.take()  # a cookie, and nothing else
            assert isinstance(answer, p.Cookie) and answer.nonce == sync.nonce
            assert len(stranger.got[-1]) <= len(request)
            assert host_side.peer is None
            stranger.send(p.encode(dataclasses.replace(sync, cookie=answer.cookie)))
            _poll(host, now)
            assert p.Bye(reason) in stranger.take()  # told why
            assert host.failure is None and host_side.peer is None  # and still hosting
            assert host.turned_away
        _through(host, real, now)
        assert host_side.peer == real_side.sock.getsockname()
        assert host.setup().fighters == ("kiko", "bonbon")
    finally:
        for side in (host_side, real_side):
            side.close()
        for stranger in strangers:
            stranger.close()


def test_a_cookie_lets_in_only_the_address_it_was_sent_to(
    roster: Mapping[str, FighterDef],
) -> None:
    """A spoofed source cannot take the slot: it never sees the cookie sent there, and a
    cookie seen elsewhere (or made up, or stale) does not fit its address."""
    from game.net.cookie import COOKIE_PERIOD_MS

    now = [0.0]
    door = GuestDoor(lambda: now[0])
    sent: list[tuple[bytes, tuple[str, int]]] = []

    def answer(data: bytes, address: tuple[str, int]) -> None:
        sent.append((data, address))

    here, there = ("127.0.0.1", 5000), ("127.0.0.1", 5001)
    request = p.encode(_guest_sync(roster))
    assert door.knock(request, here, answer) is False
    ((data, to),) = sent
    message = p.decode(data)[1]
    assert to == here and isinstance(message, p.Cookie) and len(data) < len(request)
    echoed = p.encode(dataclasses.replace(_guest_sync(roster), cookie=message.cookie))
    assert door.knock(echoed, there, answer) is False  # seen by someone else
    made_up = p.encode(dataclasses.replace(_guest_sync(roster), cookie=b"12345678"))
    assert door.knock(made_up, here, answer) is False
    assert door.knock(echoed, here, answer) is True  # from the address it went to
    assert all(len(d) <= len(request) for d, _ in sent)
    now[0] += 2 * COOKIE_PERIOD_MS
    assert door.knock(echoed, here, answer) is False  # stale


def test_a_copied_cookie_does_not_take_a_real_host_slot(roster: Mapping[str, FighterDef]) -> None:
    now = [0.0]
    host_side, host = _host(roster, now)
    port = host_side.sock.getsockname()[1]
    victim, spoofer = _Stranger(port), _Stranger(port)
    try:
        sync = _guest_sync(roster)
        victim.send(p.encode(sync))
        _poll(host, now)
        (cookie,) = victim.take()
        assert isinstance(cookie, p.Cookie)
        spoofer.send(p.encode(dataclasses.replace(sync, cookie=cookie.cookie)))
        _poll(host, now)
        assert host_side.peer is None and host.theirs is None
    finally:
        for side in (host_side, victim, spoofer):
            side.close()


def test_a_ghost_guest_cannot_hold_the_slot_against_a_real_one(
    roster: Mapping[str, FighterDef],
) -> None:
    """Two ghosts re-send a compatible Sync every 200 ms and never complete the
    handshake: one never echoes the cookie (it is never let in), the other does (it is
    let in, then let go after COMPLETE_WITHIN_MS, told so, and kept out). A real guest
    that comes a second later gets in well before it would give up (10 s)."""
    from game.net.online import JOIN_WAIT_MS

    now = [0.0]
    host_side, host = _host(roster, now)
    port = host_side.sock.getsockname()[1]
    dumb, smart = _Stranger(port), _Stranger(port)
    real_side, real = _guest(roster, now, port, "bonbon")
    cookie = p.NO_COOKIE
    held: list[float] = []  # the times the smart ghost held the slot
    try:
        sync = _guest_sync(roster)
        next_send = 0.0
        while not (host.done and real.done) and now[0] < 30_000:
            if now[0] >= next_send:
                dumb.send(p.encode(sync))
                smart.send(p.encode(dataclasses.replace(sync, cookie=cookie)))
                next_send += 200.0
            if now[0] >= 1000.0:
                real.poll()
            host.poll()
            _settle()
            for message in smart.take():
                if isinstance(message, p.Cookie):
                    cookie = message.cookie
            if host_side.peer == smart.address:
                held.append(now[0])
            now[0] += FRAME_MS
        assert host.done and real.done
        assert host_side.peer == real_side.sock.getsockname()
        assert now[0] - 1000.0 < JOIN_WAIT_MS - 3000.0  # in, with time to spare
        assert held and held[-1] - held[0] <= COMPLETE_WITHIN_MS + FRAME_MS
        smart.take()
        assert p.Bye(p.TOO_SLOW) in [p.decode(d)[1] for d in smart.got]
        assert all(isinstance(p.decode(d)[1], p.Cookie) for d in dumb.got)  # only cookies
        # Kept out for a while: the smart ghost's next Syncs are not let in.
        assert held[-1] + BAR_MS > now[0]
    finally:
        for side in (host_side, real_side, dumb, smart):
            side.close()


def test_a_ghost_proving_port_after_port_cannot_hold_the_slot(
    roster: Mapping[str, FighterDef],
) -> None:
    """A cookie proves only that a port receives: one machine proving twelve ports could
    take the slot from each in turn, COMPLETE_WITHIN_MS at a time, for ever (the real
    guest never got in). The host bars the machine it let go, so the real guest, on
    another machine, gets in; and it plays under a token the ghost never saw."""
    from game.net.online import JOIN_WAIT_MS

    now = [0.0]
    host_side, host = _host(roster, now)
    port = host_side.sock.getsockname()[1]
    ghosts = [_Stranger(port) for _ in range(12)]
    cookies = [p.NO_COOKIE] * len(ghosts)
    real_side, real = _guest(roster, now, port, "bonbon")
    seen_tokens: set[int] = set()
    try:
        sync = _guest_sync(roster)
        next_send = 0.0
        while not (host.done and real.done) and now[0] < 30_000:
            if now[0] >= next_send:
                for ghost, cookie in zip(ghosts, cookies, strict=True):
                    ghost.send(p.encode(dataclasses.replace(sync, cookie=cookie)))
                next_send += 200.0
            if now[0] >= 1000.0:
                real.poll()
            host.poll()
            _settle()
            for i, ghost in enumerate(ghosts):
                for data in ghost.take_raw():
                    token, message = p.decode(data)
                    seen_tokens.add(token)
                    if isinstance(message, p.Cookie):
                        cookies[i] = message.cookie
            now[0] += FRAME_MS
        assert host.done and real.done
        assert host_side.peer == real_side.sock.getsockname()
        assert now[0] - 1000.0 < JOIN_WAIT_MS - 3000.0  # in, with time to spare
        assert host.token not in seen_tokens
    finally:
        for side in (host_side, real_side, *ghosts):
            side.close()


def test_a_guest_that_comes_while_a_match_is_on_is_told_the_host_is_playing(
    roster: Mapping[str, FighterDef],
) -> None:
    from game.controllers import IdleController
    from game.net.peer import online_peer
    from game.net.spectate import SpectatorHub

    now = [0.0]
    host_side, host = _host(roster, now)
    hub = SpectatorHub(host_side.send_to, lambda: now[0], roster)
    host_side.others = hub.take
    port = host_side.sock.getsockname()[1]
    first_side, first = _guest(roster, now, port, "tetsu")
    second_side, second = _guest(roster, now, port, "bonbon")
    try:
        _through(host, first, now)
        setup = host.setup()
        peer = online_peer(setup, roster, IdleController(), host_side, lambda: now[0], views=False)
        hub.start(peer.session, setup)
        while second.failure is None and now[0] < 20_000:
            second.poll()
            first.poll()
            _settle()
            peer.frame()
            hub.serve()
            now[0] += FRAME_MS
        assert second.failure == "this host is already playing"
        assert now[0] < 11_000  # told, not left to time out
        assert host_side.peer == first_side.sock.getsockname()  # the match's guest stays
    finally:
        for side in (host_side, first_side, second_side):
            side.close()
