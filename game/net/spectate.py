"""Spectators: watching an online match from a third machine, confirmed inputs only.

The host serves them (`SpectatorHub`, on its own socket beside the player it plays):
a `Watch` with the same version and data is answered with `WatchSetup` (the match as
the handshake agreed it), then every frame each spectator is sent the confirmed input
pairs it has not acknowledged (up to 64 ticks a packet, from its last `WatchAck`), so
loss is covered as for the players, by the next packet. A spectator joining late gets
the match from its first tick and catches up (two ticks a frame while it is behind).

A spectator (`Spectator`) never predicts and never rolls back: it runs a tick only
when both players' inputs for it are confirmed, so what it shows is the match as it
happened, and its replay is the players' replay, byte for byte. What it has it shows
to the end: the host leaving (a Bye) or going silent ends it only once it runs out.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from game import __version__
from game.net import protocol as p
from game.net.handshake import RESEND_MS, THEY_REFUSED, Setup, data_digest, encoding_digest
from game.net.peer import DISCONNECTED_MS
from game.net.transport import Transport
from game.session import MatchSession
from game.sim.fighters import FighterDef
from game.sim.inputs import TickInput
from game.sim.state import GameState

Address = tuple[str, int]
MAX_SPECTATORS = 8
CATCH_UP_AFTER = 6  # ticks buffered: past this a spectator runs two ticks a frame
ASK_FOR_MS = 10_000.0

ASKING, WATCHING, DONE, GONE, REFUSED = "asking", "watching", "done", "gone", "refused"


@dataclass
class Watcher:
    address: Address
    last_heard_ms: float
    session: MatchSession  # the match it watches (a rematch's spectators ask again)
    token: int
    acked: int = -1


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
            if exc.kind == p.WATCH:  # a spectator of another version: told so, in ours
                self.send_to(p.encode(p.Bye(p.DIFFERENT_VERSION)), address)
            else:
                self.dropped += 1
            return
        except p.ProtocolError:
            self.dropped += 1
            return
        now = self.clock()
        watcher = self.watchers.get(address)
        if isinstance(message, p.Watch):
            self._answer(message, address, now)
        elif watcher is None or token != watcher.token:
            self.dropped += 1
        elif isinstance(message, p.WatchAck):
            if message.tick < watcher.session.logged:
                watcher.acked = max(watcher.acked, message.tick)
                watcher.last_heard_ms = now
            else:
                self.dropped += 1  # an acknowledgement of ticks never sent
        elif isinstance(message, p.Bye):
            del self.watchers[address]
        else:
            self.dropped += 1

    def _answer(self, message: p.Watch, address: Address, now: float) -> None:
        reason = None
        if message.version != __version__:
            reason = p.DIFFERENT_VERSION
        elif message.data_digest != self._data:
            reason = p.DIFFERENT_DATA
        elif message.encoding_digest != self._encoding:
            reason = p.DIFFERENT_ENCODING
        if reason is not None:
            self.send_to(p.encode(p.Bye(reason)), address)
            return
        setup, session = self.setup, self.session
        if setup is None or session is None:
            return  # no match yet: it asks again every 200 ms
        watcher = self.watchers.get(address)
        if watcher is None or watcher.token != setup.token:
            if watcher is None and len(self.watchers) >= MAX_SPECTATORS:
                self.dropped += 1
                return
            self.watchers[address] = Watcher(address, now, session, setup.token)
        self.watchers[address].last_heard_ms = now
        answer = p.WatchSetup(
            nonce=message.nonce,
            seed=setup.seed,
            config=setup.config,
            limit=setup.limit or 0,
            token=setup.token,
            fighters=setup.fighters,
            labels=setup.labels,
        )
        self.send_to(p.encode(answer, setup.token), address)

    def serve(self) -> None:
        """Once a frame: what each watcher has not acknowledged of its match's confirmed
        inputs."""
        now = self.clock()
        silent = [a for a, w in self.watchers.items() if now - w.last_heard_ms > DISCONNECTED_MS]
        for address in silent:
            del self.watchers[address]
        for watcher in self.watchers.values():
            session = watcher.session
            confirmed = session.confirmed_tick
            # What it has not acknowledged; or, with all of it, the last pair again (a
            # keep-alive: it may still be catching up, and must not think us gone).
            start = min(watcher.acked + 1, confirmed)
            if start < 0:
                continue
            pairs = session.input_range(start, min(start + p.MAX_INPUTS, confirmed + 1))
            self.send_to(p.encode(p.Confirmed(start, pairs), watcher.token), watcher.address)

    @property
    def caught_up(self) -> bool:
        """Every watcher has every confirmed tick of its match (safe to stop serving)."""
        return all(w.acked >= w.session.confirmed_tick for w in self.watchers.values())


@dataclass
class FeedController:
    """A player's side in a spectator's session: the confirmed inputs as they came."""

    feed: list[TickInput]
    player: int
    label: str

    def buttons(self, state: GameState, player: int) -> int:
        return self.feed[state.tick][self.player]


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
        self.feed: list[TickInput] = []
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
        self._receive(now)
        if self.status == ASKING:
            if now - self.started_ms > ASK_FOR_MS:
                self.status, self.failure = GONE, "no answer from the host"
            elif self._asked_at is None or now - self._asked_at >= RESEND_MS:
                self.transport.send(p.encode(p.Watch(self._nonce, *self._fields())))
                self._asked_at = now
            return False
        if self.status != WATCHING:
            return False
        assert self.session is not None
        starved = self.session.tick >= len(self.feed)  # nothing left to show
        if starved and self.host_left:
            self.status, self.failure = GONE, "the host left"
            return False
        if starved and now - self.last_heard_ms > DISCONNECTED_MS:
            self.status, self.failure = GONE, "the host is gone"
            return False
        self.transport.send(p.encode(p.WatchAck(len(self.feed) - 1), self.token))
        ran = self._run()
        if self.status == DONE:  # through: the host need not serve us any more
            for _ in range(3):
                self.transport.send(p.encode(p.Bye(), self.token))
        return ran

    def _fields(self) -> tuple[bytes, bytes, str]:
        return self._ask.data_digest, self._ask.encoding_digest, self._ask.version

    def _run(self) -> bool:
        session = self.session
        assert session is not None
        ahead = len(self.feed) - session.tick
        ran = False
        for _ in range(2 if ahead > CATCH_UP_AFTER else 1):
            if session.over or (self.limit is not None and session.tick >= self.limit):
                self.status = DONE
                break
            if session.tick >= len(self.feed):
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
        self.token = setup.token
        self.status = WATCHING

    def _take(self, message: p.Confirmed) -> bool:
        """New confirmed pairs, contiguous from what we have; False (dropped) for a gap,
        a change to one we have, or ticks far past the match's length."""
        feed = self.feed
        first, pairs = message.first_tick, message.pairs
        overlap = pairs[: max(0, len(feed) - first)]
        if first > len(feed) or tuple(feed[first : first + len(overlap)]) != overlap:
            self.dropped += 1
            return False
        for pair in pairs[len(feed) - first :]:
            feed.append((pair[0], pair[1]))
        return True
