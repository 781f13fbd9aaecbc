"""The rollback peer: GGPO's model of online play, on a `MatchSession`.

Each frame (`frame()`, once per frame of the caller's loop) the peer:

1. takes every datagram that arrived (`Transport.receive`); one that does not decode, or
   that gives inputs no honest peer could send (a confirmed tick changed, a gap, ticks
   far ahead) is dropped and counted, and nothing else happens;
2. writes the peer's new inputs into the session's log; if any differs from what was
   predicted for a tick already run, it rolls the session back to that tick and
   re-simulates up to where it was (the session's event log cancels what was undone, so
   nothing shows or sounds twice);
3. watches the link: 750 ms without a packet and it is *interrupted* (the match waits
   once prediction runs out, the HUD counts down), 5000 ms and it is *disconnected*;
4. runs the next tick, unless that would put it more than 8 ticks past the peer's last
   input (then it waits: prediction is GGPO's repeat-the-last-input, and 8 is GGPO's
   window) or the match is over or at its tick limit;
5. sends one packet of every local input the peer has not acknowledged (up to 64 ticks,
   the last tick it has from the peer as the acknowledgement), so loss is covered by the
   next packet, never by a resend timer; every 100 ms a numbered quality report (how far
   ahead this side runs, a timestamp the peer echoes for the ping); every 60 ticks the
   checksum of a *confirmed* tick, compared with the peer's for desync detection; a
   difference stops this side with DESYNC and tells the peer (`Desynced`), which stops
   too, whichever direction's checksum was wrong.

Local inputs go out `delay` ticks ahead (0 to 4): what the local controller gives while
tick t runs is this side's input for tick t + delay, so the peer has it sooner and has
to predict less. `frame_ms()` is how long the caller's next frame should last: the side
that runs ahead (the frame advantage both sides measure, averaged over 32 frames) slows
down by up to 10 %, smoothly, instead of freezing.

The peer reads time only through the `clock` it is given (ms): the fake network's
virtual clock in tests, the monotonic clock in the game. It writes no files: a desync
is reported (`desync`), the caller writes the dumps.

What it keeps grows with the match only in the session's input log (what a replay
needs): the inputs planned and received are dropped once the peer has them and the
session has run them, and of its rollbacks it keeps counts and the last
`ROLLBACKS_KEPT` (the F1 panel's last second, the benchmark's spread).
"""

from __future__ import annotations

import statistics
import time
from collections import deque
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from game.net import protocol as p
from game.net.handshake import Setup
from game.net.transport import Transport
from game.session import Controller, MatchSession
from game.sim.constants import TICK_HZ
from game.sim.fighters import FighterDef
from game.sim.state import GameState, Snapshot, checksum_of

TICK_MS = 1000.0 / TICK_HZ
MAX_PREDICTION = 8  # ticks run past the peer's last input before the game waits
DEFAULT_DELAY = 2
INTERRUPTED_MS = 750.0
DISCONNECTED_MS = 5000.0
QUALITY_EVERY_MS = 100.0
CHECKSUM_EVERY = 60  # ticks
ADVANTAGE_FRAMES = 32  # frames the frame advantage is averaged over
MAX_SLOWDOWN = 0.10  # the most a frame is lengthened to let the peer catch up
SLOWDOWN_PER_FRAME = 0.05  # lengthening per frame of (averaged) advantage
# An honest peer never sends inputs further past this side's tick than its prediction
# window plus both input delays; anything past this is dropped.
MAX_AHEAD = 64
PING_SAMPLES = 16
RECENT_MS = 1000.0  # "the last second" of the HUD's rollback figure
SUMS_KEPT = 8
ROLLBACKS_KEPT = 4096
DROP_EVERY = 256  # inputs no longer needed are dropped this many at a time

RUNNING, DONE, DISCONNECTED, DESYNC = "running", "done", "disconnected", "desync"


@dataclass
class DelayedInput:
    """The local player's controller, `delay` ticks ahead: while tick t runs it asks the
    inner controller (a device, the CPU) and plans the answer for tick t + delay; the
    first `delay` ticks are no buttons. `planned` is every local input so far, the ones
    the peer is sent."""

    inner: Controller
    delay: int
    planned: list[int] = field(default_factory=list)  # from tick `first` on
    # Who plays, as both sides' replays record it (the handshake's cleaned label).
    shown_as: str | None = None
    first: int = 0  # the tick of planned[0] (those before it: the peer has them)

    @property
    def label(self) -> str:
        return self.shown_as if self.shown_as is not None else self.inner.label

    @property
    def end(self) -> int:
        """The first tick not planned yet."""
        return self.first + len(self.planned)

    def buttons(self, state: GameState, player: int) -> int:
        tick = state.tick
        while self.end < tick + self.delay:
            self.planned.append(0)
        if self.end == tick + self.delay:
            buttons = self.inner.buttons(state, player)
            self.planned.append(0 if buttons is None else buttons)
        return self.planned[tick - self.first]

    def drop_before(self, tick: int) -> None:
        """Forget the inputs before `tick` (the last one planned is always kept)."""
        count = min(tick - self.first, len(self.planned) - 1)
        if count >= DROP_EVERY:
            del self.planned[:count]
            self.first += count


@dataclass
class RemoteInput:
    """The peer's controller: its inputs as they arrived, in order from tick 0 (None for
    a tick not received yet: the session predicts it)."""

    label: str
    received: list[int] = field(default_factory=list)  # from tick `first` on
    first: int = 0  # the tick of received[0] (those before it are in the session's log)

    @property
    def next(self) -> int:
        """The first tick of the peer's not received yet."""
        return self.first + len(self.received)

    def buttons(self, state: GameState, player: int) -> int | None:
        tick = state.tick
        return self.received[tick - self.first] if self.first <= tick < self.next else None

    def drop_before(self, tick: int) -> None:
        count = min(tick, self.next) - self.first
        if count >= DROP_EVERY:
            del self.received[:count]
            self.first += count


@dataclass(frozen=True)
class Rollback:
    at_ms: float
    ticks: int
    cost_ms: float


@dataclass
class NetStats:
    """What the HUD and the F1 panel show, and what the headless run prints."""

    dropped: int = 0  # datagrams that were not well-formed messages of ours
    refused: int = 0  # well-formed inputs no honest peer sends (changed, gapped, far)
    packets_in: int = 0
    packets_out: int = 0
    waits: int = 0  # frames the game waited for the peer (prediction ran out)
    rollbacks: deque[Rollback] = field(default_factory=lambda: deque(maxlen=ROLLBACKS_KEPT))
    rollback_count: int = 0
    longest_rollback: int = 0
    ping: deque[float] = field(default_factory=lambda: deque(maxlen=PING_SAMPLES))
    reports: int = 0  # quality reports received (each number once: a link duplicates)
    first_report: int | None = None
    last_report: int = -1
    recent_reports: deque[int] = field(default_factory=lambda: deque(maxlen=64))

    @property
    def ping_ms(self) -> float:
        return statistics.fmean(self.ping) if self.ping else 0.0

    @property
    def jitter_ms(self) -> float:
        return statistics.pstdev(self.ping) if len(self.ping) > 1 else 0.0

    @property
    def loss(self) -> float:
        """The share of the peer's quality reports that never came (they are numbered)."""
        if self.first_report is None:
            return 0.0
        expected = self.last_report - self.first_report + 1
        return max(0.0, 1.0 - self.reports / expected)

    def add_rollback(self, rollback: Rollback) -> None:
        self.rollbacks.append(rollback)
        self.rollback_count += 1
        self.longest_rollback = max(self.longest_rollback, rollback.ticks)

    def recent_rollback_ticks(self, now_ms: float) -> int:
        """Ticks re-simulated in the last second."""
        total = 0
        for r in reversed(self.rollbacks):
            if r.at_ms < now_ms - RECENT_MS:
                break
            total += r.ticks
        return total

    def rollbacks_in_last_second(self, now_ms: float) -> int:
        count = 0
        for r in reversed(self.rollbacks):
            if r.at_ms < now_ms - RECENT_MS:
                break
            count += 1
        return count


@dataclass(frozen=True)
class Desync:
    tick: int
    local: int
    remote: int
    snapshot: Snapshot  # this side's state at `tick`


class RollbackPeer:
    """One side of an online match: its session, its transport, the protocol between."""

    def __init__(
        self,
        session: MatchSession,
        local: int,
        transport: Transport,
        clock: Callable[[], float],
        *,
        delay: int = DEFAULT_DELAY,
        remote_delay: int = DEFAULT_DELAY,
        remote_label: str = "remote",
        local_label: str | None = None,
        limit: int | None = None,
        token: int = 0,
    ) -> None:
        """`session` at tick 0; its controller for `local` plays this side, the other is
        replaced by the peer's inputs. `limit`: the match stops at this tick (a scripted
        run), else when it is over."""
        if session.tick != 0:
            raise ValueError("an online match starts from tick 0")
        if not 0 <= delay <= p.MAX_DELAY:
            raise ValueError(f"input delay {delay}: 0 to {p.MAX_DELAY} ticks")
        self.session = session
        self.local = local
        self.remote_player = 1 - local
        self.transport = transport
        self.clock = clock
        self.delay = delay
        self.remote_delay = remote_delay
        self.limit = limit
        self.token = token
        self.local_input = DelayedInput(session.controllers[local], delay, shown_as=local_label)
        self.remote = RemoteInput(remote_label)
        session.controllers[local] = self.local_input
        session.controllers[self.remote_player] = self.remote
        self.stats = NetStats()
        self.status = RUNNING
        self.desync: Desync | None = None
        self.started_ms = clock()
        self.last_heard_ms = self.started_ms
        self.interrupted_at_ms: float | None = None
        self.disconnected_at_ms: float | None = None
        self.peer_left = False
        self.rematch_asked = False  # after the match, the peer has begun the next one's
        # The link went (the peer left, or 5 s of silence) after the match had ended here:
        # the status stays "done" (its result and replay stand), this says the peer is gone.
        self.link_lost = False
        self.peer_ack = -1  # the last of our ticks the peer has
        self._local_advantage = 0.0
        self._remote_advantage = 0
        self._advantage: deque[float] = deque(maxlen=ADVANTAGE_FRAMES)
        self._quality_at = -QUALITY_EVERY_MS
        self._quality_number = 0
        self._next_sum = CHECKSUM_EVERY
        # tick -> (checksum, the snapshot it is of: a desync's dump)
        self._local_sums: dict[int, tuple[int, Snapshot]] = {}
        self._remote_sums: dict[int, int] = {}
        self._last_sum: p.Checksum | None = None
        self._rollback_from: int | None = None

    # -- reading ---------------------------------------------------------------------

    @property
    def predicted(self) -> int:
        """Ticks run past the peer's last input (0 to 8)."""
        return max(0, self.session.tick - self.remote.next)

    @property
    def interrupted(self) -> bool:
        return self.interrupted_at_ms is not None and self.status == RUNNING

    def silent_ms(self) -> float:
        return self.clock() - self.last_heard_ms

    @property
    def finished(self) -> bool:
        """Done, and the peer has every input of ours it needs: safe to leave."""
        return self.status == DONE and self.peer_ack >= self.session.tick - 1

    @property
    def frame_advantage(self) -> float:
        """How many frames this side runs ahead of the peer (averaged; negative: behind)."""
        return statistics.fmean(self._advantage) / 2.0 if self._advantage else 0.0

    def frame_ms(self) -> float:
        """How long the next frame should last: a little longer while this side is ahead."""
        slow = min(MAX_SLOWDOWN, max(0.0, self.frame_advantage * SLOWDOWN_PER_FRAME))
        return TICK_MS * (1.0 + slow)

    # -- running ---------------------------------------------------------------------

    def poll(self) -> None:
        """Between frames, as often as the caller likes: take what arrived and answer
        it (a quality report is echoed at once, so the ping measures the network, not
        the frame rate). Corrections wait for the next frame's rollback."""
        if self.status not in (DISCONNECTED, DESYNC):
            self._receive(self.clock())

    def frame(self) -> bool:
        """One frame of the caller's loop; True if a tick ran (a new view to draw)."""
        now = self.clock()
        if self.status in (DISCONNECTED, DESYNC):
            return False
        self._receive(now)
        if self._rollback_from is not None:
            self._roll_back(self._rollback_from, now)
            self._rollback_from = None
        self._watch_link(now)
        ran = False
        if self.status == RUNNING and self._may_advance():
            self.session.advance()
            ran = True
        elif self.status == RUNNING and not self.peer_left:
            self.stats.waits += 1
        self._measure_advantage()
        self._confirm_sums()
        if self.status == RUNNING and self._ended():
            self.status = DONE
        if self.peer_left and (self.status == DONE or not self._may_advance()):
            # It left: once the match has ended here too on its inputs, or, where they
            # run out before the end, the match is cut short.
            self._disconnect(now)
        if self.status == RUNNING or (self.status == DONE and not self.link_lost):
            self._send(now)
        session = self.session
        self.local_input.drop_before(min(self.peer_ack + 1, session.tick))
        self.remote.drop_before(session.logged)
        return ran

    def leave(self) -> None:
        """Tell the peer this side is going (it ends the match there at once, or, ended
        already, knows the other side has gone); a match still on is cut short here too.
        After a desync, the peer is told that again instead (it stops with DESYNC too)."""
        if self.status == DESYNC:
            self._tell_desync()
            return
        for _ in range(3):  # it may be lost; three copies make that unlikely
            self._put(p.Bye())
        if self.status == RUNNING:
            self._disconnect(self.clock())

    def _may_advance(self) -> bool:
        s = self.session
        if s.over or (self.limit is not None and s.tick >= self.limit):
            return False
        if self.peer_left:  # no more inputs will come: only ticks it sent are run
            return s.tick < self.remote.next
        return s.tick + 1 - self.remote.next <= MAX_PREDICTION

    def _ended(self) -> bool:
        s = self.session
        stopped = s.over or (self.limit is not None and s.tick >= self.limit)
        return stopped and s.confirmed_tick >= s.tick - 1

    # -- receiving -------------------------------------------------------------------

    def _receive(self, now: float) -> None:
        """Take what arrived; note the earliest tick already run whose input changed."""
        for data in self.transport.receive():
            try:
                token, message = p.decode(data)
            except p.ProtocolError:
                self.stats.dropped += 1
                continue
            if token != self.token and not isinstance(message, p.Sync):
                self.stats.dropped += 1  # another match's (a Sync: the peer's handshake)
                continue
            self.stats.packets_in += 1
            self.last_heard_ms = now
            if isinstance(message, p.Inputs):
                changed = self._take_inputs(message)
                if changed is not None and (
                    self._rollback_from is None or changed < self._rollback_from
                ):
                    self._rollback_from = changed
            elif isinstance(message, p.Quality):
                self._take_quality(message)
            elif isinstance(message, p.QualityReply):
                rtt = (int(now) - message.timestamp_ms) & 0xFFFFFFFF
                if rtt < DISCONNECTED_MS * 2:
                    self.stats.ping.append(float(rtt))
            elif isinstance(message, p.Checksum):
                self._take_sum(message)
            elif isinstance(message, p.Desynced):
                self._take_desync(message)
            elif isinstance(message, p.Sync) and not self.remote.next:
                # The peer is still in its handshake (it missed our replies): answer.
                # (Once its inputs come, a Sync is the next match's: not ours to answer.)
                self._put(p.SyncReply(message.nonce))
            elif isinstance(message, p.Sync) and self.status == DONE:
                self.rematch_asked = True  # the next match's handshake: it chose REMATCH
            elif isinstance(message, p.Bye):
                # The peer leaves once it has ended the match and we have acknowledged
                # all its inputs, which may be a tick or more before we are through:
                # the ticks it sent are still run (`frame`), so both end alike.
                self.peer_left = True
                if self.status != RUNNING:
                    self._disconnect(now)

    def _take_inputs(self, message: p.Inputs) -> int | None:
        remote = self.remote
        received = remote.received
        first, buttons = message.first_tick, message.buttons
        nxt = remote.next
        # Refuse, whole, what no honest peer sends: a gap after what we have (it always
        # sends from our acknowledgement on), a confirmed input changed, ticks far past
        # ours, an acknowledgement of inputs we never sent.
        overlap = buttons[: max(0, nxt - first)]
        if (
            first > nxt
            or self._had(first, len(overlap)) != overlap
            or first + len(buttons) > self.session.tick + MAX_AHEAD
            or message.ack >= self.local_input.end
        ):
            self.stats.refused += 1
            return None
        self.peer_ack = max(self.peer_ack, message.ack)
        session = self.session
        earliest: int | None = None
        for tick in range(nxt, first + len(buttons)):
            value = buttons[tick - first]
            received.append(value)
            if tick < session.logged:
                changed = session.set_input(tick, self.remote_player, value)
                if changed and tick < session.tick and earliest is None:
                    earliest = tick
        return earliest

    def _had(self, first: int, count: int) -> tuple[int, ...]:
        """The peer's inputs received for ticks first.. first + count - 1 (those dropped
        from `remote.received` from the session's log, where they are)."""
        remote, player = self.remote, self.remote_player
        logged = self.session.input_range(first, min(first + count, remote.first))
        start = max(first, remote.first) - remote.first
        kept = remote.received[start : start + count - len(logged)]
        return tuple(pair[player] for pair in logged) + tuple(kept)

    def _take_quality(self, message: p.Quality) -> None:
        self._remote_advantage = message.frame_advantage
        self._put(p.QualityReply(message.timestamp_ms))
        stats = self.stats
        if message.number in stats.recent_reports:
            return  # a copy the network made: counted once, or the loss figure reads low
        stats.recent_reports.append(message.number)
        if stats.first_report is None:
            stats.first_report = message.number
        stats.last_report = max(stats.last_report, message.number)
        if message.number >= stats.first_report:
            stats.reports += 1

    def _take_sum(self, message: p.Checksum) -> None:
        if message.tick % CHECKSUM_EVERY or message.tick > self.session.tick + MAX_AHEAD:
            self.stats.refused += 1
            return
        self._remote_sums[message.tick] = message.value
        while len(self._remote_sums) > SUMS_KEPT:
            del self._remote_sums[min(self._remote_sums)]
        self._compare_sums()

    # -- rolling back ----------------------------------------------------------------

    def _roll_back(self, tick: int, now: float) -> None:
        session = self.session
        until = session.tick
        start = time.perf_counter()
        session.rollback_to(tick)
        session.resimulate(until, stop_when_over=True)
        cost = (time.perf_counter() - start) * 1000.0
        self.stats.add_rollback(Rollback(now, until - tick, cost))

    # -- the link ----------------------------------------------------------------------

    def _watch_link(self, now: float) -> None:
        silent = now - self.last_heard_ms
        if silent >= DISCONNECTED_MS:
            self._disconnect(now)
        elif silent >= INTERRUPTED_MS:
            if self.interrupted_at_ms is None:
                self.interrupted_at_ms = now
        else:
            self.interrupted_at_ms = None

    def _disconnect(self, now: float) -> None:
        if self.status == RUNNING:
            self.status = DISCONNECTED
            self.disconnected_at_ms = now
        elif self.status == DONE and not self.link_lost:
            self.link_lost = True
            self.disconnected_at_ms = now

    @property
    def gone(self) -> bool:
        """The peer is gone: the match was cut short, or it left after it ended."""
        return self.status in (DISCONNECTED, DESYNC) or self.link_lost

    def _measure_advantage(self) -> None:
        # Where the peer is now: the tick it ran when it planned its last input we have,
        # plus the half round trip since.
        if not self.remote.next:
            return
        remote_now = self.remote.next - 1 - self.remote_delay + self.stats.ping_ms / 2 / TICK_MS
        local = self.session.tick - remote_now
        self._local_advantage = local
        self._advantage.append(local - self._remote_advantage)

    # -- desync detection ------------------------------------------------------------

    def _confirm_sums(self) -> None:
        session = self.session
        while self._next_sum <= min(session.confirmed_tick + 1, session.tick):
            tick = self._next_sum
            snapshot = session.snapshot_at(tick)
            self._next_sum += CHECKSUM_EVERY
            if snapshot is None:  # (cannot happen: confirmed is at most 8 ticks back)
                continue
            value = int(checksum_of(snapshot), 16)
            self._local_sums[tick] = (value, snapshot)
            while len(self._local_sums) > SUMS_KEPT:
                del self._local_sums[min(self._local_sums)]
            self._last_sum = p.Checksum(tick, value)
            self._put(self._last_sum)
            self._compare_sums()

    def _compare_sums(self) -> None:
        for tick, value in sorted(self._remote_sums.items()):
            local = self._local_sums.get(tick)
            if local is not None and local[0] != value and self.desync is None:
                self.desync = Desync(tick, local[0], value, local[1])
                self.status = DESYNC
                self._tell_desync()

    def _tell_desync(self) -> None:
        """The peer stops too: it may have seen nothing wrong (the checksum that went
        wrong was the one it sent, or it was changed on the way here)."""
        desync = self.desync
        if desync is not None:
            for _ in range(3):  # it may be lost; three copies make that unlikely
                self._put(p.Desynced(desync.tick, desync.local, desync.remote))

    def _take_desync(self, message: p.Desynced) -> None:
        """The peer found the checksums of a tick differ: stop at that tick too, with
        this side's state there for the dump (a tick this side never checked, or no
        longer has, is refused: no honest peer sends it)."""
        local = self._local_sums.get(message.tick)
        if local is None:
            self.stats.refused += 1
            return
        if self.desync is None:
            self.desync = Desync(message.tick, local[0], message.checksum, local[1])
            self.status = DESYNC

    # -- sending ---------------------------------------------------------------------

    def _send(self, now: float) -> None:
        local = self.local_input
        planned = local.planned
        ack = self.remote.next - 1
        start = self.peer_ack + 1
        if start < local.end:
            at = start - local.first  # (never negative: what it lacks is kept)
            self._put(p.Inputs(start, tuple(planned[at : at + p.MAX_INPUTS]), ack))
        elif planned:  # all acknowledged: the last one again, as a keep-alive and an ack
            self._put(p.Inputs(local.end - 1, (planned[-1],), ack))
        if now - self._quality_at >= QUALITY_EVERY_MS:
            self._quality_at = now
            advantage = round(self._local_advantage)
            self._put(p.Quality(max(-128, min(127, advantage)), int(now), self._quality_number))
            self._quality_number += 1
            if self._last_sum is not None:  # again, in case the first was lost
                self._put(self._last_sum)

    def _put(self, message: p.Message) -> None:
        self.transport.send(p.encode(message, self.token))
        self.stats.packets_out += 1


def online_peer(
    setup: Setup,
    roster: Mapping[str, FighterDef],
    controller: Controller,
    transport: Transport,
    clock: Callable[[], float],
    *,
    limit: int | None = None,
    views: bool = True,
) -> RollbackPeer:
    """The match a handshake agreed on, with `controller` playing this side (`limit`,
    for a test: stop at this tick, whatever the handshake said)."""
    local = setup.local
    controllers: list[Controller] = [controller, controller]
    session = MatchSession(
        roster, setup.fighters, controllers, seed=setup.seed, config=setup.config, views=views
    )
    return RollbackPeer(
        session,
        local,
        transport,
        clock,
        delay=setup.delays[local],
        remote_delay=setup.delays[1 - local],
        remote_label=setup.labels[1 - local],
        local_label=setup.labels[local],
        limit=setup.limit if limit is None else limit,
        token=setup.token,
    )
