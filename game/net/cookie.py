"""Cookies: how a host tells an address that receives what it is sent from one that is
only written on a packet (a spoofed source), keeping nothing per stranger (DTLS's
HelloVerifyRequest, TCP's SYN cookies).

A request (a guest's `Sync`, a spectator's `Watch`) from an address that has not shown
yet that it receives there is answered with a `Cookie`: 8 bytes of a keyed hash of that
address and the time, in a datagram smaller than the request, so whoever wrote another
address on a packet gets no more sent there than it sent. A request that echoes the
cookie comes from someone who received it at that address: only such a one takes a
slot, a buffer, or answers larger than itself. The key is drawn per process; a cookie
stays good for one to two periods, so a host never needs to remember what it gave.
"""

from __future__ import annotations

import hashlib
import hmac
import os
from collections.abc import Callable

from game.net import protocol as p

Address = tuple[str, int]
COOKIE_PERIOD_MS = 30_000.0


class CookieJar:
    """Makes and checks the cookies of one host (its key, its clock in ms)."""

    def __init__(self, clock: Callable[[], float], key: bytes | None = None) -> None:
        self.clock = clock
        self._key = key if key is not None else os.urandom(16)

    def cookie(self, address: Address) -> bytes:
        """The cookie of `address` now."""
        return self._of(address, int(self.clock() // COOKIE_PERIOD_MS))

    def fits(self, cookie: bytes, address: Address) -> bool:
        """Whether `cookie` is one this host gave `address` (this period or the last)."""
        period = int(self.clock() // COOKIE_PERIOD_MS)
        return any(hmac.compare_digest(cookie, self._of(address, t)) for t in (period, period - 1))

    def answer(self, nonce: int, address: Address) -> bytes:
        """The `Cookie` datagram for a request with `nonce` from `address`."""
        return p.encode(p.Cookie(nonce, self.cookie(address)))

    def _of(self, address: Address, period: int) -> bytes:
        data = f"{address[0]}|{address[1]}|{period}".encode()
        return hashlib.blake2b(data, key=self._key, digest_size=p.COOKIE_BYTES).digest()


def no_larger(answer: bytes, request: bytes) -> bool:
    """An answer to an address not shown to receive there may be sent only if it is no
    larger than the request (no amplification, whatever source the request names)."""
    return len(answer) <= len(request)
