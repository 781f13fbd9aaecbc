"""`bench --sim`: the simulation's cost per tick and the rollback budget of online play.

Measured on CPU-vs-CPU matches so every system does real work (moves, hits, shocks,
shields). Rollback is what a GGPO-style client pays when a late input arrives: load the
saved state of 8 ticks ago and simulate those 8 ticks again, on top of the save it makes
every tick.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Mapping

from game.runner import cpu_controller, run_match
from game.sim.fighters import FighterDef
from game.sim.state import load, new_game, save
from game.sim.step import step

ROLLBACK_TICKS = 8
MATCHUPS = (("bonbon", "tetsu"), ("kiko", "bonbon"), ("tetsu", "kiko"))


def bench_sim(roster: Mapping[str, FighterDef], *, ticks: int = 3000) -> dict[str, float]:
    per_tick: list[float] = []
    rollback: list[float] = []
    clock = time.perf_counter
    for seed, fighters in enumerate(MATCHUPS):
        if any(f not in roster for f in fighters):
            fighters = (next(iter(roster)), next(iter(roster)))
        cpu = cpu_controller("normal")
        live = run_match(new_game(roster, fighters, seed=seed), (cpu, cpu), max_ticks=ticks)
        per_tick.extend(live.tick_seconds)

        # Re-run the same inputs, rolling back every few ticks as a client would.
        state = new_game(roster, fighters, seed=seed)
        recorded = live.inputs
        for i in range(0, len(recorded) - ROLLBACK_TICKS, ROLLBACK_TICKS):
            start = clock()
            snapshot = save(state)
            load(state, snapshot)
            for j in range(i, i + ROLLBACK_TICKS):
                step(state, recorded[j])
            rollback.append(clock() - start)
    return {
        "sim_us_per_tick": round(statistics.median(per_tick) * 1e6, 2),
        "rollback_ms": round(statistics.median(rollback) * 1e3, 4),
    }
