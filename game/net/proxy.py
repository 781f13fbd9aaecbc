"""A UDP damage proxy: the fake network's damage (latency, jitter, bursty loss,
duplication) on real sockets and the real clock, between a host and whoever joins
through it. This machine's kernel has no netem; this does the same in user space.

    python -m game netplay proxy --listen 7600 --to 127.0.0.1:7500 --preset poor

The joining side connects to the proxy's port; the proxy forwards to the host from a
socket of its own (so the host sees the proxy as its guest) and sends the host's
answers back to the first address that spoke to it.
"""

from __future__ import annotations

import heapq
import random
import select
import socket
import time
from dataclasses import dataclass, field

from game.net.fakenet import PRESETS, Damage, Link
from game.net.udp import MAX_DATAGRAM, Address, open_socket

TO_HOST, TO_GUEST = 0, 1


@dataclass
class DamageProxy:
    listen: socket.socket  # the guest's side
    upstream: socket.socket  # the host's side
    host: Address
    damage: Damage
    seed: int = 0
    guest: Address | None = None
    forwarded: list[int] = field(default_factory=lambda: [0, 0])
    _queue: list[tuple[float, int, int, bytes]] = field(default_factory=list)
    _order: int = 0

    def __post_init__(self) -> None:
        self._links = (
            Link(self.damage, random.Random(self.seed * 2 + 1)),
            Link(self.damage, random.Random(self.seed * 2 + 2)),
        )

    @classmethod
    def open(cls, listen_port: int, host: Address, preset: str, seed: int = 0) -> DamageProxy:
        return cls(open_socket(listen_port), open_socket(0), host, PRESETS[preset], seed)

    @property
    def port(self) -> int:
        return int(self.listen.getsockname()[1])

    def run(self, seconds: float | None = None) -> None:
        """Forward until `seconds` have passed (None: until interrupted)."""
        end = None if seconds is None else time.monotonic() + seconds
        while end is None or time.monotonic() < end:
            self.step(0.001)

    def step(self, wait_s: float) -> None:
        readable, _, _ = select.select([self.listen, self.upstream], [], [], wait_s)
        now = time.monotonic() * 1000.0
        for sock in readable:
            self._take(sock, now)
        while self._queue and self._queue[0][0] <= now:
            _, _, direction, data = heapq.heappop(self._queue)
            self._deliver(direction, data)

    def _take(self, sock: socket.socket, now: float) -> None:
        while True:
            try:
                data, addr = sock.recvfrom(MAX_DATAGRAM + 1)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                continue
            if sock is self.listen:
                if self.guest is None:
                    self.guest = (addr[0], addr[1])
                if (addr[0], addr[1]) != self.guest:
                    continue
                direction = TO_HOST
            else:
                if (addr[0], addr[1]) != self.host:
                    continue
                direction = TO_GUEST
            link = self._links[direction]
            link.sent += 1
            if link.lost_now():
                link.lost += 1
                continue
            copies = 2 if link.rng.random() < link.damage.duplicate else 1
            for _ in range(copies):
                self._order += 1
                heapq.heappush(self._queue, (now + link.delay_ms(), self._order, direction, data))

    def _deliver(self, direction: int, data: bytes) -> None:
        try:
            if direction == TO_HOST:
                self.upstream.sendto(data, self.host)
                self.forwarded[TO_HOST] += 1
            elif self.guest is not None:
                self.listen.sendto(data, self.guest)
                self.forwarded[TO_GUEST] += 1
        except OSError:
            pass  # the far side is gone for now: as a real network would, drop it

    def close(self) -> None:
        self.listen.close()
        self.upstream.close()
