"""Online play on the real clock: the handshake and the match paced at 60 Hz over a
transport, and what is left when it ends (the result, a desync's dumps).

`Pacer` is the loop both the headless `netplay host/join --headless` and the window
share: it calls the peer's `frame()` when a frame is due (`frame_ms()` apart: time sync
lengthens them) and `poll()` in between, so the ping is the network's. A frame that
comes late (a stall) is not followed by a burst of catch-up frames: the schedule starts
again from now, and time sync evens out the rest.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

from game.files import atomic_write
from game.net import protocol as p
from game.net.handshake import Handshake
from game.net.peer import DESYNC, DISCONNECTED, RollbackPeer
from game.net.udp import Address, show
from game.sim.fighters import FighterDef
from game.sim.state import checksum_of, encode_snapshot, result_rows

POLL_S = 0.001
LATE_MS = 100.0  # a frame this late resets the schedule instead of bursting to catch up
JOIN_WAIT_MS = 10_000.0


def monotonic_ms() -> float:
    return time.monotonic() * 1000.0


class HandshakeFailed(Exception):
    """The handshake ended without a match: one line saying why."""


def shake_hands(
    shake: Handshake,
    *,
    wait_ms: float | None,
    peer: Callable[[], Address | None],
    clock: Callable[[], float] = monotonic_ms,
    sleep: Callable[[float], None] = time.sleep,
) -> None:
    """Poll the handshake until it is through; HandshakeFailed if it fails, or if no
    answer comes within `wait_ms` (None: wait as long as it takes, a host)."""
    start = clock()
    try:
        _shake(shake, wait_ms, peer, clock, sleep, start)
    except BaseException:
        shake.leave()  # Ctrl+C, a kill, giving up: the other side hears at once
        raise


def _shake(
    shake: Handshake,
    wait_ms: float | None,
    peer: Callable[[], Address | None],
    clock: Callable[[], float],
    sleep: Callable[[float], None],
    start: float,
) -> None:
    while not shake.done:
        shake.poll()
        if shake.failure is not None:
            raise HandshakeFailed(shake.failure)
        if wait_ms is not None and clock() - start > wait_ms and shake.theirs is None:
            waited = f"{wait_ms / 1000:g} s"
            if shake.mine.role == p.HOST:
                raise HandshakeFailed(f"no one joined in {waited}")
            raise HandshakeFailed(
                f"no answer from {show(peer())} in {waited} (is the other side hosting, "
                "and its UDP port open?)"
            )
        sleep(POLL_S)


@dataclass
class Pacer:
    peer: RollbackPeer
    clock: Callable[[], float] = monotonic_ms
    sleep: Callable[[float], None] = time.sleep
    after_frame: Callable[[], None] = lambda: None  # (a host serves its spectators)

    def __post_init__(self) -> None:
        self.due_ms = self.clock()

    def run_frame(self) -> bool:
        """Wait (polling) until the next frame is due, then run it; True if it ran a tick."""
        while True:
            now = self.clock()
            if now >= self.due_ms:
                break
            self.peer.poll()
            self.sleep(min(POLL_S, (self.due_ms - now) / 1000.0))
        if now - self.due_ms > LATE_MS:
            self.due_ms = now
        ran = self.peer.frame()
        self.after_frame()
        self.due_ms += self.peer.frame_ms()
        return ran


def play_out(
    peer: RollbackPeer,
    pacer: Pacer,
    *,
    linger_ms: float = 5000.0,
    served: Callable[[], bool] = lambda: True,
) -> None:
    """Run frames until the match has ended for this side and the peer (and, `served`,
    every spectator) has every input it needs, or `linger_ms` after it ended."""
    ended_at: float | None = None
    while True:
        pacer.run_frame()
        if peer.status in (DISCONNECTED, DESYNC):
            return
        if (peer.finished or peer.link_lost) and served():
            return
        if peer.status == "done":
            ended_at = ended_at if ended_at is not None else pacer.clock()
            if pacer.clock() - ended_at > linger_ms:
                return


def summary(peer: RollbackPeer, address: Address | None) -> dict[str, object]:
    """The headless run's JSON: the final *confirmed* state's checksum, and the link."""
    session = peer.session
    confirmed = min(session.confirmed_tick + 1, session.tick)
    snapshot = session.snapshot_at(confirmed)
    stats = peer.stats
    return {
        "status": peer.status,
        "ticks": confirmed,
        "checksum": checksum_of(snapshot) if snapshot is not None else None,
        "winner": session.state.match.winner if confirmed == session.tick else None,
        "rounds": result_rows(session.state) if confirmed == session.tick else [],
        "player": f"p{peer.local + 1}",
        "peer": show(address),
        "rollbacks": {"count": stats.rollback_count, "longest": stats.longest_rollback},
        "waits": stats.waits,
        "ping_ms": round(stats.ping_ms, 1),
        "dropped": stats.dropped + stats.refused,
        "desync_tick": peer.desync.tick if peer.desync else None,
    }


def write_desync_dumps(
    peer: RollbackPeer, folder: Path, roster: Mapping[str, FighterDef]
) -> list[Path]:
    """The state at the tick the checksums parted and the input log, for debugging: one
    JSON file per side (named by the side), written whole or not at all."""
    desync = peer.desync
    if desync is None:
        return []
    session = peer.session
    inputs = session.input_range(0, desync.tick)
    dump = {
        "format": "chibi-shock-desync",
        "tick": desync.tick,
        "player": f"p{peer.local + 1}",
        "checksum": f"{desync.local:016x}",
        "peer_checksum": f"{desync.remote:016x}",
        "fighters": list(session.fighters),
        "fighter_digests": [roster[f].digest for f in session.fighters],
        "seed": session.seed,
        "config": {
            "round_seconds": session.config.round_seconds,
            "rounds_to_win": session.config.rounds_to_win,
            "ring_half_size_m": session.config.ring_half_size_m,
            "kids": session.config.kids,
        },
        "inputs": "".join(f"{a:02x}{b:02x}" for a, b in inputs),
        "state": encode_snapshot(desync.snapshot).hex(),
    }
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"desync-{desync.tick}-p{peer.local + 1}.json"
    atomic_write(path, json.dumps(dump, indent=1).encode())
    return [path]
