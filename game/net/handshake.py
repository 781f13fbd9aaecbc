"""The handshake before an online match: a few sync round trips, each echoing a fresh
random nonce (GGPO's five), that also carry what the two sides must agree on.

Each side sends `Sync` (its nonce, version, digests, fighter, who plays it; the host its
seed and rules too) every 200 ms until the peer echoes that nonce, then at once the next
with a new nonce; it answers every `Sync` it gets with `SyncReply`. It is through when
five of its own have been echoed and it has the peer's. A guest that gets a `Cookie`
for its nonce (a host on a real socket lets in only an address that echoes one: see
`game.net.door`) sends its `Sync` again at once with it, and every one after.

Whatever differs that must not (the game version, the fighter data, the state encoding,
both sides hosting) is said in one line on both sides: each checks the other's `Sync`
itself. The handshake ends there, but for a host that can take another guest
(`forget_peer`: one on a real socket): it tells that guest why (a `Bye`), notes it
(`turned_away`) and goes on hosting, as it does when its guest leaves: a stranger cannot
stop it. Such a host also lets go of a guest that went silent, or that has not completed
the handshake `COMPLETE_WITHIN_MS` after it came (telling it so), so one that keeps the
handshake going without ever completing it cannot hold the slot.

Once through, `setup()` says what the match is: the host plays p1 and its seed and
rules win; each side plays the fighter it picked.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace

from game import __version__
from game.net import protocol as p
from game.net.transport import Transport
from game.replay import derived_digest
from game.sim.encoding import digest
from game.sim.fighters import FighterDef
from game.sim.state import MatchConfig, checksum, new_game

ROUND_TRIPS = 5
RESEND_MS = 200.0
# A host lets go of a guest this long silent in the handshake (it may take another); a
# guest gives up on a host that answered, then went this long silent.
FORGET_AFTER_MS = 5000.0
# A host that can take another lets go of a guest whose handshake has not completed this
# long after its first packet: five round trips take 1.3 s on the fake network's `poor`
# preset, 3.2 s on `terrible` (500 ms round trips, 15 % loss), 4.3 s at worst in 40 tries.
COMPLETE_WITHIN_MS = 6000.0
MAX_SPECTATORS = 8  # a host serves at most this many
# What a side is told when the other refuses the match.
THEY_REFUSED = {
    p.LEAVING: "the other side left",
    p.DIFFERENT_VERSION: "the other side runs a different version of Chibi Shock",
    p.DIFFERENT_DATA: (
        "the other side has different fighter data (both need the same version's assets)"
    ),
    p.DIFFERENT_ENCODING: (
        "the other side computes a different state from the same data (its "
        "floating-point maths differ), so a match could not stay in sync"
    ),
    p.SAME_ROLE: "both sides are hosting, or both joining: one hosts, the other joins",
    p.NO_FIGHTER: "the other side does not have the fighter picked here",
    p.BUSY: "this host is already playing",
    p.FULL: f"the host has {MAX_SPECTATORS} spectators",
    p.TOO_SLOW: (
        f"the host let this handshake go: it did not complete in "
        f"{COMPLETE_WITHIN_MS / 1000:g} s (a poor link?)"
    ),
}


def data_digest(roster: Mapping[str, FighterDef]) -> bytes:
    """8 bytes over every fighter: its files' digest and what loading derived from them."""
    rows = tuple(
        (name, roster[name].digest, derived_digest(roster[name])) for name in sorted(roster)
    )
    return bytes.fromhex(digest(rows))[:8]


def encoding_digest(roster: Mapping[str, FighterDef]) -> bytes:
    """8 bytes: the checksum of a fresh match's state (the encoding and its numbers)."""
    first = min(roster)
    return bytes.fromhex(checksum(new_game(roster, (first, first), seed=0)))


@dataclass(frozen=True)
class Setup:
    """What the two sides agreed to play."""

    seed: int
    config: MatchConfig
    fighters: tuple[str, str]
    labels: tuple[str, str]  # who plays p1, p2 (as replays record it)
    delays: tuple[int, int]  # each side's input delay
    local: int  # the player this side plays
    token: int  # the session token every packet of the match carries
    limit: int | None = None  # the tick the match stops at (None: when it is over)


class Handshake:
    """Run `poll()` once a frame until `done` or `failure`."""

    def __init__(
        self,
        transport: Transport,
        clock: Callable[[], float],
        roster: Mapping[str, FighterDef],
        *,
        role: int,
        fighter: str,
        label: str,
        delay: int,
        seed: int = 0,
        config: MatchConfig | None = None,
        limit: int | None = None,
        rng: random.Random | None = None,
        previous_token: int = 0,
        forget_peer: Callable[[], None] | None = None,
    ) -> None:
        """`seed`, `config` and `limit` (stop at this tick) count only for the host.
        `previous_token`: a rematch's, the last match's token (a Bye under it says the
        other side left). `forget_peer`: a host's, to let go of its guest (it went silent,
        it was turned away, it took too long) so another may come."""
        if fighter not in roster:
            raise ValueError(f"no fighter {fighter!r}")
        self.transport = transport
        self.clock = clock
        self.roster = roster
        self._rng = rng or random.SystemRandom()
        self.mine = p.Sync(
            nonce=0,
            role=role,
            delay=delay,
            seed=seed,
            config=config or MatchConfig(),
            limit=limit or 0,
            data_digest=data_digest(roster),
            encoding_digest=encoding_digest(roster),
            version=__version__,
            fighter=fighter,
            label=_text(label),
        )
        self.theirs: p.Sync | None = None
        self.echoed = 0
        self.failure: str | None = None
        self.turned_away = ""  # a host's: the last guest it turned away, and why
        self.dropped = 0
        self._nonce = self._new_nonce()
        self._sent_at: float | None = None
        # The session token: the host draws it, the guest takes it from the host's
        # packets; every packet of the match carries it.
        self.token = self._rng.getrandbits(32) | 1 if role == p.HOST else 0
        self.previous_token = previous_token
        self._forget_peer = forget_peer
        self._heard_ms: float | None = None  # the last valid packet from the peer
        self._met_ms: float | None = None  # the first, from this peer

    @property
    def done(self) -> bool:
        return (
            self.failure is None
            and self.echoed >= ROUND_TRIPS
            and self.theirs is not None
            and self.token != 0
        )

    def poll(self) -> None:
        """Take what arrived, answer it, send our next `Sync` when due. Once through it
        goes on answering the peer's (until the match's peer takes the transport)."""
        if self.failure is not None:
            return
        now = self.clock()
        resend = self._sent_at is None or now - self._sent_at >= RESEND_MS
        for data in self.transport.receive():
            try:
                token, message = p.decode(data)
            except p.ForeignVersion as exc:
                self._refuse(
                    p.DIFFERENT_VERSION,
                    f"the other side runs a different version of Chibi Shock (it speaks "
                    f"protocol {exc.version}, this game {p.VERSION})",
                )
                return
            except p.ProtocolError:
                self.dropped += 1
                continue
            self._heard_ms = now
            self._met_ms = now if self._met_ms is None else self._met_ms
            if self.mine.role == p.GUEST and token and isinstance(message, p.Sync | p.SyncReply):
                self.token = token
            if isinstance(message, p.Cookie):
                if self.mine.role == p.GUEST and message.nonce == self._nonce:
                    self.mine = replace(self.mine, cookie=message.cookie)
                    resend = True  # at once: the host lets us in on this one
                continue
            if isinstance(message, p.Sync):
                refusal = self._mismatch(message)
                if refusal is not None:
                    self._refuse(*refusal)
                    return
                self.theirs = message
                self.transport.send(p.encode(p.SyncReply(message.nonce), self.token))
            elif isinstance(message, p.Bye) and (
                message.reason != p.LEAVING
                or (token and token in (self.token, self.previous_token))
            ):
                # Refused, or gone (a Bye of this handshake, or of the match before it).
                if self._forget_peer is not None:  # a host: the next guest may stay
                    self.turned_away = f"a guest that gave up ({THEY_REFUSED[message.reason]})"
                    self._let_go()
                else:
                    self.failure = THEY_REFUSED[message.reason]
                return
            elif isinstance(message, p.SyncReply) and message.nonce == self._nonce:
                self.echoed += 1
                self._nonce = self._new_nonce()
                resend = True
            # Anything else (the peer through already, sending inputs) waits for the match.
        if resend and self.echoed < ROUND_TRIPS:
            self.transport.send(p.encode(replace(self.mine, nonce=self._nonce), self.token))
            self._sent_at = now
        heard, met = self._heard_ms, self._met_ms
        quiet = heard is not None and now - heard > FORGET_AFTER_MS
        slow = met is not None and now - met > COMPLETE_WITHIN_MS
        if self._forget_peer is not None and (quiet or slow) and not self.done:
            # The guest went quiet in the handshake, or keeps it going without completing
            # it: wait for another.
            if not quiet:
                self._tell(p.TOO_SLOW)
                self.turned_away = (
                    f"a guest that did not complete the handshake in "
                    f"{COMPLETE_WITHIN_MS / 1000:g} s"
                )
            self._let_go()
        elif quiet and self.theirs is not None and not self.done:
            # It was in this handshake with us, and went (killed, a cable: no Bye).
            other = "host" if self.mine.role == p.GUEST else "other side"
            self.failure = f"the {other} went silent in the middle of the handshake"

    def leave(self) -> None:
        """Tell the other side this one is going (under this handshake's token and the
        last match's: it may still be in either)."""
        for token in {self.token, self.previous_token} - {0} or {0}:
            for _ in range(3):
                self.transport.send(p.encode(p.Bye(), token))

    def _mismatch(self, theirs: p.Sync) -> tuple[int, str] | None:
        """(reason, the line to show) if the two games cannot play each other."""
        mine = self.mine
        if theirs.version != mine.version:
            return p.DIFFERENT_VERSION, (
                f"the other side runs a different version of Chibi Shock "
                f"({theirs.version}; this is {mine.version})"
            )
        if theirs.data_digest != mine.data_digest:
            return p.DIFFERENT_DATA, THEY_REFUSED[p.DIFFERENT_DATA]
        if theirs.encoding_digest != mine.encoding_digest:
            return p.DIFFERENT_ENCODING, THEY_REFUSED[p.DIFFERENT_ENCODING]
        if theirs.role == mine.role:
            both = "hosting" if mine.role == p.HOST else "joining"
            return p.SAME_ROLE, f"both sides are {both}: one hosts, the other joins"
        if theirs.fighter not in self.roster:
            return p.NO_FIGHTER, (
                f"the other side picked a fighter this game does not have ({theirs.fighter})"
            )
        return None

    def _refuse(self, reason: int, line: str) -> None:
        """Tell the peer why (three copies: one may be lost); fail with `line`, or, a host
        that can take another guest, note it and wait for the next."""
        self._tell(reason)
        if self._forget_peer is not None:
            self.turned_away = line
            self._let_go()
        else:
            self.failure = line

    def _tell(self, reason: int) -> None:
        for _ in range(3):
            self.transport.send(p.encode(p.Bye(reason), self.token))

    def _let_go(self) -> None:
        """A host's: this guest is not the one; start again for the next."""
        if self._forget_peer is not None:
            self._forget_peer()
        self.theirs, self.echoed, self._heard_ms, self._met_ms = None, 0, None, None
        self._nonce = self._new_nonce()
        self._sent_at = None
        # A new token: the one let go has seen this one, and must not be able to speak
        # into the next guest's match under it.
        self.token = self._rng.getrandbits(32) | 1

    def setup(self) -> Setup:
        """The match both sides will play (once `done`)."""
        theirs = self.theirs
        if not self.done or theirs is None:
            raise RuntimeError("the handshake is not through")
        host, guest = (self.mine, theirs) if self.mine.role == p.HOST else (theirs, self.mine)
        return Setup(
            seed=host.seed,
            config=host.config,
            fighters=(host.fighter, guest.fighter),
            labels=(host.label, guest.label),
            delays=(host.delay, guest.delay),
            local=0 if self.mine.role == p.HOST else 1,
            token=self.token,
            limit=host.limit or None,
        )

    def _new_nonce(self) -> int:
        return self._rng.getrandbits(32)


def _text(label: str) -> str:
    """A label as a `Sync` carries it: printable ASCII without spaces, 1 to 32 chars."""
    kept = "".join(c if "!" <= c <= "~" else "_" for c in label)[: p.MAX_TEXT]
    return kept or "player"
