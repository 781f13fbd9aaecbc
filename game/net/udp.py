"""The plain UDP transport: one non-blocking socket, one peer address.

Everything from any other address is dropped and counted, as is anything bigger than
our largest message could be. A host does not know its peer's address until it hears
from it: while it has none, each `Sync` knocks at its `door` (`game.net.door`), which
lets in only an address that has shown it receives there (it echoed a cookie); from
then on only that one, until `forget()`.
"""

from __future__ import annotations

import socket
from collections.abc import Callable
from dataclasses import dataclass

from game.net.door import GuestDoor
from game.sim.tables import clip

DEFAULT_PORT = 7500
MAX_DATAGRAM = 512  # our biggest message (64 inputs, or a Sync) is under 200 bytes
MAX_PER_POLL = 256  # datagrams taken in one receive(): a flood cannot stall a frame
Address = tuple[str, int]


class NetError(ValueError):
    """A socket that cannot be opened, an address that does not resolve: one line."""


@dataclass
class UdpTransport:
    sock: socket.socket
    peer: Address | None = None
    door: GuestDoor | None = None  # a host's: who may become the peer
    # What comes from other addresses goes here if set (a host's spectators), else is
    # counted and dropped.
    others: Callable[[bytes, Address], None] | None = None
    foreign: int = 0  # from another address (or not let in while waiting)
    oversized: int = 0
    send_errors: int = 0

    def send(self, data: bytes) -> None:
        if self.peer is None:
            return
        try:
            self.sock.sendto(data, self.peer)
        except OSError:
            self.send_errors += 1  # unreachable for now: the link watch will say so

    def send_to(self, data: bytes, address: Address) -> None:
        """A datagram to someone else than the peer (a spectator)."""
        try:
            self.sock.sendto(data, address)
        except OSError:
            self.send_errors += 1

    def receive(self) -> list[bytes]:
        got: list[bytes] = []
        for _ in range(MAX_PER_POLL):
            try:
                data, addr = self.sock.recvfrom(MAX_DATAGRAM + 1)
            except (BlockingIOError, InterruptedError):
                break
            except OSError:
                continue  # an ICMP error for an earlier send (port unreachable)
            address = (addr[0], addr[1])
            if len(data) > MAX_DATAGRAM:
                self.oversized += 1
                continue
            if self.peer is None and self.door is not None:
                let_in = self.door.knock(data, address, self.send_to)
                if let_in:
                    self.peer = address
                elif let_in is not None:  # a Sync turned away (answered if due)
                    self.foreign += 1
                    continue
            if address != self.peer:
                if self.others is not None:
                    self.others(data, address)
                else:
                    self.foreign += 1
                continue
            got.append(data)
        return got

    def forget(self) -> None:
        """A host lets go of its guest (it may take another); the door keeps that one out
        for a while, so it cannot hold the slot by coming back."""
        if self.peer is not None and self.door is not None:
            self.door.bar(self.peer)
        self.peer = None

    def close(self) -> None:
        self.sock.close()


def open_socket(port: int, host: str = "") -> socket.socket:
    """A non-blocking UDP socket bound to `port` (0: any free one)."""
    if not 0 <= port <= 65535:
        raise NetError(f"--port: {port} is not a port (0 to 65535)")
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        sock.bind((host, port))
    except OSError as exc:
        sock.close()
        raise NetError(f"cannot listen on UDP port {port}: {exc.strerror}") from None
    sock.setblocking(False)
    return sock


def resolve(text: str, default_port: int = DEFAULT_PORT) -> Address:
    """ "HOST:PORT" (or "HOST", the default port) as an IPv4 address and port."""
    if text.startswith("[") or text.count(":") > 1:
        raise NetError(f"{clip(text)!r}: IPv6 addresses are not supported yet; type an IPv4 one")
    host, sep, port_text = text.rpartition(":")
    if not sep:
        host, port_text = text, str(default_port)
    digits = port_text.isascii() and port_text.isdigit()  # ("²".isdigit() is True)
    if not host or not digits or not 0 < int(port_text) <= 65535:
        raise NetError(f"{clip(text)!r} is not an address like 192.168.1.20:{default_port}")
    try:
        infos = socket.getaddrinfo(host, int(port_text), socket.AF_INET, socket.SOCK_DGRAM)
    except (OSError, UnicodeError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise NetError(f"cannot find the host {clip(host)!r}: {reason}") from None
    address = infos[0][4]
    return (str(address[0]), int(address[1]))


def show(address: Address | None) -> str:
    return "?" if address is None else f"{address[0]}:{address[1]}"


def local_address() -> str:
    """This machine's address on its network, as a friend on the LAN would type it
    (the address the route out goes from; no packet is sent); 127.0.0.1 without one."""
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        probe.connect(("192.0.2.1", 9))  # TEST-NET-1: a route is looked up, nothing sent
        return str(probe.getsockname()[0])
    except OSError:
        return "127.0.0.1"
    finally:
        probe.close()
