"""An in-process network with a virtual clock and seeded damage, one setting per
direction: latency, jitter, loss (in bursts), duplication; reordering comes from jitter
(two packets whose delays cross arrive the other way round).

This machine's kernel has no netem, so the damage is done here: the rollback tests run
two sessions over a `FakeNetwork` and advance its clock a frame at a time. The same seed
gives the same deliveries, always.

Loss follows a two-state (Gilbert) model: from the good state a packet starts a loss
burst with probability p, inside a burst each next packet is lost too with probability
1 - 1/burst, so bursts average `burst` packets and the long-run loss rate is `loss`.
"""

from __future__ import annotations

import heapq
import random
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Damage:
    latency_ms: float = 0.0
    jitter_ms: float = 0.0  # each packet's delay is latency +- up to this, uniformly
    loss: float = 0.0  # long-run share of packets lost
    duplicate: float = 0.0  # share of packets delivered twice (the copy with its own delay)
    burst: float = 1.0  # mean length of a run of lost packets


PRESETS = {
    "lan": Damage(latency_ms=2.0),
    "poor": Damage(latency_ms=100.0, jitter_ms=50.0, loss=0.05),
    "terrible": Damage(latency_ms=250.0, jitter_ms=100.0, loss=0.15, duplicate=0.02),
    "mobile": Damage(latency_ms=60.0, jitter_ms=40.0, loss=0.12, burst=4.0),
}


@dataclass
class Link:
    """One direction: its damage, its own random stream, and whether it is in a burst."""

    damage: Damage
    rng: random.Random
    in_burst: bool = False
    sent: int = 0
    lost: int = 0

    def lost_now(self) -> bool:
        d = self.damage
        if d.loss <= 0.0:
            return False
        stay = 1.0 - 1.0 / max(1.0, d.burst)
        leave = 1.0 - stay
        enter = d.loss * leave / (1.0 - d.loss) if d.loss < 1.0 else 1.0
        self.in_burst = self.rng.random() < (stay if self.in_burst else enter)
        return self.in_burst

    def delay_ms(self) -> float:
        d = self.damage
        return max(0.0, d.latency_ms + self.rng.uniform(-d.jitter_ms, d.jitter_ms))


@dataclass
class FakeNetwork:
    """Two endpoints, 0 and 1, joined by two damaged links."""

    damage: tuple[Damage, Damage]  # 0 -> 1, 1 -> 0
    seed: int = 0
    now_ms: float = 0.0
    _queue: list[tuple[float, int, int, bytes]] = field(default_factory=list)
    _order: int = 0
    cut_off: bool = False

    def __post_init__(self) -> None:
        self._links = (
            Link(self.damage[0], random.Random(self.seed * 2 + 1)),
            Link(self.damage[1], random.Random(self.seed * 2 + 2)),
        )
        self._inbox: tuple[list[bytes], list[bytes]] = ([], [])

    @classmethod
    def preset(cls, name: str, seed: int = 0) -> FakeNetwork:
        d = PRESETS[name]
        return cls((d, d), seed)

    def endpoint(self, side: int) -> Endpoint:
        return Endpoint(self, side)

    def cut(self) -> None:
        """Pull the cable: nothing in flight arrives, nothing sent from now on does."""
        self.cut_off = True
        self._queue.clear()

    def send(self, side: int, data: bytes) -> None:
        link = self._links[side]
        link.sent += 1
        if self.cut_off or link.lost_now():
            link.lost += 1
            return
        copies = 2 if link.rng.random() < link.damage.duplicate else 1
        for _ in range(copies):
            self._order += 1
            at = self.now_ms + link.delay_ms()
            heapq.heappush(self._queue, (at, self._order, 1 - side, bytes(data)))

    def advance(self, ms: float) -> None:
        """Move the clock on; what is due by then lands in its endpoint's inbox."""
        self.now_ms += ms
        while self._queue and self._queue[0][0] <= self.now_ms:
            _, _, to, data = heapq.heappop(self._queue)
            self._inbox[to].append(data)

    def take(self, side: int) -> list[bytes]:
        inbox = self._inbox[side]
        taken = list(inbox)
        inbox.clear()
        return taken

    def stats(self, side: int) -> tuple[int, int]:
        """(sent, lost) on the link from `side`."""
        link = self._links[side]
        return link.sent, link.lost


@dataclass
class Endpoint:
    """One side's `Transport` on a fake network."""

    network: FakeNetwork
    side: int

    def send(self, data: bytes) -> None:
        self.network.send(self.side, data)

    def receive(self) -> list[bytes]:
        return self.network.take(self.side)
