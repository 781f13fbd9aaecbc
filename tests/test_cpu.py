"""The CPU fighter: full matches end properly, both sides fight, it is deterministic and pure.

Only what must hold whatever the tuning is asserted here. How often one level or fighter
beats another, how rounds tend to end and how many hits and blocks a match holds are
balance, measured by `scripts/balance.py` (tables), not asserted on today's numbers.
"""

from __future__ import annotations

import itertools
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
from game.sim import actions, cpu
from game.sim import events as ev
from game.sim.components import NEVER, Action, Controls, Motion, Struck, Transform
from game.sim.cpu import (
    LEVEL_ALIASES,
    LEVELS,
    cpu_input,
    frame_reaches,
    hit_distances,
    is_low,
    lands_after,
    level_named,
    stopped_distance,
)
from game.sim.fighters import FighterDef
from game.sim.inputs import ALL_BUTTONS, BACK, DOWN, FORWARD, GUARD, KICK, PUNCH, UP
from game.sim.kinds import ActionKind
from game.sim.rng import seed_state
from game.sim.state import GameState, checksum, new_game, save
from game.sim.step import step
from game.sim.systems.input import DOUBLE_TAP_TICKS
from tests.scenario import fight_state, hold, play_cpu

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
    """Levels 1 to 8: each reacts sooner (40 ticks at 1, 10 at 8, never faster),
    guards, punishes and keeps its distance more than the one below it."""
    levels = [LEVELS[str(n)] for n in range(1, 9)]
    assert list(LEVELS) == [str(n) for n in range(1, 9)]
    assert levels[0].reaction_frames == 40 and levels[-1].reaction_frames == 10
    for lower, upper in itertools.pairwise(levels):
        assert lower.reaction_frames > upper.reaction_frames >= 10
        # A jump is seen sooner than a blow, never sooner than 10 ticks (rollback-safe).
        assert lower.jump_sight_frames >= upper.jump_sight_frames >= 10
        assert upper.jump_sight_frames <= upper.reaction_frames
        assert lower.guard_chance < upper.guard_chance <= 1.0
        assert lower.anticipate_chance < upper.anticipate_chance
        assert lower.punish_chance < upper.punish_chance <= 1.0
        assert lower.spacing < upper.spacing
        assert lower.read_chance < upper.read_chance < 1.0
    assert {name: level_named(name) for name in LEVEL_ALIASES} == {
        "easy": LEVELS["2"],
        "normal": LEVELS["4"],
        "hard": LEVELS["6"],
    }
    assert CpuController("hard").label == "cpu:hard"
    assert CpuController("7").label == "cpu:7"
    for bad in ("impossible", "0", "9", ""):
        with pytest.raises(ValueError, match="unknown CPU level"):
            CpuController(bad)


def test_low_attacks_are_the_ones_under_the_guard(roster: Roster) -> None:
    """What the CPU crouch-guards is the attack's level: the low kick and the low punch,
    not the punches to the head or the overhead."""
    moves = roster["kiko"].moves
    assert is_low(moves["low_kick"].attack) and is_low(moves["low_punch"].attack)
    for name in ("jab_punch", "straight_punch", "axe_kick", "double_palm_punch"):
        assert not is_low(moves[name].attack), name


def test_a_lunging_blow_reaches_farther_on_its_later_frames(roster: Roster) -> None:
    """The reach table is kept frame by frame: the straight punch lunges, so it strikes
    from farther on its last live frame than on its first; the farthest of any frame is
    the reach the CPU pokes from; a high strikes a crouch on no frame."""
    kiko = roster["kiko"]
    frames = frame_reaches(kiko, kiko)[("straight_punch", "stand")]
    first, last = frames[0], frames[-1]
    assert first[0] < last[0] and 0.0 < first[1] < last[1]
    assert hit_distances(kiko, kiko)[("straight_punch", "stand")] == max(m for _, m in frames)
    assert all(m == 0.0 for _, m in frame_reaches(kiko, kiko)[("straight_punch", "crouch")])


def test_a_punish_is_timed_by_the_first_frame_that_reaches(roster: Roster) -> None:
    """How soon a blow lands at a distance: on its first frame when that reaches, on a
    later frame when only the lunge gets there, after steps in when none does, and not
    at all past its reach when it cannot walk."""
    kiko = roster["kiko"]
    frames = frame_reaches(kiko, kiko)[("straight_punch", "stand")]
    (f0, near), (f1, far) = frames[0], frames[-1]
    assert lands_after(frames, near, 0.0) == (0, f0)
    walk, later = lands_after(frames, (near + far) / 2.0, 0.0) or (-1, 0)
    assert walk == 0 and f0 < later <= f1
    assert lands_after(frames, far + 0.05, 0.0) is None
    walk, frame = lands_after(frames, far + 0.05, 0.02) or (0, 0)
    assert walk >= 1 and walk + frame <= 3 + f1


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
        assert cpu_input(state, 0, level_named("hard")) == 0
        assert cpu_input(state, 1, level_named("hard")) == 0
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
    small = ("--sections", "pairs", "--matches", "1", "--levels", "easy,hard")
    small = (*small, "--fighters", "kiko,tetsu")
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


def test_balance_script_prints_patterns_and_the_ladder() -> None:
    """A small run of the pattern and ladder tables: every pattern against every level
    asked for, each level against the one two below it, every match finished."""
    small = ("--sections", "patterns,ladder", "--fighters", "kiko", "--pattern-seeds", "1")
    small = (*small, "--patterns", "G*1;P*2,.*8", "--pattern-levels", "2,6")
    small = (*small, "--ladder-levels", "2,3,4", "--ladder-matches", "2")
    out = _balance(*small)
    assert "4 pattern-vs-CPU matches" in out and "2 CPU-vs-CPU ladder matches" in out
    assert "== fixed patterns against the CPU" in out and "== level N against level N-2" in out
    assert "hold guard (G*1)" in out and "jab mash (P*2,.*8)" in out
    games = json.loads(_balance(*small, "--json"))
    assert len(games) == 6
    sides = [tuple(g["levels"]) for g in games]
    assert sides[:4] == [
        ("2", "pattern:G*1"),
        ("6", "pattern:G*1"),
        ("2", "pattern:P*2,.*8"),
        ("6", "pattern:P*2,.*8"),
    ]
    assert sides[4:] == [("4", "2"), ("2", "4")]
    assert all(g["winner"] in (0, 1, None) and g["reasons"] for g in games)
    bad = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "balance.py"), "--patterns", "P*0"],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert bad.returncode == 2 and "--patterns" in bad.stderr


def _against_pattern(roster: Roster, pattern: str, level: str, seed: int) -> MatchRun:
    from game.controllers import PatternController
    from game.runner import run_match
    from game.session import MatchSession

    sides = [PatternController.looping(pattern), CpuController(level)]
    session = MatchSession(roster, ("kiko", "tetsu"), sides, seed=seed, views=False)
    return run_match(session, max_ticks=20_000)


@pytest.mark.parametrize("level", ["normal", "8"])
def test_holding_guard_loses_to_throws_and_mids(roster: Roster, level: str) -> None:
    """Holding a standing guard loses the match to throws; holding a crouching guard
    loses it to the mids a crouching guard does not stop."""
    standing = _against_pattern(roster, "G*1", level, seed=3)
    assert standing.state.match.winner == "p2"
    events = standing.session.events.all_events()
    assert any(isinstance(e, ev.Throw) and e.attacker == 1 for e in events)
    crouching = _against_pattern(roster, "DG*1", level, seed=3)
    assert crouching.state.match.winner == "p2"
    landed = [e.move for e in crouching.session.events.all_events() if isinstance(e, ev.Hit)]
    assert landed and all(roster["tetsu"].moves[m].attack.level == "mid" for m in landed)


def test_the_cpu_escapes_throws_more_the_higher_its_level(roster: Roster) -> None:
    """Thrown from close range on the first fight tick, over 20 RNG states: level 8
    breaks free of most grabs, level 1 of few."""
    from game.sim.inputs import GUARD, PUNCH
    from game.sim.rng import seed_state
    from tests.scenario import fight_state

    rates = {}
    for level in ("1", "8"):
        grabs = escapes = 0
        for seed in range(20):
            state = fight_state(roster, distance=0.55)
            state.rng = seed_state(seed)
            events = step(state, (PUNCH | GUARD, 0))
            for _ in range(40):
                events += step(state, (0, cpu_input(state, 1, LEVELS[level])))
            grabs += sum(isinstance(e, ev.Throw) for e in events)
            escapes += sum(isinstance(e, ev.ThrowEscape) for e in events)
        assert grabs >= 5, (level, grabs)
        rates[level] = escapes / grabs
    assert rates["8"] > 0.3 and rates["1"] < 0.15, rates


def test_a_repeated_jump_in_loses_to_level_8(roster: Roster) -> None:
    """Jump-in kicks over and over: level 8 guards each jump it has seen through to its
    end (one answer per jump), leaves a spent jump unguarded, and punishes the landing,
    with a throw where the lander is in range."""
    throws = 0
    for seed in (1, 2, 3):
        run = _against_pattern(roster, "UF*10,K*2,.*30", "8", seed=seed)
        assert run.state.match.winner == "p2", seed
        events = run.session.events.all_events()
        throws += sum(isinstance(e, ev.Throw) and e.attacker == 1 for e in events)
    assert throws > 0


def _struck_lately(
    roster: Roster, move: str, streak: int, distance: float, seed: int
) -> tuple[GameState, int]:
    """Player 2 touched by `move` `streak` times in a row, the last 20 ticks ago, player 1
    standing `distance` away; the RNG state drawn from `seed`."""
    state = fight_state(roster, distance=distance)
    step(state, (0, 0))  # both stand idle, the shields down
    struck = state.world.component(state.fighters[1], Struck)
    data = roster["kiko"].moves[move]
    level = "throw" if data.kind is ActionKind.THROW else data.attack.level.value
    struck.move, struck.level, struck.tick, struck.streak = move, level, state.tick - 20, streak
    state.rng = seed_state(seed)
    return state, 1


@pytest.mark.parametrize(("move", "guard"), [("straight_punch", GUARD), ("low_kick", GUARD | DOWN)])
def test_a_blow_thrown_again_and_again_is_guarded_at_its_level(
    roster: Roster, move: str, guard: int
) -> None:
    """Level 4, touched by the same blow three times in a row lately, the opponent in its
    reach: it guards that blow at its level in most plan windows (standing against the
    high straight, crouching against the low kick); after a single one, far less often."""
    shares = {}
    for streak in (1, 3):
        picks = Counter(
            cpu_input(*_struck_lately(roster, move, streak, 0.55, seed), LEVELS["4"])
            for seed in range(60)
        )
        shares[streak] = picks[guard] / 60
    assert shares[3] >= 0.7 and shares[1] <= 0.4, shares


def test_a_throw_gone_for_again_and_again_is_struck_first_or_escaped(roster: Roster) -> None:
    """Thrown three times in a row lately, with the thrower in throw range, level 4 mostly
    strikes first (a throw whiffs on a fighter attacking) or steps out of range, and
    guards (what a throw beats) far less than it would without the habit. Grabbed by
    that throw once more, it breaks free far more often than its level's rate."""
    picks = {
        streak: Counter(
            cpu_input(*_struck_lately(roster, "throw", streak, 0.6, seed), LEVELS["4"])
            for seed in range(60)
        )
        for streak in (0, 3)
    }
    answered = sum(n for buttons, n in picks[3].items() if buttons & (PUNCH | KICK | BACK))
    assert answered >= 45, picks
    assert picks[3][GUARD] * 4 <= picks[0][GUARD], picks
    escapes = {}
    for streak in (0, 3):
        grabs = escaped = 0
        for seed in range(100):
            state, _ = _struck_lately(roster, "throw", streak, 0.55, seed)
            events = step(state, (PUNCH | GUARD, 0))
            for _ in range(40):
                events += step(state, (0, cpu_input(state, 1, LEVELS["4"])))
            # (A grab it saw coming it may have struck first: the throw whiffed.)
            grabs += sum(isinstance(e, ev.Throw) for e in events)
            escaped += sum(isinstance(e, ev.ThrowEscape) for e in events)
        assert grabs >= 8, (streak, grabs)
        escapes[streak] = escaped / grabs
    assert escapes[3] >= 0.6 and escapes[0] <= 0.45, escapes


def test_a_punish_is_measured_from_where_the_push_back_stops(roster: Roster) -> None:
    """A fighter sliding on the floor (pushed back by a block) comes to rest where the CPU
    measures its punishes from."""
    state = fight_state(roster, distance=1.0)
    t1, t2 = (state.world.component(e, Transform) for e in state.fighters)
    motion = state.world.component(state.fighters[1], Motion)
    motion.vx = 0.04
    expected = stopped_distance(t2, motion, t1.x, t1.z)
    assert expected > 1.1
    hold(state, 0, 0, 60)
    assert abs(expected - abs(t2.x - t1.x)) < 1e-6


def test_a_touch_younger_than_online_corrections_does_not_change_the_read(
    roster: Roster,
) -> None:
    """The habit read is rollback-safe: a touch in the last few ticks (one a corrected
    remote input could take back) leaves the CPU's choice as it was without it."""
    for seed in range(40):
        state, player = _struck_lately(roster, "straight_punch", 3, 0.55, seed)
        before = cpu_input(state, player, LEVELS["6"])
        struck = state.world.component(state.fighters[player], Struck)
        struck.remember("low_kick", "low", state.tick - 3)
        assert cpu_input(state, player, LEVELS["6"]) == before, seed


def _string_goes_on(roster: Roster, level: str, p1: int, seed: int) -> tuple[bool, bool]:
    """Player 2's jab on player 1 (who holds `p1`), then the CPU at `level` plays player 2:
    (whether it went on to the second punch, whether that touched)."""
    state = fight_state(roster, distance=0.62)
    state.rng = seed_state(seed)
    step(state, (p1, PUNCH))
    went_on = touched = False
    for _ in range(40):
        events = step(state, (p1, cpu_input(state, 1, LEVELS[level])))
        went_on |= state.world.component(state.fighters[1], Action).name == "one_two"
        touched |= any(isinstance(e, ev.Hit | ev.Block) and e.move == "one_two" for e in events)
    return went_on, touched


def test_the_cpu_goes_on_with_a_string_it_sees_hit(roster: Roster) -> None:
    """Level 8 waits to see how its jab landed: struck, it goes on to the second punch
    (which combos) nearly every time; blocked, far less often (the string's enders are
    punished when blocked). Level 3 cannot see it in time and goes on blind, now and then,
    hit or blocked alike. Level 1, a newcomer's, strikes one blow at a time: never."""
    shares = {}
    for level, p1 in itertools.product(("8", "3", "1"), (0, GUARD)):
        played = [_string_goes_on(roster, level, p1, seed) for seed in range(40)]
        assert all(touched for went_on, touched in played if went_on)
        shares[(level, p1)] = sum(went_on for went_on, _ in played) / 40
    assert shares[("8", 0)] >= 0.9, shares
    assert shares[("8", GUARD)] <= 0.6, shares
    assert abs(shares[("3", 0)] - shares[("3", GUARD)]) <= 0.25, shares
    assert 0.2 <= shares[("3", 0)] <= 0.8, shares
    assert shares[("1", 0)] == shares[("1", GUARD)] == 0.0, shares


def test_the_newcomer_levels_are_gentler_than_the_line_above(roster: Roster) -> None:
    """Levels 1 and 2 (a child's first matches) react later than level 3, 1 later than
    2; level 1 never punishes, and never throws a fighter who only guards within a
    throw's range, where level 3 does (20 RNG states, 300 ticks each)."""
    one, two, three = (LEVELS[n] for n in ("1", "2", "3"))
    assert one.reaction_frames > two.reaction_frames > three.reaction_frames
    assert one.punish_chance == 0.0 < two.punish_chance < three.punish_chance
    assert not one.throws and not one.strings
    throws = {}
    for level in ("1", "3"):
        throws[level] = 0
        for seed in range(20):
            state = fight_state(roster, distance=0.55)
            state.rng = seed_state(seed)
            for _ in range(300):
                events = step(state, (GUARD, cpu_input(state, 1, LEVELS[level])))
                throws[level] += sum(isinstance(e, ev.Throw) and e.attacker == 1 for e in events)
    assert throws["1"] == 0 and throws["3"] > 0, throws


def test_a_punish_is_chosen_by_what_follows_it(roster: Roster) -> None:
    """A jab that a level can confirm into its string is worth the string (5 + 6 + 13),
    more than the straight's 9: level 8 punishes with it; level 4, too slow to see the
    jab land in time and seldom going on blind, with the straight. The launcher counts
    its juggle at the levels that juggle."""
    from game.sim.cpu import punish_value

    kiko = roster["kiko"]
    jab, straight = kiko.moves["jab_punch"], kiko.moves["straight_punch"]
    assert punish_value(kiko, jab, LEVELS["8"]) == 5 + 6 + 13
    assert punish_value(kiko, jab, LEVELS["8"]) > punish_value(kiko, straight, LEVELS["8"])
    assert punish_value(kiko, jab, LEVELS["4"]) < punish_value(kiko, straight, LEVELS["4"])
    uppercut = kiko.moves["rising_uppercut"]
    assert punish_value(kiko, uppercut, LEVELS["8"]) > punish_value(kiko, uppercut, LEVELS["2"])
    assert punish_value(kiko, uppercut, LEVELS["2"]) > uppercut.attack.damage


def _first_choices(roster: Roster, level: str, distance: float, seeds: int) -> Counter[str]:
    """What the CPU (player 1, Kiko against Tetsu standing still `distance` apart) does
    on its first tick, over many seeds: "attack", "forward", or "other"."""
    choices: Counter[str] = Counter()
    for seed in range(seeds):
        state = fight_state(roster, ("kiko", "tetsu"), distance)
        state.rng = seed_state(seed)
        buttons = cpu_input(state, 0, LEVELS[level])
        if buttons & (PUNCH | KICK):
            choices["attack"] += 1
        elif buttons == FORWARD:
            choices["forward"] += 1
        else:
            choices["other"] += 1
    return choices


def test_from_where_only_unsafe_blows_reach_a_cautious_cpu_walks_in(roster: Roster) -> None:
    """Just inside the straight punch's reach (the farthest of Kiko's ground blows, and
    punished when guarded) the most cautious level mostly walks in for its safer blows,
    where a reckless one throws the straight from there."""
    from game.sim.cpu import POKE_MARGIN_M, unsafe_on_block

    kiko, tetsu = roster["kiko"], roster["tetsu"]
    reach = hit_distances(kiko, tetsu)
    ground = [m for m in kiko.openers if m.command is not None and not m.command.air]
    farthest = max(reach[(m.name, "stand")] for m in ground)
    distance = farthest - POKE_MARGIN_M - 0.01
    pokes = [m for m in ground if reach[(m.name, "stand")] - POKE_MARGIN_M >= distance]
    assert pokes and all(unsafe_on_block(m.attack, tetsu) for m in pokes)
    cautious, reckless = (_first_choices(roster, lv, distance, 120) for lv in ("8", "1"))
    assert cautious["attack"] and reckless["attack"]
    assert cautious["forward"] > 1.5 * cautious["attack"], cautious

    # Of its choices between striking and walking in (the reckless never walks in).
    def striking(choices: Counter[str]) -> float:
        return choices["attack"] / (choices["attack"] + choices["forward"])

    assert striking(reckless) > 1.5 * striking(cautious), (reckless, cautious)


def _kote_string(shipped: Roster, level: str, seed: int) -> tuple[bool, set[str]]:
    """Kiko's own string B+P+K, P, P (the last two straight blows) on a CPU Tetsu at
    `level`: (whether it sidestepped, the moves of hers that touched)."""
    state = fight_state(shipped, ("kiko", "tetsu"), 0.62)
    state.rng = seed_state(seed)
    presses = {0: BACK | PUNCH | KICK, 12: PUNCH, 24: PUNCH}
    stepped, touched = False, set()
    for t in range(60):
        events = step(state, (presses.get(t, 0), cpu_input(state, 1, LEVELS[level])))
        stepped |= state.world.component(state.fighters[1], Action).kind is ActionKind.SIDESTEP
        touched |= {e.move for e in events if isinstance(e, ev.Hit | ev.Block) and e.attacker == 0}
    return stepped, touched


def test_the_cpu_steps_aside_from_a_straight_string_it_blocked(shipped_roster: Roster) -> None:
    """Kiko's kote string ends in two straight blows (not circular): level 8, having
    blocked the first, steps aside from the rest often, and then the finishing chop
    misses; level 1 never does."""
    kiko = shipped_roster["kiko"]
    assert not any(kiko.moves[n].attack.circular for n in kiko.next_moves["kote_do"])
    top = [_kote_string(shipped_roster, "8", seed) for seed in range(30)]
    steps = [touched for stepped, touched in top if stepped]
    assert len(steps) >= 10, len(steps)
    assert sum("kote_do_men" not in touched for touched in steps) >= 0.8 * len(steps)
    assert not any(
        stepped for stepped, _ in (_kote_string(shipped_roster, "1", s) for s in range(30))
    )


def test_a_crouching_guard_stood_for_a_tick_does_not_step_but_a_tapped_one_does() -> None:
    """A guard crouching for eight ticks, standing for one (a jab seen high), then
    crouching again is not a double tap of down: the crouch waits until the tap's time
    is past (found by the balance search: Gan's jab loop struck a level-6 CPU stepping
    aside 13 times in 10 matches). Down tapped for a tick under the guard, let go and
    pressed again is the step the CPU means (`_step_aside`): it goes through."""
    held_long = Controls(held=GUARD, tap_ticks=(NEVER, 100), stick_ticks=(NEVER, 107, NEVER, NEVER))
    assert cpu._apart_from_tap(GUARD | DOWN, held_long, 109) == GUARD
    assert cpu._apart_from_tap(GUARD | DOWN, held_long, 100 + DOUBLE_TAP_TICKS + 1) == GUARD | DOWN
    tapped = Controls(held=GUARD, tap_ticks=(NEVER, 100), stick_ticks=(NEVER, 100, NEVER, NEVER))
    assert cpu._apart_from_tap(GUARD | DOWN, tapped, 102) == GUARD | DOWN
    # Without the guard held, no press finishes a double tap.
    open_tap = Controls(held=0, tap_ticks=(NEVER, 100), stick_ticks=(NEVER, 100, NEVER, NEVER))
    assert cpu._apart_from_tap(DOWN, open_tap, 102) == 0


def _at_the_edge(roster: Roster, seed: int, z: float) -> GameState:
    """Player 2 (the CPU) with the ring's +x edge 0.2 m behind it, `z` off the middle
    of that edge, player 1 close in front; the RNG state drawn from `seed`."""
    state = fight_state(roster, ("kiko", "tetsu"), distance=0.7)
    state.rng = seed_state(seed)
    edge = state.config.ring_half_size_m
    for player, x in ((0, edge - 0.9), (1, edge - 0.2)):
        t = state.world.component(state.fighters[player], Transform)
        t.x, t.z = x, z
    return state


def test_with_the_edge_behind_the_cpu_steps_along_it_towards_the_centre(roster: Roster) -> None:
    """Pinned at the edge (a knockdown or a throw would ring it out), levels 4 to 8 step
    aside towards the ring's centre within a second in most of ten seeds, never away
    from it, on either side of the edge's middle; level 1 (no sidesteps) never does."""
    for level in ("1", "4", "6", "8"):
        stepped = 0
        for seed in range(10):
            for z in (0.8, -0.8):
                state = _at_the_edge(roster, seed, z)
                t = state.world.component(state.fighters[1], Transform)
                names = set()
                for _ in range(60):
                    step(state, (0, cpu_input(state, 1, LEVELS[level])))
                    names.add(state.world.component(state.fighters[1], Action).name)
                if names & {"sidestep_in", "sidestep_out"}:
                    stepped += 1
                    assert abs(t.z) < abs(z) - 0.3, (level, seed, z, t.z)
        if level == "1":
            assert stepped == 0
        else:
            assert stepped >= 7, (level, stepped)


def test_knocked_down_with_the_edge_behind_the_cpu_rolls_towards_the_centre(
    roster: Roster,
) -> None:
    """Lying with the edge behind, level 8 gets up rolling along the edge towards the
    centre (into the screen or out of it, whichever is nearer the middle) in most falls."""
    rolls = {0.8: 0, -0.8: 0}
    for seed in range(10):
        for z in rolls:
            state = _at_the_edge(roster, seed, z)
            down = state.world.component(state.fighters[1], Action)
            actions.enter(down, ActionKind.DOWN, 40)
            down.frame = 40 - 2
            rolled = cpu_input(state, 1, LEVELS["8"])
            # Player 2 faces -x: up (into the screen) rolls it to -z.
            towards = UP if z > 0 else DOWN
            rolls[z] += rolled == towards
            assert rolled not in (UP if z < 0 else DOWN, BACK)
    assert min(rolls.values()) >= 5, rolls


def test_a_crouching_guard_then_a_straight_is_the_straight_not_the_rising_uppercut(
    roster: Roster,
) -> None:
    """Down held for a crouching guard, then F+P: by the rules the motion D, F+P (the
    rising uppercut, 14 ticks of startup: the balance search's jab loop struck it in its
    startup at level 4). The CPU meaning the straight holds the press until the motion's
    ticks are past; meaning the uppercut, it keeps down held with the press."""
    tetsu = roster["tetsu"]
    held_down = (NEVER, 199, NEVER, NEVER)  # down last held on tick 199
    crouched = Controls(held=GUARD | DOWN, previous=GUARD | DOWN, stick_ticks=held_down)
    straight = cpu._press(tetsu.moves["straight_punch"], crouched.held)
    assert cpu._apart_from_motion(straight, crouched, tetsu, 200) == FORWARD
    uppercut = cpu._press(tetsu.moves["rising_uppercut"], crouched.held)
    assert uppercut & DOWN
    assert cpu._apart_from_motion(uppercut, crouched, tetsu, 200) == uppercut
    # From standing: down for a tick, then the press (and down held with it).
    assert cpu._press(tetsu.moves["rising_uppercut"], 0) == DOWN
    pressed = Controls(held=DOWN, previous=0, stick_ticks=held_down)
    then = cpu._press(tetsu.moves["rising_uppercut"], DOWN)
    assert cpu._apart_from_motion(then, pressed, tetsu, 200) == then
