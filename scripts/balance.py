"""Balance: CPU matches played headless, and tables of how they went.

Run `.venv/bin/python scripts/balance.py` (about a minute with the defaults) after tuning
a fighter, a move or the CPU. It prints three sections (`--sections`):

- `patterns`: fixed button patterns (the one-button strategies of issue 8: hold guard,
  crouch guard, jab mash, low-kick mash, jump-in kick, throw mash; the straight punch,
  the longest quick blow, mashed standing or walking in; and the strings P, P, K and
  P, P, D+K played over and over, standing or walking in) against CPU levels 2,
  4, 6 and 8, `--pattern-seeds` matches each: the CPU's wins, draws and losses, how the
  rounds ended, and the time-overs the pattern side won. Target: every pattern loses at
  least 9 of 10 to level 4 and above, and never wins a match by time-over.
- `ladder`: level N against level N-2 over `--ladder-matches` seeded matches. Target:
  level N wins at least 70 %.
- `pairs`: who beats whom how often per pair of CPU levels (`--levels`) and per pair of
  fighters, how rounds end, and what a match holds (hits, blocks, shocks, ring-outs,
  which moves land).

`--search MINUTES` (or `--evaluations N`) is another mode: the pattern search of
`scripts/balance_search.py` (its flags), which looks for the patterns no one thought of.

These are measurements, not tests: the unit suite checks only what must always hold
(every match ends, the same seed gives the same match, the CPU is pure); whether level 6
beats level 4 often enough is read here, on today's numbers.

Every (level pair, fighter pair) cell plays `--matches` matches for each of the two side
assignments, seeds counting up from `--seed`, so p1's edge (if any) cancels out; pattern
and ladder matches alternate sides and go round the fighter pairs the same way. The
whole run is deterministic: the same arguments print the same tables.

    scripts/balance.py [--sections patterns,ladder,pairs] [--matches N] [--seed S]
                       [--levels easy,normal,hard] [--fighters bonbon,kiko,tetsu]
                       [--patterns 'G*1;P*2,.*8'] [--pattern-levels 2,4,6,8]
                       [--pattern-seeds 10] [--ladder-matches 20] [--json]
"""

from __future__ import annotations

import argparse
import itertools
import json
import subprocess
import sys
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from game.controllers import CpuController, parse_pattern  # noqa: E402
from game.runner import controller_for, run_match  # noqa: E402
from game.session import Controller, MatchSession  # noqa: E402
from game.sim import events as ev  # noqa: E402
from game.sim.cpu import LEVEL_ALIASES, LEVELS  # noqa: E402
from game.sim.fighters import FighterDef, load_roster  # noqa: E402
from game.sim.state import MatchConfig  # noqa: E402

REASONS = ("ko", "double_ko", "ring_out", "time")
MAX_TICKS = 20_000  # far above any match: rounds are timed
SECTIONS = ("patterns", "ladder", "pairs")
# name, pattern (the `pattern:` side value without its prefix)
PATTERNS = (
    ("hold guard", "G*1"),
    ("crouch guard", "DG*1"),
    ("jab mash", "P*2,.*8"),
    ("low-kick mash", "DK*2,D*12"),
    ("jump-in kick", "UF*10,K*2,.*30"),
    ("throw mash", "PG*2,.*10"),
    ("straight mash", "FP*2,.*10"),
    ("walk-in straight", "FP*2,F*4"),
    ("string P,P,K", "P*2,.*4,P*2,.*8,K*2,.*30"),
    ("string P,P,D+K", "P*2,.*4,P*2,.*8,DK*2,.*30"),
    ("walk-in P,P,K", "F*6,P*2,.*4,P*2,.*8,K*2,.*16"),
)
PATTERN_LEVELS = ("2", "4", "6", "8")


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
    round_winners: tuple[int | None, ...] = ()  # per round: 0, 1, or None for a draw
    damage: tuple[int, int] = (0, 0)  # dealt by


def play(
    roster: Mapping[str, FighterDef],
    fighters: tuple[str, str],
    levels: tuple[str, str],
    seed: int,
    config: MatchConfig | None = None,
) -> Game:
    """One match; a side's level is a CPU level, or a side value that is not a CPU
    (`pattern:...`, `random:SEED`); `config` sets the rules (Kids mode, round length)."""
    sides: list[Controller] = [
        CpuController(level) if level in LEVELS or level in LEVEL_ALIASES else controller_for(level)
        for level in levels
    ]
    session = MatchSession(roster, fighters, sides, seed=seed, config=config, views=False)
    run = run_match(session, max_ticks=MAX_TICKS)
    state = session.state
    moves: Counter[str] = Counter(
        e.move for e in session.events.all_events() if isinstance(e, ev.Hit)
    )
    if state.match.phase != "match_over":
        raise RuntimeError(f"seed {seed} {fighters} {levels}: no end in {MAX_TICKS} ticks")
    winner = {"p1": 0, "p2": 1}.get(state.match.winner or "draw")
    s = run.stats
    damage = [0, 0]
    for e in session.events.all_events():
        if isinstance(e, ev.Hit):
            damage[e.attacker] += e.damage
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
        tuple({"p1": 0, "p2": 1}.get(r.winner) for r in state.match.results),
        (damage[0], damage[1]),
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


def play_patterns(
    roster: Mapping[str, FighterDef],
    patterns: Sequence[tuple[str, str]],
    levels: Sequence[str],
    fighters: Sequence[str],
    matches: int,
    seed: int,
) -> list[Game]:
    """Each pattern against each level `matches` times: sides alternate, fighter pairs
    (mirrors too) go round."""
    pairs = list(itertools.product(fighters, repeat=2))
    games: list[Game] = []
    for _, pattern in patterns:
        for level in levels:
            for i in range(matches):
                pair = pairs[i % len(pairs)]
                sides = (level, f"pattern:{pattern}")
                if i % 2:
                    sides = (sides[1], sides[0])
                games.append(play(roster, pair, sides, seed))
                seed += 1
    return games


def play_ladder(
    roster: Mapping[str, FighterDef],
    levels: Sequence[str],
    fighters: Sequence[str],
    matches: int,
    seed: int,
) -> list[Game]:
    """Level N against level N-2, `matches` times each, sides alternating."""
    pairs = list(itertools.product(fighters, repeat=2))
    games: list[Game] = []
    for upper, lower in zip(levels[2:], levels, strict=False):
        for i in range(matches):
            pair = pairs[i % len(pairs)]
            sides = (upper, lower) if i % 2 == 0 else (lower, upper)
            games.append(play(roster, pair, sides, seed))
            seed += 1
    return games


def patterns_table(games: Sequence[Game], patterns: Sequence[tuple[str, str]]) -> str:
    rows = []
    for name, pattern in patterns:
        side = f"pattern:{pattern}"
        levels = dict.fromkeys(
            g.levels[1 - g.levels.index(side)] for g in games if side in g.levels
        )
        for level in levels:
            cell = [g for g in games if side in g.levels and level in g.levels]
            cpu_won = sum(g.winner == g.levels.index(level) for g in cell)
            pattern_won = sum(g.winner == g.levels.index(side) for g in cell)
            draws = sum(g.winner is None for g in cell)
            reasons = Counter(r for g in cell for r in g.reasons)
            time_won = sum(
                g.winner == g.levels.index(side) and g.reasons[-1] == "time" for g in cell
            )
            time_rounds = sum(
                w == g.levels.index(side) and r == "time"
                for g in cell
                for w, r in zip(g.round_winners, g.reasons, strict=True)
            )
            rows.append(
                [
                    f"{name} ({pattern})",
                    level,
                    len(cell),
                    cpu_won,
                    draws,
                    pattern_won,
                    " ".join(f"{r} {reasons[r]}" for r in REASONS if reasons[r]),
                    f"{time_won} / {time_rounds}",
                ]
            )
    header = [
        "pattern",
        "CPU",
        "matches",
        "CPU won",
        "draws",
        "CPU lost",
        "rounds ended",
        "pattern won by time (matches / rounds)",
    ]
    return table(
        "fixed patterns against the CPU (target: CPU wins 9 of 10 at level 4+, no time-over lost)",
        header,
        rows,
    )


def ladder_table(games: Sequence[Game], levels: Sequence[str]) -> str:
    rows = []
    for upper, lower in zip(levels[2:], levels, strict=False):
        cell = [g for g in games if sorted(g.levels) == sorted((upper, lower))]
        won = sum(g.winner == g.levels.index(upper) for g in cell)
        lost = sum(g.winner == g.levels.index(lower) for g in cell)
        draws = sum(g.winner is None for g in cell)
        rows.append([upper, lower, len(cell), won, draws, lost, pct(won, len(cell))])
    header = ["level N", "level N-2", "matches", "N won", "draws", "N lost", "N win rate"]
    return table("level N against level N-2 (target: N wins at least 70 %)", header, rows)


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
    args_given = sys.argv[1:] if argv is None else list(argv)
    if any(a.split("=")[0] in ("--search", "--evaluations") for a in args_given):
        # The pattern search is a mode of its own, with its own flags, in a script of its
        # own (which imports this one: run, not imported, so no import circle).
        search = Path(__file__).resolve().with_name("balance_search.py")
        return subprocess.run([sys.executable, str(search), *args_given], check=False).returncode
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    parser.add_argument(
        "--sections", default=",".join(SECTIONS), help=f"which tables: {','.join(SECTIONS)}"
    )
    parser.add_argument(
        "--matches", type=int, default=2, help="pairs: matches per side assignment of each cell"
    )
    parser.add_argument("--seed", type=int, default=1000, help="first match's seed")
    parser.add_argument(
        "--levels", default=",".join(PATTERN_LEVELS), help="pairs: CPU levels to pair"
    )
    parser.add_argument("--fighters", help="fighter ids to pair (default: the whole roster)")
    parser.add_argument(
        "--patterns",
        default=";".join(p for _, p in PATTERNS),
        help="patterns: `;`-separated patterns as `--p1 pattern:...` takes them",
    )
    parser.add_argument(
        "--pattern-levels", default=",".join(PATTERN_LEVELS), help="patterns: CPU levels"
    )
    parser.add_argument("--pattern-seeds", type=int, default=10, help="patterns: matches a cell")
    parser.add_argument(
        "--ladder-levels", default=",".join(LEVELS), help="ladder: the levels, weakest first"
    )
    parser.add_argument("--ladder-matches", type=int, default=20, help="ladder: matches a pair")
    parser.add_argument("--json", action="store_true", help="print every match as JSON")
    args = parser.parse_args(argv)
    roster = load_roster()
    sections = args.sections.split(",")
    fighters = args.fighters.split(",") if args.fighters else list(roster)
    known = ", ".join([*LEVELS, *LEVEL_ALIASES])
    level_lists = {}
    for flag in ("levels", "pattern_levels", "ladder_levels"):
        level_lists[flag] = getattr(args, flag).split(",")
        for level in level_lists[flag]:
            if level not in LEVELS and level not in LEVEL_ALIASES:
                name = flag.replace("_", "-")
                parser.error(f"--{name}: no level {level!r} (known: {known})")
    for section in sections:
        if section not in SECTIONS:
            parser.error(f"--sections: no section {section!r} (known: {', '.join(SECTIONS)})")
    for fighter in fighters:
        if fighter not in roster:
            parser.error(f"--fighters: no fighter {fighter!r} (known: {', '.join(roster)})")
    names = dict((p, n) for n, p in PATTERNS)
    patterns = []
    for pattern in args.patterns.split(";"):
        try:
            parse_pattern(pattern)
        except ValueError as exc:
            parser.error(f"--patterns: {pattern!r}: {exc}")
        patterns.append((names.get(pattern, "pattern"), pattern))
    for flag in ("matches", "pattern_seeds", "ladder_matches"):
        if getattr(args, flag) < 1:
            parser.error(f"--{flag.replace('_', '-')}: must be at least 1")

    # Each section counts its seeds up from --seed: what one plays does not change
    # with what the others play.
    seed = args.seed
    games: dict[str, list[Game]] = {}
    if "patterns" in sections:
        games["patterns"] = play_patterns(
            roster, patterns, level_lists["pattern_levels"], fighters, args.pattern_seeds, seed
        )
    if "ladder" in sections:
        games["ladder"] = play_ladder(
            roster, level_lists["ladder_levels"], fighters, args.ladder_matches, seed
        )
    if "pairs" in sections:
        games["pairs"] = play_all(roster, level_lists["levels"], fighters, args.matches, seed)
    if args.json:
        print(json.dumps([g for section in games.values() for g in summary(section)]))
        return 0
    texts: list[str] = []
    if "patterns" in games:
        played = games["patterns"]
        texts.append(f"{len(played)} pattern-vs-CPU matches (seeds {args.seed}..)")
        texts.append(patterns_table(played, patterns))
    if "ladder" in games:
        played = games["ladder"]
        texts.append(f"{len(played)} CPU-vs-CPU ladder matches (seeds {seed}..)")
        texts.append(ladder_table(played, level_lists["ladder_levels"]))
    if "pairs" in games:
        played = games["pairs"]
        levels = level_lists["levels"]
        level_pairs = list(itertools.combinations_with_replacement(levels, 2))
        texts.append(f"{len(played)} CPU-vs-CPU matches (seeds {seed}..{seed + len(played) - 1})")
        texts += [
            level_table(played, level_pairs),
            matchup_table(played, fighters),
            reasons_table(played, level_pairs),
            per_match_table(played, level_pairs),
            moves_table(played, roster),
        ]
    print("\n\n".join(texts))
    return 0


if __name__ == "__main__":
    sys.exit(main())
