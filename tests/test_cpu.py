"""The CPU fighter: full matches end properly, both sides fight, it is deterministic and pure.

Only what must hold whatever the tuning is asserted here. How often one level or fighter
beats another, how rounds tend to end and how many hits and blocks a match holds are
balance, measured by `scripts/balance.py` (tables), not asserted on today's numbers.
"""

from __future__ import annotations

import json
import subprocess
import sys
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from game.controllers import CpuController
from game.runner import MatchRun
from game.sim import events as ev
from game.sim.cpu import LEVELS, cpu_input
from game.sim.fighters import FighterDef
from game.sim.inputs import ALL_BUTTONS
from game.sim.state import checksum, new_game, save
from game.sim.step import step
from tests.scenario import play_cpu

Roster = Mapping[str, FighterDef]
ROOT = Path(__file__).resolve().parent.parent
FIGHTERS = ("bonbon", "kiko", "tetsu")
MATCHUPS = [(a, b) for a in FIGHTERS for b in FIGHTERS]  # all 9, mirrors included
REASONS = {"ko", "double_ko", "ring_out", "time"}
MAX_TICKS = 20_000
N_MATCHES = 20


@dataclass
class Played:
    run: MatchRun
    fighters: tuple[str, str]
    seed: int
    hit_moves: Counter[str] = field(default_factory=Counter)


def play(roster: Roster, fighters: tuple[str, str], seed: int, levels: tuple[str, str]) -> Played:
    result = play_cpu(roster, fighters, levels, seed=seed, max_ticks=MAX_TICKS)
    moves: Counter[str] = Counter(
        e.move for e in result.session.events.all_events() if isinstance(e, ev.Hit)
    )
    return Played(result, fighters, seed, moves)


@pytest.fixture(scope="module")
def matches(roster: Roster) -> list[Played]:
    """20 normal-vs-normal matches, seeds 100..119, rotating through the matchups."""
    return [
        play(roster, MATCHUPS[i % len(MATCHUPS)], 100 + i, ("normal", "normal"))
        for i in range(N_MATCHES)
    ]


def test_every_match_ends(matches: list[Played]) -> None:
    for m in matches:
        state = m.run.state
        assert state.match.phase == "match_over", f"seed {m.seed} {m.fighters}: not over"
        assert state.tick < MAX_TICKS
        assert state.match.winner in ("p1", "p2", "draw")
        need = state.config.rounds_to_win
        assert max(state.match.wins) >= need
        if state.match.winner != "draw":
            winner = 0 if state.match.winner == "p1" else 1
            assert state.match.wins[winner] >= need > state.match.wins[1 - winner]


def test_every_round_ends_by_a_rule(matches: list[Played]) -> None:
    for m in matches:
        results = m.run.state.match.results
        need = m.run.state.config.rounds_to_win
        # Every round gives someone a win (a draw gives both), so a match is short.
        assert need <= len(results) <= 2 * need - 1
        assert [r.round for r in results] == list(range(1, len(results) + 1))
        for r in results:
            assert r.reason in REASONS, f"seed {m.seed}: round {r.round} ended by {r.reason!r}"
            assert r.winner in ("p1", "p2", "draw")
            assert 0 < r.ticks <= m.run.state.config.round_ticks
            if r.reason == "double_ko":
                assert r.winner == "draw"
            if r.reason == "ko":
                assert r.winner != "draw"


def test_both_sides_land_hits_and_block(matches: list[Played]) -> None:
    """Over 20 whole matches each side's CPU attacks and guards at least once: a CPU that
    never lands a blow or never raises its shield is broken, not badly tuned."""
    for player in (0, 1):
        assert sum(m.run.stats.hits[player] for m in matches) > 0, f"p{player + 1} never hit"
        assert sum(m.run.stats.blocks[player] for m in matches) > 0, f"p{player + 1} never blocked"


def test_only_attacks_land(matches: list[Played], roster: Roster) -> None:
    landed: Counter[str] = Counter()
    for m in matches:
        landed.update(m.hit_moves)
    attacks = {mv.name for f in roster.values() for mv in f.attacks}
    assert landed and set(landed) <= attacks, landed


def test_match_records_add_up(matches: list[Played]) -> None:
    for m in matches:
        assert sum(m.hit_moves.values()) == sum(m.run.stats.hits)
        assert len(m.run.inputs) == m.run.state.tick
        for buttons in m.run.inputs:
            assert all(0 <= b <= ALL_BUTTONS for b in buttons)


def test_same_seed_gives_identical_match(roster: Roster) -> None:
    for fighters, seed in ((("kiko", "tetsu"), 7), (("bonbon", "bonbon"), 8)):
        a = play(roster, fighters, seed, ("normal", "hard"))
        b = play(roster, fighters, seed, ("normal", "hard"))
        assert a.run.inputs == b.run.inputs
        assert checksum(a.run.state) == checksum(b.run.state)
        assert a.run.state.match.results == b.run.state.match.results
        assert a.run.stats == b.run.stats


def test_different_seeds_give_different_matches(roster: Roster) -> None:
    runs = [play(roster, ("kiko", "tetsu"), seed, ("normal", "normal")) for seed in range(5)]
    checksums = {checksum(r.run.state) for r in runs}
    assert len(checksums) == len(runs)
    inputs = {r.run.inputs for r in runs}
    assert len(inputs) == len(runs)
    assert len({r.run.state.tick for r in runs}) > 1


def test_levels_are_ordered() -> None:
    easy, normal, hard = LEVELS["easy"], LEVELS["normal"], LEVELS["hard"]
    assert easy.reaction_frames > normal.reaction_frames > hard.reaction_frames
    assert easy.guard_chance < normal.guard_chance < hard.guard_chance
    assert easy.punish_chance < normal.punish_chance < hard.punish_chance
    with pytest.raises(ValueError, match="unknown CPU level"):
        CpuController("impossible")


@pytest.mark.parametrize("level", sorted(LEVELS))
def test_cpu_input_is_pure(roster: Roster, level: str) -> None:
    state = new_game(roster, ("tetsu", "bonbon"), seed=31)
    cpu = LEVELS[level]
    nonzero = 0
    for _ in range(2500):
        if state.match.phase == "match_over":
            break
        before = save(state)
        digest = checksum(state)
        picks = []
        for player in (0, 1):
            first = cpu_input(state, player, cpu)
            assert save(state) == before, f"tick {state.tick}: cpu_input changed the state"
            second = cpu_input(state, player, cpu)
            assert first == second, f"tick {state.tick}: p{player + 1} changed its mind"
            assert checksum(state) == digest
            picks.append(first)
        first = (picks[0], picks[1])
        assert all(0 <= b <= ALL_BUTTONS for b in first)
        nonzero += any(first)
        step(state, first)
    assert nonzero > 100  # it really did play


def test_cpu_is_idle_outside_the_fight(roster: Roster) -> None:
    state = new_game(roster, ("kiko", "kiko"), seed=4)
    for _ in range(60):
        assert state.match.phase == "intro"
        assert cpu_input(state, 0, LEVELS["hard"]) == 0
        assert cpu_input(state, 1, LEVELS["hard"]) == 0
        step(state, (0, 0))


def _balance(*args: str) -> str:
    done = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "balance.py"), *args],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_balance_script_prints_its_tables() -> None:
    """scripts/balance.py (where balance is measured) still runs: every table, every cell."""
    small = ("--matches", "1", "--levels", "easy,hard", "--fighters", "kiko,tetsu")
    out = _balance(*small)
    assert out.startswith("18 CPU-vs-CPU matches")
    for title in ("win rates per CPU level pair", "row fighter's win rate against the column"):
        assert f"== {title}" in out
    for title in ("how rounds end", "per match, both sides together", "hits by move"):
        assert f"== {title}" in out
    assert "easy-hard" in out and "straight_punch" in out
    games = json.loads(_balance(*small, "--json"))
    # 3 level pairs x 3 fighter pairs x both side assignments, all finished.
    assert len(games) == 18
    assert {tuple(g["levels"]) for g in games} == {
        ("easy", "easy"),
        ("easy", "hard"),
        ("hard", "easy"),
        ("hard", "hard"),
    }
    assert all(g["winner"] in (0, 1, None) and g["reasons"] for g in games)
