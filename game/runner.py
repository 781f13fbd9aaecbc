"""Running a match headless: a match session driven to its end, statistics from its events.

This is the loop the `sim` and `replay` commands share. It lives outside `game.sim`
because it reads the wall clock (to report microseconds per tick); the simulation itself
never does.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

from game.controllers import (
    MAX_RANDOM_SEED,
    CpuController,
    IdleController,
    PatternController,
    RandomController,
)
from game.session import Controller, MatchSession
from game.sim import events as ev
from game.sim.cpu import LEVEL_ALIASES, LEVELS
from game.sim.inputs import TickInput
from game.sim.state import GameState, checksum, result_rows
from game.sim.tables import clip

SIDE_VALUES = "cpu, cpu:1 ... cpu:8, cpu:easy|normal|hard, idle, pattern:PATTERN or random:SEED"


def controller_for(spec: str) -> Controller:
    """A command-line side that is not a device: `cpu` (level 4, normal), `cpu:LEVEL`
    (1 to 8, or easy / normal / hard), `idle`, `pattern:PATTERN` (see
    `controllers.parse_pattern`) or `random:SEED` (seeded random presses, SEED 0 to
    2^64 - 1). Every command that takes a side parses it here. Raises
    ValueError with one line saying what is wrong."""
    if spec == "idle":
        return IdleController()
    if spec == "cpu":
        return CpuController("normal")
    if spec.startswith("cpu:"):
        level = spec[4:]
        if level in LEVELS or level in LEVEL_ALIASES:
            return CpuController(level)
        known = ", ".join([*LEVELS, *LEVEL_ALIASES])
        raise ValueError(f"no CPU level {clip(level)!r} (known: {known})")
    if spec.startswith("pattern:"):
        try:
            return PatternController.looping(spec[8:])
        except ValueError as exc:
            raise ValueError(f"bad pattern {clip(spec[8:])!r}: {exc}") from None
    if spec.startswith("random:"):
        seed = spec[7:]
        if len(seed) <= 20 and seed.isascii() and seed.isdecimal() and int(seed) <= MAX_RANDOM_SEED:
            return RandomController(int(seed))
        raise ValueError(f"random: expected a seed 0 to 2^64 - 1, got {clip(seed)!r}")
    raise ValueError(f"expected {SIDE_VALUES}, got {clip(spec)!r}")


@dataclass
class MatchStats:
    """Per player [p1, p2]: hits landed by, blows blocked by, shocks taken by, ring-outs
    suffered by."""

    hits: list[int] = field(default_factory=lambda: [0, 0])
    blocks: list[int] = field(default_factory=lambda: [0, 0])
    shocks: list[int] = field(default_factory=lambda: [0, 0])
    ring_outs: list[int] = field(default_factory=lambda: [0, 0])

    @classmethod
    def of(cls, events: Sequence[ev.Event]) -> MatchStats:
        stats = cls()
        for e in events:
            if isinstance(e, ev.Hit):
                stats.hits[e.attacker] += 1
            elif isinstance(e, ev.Block):
                stats.blocks[e.defender] += 1
            elif isinstance(e, ev.ShockEvent):
                stats.shocks[e.player] += 1
            elif isinstance(e, ev.RingOut):
                stats.ring_outs[e.player] += 1
        return stats


@dataclass
class MatchRun:
    """A finished (or stopped) run: its session and how long each tick took."""

    session: MatchSession
    tick_seconds: list[float]

    @property
    def state(self) -> GameState:
        return self.session.state

    @property
    def inputs(self) -> tuple[TickInput, ...]:
        return self.session.inputs

    @property
    def stats(self) -> MatchStats:
        return MatchStats.of(self.session.events.all_events())

    def summary(self) -> dict[str, object]:
        state = self.session.state
        stats = self.stats
        per_tick = statistics.median(self.tick_seconds) if self.tick_seconds else 0.0
        return {
            "ticks": state.tick,
            "checksum": checksum(state),
            "winner": state.match.winner,
            "rounds": result_rows(state),
            "hits": stats.hits,
            "blocks": stats.blocks,
            "shocks": stats.shocks,
            "ring_outs": stats.ring_outs,
            "sim_us_per_tick": round(per_tick * 1e6, 2),
        }


def run_match(session: MatchSession, *, max_ticks: int, until_over: bool = True) -> MatchRun:
    """Advance until the match is over (unless `until_over` is False: a replay runs every
    tick it recorded) or `max_ticks` have run. The timing covers the controllers' choice
    and the tick, as a live game pays for both."""
    timings: list[float] = []
    clock = time.perf_counter
    while session.tick < max_ticks and not (until_over and session.over):
        start = clock()
        session.advance()
        timings.append(clock() - start)
    return MatchRun(session, timings)
