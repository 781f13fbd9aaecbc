"""GGPO's sync test on a match session: every tick, roll back `distance` ticks and
re-simulate them, and each re-simulated tick must give the checksum it gave the first
time, and the event log must find nothing new and nothing gone (a re-simulated blow
never sparks or sounds twice).

It catches what online play cannot survive: state the snapshot misses, a system that
reads something outside the state, an effect keyed so that re-simulating renames it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from game.session import Controller, MatchSession
from game.sim.fighters import FighterDef
from game.sim.state import MatchConfig, checksum

MIN_DISTANCE, MAX_DISTANCE = 1, 8


@dataclass(frozen=True)
class SyncTestResult:
    ticks: int
    distance: int
    rollbacks: int
    checksum: str
    mismatch_tick: int | None  # the first tick that re-simulated differently
    effects_replayed: int  # effects fired or cancelled by a re-simulation (must be 0)

    def to_json(self) -> dict[str, object]:
        return {
            "ticks": self.ticks,
            "distance": self.distance,
            "rollbacks": self.rollbacks,
            "checksum": self.checksum,
            "mismatch_tick": self.mismatch_tick,
            "effects_replayed": self.effects_replayed,
        }


def sync_test(
    roster: Mapping[str, FighterDef],
    fighters: tuple[str, str],
    controllers: Sequence[Controller],
    *,
    ticks: int,
    distance: int,
    seed: int = 0,
    config: MatchConfig | None = None,
) -> SyncTestResult:
    if not MIN_DISTANCE <= distance <= MAX_DISTANCE:
        raise ValueError(f"distance {distance}: {MIN_DISTANCE} to {MAX_DISTANCE} ticks")
    session = MatchSession(roster, fighters, controllers, seed=seed, config=config)
    sums: dict[int, str] = {}
    rollbacks = replayed = 0
    mismatch: int | None = None
    while session.tick < ticks and mismatch is None:
        session.advance()
        sums[session.tick] = checksum(session.state)
        session.drain_effects()  # what presentation would be told this tick
        if session.tick < distance:
            continue
        now = session.tick
        session.rollback_to(now - distance)
        rollbacks += 1
        while session.tick < now:
            session.advance()
            if checksum(session.state) != sums[session.tick]:
                mismatch = session.tick
                break
        fired, cancelled = session.drain_effects()
        replayed += len(fired) + len(cancelled)
        sums.pop(now - distance - 1, None)
    return SyncTestResult(
        ticks=session.tick,
        distance=distance,
        rollbacks=rollbacks,
        checksum=checksum(session.state),
        mismatch_tick=mismatch,
        effects_replayed=replayed,
    )
