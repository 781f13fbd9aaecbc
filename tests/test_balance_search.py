"""The pattern search's pure parts (`scripts/balance_search.py`): what it mutates stays a
pattern `parse_pattern` takes, and with a number of evaluations a search is a function of
its seed. The search itself is a benchmark, run by hand (README, The CPU)."""

from __future__ import annotations

import importlib.util
import random
import sys
from collections.abc import Mapping
from pathlib import Path
from types import ModuleType

import pytest

from game.controllers import parse_pattern
from game.sim.fighters import FighterDef

SCRIPTS = Path(__file__).resolve().parent.parent / "scripts"


@pytest.fixture(scope="module")
def search() -> ModuleType:
    sys.path.insert(0, str(SCRIPTS))
    spec = importlib.util.spec_from_file_location("balance_search", SCRIPTS / "balance_search.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["balance_search"] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def check(search: ModuleType, segments: list[tuple[str, int]]) -> None:
    text = search.pattern_text(segments)
    steps = parse_pattern(text)  # raises if it is not a pattern
    assert 1 <= len(steps) <= search.MAX_SEGMENTS
    for letters, ticks in segments:
        assert 1 <= ticks <= search.MAX_SEGMENT_TICKS
        assert letters == "." or letters == "".join(c for c in search.LETTERS if c in letters)
        assert not {"U", "D"} <= set(letters) and not {"B", "F"} <= set(letters)
    assert search.segments_of(text) == segments


def test_drawn_and_mutated_patterns_are_patterns(search: ModuleType) -> None:
    rng = random.Random(5)
    kinds = set()
    for _ in range(300):
        segments = search.random_pattern(rng)
        check(search, segments)
        for _ in range(10):
            mutated = search.mutate(segments, rng)
            check(search, mutated)
            kinds.add(len(mutated) - len(segments))
            segments = mutated
    assert kinds == {-1, 0, 1}  # segments removed, changed and added
    for text in search.STARTERS:
        check(search, search.segments_of(text))


def test_candidates_are_a_function_of_the_seed(search: ModuleType) -> None:
    best = search.segments_of("F*4,P*2,.*4")

    def draws(seed: int) -> list[str]:
        rng = random.Random(seed)
        return [search.pattern_text(search.candidate(best, rng)) for _ in range(50)]

    assert draws(1) == draws(1)
    assert draws(1) != draws(2)


def test_a_better_score_is_more_wins_then_rounds_then_damage(search: ModuleType) -> None:
    score = search.Score
    assert score(3, 1, 3, 1, 0, 0).key() > score(3, 0, 6, 5, 5, 900).key()
    assert score(3, 0, 6, 2, 0, 0).key() > score(3, 0, 6, 1, 1, 500).key()
    assert score(3, 0, 6, 1, 0, 80).key() > score(3, 0, 6, 1, 0, 70).key()


def test_a_search_of_n_evaluations_is_the_same_twice(
    search: ModuleType, roster: Mapping[str, FighterDef]
) -> None:
    rules = search.Rules(roster, ("kiko", "tetsu"), round_seconds=2, rounds_to_win=1)

    def once(seed: int) -> dict[str, object]:
        climbs, rows = search.run(
            rules,
            seed=seed,
            levels=("4",),
            kids_modes=(False,),
            climb_matches=1,
            fresh_matches=1,
            fixed_matches=1,
            evaluations=6,
        )
        assert [c.evaluations for c in climbs] == [6, 6]
        for c in climbs:
            parse_pattern(c.best)
        table = search.results_table(rows)
        assert "best found" in table and "random presses" in table
        return dict(search.report(climbs, rows))

    assert once(7) == once(7)
