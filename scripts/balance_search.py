"""Balance search: looking for a button pattern that beats the CPU, and tables of the best.

`scripts/balance.py` plays the patterns someone thought of; this looks for the ones no
one did. Per fighter, with Kids mode off and on for the pattern side, against CPU levels
4, 6 and 8 (a cell each), a seeded random search and hill climb over `pattern:` strings
(letters U D B F P K G or `.`, `*TICKS` each, up to 8 segments): it starts from the
known mashes, then mutates the best so far (a segment's letters or ticks, a segment
added, removed or redrawn) or, now and then, draws a fresh pattern; a candidate at least
as good as the best takes its place. Fitness, over a few climbing seeds: matches won,
then rounds won, then damage dealt. The CPU side goes round the fighters and the sides
alternate, the same rotation for every candidate.

At the end each cell's best is played again over fresh seeds (disjoint from the climbing
ones) and printed as a table with fixed rows: random presses (`random:SEED`, one seed a
match) and the mashes against levels 1 and 2, and the known bad patterns against 4, 6
and 8. The targets are the issue's: see README (The CPU).

    scripts/balance_search.py --search MINUTES | --evaluations N [--seed S]
        [--fighters bonbon,tetsu] [--levels 4,6,8] [--kids off,on] [--climb-matches 3]
        [--fresh-matches 20] [--fixed-matches 10] [--round-seconds 30]
        [--rounds-to-win 2] [--json]

(`scripts/balance.py --search MINUTES` and `--evaluations N` run this too.) `--search`
splits MINUTES of wall time over the cells (a cell that ends early leaves its time to
the next); the clock decides only how many candidates a cell gets, every match is
deterministic. `--evaluations N` gives each cell N candidates and reads no clock: the
same arguments print the same tables.
"""

from __future__ import annotations

import argparse
import json
import random
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

from balance import Game, pct, play, table  # noqa: E402

from game.controllers import parse_pattern  # noqa: E402
from game.sim.cpu import LEVEL_ALIASES, LEVELS  # noqa: E402
from game.sim.fighters import FighterDef, load_roster  # noqa: E402
from game.sim.state import CONFIG_RANGES, MatchConfig  # noqa: E402

LETTERS = "UDBFPKG"  # the canonical order a segment's letters are written in
MAX_SEGMENTS = 8
MAX_SEGMENT_TICKS = 60  # a second: longer holds are waiting, which `.` segments do
SEARCH_LEVELS = ("4", "6", "8")
# Where the search starts in every cell: the mashes known to do best.
STARTERS = ("P*1,.*8", "F*4,P*2,.*4,P*2,.*8,DK*2,.*20", "K*1,.*8")
# A fresh pattern instead of a mutation of the best, this often.
RESTART_SHARE = 0.2
# Fresh seeds start this far above --seed: never a climbing seed.
FRESH_SEED_OFFSET = 100_000
# Fixed rows: (name, pattern, fighter (None: every fighter, a row each), Kids mode).
KNOWN_BAD = (
    ("walk in, jab, jab, low kick", "F*4,P*2,.*4,P*2,.*8,DK*2,.*20", None, False),
    ("Kids-mode Bonbon jab mash", "P*1,.*8", "bonbon", True),
    ("Tetsu's F+P+K held, back", "FPK*12,B*28", "tetsu", False),
)
MASHES = (
    ("jab mash", "P*1,.*8"),
    ("kick mash", "K*1,.*8"),
    ("P,P,K loop", "P*2,.*4,P*2,.*8,K*2,.*30"),
)
MASH_LEVELS = ("1", "2")
RANDOM_NAME = "random presses"
# The targets, as the pattern side's most (or least) share of wins.
MOST_WINS = {"4": 0.20, "6": 0.10, "8": 0.05}
MOST_TIME_ROUNDS = {"6": 0.05, "8": 0.05}  # of rounds played, won by time-over
LEAST_WINS = {(RANDOM_NAME, "1"): 0.6, (RANDOM_NAME, "2"): 0.3}
LEAST_WINS.update({(name, "1"): 0.6 for name, _ in MASHES})

Segment = tuple[str, int]  # letters in LETTERS order, or ".", and ticks


# -- patterns ------------------------------------------------------------------------


def pattern_text(segments: Sequence[Segment]) -> str:
    return ",".join(f"{letters}*{ticks}" for letters, ticks in segments)


def segments_of(text: str) -> list[Segment]:
    parse_pattern(text)  # ValueError if it is not a pattern
    out = []
    for part in text.split(","):
        letters, _, ticks = part.partition("*")
        out.append((letters, int(ticks)))
    return out


def random_letters(rng: random.Random) -> str:
    """Nothing a third of the time, else one to three letters (a stick never holds up
    with down or back with forward)."""
    if rng.random() < 1 / 3:
        return "."
    picked = set(rng.sample(LETTERS, rng.choice((1, 1, 2, 2, 3))))
    if {"U", "D"} <= picked:
        picked.discard(rng.choice("UD"))
    if {"B", "F"} <= picked:
        picked.discard(rng.choice("BF"))
    return "".join(c for c in LETTERS if c in picked)


def random_ticks(rng: random.Random) -> int:
    """Short presses more often than long holds."""
    return min(MAX_SEGMENT_TICKS, max(1, int(rng.expovariate(1 / 8)) + 1))


def random_pattern(rng: random.Random) -> list[Segment]:
    return [(random_letters(rng), random_ticks(rng)) for _ in range(rng.randint(1, MAX_SEGMENTS))]


def toggle_letter(letters: str, rng: random.Random) -> str:
    """One letter in or out (a direction swaps out its opposite)."""
    picked = set() if letters == "." else set(letters)
    letter = rng.choice(LETTERS)
    if letter in picked:
        picked.discard(letter)
    else:
        picked.add(letter)
        for a, b in (("U", "D"), ("B", "F")):
            if letter in (a, b):
                picked.discard(b if letter == a else a)
    return "".join(c for c in LETTERS if c in picked) or "."


def mutate(segments: Sequence[Segment], rng: random.Random) -> list[Segment]:
    """One change: a segment's letters or ticks, a segment added, removed or redrawn."""
    out = list(segments)
    moves = ["letters", "ticks", "redraw"]
    if len(out) < MAX_SEGMENTS:
        moves.append("add")
    if len(out) > 1:
        moves.append("remove")
    move = rng.choice(moves)
    i = rng.randrange(len(out))
    letters, ticks = out[i]
    if move == "letters":
        out[i] = (toggle_letter(letters, rng), ticks)
    elif move == "ticks":
        step = rng.randint(1, max(1, ticks // 2))
        ticks = ticks + step if rng.random() < 0.5 else ticks - step
        out[i] = (letters, min(MAX_SEGMENT_TICKS, max(1, ticks)))
    elif move == "redraw":
        out[i] = (random_letters(rng), random_ticks(rng))
    elif move == "add":
        out.insert(rng.randrange(len(out) + 1), (random_letters(rng), random_ticks(rng)))
    else:
        del out[i]
    return out


def candidate(best: Sequence[Segment] | None, rng: random.Random) -> list[Segment]:
    if best is None or rng.random() < RESTART_SHARE:
        return random_pattern(rng)
    out = mutate(best, rng)
    for _ in range(rng.choice((0, 0, 1, 2))):  # now and then a bigger jump
        out = mutate(out, rng)
    return out


# -- scoring -------------------------------------------------------------------------


@dataclass(frozen=True)
class Score:
    """How the pattern side did over a set of matches."""

    matches: int = 0
    wins: int = 0
    rounds: int = 0
    round_wins: int = 0
    time_round_wins: int = 0  # rounds it won by time-over
    damage: int = 0  # dealt

    def key(self) -> tuple[int, int, int]:
        return (self.wins, self.round_wins, self.damage)

    def add(self, game: Game, side: int) -> Score:
        won = [w == side for w in game.round_winners]
        return Score(
            self.matches + 1,
            self.wins + (game.winner == side),
            self.rounds + len(game.round_winners),
            self.round_wins + sum(won),
            self.time_round_wins
            + sum(w and r == "time" for w, r in zip(won, game.reasons, strict=True)),
            self.damage + game.damage[side],
        )


@dataclass(frozen=True)
class Rules:
    """What every match of a run shares: the roster, the rules, the CPU fighters' round."""

    roster: Mapping[str, FighterDef]
    fighters: tuple[str, ...]
    round_seconds: int
    rounds_to_win: int

    def config(self, kids_side: int | None) -> MatchConfig:
        return MatchConfig(
            round_seconds=self.round_seconds,
            rounds_to_win=self.rounds_to_win,
            kids=0 if kids_side is None else 1 << kids_side,
        )


def score(
    rules: Rules,
    side_value: Callable[[int], str],
    fighter: str | None,
    kids: bool,
    level: str,
    seeds: Sequence[int],
) -> Score:
    """Match k (seed `seeds[k]`): the side `side_value(k)` (a pattern, random presses)
    plays `fighter` (None: the fighters in turn) against the CPU at `level`, on p1 when k
    is even; the CPU's fighter goes round the fighters."""
    n = len(rules.fighters)
    total = Score()
    for k, seed in enumerate(seeds):
        own = fighter if fighter is not None else rules.fighters[k % n]
        other = rules.fighters[(k + (0 if fighter is not None else 1 + k // n)) % n]
        side = k % 2
        levels = (side_value(k), level) if side == 0 else (level, side_value(k))
        pair = (own, other) if side == 0 else (other, own)
        game = play(rules.roster, pair, levels, seed, rules.config(side if kids else None))
        total = total.add(game, side)
    return total


def fixed_side(text: str) -> Callable[[int], str]:
    """The pattern's side value for every match."""
    side = f"pattern:{text}"
    return lambda _k: side


# -- the search ----------------------------------------------------------------------


@dataclass(frozen=True)
class Cell:
    fighter: str
    kids: bool
    level: str


@dataclass
class Climb:
    """One cell's search: its best pattern and how it scored on the climbing seeds."""

    cell: Cell
    best: str
    climb: Score
    evaluations: int
    improvements: int


def climb(
    rules: Rules,
    cell: Cell,
    seeds: Sequence[int],
    rng: random.Random,
    more: Callable[[int], bool],
) -> Climb:
    """Candidates while `more(evaluations so far)` (at least one): the starters first,
    then mutations of the best and fresh draws. A candidate tried before is not played
    again."""
    seen: dict[str, Score] = {}
    best: list[Segment] | None = None
    best_score = Score()
    improvements = 0
    while not seen or more(len(seen)):
        if len(seen) < len(STARTERS):
            segments = segments_of(STARTERS[len(seen)])
        else:
            for _ in range(100):
                segments = candidate(best, rng)
                if pattern_text(segments) not in seen:
                    break
        text = pattern_text(segments)
        result = score(rules, fixed_side(text), cell.fighter, cell.kids, cell.level, seeds)
        seen[text] = result
        if best is None or result.key() >= best_score.key():
            improvements += best is None or result.key() > best_score.key()
            best, best_score = segments, result
    assert best is not None
    return Climb(cell, pattern_text(best), best_score, len(seen), improvements)


@dataclass(frozen=True)
class Row:
    """A table row: a side value's matches over fresh seeds against one CPU level."""

    kind: str  # "search", "fixed" or "known bad"
    name: str
    fighter: str  # a fighter, or "all" (in turn)
    kids: bool
    level: str
    pattern: str
    fresh: Score

    def target(self) -> tuple[str, bool | None]:
        """The issue's target for this row, and whether it is met (None: no target)."""
        wins = self.fresh.wins / self.fresh.matches if self.fresh.matches else 0.0
        time_share = self.fresh.time_round_wins / self.fresh.rounds if self.fresh.rounds else 0.0
        least = LEAST_WINS.get((self.name, self.level))
        if least is not None:
            return f"wins >= {least:.0%}", wins >= least
        if self.level in MOST_WINS:
            most = MOST_WINS[self.level]
            words = f"wins <= {most:.0%}"
            met = wins <= most
            if self.level in MOST_TIME_ROUNDS:
                words += f", time <= {MOST_TIME_ROUNDS[self.level]:.0%}"
                met = met and time_share <= MOST_TIME_ROUNDS[self.level]
            return words, met
        return "-", None


def results_table(rows: Sequence[Row]) -> str:
    body = []
    width = max((len(row.pattern) for row in rows), default=0)
    for row in rows:
        s = row.fresh
        words, met = row.target()
        body.append(
            [
                row.name,
                row.fighter,
                "on" if row.kids else "off",
                row.level,
                f"{s.wins}/{s.matches}",
                pct(s.wins, s.matches),
                f"{s.round_wins}/{s.rounds}",
                f"{pct(s.time_round_wins, s.rounds).strip()} ({s.time_round_wins})",
                words,
                {True: "met", False: "MISSED", None: "-"}[met],
                row.pattern.ljust(width),
            ]
        )
    header = [
        "row",
        "fighter",
        "kids",
        "CPU",
        "won",
        "win %",
        "rounds won",
        "rounds won by time",
        "target (pattern side)",
        "",
        "pattern".ljust(width),
    ]
    return table("the pattern side over fresh seeds (target: README, The CPU)", header, body)


def run(
    rules: Rules,
    *,
    seed: int,
    levels: Sequence[str],
    kids_modes: Sequence[bool],
    climb_matches: int,
    fresh_matches: int,
    fixed_matches: int,
    evaluations: int | None = None,
    minutes: float | None = None,
    progress: Callable[[str], None] = lambda _line: None,
) -> tuple[list[Climb], list[Row]]:
    """The search and the table's rows. With `evaluations` the result is a function of
    the arguments; with `minutes` (the clock read between candidates) only how many
    candidates each cell gets varies."""
    cells = [Cell(f, k, lv) for f in rules.fighters for k in kids_modes for lv in levels]
    climb_seeds = [seed + k for k in range(climb_matches)]
    fresh_seeds = [seed + FRESH_SEED_OFFSET + k for k in range(fresh_matches)]
    fixed_seeds = [seed + FRESH_SEED_OFFSET + k for k in range(fixed_matches)]
    start = time.monotonic()
    climbs: list[Climb] = []
    for i, cell in enumerate(cells):
        if evaluations is not None:
            count = evaluations

            def more(done: int, count: int = count) -> bool:
                return done < count
        else:
            assert minutes is not None
            deadline = start + minutes * 60.0 * (i + 1) / len(cells)

            def more(done: int, deadline: float = deadline) -> bool:
                return time.monotonic() < deadline

        # Each cell's draws from its own seed: a cell's search does not depend on how
        # many candidates the cells before it got.
        rng = random.Random(seed * 1_000_003 + i)
        result = climb(rules, cell, climb_seeds, rng, more)
        climbs.append(result)
        progress(
            f"{cell.fighter} kids {'on' if cell.kids else 'off'} cpu:{cell.level}: "
            f"{result.evaluations} candidates, best {result.best} "
            f"({result.climb.wins}/{result.climb.matches} on the climbing seeds)"
        )

    progress(f"the best patterns over {fresh_matches} fresh seeds")
    # A pattern played again on the same seeds plays the same matches (a cell's best is
    # often a known bad pattern's row): each is played once.
    played: dict[tuple[str, str | None, bool, str, tuple[int, ...]], Score] = {}

    def replay(text: str, fighter: str | None, kids: bool, level: str, seeds: list[int]) -> Score:
        key = (text, fighter, kids, level, tuple(seeds))
        if key not in played:
            played[key] = score(rules, fixed_side(text), fighter, kids, level, seeds)
        return played[key]

    rows = []
    for c in climbs:
        cell = c.cell
        fresh = replay(c.best, cell.fighter, cell.kids, cell.level, fresh_seeds)
        rows.append(Row("search", "best found", cell.fighter, cell.kids, cell.level, c.best, fresh))
    progress("the fixed rows")
    for level in MASH_LEVELS:

        def random_side(k: int) -> str:
            return f"random:{seed + k}"

        rows.append(
            Row(
                "fixed",
                RANDOM_NAME,
                "all",
                False,
                level,
                f"random:{seed}..{seed + fixed_matches - 1}",
                score(rules, random_side, None, False, level, fixed_seeds),
            )
        )
        for name, text in MASHES:
            fresh = replay(text, None, False, level, fixed_seeds)
            rows.append(Row("fixed", name, "all", False, level, text, fresh))
    for name, text, fighter, kids in KNOWN_BAD:
        for who in [fighter] if fighter is not None else list(rules.fighters):
            if who not in rules.fighters:
                continue
            for level in levels:
                fresh = replay(text, who, kids, level, fresh_seeds)
                rows.append(Row("known bad", name, who, kids, level, text, fresh))
    return climbs, rows


def report(climbs: Sequence[Climb], rows: Sequence[Row]) -> dict[str, object]:
    def row(r: Row) -> dict[str, object]:
        words, met = r.target()
        return {**asdict(r), "target": words, "met": met}

    return {
        "cells": [
            {
                "fighter": c.cell.fighter,
                "kids": c.cell.kids,
                "level": c.cell.level,
                "best": c.best,
                "climb": asdict(c.climb),
                "evaluations": c.evaluations,
                "improvements": c.improvements,
            }
            for c in climbs
        ],
        "rows": [row(r) for r in rows],
    }


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    budget = parser.add_mutually_exclusive_group(required=True)
    budget.add_argument("--search", type=float, metavar="MINUTES", help="wall time to search")
    budget.add_argument(
        "--evaluations", type=int, metavar="N", help="candidates a cell (deterministic)"
    )
    parser.add_argument("--seed", type=int, default=1000, help="climbing seeds start here")
    parser.add_argument("--fighters", help="pattern-side fighters (default: the whole roster)")
    parser.add_argument("--levels", default=",".join(SEARCH_LEVELS), help="CPU levels to beat")
    parser.add_argument("--kids", default="off,on", help="Kids mode on the pattern side")
    parser.add_argument("--climb-matches", type=int, default=3, help="matches a candidate")
    parser.add_argument("--fresh-matches", type=int, default=20, help="matches a best pattern")
    parser.add_argument("--fixed-matches", type=int, default=10, help="random and mash rows")
    lo, hi = CONFIG_RANGES["round_seconds"]
    parser.add_argument("--round-seconds", type=int, default=MatchConfig().round_seconds)
    parser.add_argument("--rounds-to-win", type=int, default=MatchConfig().rounds_to_win)
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    args = parser.parse_args(argv)
    roster = load_roster()
    fighters = args.fighters.split(",") if args.fighters else list(roster)
    for fighter in fighters:
        if fighter not in roster:
            parser.error(f"--fighters: no fighter {fighter!r} (known: {', '.join(roster)})")
    levels = args.levels.split(",")
    for level in levels:
        if level not in LEVELS and level not in LEVEL_ALIASES:
            parser.error(f"--levels: no level {level!r} (known: {', '.join(LEVELS)})")
    kids_words = {"off": False, "on": True}
    kids = []
    for word in args.kids.split(","):
        if word not in kids_words:
            parser.error(f"--kids: expected off, on or off,on, got {word!r}")
        kids.append(kids_words[word])
    for flag in ("climb_matches", "fresh_matches", "fixed_matches", "rounds_to_win"):
        if getattr(args, flag) < 1:
            parser.error(f"--{flag.replace('_', '-')}: must be at least 1")
    if not 0 <= args.seed <= 1 << 63:
        parser.error("--seed: must be 0 to 2^63")
    if not lo <= args.round_seconds <= hi:
        parser.error(f"--round-seconds: must be {lo:.0f} to {hi:.0f}")
    if args.evaluations is not None and args.evaluations < 1:
        parser.error("--evaluations: must be at least 1")
    if args.search is not None and not 0 < args.search < 24 * 60:
        parser.error("--search: must be more than 0 minutes and less than a day")
    rules = Rules(roster, tuple(fighters), args.round_seconds, args.rounds_to_win)
    began = time.monotonic()
    climbs, rows = run(
        rules,
        seed=args.seed,
        levels=levels,
        kids_modes=kids,
        climb_matches=args.climb_matches,
        fresh_matches=args.fresh_matches,
        fixed_matches=args.fixed_matches,
        evaluations=args.evaluations,
        minutes=args.search,
        progress=lambda line: print(line, file=sys.stderr, flush=True),
    )
    # The time taken goes to stderr: with --evaluations, stdout is a function of the
    # arguments.
    print(f"{time.monotonic() - began:.0f} s in all", file=sys.stderr)
    if args.json:
        print(json.dumps(report(climbs, rows)))
        return 0
    searched = sum(c.evaluations for c in climbs)
    budget_words = (
        f"{args.evaluations} candidates a cell"
        if args.evaluations is not None
        else f"{args.search:g} minutes"
    )
    print(
        f"{searched} candidates over {len(climbs)} cells ({budget_words}, "
        f"{args.climb_matches} climbing matches each, seeds {args.seed}..); best patterns "
        f"and fixed rows over fresh seeds {args.seed + FRESH_SEED_OFFSET}.."
    )
    print(results_table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
