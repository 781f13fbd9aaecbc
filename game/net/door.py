"""The host's door: which stranger takes its one guest slot.

A host's socket hears anyone. While it has no guest, every `Sync` that comes knocks
here: one that does not echo a cookie of its address is answered with one (smaller
than itself) and nothing else; one that does is let in, and the handshake takes it
from there (it turns away a game that differs, with its reason, and goes on hosting).
A `Sync` of another protocol version is told so (a `Bye` in ours, which that game names
as another version) when the `Bye` is no larger than it, and nothing is kept.

A guest the handshake let go (it differed, it went silent, it did not complete in
time) is not let in again for `BAR_MS`, so one that keeps coming back cannot hold the
slot against the next. Barred is its machine (the IP address), not only its port: a
cookie proves only that a port receives, and one machine proving port after port
could otherwise hold the slot for ever, `COMPLETE_WITHIN_MS` at a time. At most
`MAX_BARRED` machines are remembered, the oldest forgotten first.
"""

from __future__ import annotations

from collections.abc import Callable

from game.net import protocol as p
from game.net.cookie import Address, CookieJar, no_larger

BAR_MS = 10_000.0
MAX_BARRED = 16


class GuestDoor:
    def __init__(self, clock: Callable[[], float], cookies: CookieJar | None = None) -> None:
        self.clock = clock
        self.cookies = cookies or CookieJar(clock)
        self._barred: dict[str, float] = {}  # a machine's IP address -> until (ms)
        self.turned_away = ""  # the last guest turned away here, and why

    def knock(
        self, data: bytes, address: Address, answer: Callable[[bytes, Address], None]
    ) -> bool | None:
        """True: let `address` in (the slot is its). False: a `Sync` not let in (answered
        if it is to be). None: not a `Sync`, not the door's to take."""
        try:
            _token, message = p.decode(data)
        except p.ForeignVersion as exc:
            if exc.kind != p.SYNC:
                return None  # (a spectator's Watch of another version: the hub's to answer)
            refusal = p.encode(p.Bye(p.DIFFERENT_VERSION))
            if no_larger(refusal, data):
                answer(refusal, address)
            self.turned_away = (
                f"a guest of another version of Chibi Shock (it speaks protocol {exc.version}, "
                f"this game {p.VERSION})"
            )
            return False
        except p.ProtocolError:
            return None
        if not isinstance(message, p.Sync):
            return None
        if self._is_barred(address):
            return False
        if not self.cookies.fits(message.cookie, address):
            challenge = self.cookies.answer(message.nonce, address)
            if no_larger(challenge, data):  # (always: a Sync is three times a Cookie)
                answer(challenge, address)
            return False
        return True

    def bar(self, address: Address) -> None:
        """Let go of `address`: its machine is not let in again for `BAR_MS`."""
        machine = address[0]
        self._barred.pop(machine, None)
        self._barred[machine] = self.clock() + BAR_MS
        while len(self._barred) > MAX_BARRED:
            del self._barred[next(iter(self._barred))]  # the oldest

    def _is_barred(self, address: Address) -> bool:
        machine = address[0]
        until = self._barred.get(machine)
        if until is not None and self.clock() >= until:
            del self._barred[machine]
            return False
        return until is not None
