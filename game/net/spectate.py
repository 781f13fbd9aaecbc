"""Spectators: watching an online match from a third machine, confirmed inputs only.

The host serves them (`SpectatorHub`, on its own socket beside the player it plays). A
stranger is not trusted: a `Watch` that does not echo a cookie of its address is
answered with one, smaller than itself, and nothing else (`game.net.cookie`); one that
does, with the same version and data, takes one of `MAX_SPECTATORS` slots (past them it
is told "the host has 8 spectators") and is answered with `WatchSetup` (the match as
the handshake agreed it). Until its first `WatchAck` shows it receives what it is
sent, a spectator gets nothing else, and never more than `UNPROVEN_RATIO` times the
bytes it sent; one that has not acknowledged within 5 s loses its slot. Then each frame
with new confirmed ticks it is sent the pairs it has not acknowledged (up to 64 ticks,
a packet, from its last `WatchAck`: the window), so loss is covered as for the players,
by the next packet, and with nothing new, the same again every `RESEND_MS` (a
keep-alive). A spectator joining late gets the match from its first tick and catches
up (two ticks a frame while it is behind).

The host's socket hears guests too: a `Sync` from another address while a match is on
is told "this host is already playing".

A spectator (`Spectator`) never predicts and never rolls back: it runs a tick only
when both players' inputs for it are confirmed, so what it shows is the match as it
happened, and its replay is the players' replay, byte for byte. What it has it shows
to the end: the host leaving (a Bye) or going silent ends it only once it runs out. It
keeps two bytes a tick of what the host sent, and no tick past the longest match the
rules it was given allow (`longest_match`): a host cannot grow it further.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace

from game import __version__
from game.net import protocol as p
from game.net.cookie import CookieJar, no_larger
from game.net.handshake import (
    MAX_SPECTATORS,
    RESEND_MS,
    THEY_REFUSED,
    Setup,
    data_digest,
    encoding_digest,
)
from game.net.peer import DISCONNECTED_MS
from game.net.transport import Transport
from game.session import MatchSession
from game.sim.constants import ROUND_INTRO_TICKS, ROUND_OVER_TICKS
from game.sim.fighters import FighterDef
from game.sim.state import MAX_MATCH_TICKS, GameState, MatchConfig

Address = tuple[str, int]
CATCH_UP_AFTER = 6  # ticks buffered: past this a spectator runs two ticks a frame
ASK_FOR_MS = 10_000.0
# What a spectator that has not acknowledged anything yet may be sent: this many times
# the bytes it sent (so a spoofed source reflects no amplification).
UNPROVEN_RATIO = 3

ASKING, WATCHING, DONE, GONE, REFUSED = "asking", "watching", "done", "gone", "refused"


def longest_match(config: MatchConfig, limit: int | None) -> int:
    """The most ticks a match under these rules can last: `limit`, or every round (at
    most 2 x rounds_to_win - 1: each gives someone a win) through its intro, its whole
    time and its end, and never past MAX_MATCH_TICKS."""
    rounds = 2 * config.rounds_to_win - 1
    longest = rounds * (ROUND_INTRO_TICKS + config.round_ticks + ROUND_OVER_TICKS + 2) + 2
    return min(limit or longest, longest, MAX_MATCH_TICKS)


@dataclass
class Watcher:
    address: Address
    last_heard_ms: float
    session: MatchSession  # the match it watches (a rematch's spectators ask again)
    token: int
    joined_ms: float = 0.0
    acked: int = -1
    acknowledged: bool = False  # a WatchAck came: it receives what it is sent
    heard_bytes: int = 0  # what it sent (valid packets of its match)
    sent_bytes: int = 0
    sent_through: int = -1  # the last tick sent to it
    resend_at_ms: float = 0.0


@dataclass
class SpectatorHub:
    """The host's side: who watches, and what each still needs."""

    send_to: Callable[[bytes, Address], None]
    clock: Callable[[], float]
    roster: Mapping[str, FighterDef]
    watchers: dict[Address, Watcher] = field(default_factory=dict)
    session: MatchSession | None = None
    setup: Setup | None = None
    dropped: int = 0

    def __post_init__(self) -> None:
        self._data = data_digest(self.roster)
        self._encoding = encoding_digest(self.roster)
        self.cookies = CookieJar(self.clock)

    def start(self, session: MatchSession, setup: Setup) -> None:
        """A match begins: new spectators watch it. Those of the last one are served
        that one to its end (they may still be catching up), then leave."""
        self.session, self.setup = session, setup

    def between_matches(self) -> None:
        """The last match is over, the next not begun: a Watch now waits (it asks again)."""
        self.session, self.setup = None, None

    def close(self) -> None:
        """Tell every spectator the match is over for good (cut short, or the host left)."""
        for watcher in self.watchers.values():
            for _ in range(3):
                self.send_to(p.encode(p.Bye(), watcher.token), watcher.address)
        self.watchers.clear()

    def take(self, data: bytes, address: Address) -> None:
        """A datagram from an address that is not the player's (the socket's overflow)."""
        try:
            token, message = p.decode(data)
        except p.ForeignVersion as exc:
            refusal = p.encode(p.Bye(p.DIFFERENT_VERSION))
            if exc.kind == p.WATCH and no_larger(refusal, data):
                self.send_to(refusal, address)  # another version's spectator: told, in ours
            else:
                self.dropped += 1
            return
        except p.ProtocolError:
            self.dropped += 1
            return
        now = self.clock()
        watcher = self.watchers.get(address)
        if isinstance(message, p.Watch):
            self._answer(message, address, now, data)
        elif isinstance(message, p.Sync):
            self._busy(data, address)
        elif watcher is None or token != watcher.token:
            self.dropped += 1
        elif isinstance(message, p.WatchAck):
            if message.tick <= watcher.sent_through:
                watcher.heard_bytes += len(data)
                watcher.acknowledged = True
                watcher.acked = max(watcher.acked, message.tick)
                watcher.last_heard_ms = now
            else:
                self.dropped += 1  # an acknowledgement of ticks never sent
        elif isinstance(message, p.Bye):
            del self.watchers[address]
        else:
            self.dropped += 1

    def _busy(self, data: bytes, address: Address) -> None:
        """A guest's Sync from an address that is not the player's: while a match is on,
        it is told the host is playing (in one datagram smaller than the Sync)."""
        refusal = p.encode(p.Bye(p.BUSY))
        if self.session is not None and no_larger(refusal, data):
            self.send_to(refusal, address)
        else:
            self.dropped += 1  # (a handshake is on: the slot may free, it asks again)

    def _answer(self, message: p.Watch, address: Address, now: float, data: bytes) -> None:
        reason = None
        if message.version != __version__:
            reason = p.DIFFERENT_VERSION
        elif message.data_digest != self._data:
            reason = p.DIFFERENT_DATA
        elif message.encoding_digest != self._encoding:
            reason = p.DIFFERENT_ENCODING
        if reason is not None:
            self.send_to(p.encode(p.Bye(reason)), address)  # (13 bytes: less than a Watch)
            return
        if not self.cookies.fits(message.cookie, address):
            challenge = self.cookies.answer(message.nonce, address)
            if no_larger(challenge, data):  # (always: a Cookie is smaller than a Watch)
                self.send_to(challenge, address)
            return
        setup, session = self.setup, self.session
        if setup is None or session is None:
            return  # no match yet: it asks again every 200 ms
        watcher = self.watchers.get(address)
        if watcher is None or watcher.token != setup.token:
            if watcher is None and len(self.watchers) >= MAX_SPECTATORS:
                self.dropped += 1
                self.send_to(p.encode(p.Bye(p.FULL)), address)  # (less than a Watch)
                return
            watcher = Watcher(address, now, session, setup.token, joined_ms=now)
            self.watchers[address] = watcher
        watcher.heard_bytes += len(data)
        watcher.last_heard_ms = now
        answer = p.WatchSetup(
            nonce=message.nonce,
            seed=setup.seed,
            config=setup.config,
            limit=setup.limit or 0,
            token=setup.token,
            fighters=setup.fighters,
            labels=setup.labels,
        )
        self._send(watcher, p.encode(answer, setup.token))

    def _send(self, watcher: Watcher, data: bytes) -> bool:
        """Send `data` to `watcher`, unless it has not acknowledged anything yet and this
        would take what it was sent past UNPROVEN_RATIO times what it sent."""
        if not watcher.acknowledged and (
            watcher.sent_bytes + len(data) > UNPROVEN_RATIO * watcher.heard_bytes
        ):
            self.dropped += 1
            return False
        watcher.sent_bytes += len(data)
        self.send_to(data, watcher.address)
        return True

    def serve(self) -> None:
        """Once a frame: to each watcher that has acknowledged, what it has not yet of its
        match's confirmed inputs (the window from its last ack), when there is something
        new or a resend is due."""
        now = self.clock()
        gone = [
            a
            for a, w in self.watchers.items()
            if now - w.last_heard_ms > DISCONNECTED_MS
            or (not w.acknowledged and now - w.joined_ms > DISCONNECTED_MS)
        ]
        for address in gone:
            del self.watchers[address]
        for watcher in self.watchers.values():
            session = watcher.session
            confirmed = session.confirmed_tick
            if not watcher.acknowledged or confirmed < 0:
                continue
            start = watcher.acked + 1
            stop = min(start + p.MAX_INPUTS, confirmed + 1)
            due = now >= watcher.resend_at_ms
            if start >= stop:
                if not due:
                    continue
                # It has all: the last pair again, a keep-alive (it may still be catching
                # up, and must not think us gone).
                start, stop = confirmed, confirmed + 1
            elif stop - 1 <= watcher.sent_through and not due:
                continue  # nothing new since the last packet, which is not lost yet
            pairs = session.input_range(start, stop)
            if self._send(watcher, p.encode(p.Confirmed(start, pairs), watcher.token)):
                watcher.sent_through = max(watcher.sent_through, stop - 1)
                watcher.resend_at_ms = now + RESEND_MS

    @property
    def caught_up(self) -> bool:
        """Every watcher has every confirmed tick of its match (safe to stop serving)."""
        return all(w.acked >= w.session.confirmed_tick for w in self.watchers.values())


@dataclass
class FeedController:
    """A player's side in a spectator's session: the confirmed inputs as they came (two
    bytes a tick, p1's then p2's)."""

    feed: bytearray
    player: int
    label: str

    def buttons(self, state: GameState, player: int) -> int:
        return self.feed[2 * state.tick + self.player]


class Spectator:
    """The spectator's side: ask, then run the match as its confirmed inputs arrive."""

    def __init__(
        self,
        transport: Transport,
        clock: Callable[[], float],
        roster: Mapping[str, FighterDef],
        *,
        views: bool = True,
        rng: random.Random | None = None,
    ) -> None:
        self.transport = transport
        self.clock = clock
        self.roster = roster
        self.views = views
        self._rng = rng or random.SystemRandom()
        self.status = ASKING
        self.failure = ""
        self.session: MatchSession | None = None
        self.limit: int | None = None
        self.token = 0
        self.feed = bytearray()  # the confirmed inputs received, two bytes a tick
        self.most_ticks = 0  # the longest the match can be: the feed's bound
        self.dropped = 0
        self.waits = 0
        self.host_left = False  # a Bye came: show what is here, then stop
        self.started_ms = clock()
        self.last_heard_ms = self.started_ms
        self._nonce = self._rng.getrandbits(32)
        self._asked_at: float | None = None
        self._ask = p.Watch(0, data_digest(roster), encoding_digest(roster), __version__)

    def frame(self) -> bool:
        """One frame; True if a tick ran."""
        now = self.clock()
        if self.status in (DONE, GONE, REFUSED):
            return False
        asked = self.status == ASKING
        self._receive(now)
        if asked and self.status == WATCHING:
            # The setup came: acknowledge it (the host sends inputs only once it knows
            # they reach us), and run from the next frame, when they are here.
            self.transport.send(p.encode(p.WatchAck(-1), self.token))
            return False
        if self.status == ASKING:
            if now - self.started_ms > ASK_FOR_MS:
                self.status, self.failure = GONE, "no answer from the host"
            elif self._asked_at is None or now - self._asked_at >= RESEND_MS:
                self.transport.send(p.encode(replace(self._ask, nonce=self._nonce)))
                self._asked_at = now
            return False
        if self.status != WATCHING:
            return False
        assert self.session is not None
        starved = self.session.tick >= self.received  # nothing left to show
        if starved and self.host_left:
            self.status, self.failure = GONE, "the host left"
            return False
        if starved and now - self.last_heard_ms > DISCONNECTED_MS:
            self.status, self.failure = GONE, "the host is gone"
            return False
        self.transport.send(p.encode(p.WatchAck(self.received - 1), self.token))
        ran = self._run()
        if self.status == DONE:  # through: the host need not serve us any more
            for _ in range(3):
                self.transport.send(p.encode(p.Bye(), self.token))
        return ran

    @property
    def received(self) -> int:
        """Ticks of confirmed inputs received (from tick 0 on, without a gap)."""
        return len(self.feed) // 2

    def _run(self) -> bool:
        session = self.session
        assert session is not None
        ahead = self.received - session.tick
        ran = False
        for _ in range(2 if ahead > CATCH_UP_AFTER else 1):
            if session.over or (self.limit is not None and session.tick >= self.limit):
                self.status = DONE
                break
            if session.tick >= self.received:
                self.waits += 1
                break
            session.advance()
            ran = True
        if session.over or (self.limit is not None and session.tick >= self.limit):
            self.status = DONE
        return ran

    def _receive(self, now: float) -> None:
        for data in self.transport.receive():
            try:
                token, message = p.decode(data)
            except p.ForeignVersion as exc:
                self.status, self.failure = (
                    REFUSED,
                    (
                        f"the host runs a different version of Chibi Shock (it speaks protocol "
                        f"{exc.version}, this game {p.VERSION})"
                    ),
                )
                return
            except p.ProtocolError:
                self.dropped += 1
                continue
            if isinstance(message, p.Bye) and message.reason == p.LEAVING and token == self.token:
                # The host is through (or gone): what is here already is still shown.
                self.host_left = True
            elif isinstance(message, p.Bye) and message.reason != p.LEAVING:
                self.status, self.failure = REFUSED, THEY_REFUSED[message.reason]
                return
            elif isinstance(message, p.Cookie) and message.nonce == self._nonce:
                if self.status == ASKING:  # the host's proof of our address: ask with it
                    self._ask = replace(self._ask, cookie=message.cookie)
                    self._asked_at = None
            elif isinstance(message, p.WatchSetup) and message.nonce == self._nonce:
                if self.status == ASKING:
                    self._begin(message)
                self.last_heard_ms = now
            elif isinstance(message, p.Confirmed) and token == self.token and self.token:
                if self._take(message):
                    self.last_heard_ms = now
            else:
                self.dropped += 1

    def _begin(self, setup: p.WatchSetup) -> None:
        if any(f not in self.roster for f in setup.fighters):
            self.status, self.failure = REFUSED, THEY_REFUSED[p.NO_FIGHTER]
            return
        controllers = [FeedController(self.feed, i, setup.labels[i]) for i in (0, 1)]
        self.session = MatchSession(
            self.roster,
            setup.fighters,
            controllers,
            seed=setup.seed,
            config=setup.config,
            views=self.views,
        )
        self.limit = setup.limit or None
        self.most_ticks = longest_match(setup.config, self.limit)
        self.token = setup.token
        self.status = WATCHING

    def _take(self, message: p.Confirmed) -> bool:
        """New confirmed pairs, contiguous from what we have, up to the longest the match
        can be (past it, nothing is kept); False (dropped) for a gap, a change to one we
        have, or nothing but ticks past that."""
        feed, have = self.feed, self.received
        first = message.first_tick
        flat = bytes(b for pair in message.pairs for b in pair)
        overlap = flat[: max(0, 2 * (have - first))]
        if (
            first > have
            or feed[2 * first : 2 * first + len(overlap)] != overlap
            or first >= self.most_ticks
        ):
            self.dropped += 1
            return False
        feed += flat[len(overlap) : 2 * (self.most_ticks - first)]
        return True
