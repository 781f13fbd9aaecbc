"""`bench --netplay`: what online play costs a frame, under the `poor` preset.

Two peers play CPU-vs-CPU matches over the fake network (100 ms +- 50, 5 % loss), each
extracting the views a window draws, and the benchmark times every `frame()` of both:
taking the packets, the rollback and re-simulation when a late input differs from the
prediction, the tick, the sends. Reported: rollbacks a second on one side, their length (ticks,
p50 / p99 / worst), their cost (ms), and the whole frame's cost, p50 / p99 / worst:
the frame budget at 60 Hz is 16.7 ms, of which drawing needs most. (A match's first
frame pays for the CPU's reach tables, built once per fighter: the worst frame is that
one, a cost a person playing never pays.)
"""

from __future__ import annotations

from collections.abc import Mapping

from game.bench import spread
from game.controllers import CpuController
from game.net.fakenet import FakeNetwork
from game.net.rehearsal import rehearse
from game.sim.fighters import FighterDef

MATCHUPS = (("bonbon", "tetsu"), ("kiko", "gan"), ("purin", "bonbon"))
PRESET = "poor"


def bench_netplay(
    roster: Mapping[str, FighterDef], *, ticks: int = 3600, preset: str = PRESET
) -> dict[str, object]:
    lengths: list[float] = []
    costs: list[float] = []
    frames: list[float] = []
    seconds = 0.0
    waits = 0
    for seed, fighters in enumerate(MATCHUPS, start=1):
        if any(f not in roster for f in fighters):
            fighters = (next(iter(roster)), next(iter(roster)))
        cpus = [CpuController("6"), CpuController("4")]
        run = rehearse(
            FakeNetwork.preset(preset, seed), roster, fighters, cpus, ticks=ticks, seed=seed,
            views=True,
        )  # fmt: skip
        seconds += (run.network.now_ms - run.handshake_ms) / 1000.0
        for side in run.sides:
            stats = side.peer.stats
            lengths += [float(r.ticks) for r in stats.rollbacks]
            costs += [r.cost_ms / 1000.0 for r in stats.rollbacks]
            frames += side.frame_seconds
            waits += stats.waits
    return {
        "netplay_preset": preset,
        "netplay_seconds": round(seconds, 1),
        # Each side's own: both sides' rollbacks over both sides' seconds.
        "rollbacks_per_second": round(len(lengths) / (2 * seconds), 2) if seconds else 0.0,
        "rollback_ticks": spread(lengths, 1.0) if lengths else None,
        "rollback_cost_ms": spread(costs, 1e3) if costs else None,
        "netplay_frame_ms": spread(frames, 1e3),
        "netplay_frames": len(frames),
        "netplay_waits": waits,
    }
