"""Online play over the fake network, preset by preset: prints a table.

    .venv/bin/python scripts/netplay_presets.py [--seeds 1,2,3] [--ticks 1800] [--delay 2]

Two peers (CPU level 6 against level 4, the shipped fighters) play each preset's damage
for each seed, each on its own clock; per run: whether their confirmed checksums agreed
on every tick, the rollbacks a side, the longest, the frames they waited (prediction
ran out), the ping they measured, and how much longer than the ticks' own time the
match took in network time (the waiting).
"""

from __future__ import annotations

import argparse
import statistics

from game.controllers import CpuController
from game.net.fakenet import PRESETS, FakeNetwork
from game.net.peer import TICK_MS
from game.net.rehearsal import rehearse
from game.sim.fighters import load_roster

FIGHTERS = (("bonbon", "tetsu"), ("kiko", "gan"), ("purin", "kiko"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--ticks", type=int, default=1800)
    parser.add_argument("--delay", type=int, default=2, help="both sides' input delay (0-4)")
    parser.add_argument("--presets", default=",".join(PRESETS))
    args = parser.parse_args()
    roster = load_roster()
    seeds = [int(s) for s in args.seeds.split(",")]
    print(
        "| preset | seed | agree | rollbacks a side | longest | waited frames | ping ms | "
        "rollback ms p99 | slower |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for name in args.presets.split(","):
        for seed in seeds:
            fighters = FIGHTERS[seed % len(FIGHTERS)]
            cpus = [CpuController("6"), CpuController("4")]
            run = rehearse(
                FakeNetwork.preset(name, seed), roster, fighters, cpus, ticks=args.ticks, seed=seed,
                delay=args.delay,
            )  # fmt: skip
            stats = [side.peer.stats for side in run.sides]
            agree = (
                run.sides[0].sums == run.sides[1].sums and len(run.sides[0].sums) == args.ticks + 1
            )
            costs = sorted(r.cost_ms for s in stats for r in s.rollbacks) or [0.0]
            p99 = costs[min(len(costs) - 1, int(len(costs) * 0.99))]
            took = (run.network.now_ms - run.handshake_ms) / (args.ticks * TICK_MS)
            print(
                f"| {name} | {seed} | {'yes' if agree else 'NO'} | "
                f"{statistics.fmean(s.rollback_count for s in stats):.0f} | "
                f"{max(s.longest_rollback for s in stats)} | "
                f"{sum(s.waits for s in stats)} | "
                f"{statistics.fmean(s.ping_ms for s in stats):.0f} | {p99:.2f} | "
                f"{(took - 1) * 100:+.0f} % |"
            )


if __name__ == "__main__":
    main()
