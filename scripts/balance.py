"""Balance: CPU-vs-CPU matches played headless, and tables of how they went.

Run `.venv/bin/python scripts/balance.py` (about 10 s with the defaults) after tuning a
fighter, a move or the CPU. It prints who beats whom how often per pair of CPU levels and
per pair of fighters, how rounds end, and what a match holds (hits, blocks, shocks,
ring-outs, which moves land). These are measurements, not tests: the unit suite checks
only what must always hold (every match ends, the same seed gives the same match, the CPU
is pure); whether hard beats easy often enough is read here, on today's numbers.

Every (level pair, fighter pair) cell plays `--matches` matches for each of the two side
assignments, seeds counting up from `--seed`, so p1's edge (if any) cancels out. The
whole run is deterministic: the same arguments print the same tables.

    scripts/balance.py [--matches N] [--seed S] [--levels easy,normal,hard]
                       [--fighters bonbon,kiko,tetsu] [--json]
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from game.controllers import CpuController  # noqa: E402
from game.runner import run_match  # noqa: E402
from game.session import MatchSession  # noqa: E402
from game.sim import events as ev  # noqa: E402
from game.sim.cpu import LEVELS  # noqa: E402
from game.sim.fighters import FighterDef, load_roster  # noqa: E402

REASONS = ("ko", "double_ko", "ring_out", "time")
MAX_TICKS = 20_000  # far above any match: rounds are timed


@dataclass(frozen=True)
class Game:
    """One match's outcome, seen from its two sides (index 0 = p1)."""

    levels: tuple[str, str]
    fighters: tuple[str, str]
    seed: int
    winner: int | None  # 0, 1, or None for a draw
    ticks: int
    reasons: tuple[str, ...]
    hits: tuple[int, int]
    blocks: tuple[int, int]
    shocks: tuple[int, int]
    ring_outs: tuple[int, int]
    moves: Counter[str] = field(default_factory=Counter)


def play(
    roster: Mapping[str, FighterDef], fighters: tuple[str, str], levels: tuple[str, str], seed: int
) -> Game:
    cpus = [CpuController(levels[0]), CpuController(levels[1])]
    session = MatchSession(roster, fighters, cpus, seed=seed, views=False)
    run = run_match(session, max_ticks=MAX_TICKS)
    state = session.state
    moves: Counter[str] = Counter(
        e.move for e in session.events.all_events() if isinstance(e, ev.Hit)
    )
    if state.match.phase != "match_over":
        raise RuntimeError(f"seed {seed} {fighters} {levels}: no end in {MAX_TICKS} ticks")
    winner = {"p1": 0, "p2": 1}.get(state.match.winner or "draw")
    s = run.stats
    return Game(
        levels,
        fighters,
        seed,
        winner,
        state.tick,
        tuple(r.reason for r in state.match.results),
        (s.hits[0], s.hits[1]),
        (s.blocks[0], s.blocks[1]),
        (s.shocks[0], s.shocks[1]),
        (s.ring_outs[0], s.ring_outs[1]),
        moves,
    )


def play_all(
    roster: Mapping[str, FighterDef],
    levels: Sequence[str],
    fighters: Sequence[str],
    matches: int,
    seed: int,
) -> list[Game]:
    """Every level pair (a <= b in the given order) x every fighter pair (mirrors too),
    each side assignment `matches` times."""
    games: list[Game] = []
    level_pairs = list(itertools.combinations_with_replacement(levels, 2))
    fighter_pairs = list(itertools.combinations_with_replacement(fighters, 2))
    for la, lb in level_pairs:
        for fa, fb in fighter_pairs:
            for _ in range(matches):
                # Level a and fighter a on p1, then both swapped to p2.
                for side in (0, 1):
                    pair_l = (la, lb) if side == 0 else (lb, la)
                    pair_f = (fa, fb) if side == 0 else (fb, fa)
                    games.append(play(roster, pair_f, pair_l, seed))
                    seed += 1
    return games


def pct(part: float, whole: float) -> str:
    return f"{100.0 * part / whole:5.1f}%" if whole else "    -"


def table(title: str, header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    cells = [[str(h) for h in header], *[[str(c) for c in row] for row in rows]]
    widths = [max(len(row[i]) for row in cells) for i in range(len(header))]

    def line(row: Sequence[str]) -> str:
        first = row[0].ljust(widths[0])
        return "  ".join([first, *(c.rjust(w) for c, w in zip(row[1:], widths[1:], strict=True))])

    rule = "  ".join("-" * w for w in widths)
    return "\n".join([f"== {title}", line(cells[0]), rule, *(line(r) for r in cells[1:])])


def side_of(game: Game, level: str, fighter: str | None = None) -> int:
    """The side that plays `level` (and `fighter`); in a mirror, p1."""
    for side in (0, 1):
        if game.levels[side] == level and (fighter is None or game.fighters[side] == fighter):
            return side
    raise ValueError(f"{level} {fighter} not in {game}")


def level_table(games: Sequence[Game], level_pairs: Sequence[tuple[str, str]]) -> str:
    rows = []
    for la, lb in level_pairs:
        cell = [g for g in games if sorted(g.levels) == sorted((la, lb))]
        if la == lb:
            a_wins = sum(g.winner == 0 for g in cell)  # p1's share, in a mirror
            b_wins = sum(g.winner == 1 for g in cell)
        else:
            a_wins = sum(g.winner == side_of(g, la) for g in cell)
            b_wins = sum(g.winner == 1 - side_of(g, la) for g in cell)
        draws = sum(g.winner is None for g in cell)
        ticks = sum(g.ticks for g in cell) / len(cell)
        name_a, name_b = (f"{la} (p1)", f"{lb} (p2)") if la == lb else (la, lb)
        rows.append(
            [
                name_a,
                name_b,
                len(cell),
                pct(a_wins, len(cell)),
                pct(b_wins, len(cell)),
                pct(draws, len(cell)),
                f"{ticks / 60:.1f}",
            ]
        )
    header = ["level A", "level B", "matches", "A wins", "B wins", "draws", "match s"]
    return table("win rates per CPU level pair (fighters and sides alternated)", header, rows)


def matchup_table(games: Sequence[Game], fighters: Sequence[str]) -> str:
    """Row fighter's wins against the column fighter, in matches between equal levels."""
    even = [g for g in games if g.levels[0] == g.levels[1]]
    rows = []
    for fa in fighters:
        row: list[object] = [fa]
        for fb in fighters:
            cell = [g for g in even if sorted(g.fighters) == sorted((fa, fb))]
            if fa == fb:
                row.append(f"p1 {pct(sum(g.winner == 0 for g in cell), len(cell)).strip()}")
                continue
            wins = sum(g.winner == g.fighters.index(fa) for g in cell)
            row.append(pct(wins, len(cell)))
        rows.append(row)
    per_cell = len(even) // max(1, len(fighters) * (len(fighters) + 1) // 2)
    return table(
        f"row fighter's win rate against the column fighter ({per_cell} matches a cell, "
        "equal levels; a mirror: p1's)",
        ["", *fighters],
        rows,
    )


def reasons_table(games: Sequence[Game], level_pairs: Sequence[tuple[str, str]]) -> str:
    rows = []
    for pair in [*level_pairs, ("all", "all")]:
        cell = [g for g in games if pair == ("all", "all") or sorted(g.levels) == sorted(pair)]
        reasons = Counter(r for g in cell for r in g.reasons)
        total = sum(reasons.values())
        label = "all" if pair == ("all", "all") else f"{pair[0]}-{pair[1]}"
        rows.append([label, total, *(pct(reasons[r], total) for r in REASONS)])
    return table("how rounds end", ["levels", "rounds", *REASONS], rows)


def mean(values: Sequence[tuple[int, int]]) -> str:
    """Both sides' counts added, averaged over the matches."""
    return f"{sum(a + b for a, b in values) / len(values):.1f}"


def per_match_table(games: Sequence[Game], level_pairs: Sequence[tuple[str, str]]) -> str:
    rows = []
    for pair in [*level_pairs, ("all", "all")]:
        cell = [g for g in games if pair == ("all", "all") or sorted(g.levels) == sorted(pair)]
        n = len(cell)
        label = "all" if pair == ("all", "all") else f"{pair[0]}-{pair[1]}"

        rows.append(
            [
                label,
                n,
                mean([g.hits for g in cell]),
                mean([g.blocks for g in cell]),
                mean([g.shocks for g in cell]),
                mean([g.ring_outs for g in cell]),
                pct(sum(min(g.hits) > 0 for g in cell), n),
                pct(sum(sum(g.blocks) > 0 for g in cell), n),
            ]
        )
    header = [
        "levels",
        "matches",
        "hits",
        "blocks",
        "shocks",
        "ring-outs",
        "both hit",
        "any block",
    ]
    return table("per match, both sides together (means; shares of matches)", header, rows)


def moves_table(games: Sequence[Game], roster: Mapping[str, FighterDef]) -> str:
    landed: Counter[str] = Counter()
    for g in games:
        landed.update(g.moves)
    total = sum(landed.values())
    attacks = {m.name for f in roster.values() for m in f.attacks}
    # Most landed first; a move that never lands shows as 0.
    order = sorted(attacks, key=lambda name: (-landed[name], name))
    rows = [[name, landed[name], pct(landed[name], total)] for name in order]
    title = f"hits by move ({total} hits in {len(games)} matches)"
    return table(title, ["move", "hits", "share"], rows)


def summary(games: Sequence[Game]) -> list[dict[str, object]]:
    return [
        {
            "levels": list(g.levels),
            "fighters": list(g.fighters),
            "seed": g.seed,
            "winner": g.winner,
            "ticks": g.ticks,
            "reasons": list(g.reasons),
            "hits": list(g.hits),
            "blocks": list(g.blocks),
            "shocks": list(g.shocks),
            "ring_outs": list(g.ring_outs),
            "moves": dict(sorted(g.moves.items())),
        }
        for g in games
    ]


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    parser.add_argument(
        "--matches", type=int, default=2, help="matches per side assignment of each cell"
    )
    parser.add_argument("--seed", type=int, default=1000, help="first match's seed")
    parser.add_argument("--levels", default=",".join(LEVELS), help="CPU levels to pair")
    parser.add_argument("--fighters", help="fighter ids to pair (default: the whole roster)")
    parser.add_argument("--json", action="store_true", help="print every match as JSON")
    args = parser.parse_args(argv)
    roster = load_roster()
    levels = args.levels.split(",")
    fighters = args.fighters.split(",") if args.fighters else list(roster)
    for level in levels:
        if level not in LEVELS:
            parser.error(f"--levels: no level {level!r} (known: {', '.join(LEVELS)})")
    for fighter in fighters:
        if fighter not in roster:
            parser.error(f"--fighters: no fighter {fighter!r} (known: {', '.join(roster)})")
    if args.matches < 1:
        parser.error("--matches: must be at least 1")

    games = play_all(roster, levels, fighters, args.matches, args.seed)
    if args.json:
        print(json.dumps(summary(games)))
        return 0
    level_pairs = list(itertools.combinations_with_replacement(levels, 2))
    print(f"{len(games)} CPU-vs-CPU matches (seeds {args.seed}..{args.seed + len(games) - 1})")
    for text in (
        level_table(games, level_pairs),
        matchup_table(games, fighters),
        reasons_table(games, level_pairs),
        per_match_table(games, level_pairs),
        moves_table(games, roster),
    ):
        print()
        print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
