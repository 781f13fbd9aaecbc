"""Running a match headless: controllers per player, statistics from events, timing.

This is the loop the `sim`, `replay` and `bench` commands share. It lives outside
`game.sim` because it reads the wall clock (to report microseconds per tick); the
simulation itself never does.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from game.sim import events as ev
from game.sim.cpu import LEVELS, cpu_input
from game.sim.inputs import TickInput
from game.sim.state import GameState, checksum, result_rows
from game.sim.step import step

# (state, player) -> that player's buttons for the coming tick.
Controller = Callable[[GameState, int], int]


def cpu_controller(level: str) -> Controller:
    if level not in LEVELS:
        raise ValueError(f"unknown CPU level {level!r} (known: {', '.join(LEVELS)})")
    cpu_level = LEVELS[level]
    return lambda state, player: cpu_input(state, player, cpu_level)


def idle_controller(state: GameState, player: int) -> int:
    return 0


@dataclass
class MatchStats:
    """Per player [p1, p2]: hits landed by, blows blocked by, shocks taken by, ring-outs
    suffered by."""

    hits: list[int] = field(default_factory=lambda: [0, 0])
    blocks: list[int] = field(default_factory=lambda: [0, 0])
    shocks: list[int] = field(default_factory=lambda: [0, 0])
    ring_outs: list[int] = field(default_factory=lambda: [0, 0])

    def count(self, events: Sequence[ev.Event]) -> None:
        for e in events:
            if isinstance(e, ev.Hit):
                self.hits[e.attacker] += 1
            elif isinstance(e, ev.Block):
                self.blocks[e.defender] += 1
            elif isinstance(e, ev.ShockEvent):
                self.shocks[e.player] += 1
            elif isinstance(e, ev.RingOut):
                self.ring_outs[e.player] += 1


@dataclass
class MatchRun:
    """A finished (or stopped) run: the inputs it used and what came of them."""

    state: GameState
    inputs: list[TickInput]
    stats: MatchStats
    tick_seconds: list[float]

    def summary(self) -> dict[str, object]:
        per_tick = statistics.median(self.tick_seconds) if self.tick_seconds else 0.0
        return {
            "ticks": self.state.tick,
            "checksum": checksum(self.state),
            "winner": self.state.match.winner,
            "rounds": result_rows(self.state),
            "hits": self.stats.hits,
            "blocks": self.stats.blocks,
            "shocks": self.stats.shocks,
            "ring_outs": self.stats.ring_outs,
            "sim_us_per_tick": round(per_tick * 1e6, 2),
        }


def run_match(
    state: GameState,
    controllers: tuple[Controller, Controller] | None,
    *,
    max_ticks: int,
    recorded: Sequence[TickInput] | None = None,
    on_tick: Callable[[GameState, list[ev.Event]], None] | None = None,
) -> MatchRun:
    """Step until the match is over or `max_ticks` pass.

    Inputs come from the controllers, or from `recorded` (a replay) when given; the
    timing covers input choice and the step, as a live game pays for both.
    """
    stats = MatchStats()
    used: list[TickInput] = []
    timings: list[float] = []
    clock = time.perf_counter
    limit = max_ticks if recorded is None else min(max_ticks, len(recorded))
    while state.tick < limit and state.match.phase != "match_over":
        start = clock()
        if recorded is not None:
            tick_input = recorded[state.tick]
        else:
            assert controllers is not None
            tick_input = (controllers[0](state, 0), controllers[1](state, 1))
        events = step(state, tick_input)
        timings.append(clock() - start)
        used.append(tick_input)
        stats.count(events)
        if on_tick is not None:
            on_tick(state, events)
    return MatchRun(state, used, stats, timings)
