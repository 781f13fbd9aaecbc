"""`bench --sim`: what the simulation costs a player, as p50 / p99 / worst.

Measured on CPU-vs-CPU matches so every system does real work (moves, hits, shocks,
shields). First the matches are played once, timing each CPU decision on its own; then
their recorded inputs are played again through a match session, timing:

- a fight tick: `MatchSession.advance()` during the fight phase only (not the round intro
  or round-over pauses, which do little): save, step, the event log and the view, as
  every tick of the game in the window pays them;
- a rollback as a GGPO client pays it when a late input arrives: load the snapshot of 8
  ticks ago, then 8 x (save + step), and the views of the last two ticks (the ones drawn
  between), taken every 8 fight ticks;
- save, load, checksum and view extraction of one state on their own.
"""

from __future__ import annotations

import gc
import statistics
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from game.controllers import CpuController, ReplayController
from game.runner import run_match
from game.session import MatchSession
from game.sim.fighters import FighterDef
from game.sim.state import GameState, checksum, load, save
from game.sim.view import extract

ROLLBACK_TICKS = 8
MATCHUPS = (("bonbon", "tetsu"), ("kiko", "bonbon"), ("tetsu", "kiko"))


@dataclass
class TimedCpu:
    """A CPU controller that notes how long each decision took."""

    cpu: CpuController
    seconds: list[float] = field(default_factory=list)

    @property
    def label(self) -> str:
        return self.cpu.label

    def buttons(self, state: GameState, player: int) -> int:
        start = time.perf_counter()
        buttons = self.cpu.buttons(state, player)
        self.seconds.append(time.perf_counter() - start)
        return buttons


def bench_sim(roster: Mapping[str, FighterDef], *, ticks: int = 3000) -> dict[str, object]:
    clock = time.perf_counter
    fight_tick: list[float] = []
    rollback: list[float] = []
    decisions: list[float] = []
    state: GameState | None = None
    for seed, fighters in enumerate(MATCHUPS):
        if any(f not in roster for f in fighters):
            fighters = (next(iter(roster)), next(iter(roster)))
        cpus = [TimedCpu(CpuController("normal")) for _ in range(2)]
        live = MatchSession(roster, fighters, cpus, seed=seed, views=False)
        run_match(live, max_ticks=ticks)
        decisions.extend(cpus[0].seconds + cpus[1].seconds)

        recorded = live.inputs
        session = MatchSession(
            roster,
            fighters,
            [ReplayController(recorded), ReplayController(recorded)],
            seed=seed,
        )
        fought = 0
        while session.tick < len(recorded):
            fighting = session.state.match.phase == "fight"
            start = clock()
            session.advance()
            if fighting:
                fight_tick.append(clock() - start)
                fought += 1
                if fought % ROLLBACK_TICKS == 0 and session.tick >= ROLLBACK_TICKS:
                    now = session.tick
                    start = clock()
                    session.rollback_to(now - ROLLBACK_TICKS)
                    session.resimulate(now)
                    rollback.append(clock() - start)
        state = session.state
    assert state is not None
    snapshot = save(state)
    save_s = _repeat(lambda: save(state))
    load_s = _repeat(lambda: load(state, snapshot))
    checksum_s = _repeat(lambda: checksum(state))
    view_s = _repeat(lambda: extract(state))
    return {
        "fight_tick_us": spread(fight_tick, 1e6),
        "rollback_ms": spread(rollback, 1e3),
        "cpu_decision_us": spread(decisions, 1e6),
        "save_us": round(save_s * 1e6, 2),
        "load_us": round(load_s * 1e6, 2),
        "checksum_us": round(checksum_s * 1e6, 2),
        "view_us": round(view_s * 1e6, 2),
        "fight_ticks": len(fight_tick),
        "rollbacks": len(rollback),
        "gc_frozen": gc.get_freeze_count() > 0,
    }


def spread(seconds: list[float], unit: float) -> dict[str, float]:
    ordered = sorted(seconds)
    p99 = ordered[min(len(ordered) - 1, int(len(ordered) * 0.99))]
    return {
        "p50": round(statistics.median(ordered) * unit, 3),
        "p99": round(p99 * unit, 3),
        "max": round(ordered[-1] * unit, 3),
    }


def _repeat(work: Callable[[], object], times: int = 2000) -> float:
    """Median seconds of one call."""
    clock = time.perf_counter
    samples = []
    for _ in range(times):
        start = clock()
        work()
        samples.append(clock() - start)
    return statistics.median(samples)
