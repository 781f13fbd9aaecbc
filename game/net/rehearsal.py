"""Two peers playing each other over a `FakeNetwork`, in one process, on its virtual
clock: the rollback tests and `bench --netplay` both run matches this way.

Each side runs its own frames at its own pace (the time `frame_ms()` asks for, times a
`skew` for a machine whose clock runs fast or slow), so time sync has real work to do;
the network's clock moves to whichever side's frame is due next. Both sides first do
the handshake over the same damaged links, then play. Every confirmed tick's checksum
is taken on both sides, to compare tick by tick.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

from game.net import protocol as p
from game.net.fakenet import FakeNetwork
from game.net.handshake import Handshake
from game.net.peer import RollbackPeer, online_peer
from game.net.transport import Transport
from game.session import Controller
from game.sim.fighters import FighterDef
from game.sim.state import MatchConfig, checksum_of

HANDSHAKE_LIMIT_MS = 30_000.0
POLL_MS = 2.0  # how often each side takes its packets between frames, as the game does


@dataclass
class Side:
    peer: RollbackPeer
    sums: list[str] = field(default_factory=list)  # confirmed checksum of every tick
    frame_seconds: list[float] = field(default_factory=list)  # the cost of each frame()
    next_ms: float = 0.0
    most_predicted: int = 0  # the most ticks it ever ran past the peer's last input

    def take_sums(self) -> None:
        session = self.peer.session
        top = min(session.confirmed_tick + 1, session.tick)
        while len(self.sums) <= top:
            snapshot = session.snapshot_at(len(self.sums))
            if snapshot is None:
                raise AssertionError(f"tick {len(self.sums)} confirmed but gone from the ring")
            self.sums.append(checksum_of(snapshot))


@dataclass
class Rehearsal:
    network: FakeNetwork
    sides: tuple[Side, Side]
    handshake_ms: float

    @property
    def agree(self) -> bool:
        a, b = self.sides[0].sums, self.sides[1].sums
        n = min(len(a), len(b))
        return n > 0 and a[:n] == b[:n]

    def first_difference(self) -> int | None:
        a, b = self.sides[0].sums, self.sides[1].sums
        return next((t for t, (x, y) in enumerate(zip(a, b, strict=False)) if x != y), None)


def handshake(
    network: FakeNetwork,
    roster: Mapping[str, FighterDef],
    fighters: tuple[str, str],
    *,
    seed: int = 0,
    config: MatchConfig | None = None,
    labels: tuple[str, str] = ("host", "guest"),
    delay: int = 2,
) -> tuple[Handshake, Handshake]:
    """Both handshakes run to the end over the network (a frame each, 60 Hz)."""
    shakes = [
        Handshake(
            network.endpoint(side),
            lambda: network.now_ms,
            roster,
            role=(p.HOST, p.GUEST)[side],
            fighter=fighters[side],
            label=labels[side],
            delay=delay,
            seed=seed,
            config=config,
        )
        for side in (0, 1)
    ]
    return run_handshakes(network, shakes[0], shakes[1])


def run_handshakes(
    network: FakeNetwork, host: Handshake, guest: Handshake
) -> tuple[Handshake, Handshake]:
    shakes = (host, guest)
    while not all(h.done or h.failure for h in shakes):
        if network.now_ms > HANDSHAKE_LIMIT_MS:
            raise TimeoutError("the handshake did not finish in 30 s of network time")
        for shake in shakes:
            shake.poll()
        network.advance(1000.0 / 60.0)
    return host, guest


def rehearse(
    network: FakeNetwork,
    roster: Mapping[str, FighterDef],
    fighters: tuple[str, str],
    controllers: Sequence[Controller],
    *,
    ticks: int,
    seed: int = 0,
    config: MatchConfig | None = None,
    delay: int = 2,
    skew: tuple[float, float] = (1.0, 1.0),
    cut_at_ms: float | None = None,
    limit_ms: float = 600_000.0,
    wrap: Callable[[int, Transport], Transport] | None = None,
    on_frame: Callable[[int, RollbackPeer], None] | None = None,
    views: bool = False,
) -> Rehearsal:
    """Handshake, then play `ticks` ticks (or to the match's end) on both sides. With
    `cut_at_ms`, every packet is lost from then on (a pulled cable): the run goes on
    until both sides see the peer disconnected. `wrap(side, transport)` puts something
    between a side's peer and the network (a test throwing junk at it); `on_frame(side,
    peer)` runs after each of a side's frames (a test's hand in the match). `views`:
    extract the views a window draws (a benchmark pays what the game pays)."""
    shakes = handshake(network, roster, fighters, seed=seed, config=config, delay=delay)
    for shake in shakes:
        if shake.failure:
            raise ValueError(shake.failure)
    handshake_ms = network.now_ms
    clock = lambda: network.now_ms  # noqa: E731
    sides = tuple(
        Side(
            online_peer(
                shakes[s].setup(),
                roster,
                controllers[s],
                wrap(s, network.endpoint(s)) if wrap else network.endpoint(s),
                clock,
                limit=ticks,
                views=views,
            ),
            next_ms=network.now_ms,
        )
        for s in (0, 1)
    )
    perf = time.perf_counter
    while not all(_settled(side.peer) for side in sides):
        side_index = 0 if sides[0].next_ms <= sides[1].next_ms else 1
        side = sides[side_index]
        while network.now_ms + POLL_MS < side.next_ms:  # the idle time before it
            network.advance(POLL_MS)
            for other in sides:
                other.peer.poll()
        network.advance(max(0.0, side.next_ms - network.now_ms))
        if cut_at_ms is not None and network.now_ms >= cut_at_ms:
            network.cut()
        if network.now_ms > limit_ms:
            raise TimeoutError(f"{limit_ms / 1000:.0f} s of network time and not finished")
        start = perf()
        side.peer.frame()
        side.frame_seconds.append(perf() - start)
        if on_frame is not None:
            on_frame(side_index, side.peer)
        side.take_sums()
        side.most_predicted = max(side.most_predicted, side.peer.predicted)
        side.next_ms += side.peer.frame_ms() * skew[side_index]
    return Rehearsal(network, (sides[0], sides[1]), handshake_ms)


def _settled(peer: RollbackPeer) -> bool:
    return peer.finished or peer.link_lost or peer.status in ("disconnected", "desync")
