"""What a fighter learns of the opponent's sequences (`game.sim.sequences`), and the CPU that
reads them: the record is kept as moves begin, predictions are made from settled moves
only (rollback-safe), and a looped pattern is learnt and answered.

How often the CPU beats a pattern is balance (`scripts/balance.py --search`), not asserted
here; what is asserted is that the model predicts what a loop does next and when, that a
fresh move changes nothing, and that a CPU reading a loop stops being struck by it.
"""

from __future__ import annotations

import random
from collections.abc import Mapping

import pytest

from game.sim import sequences
from game.sim.components import Action, Reads
from game.sim.constants import RING_HALF_SIZE_M, START_DISTANCE_M
from game.sim.cpu import FELT_FRAMES, LEVELS, cpu_input
from game.sim.fighters import FighterDef, Level
from game.sim.inputs import DOWN, FORWARD, GUARD, KICK, PUNCH, UP
from game.sim.kinds import ActionKind
from game.sim.rng import seed_state
from game.sim.state import new_game
from game.sim.step import step
from tests.scenario import fight_state, hold

Roster = Mapping[str, FighterDef]


def _record(moves: list[tuple[int, str]]) -> Reads:
    return Reads(moves=tuple(moves))


def _loop(names: list[str], gaps: list[int], turns: int, start: int = 100) -> list[tuple[int, str]]:
    """`turns` turns of a loop of moves, each begun `gaps[i]` ticks after the one before."""
    out, tick = [], start
    for _ in range(turns):
        for name, gap in zip(names, gaps, strict=True):
            tick += gap
            out.append((tick, name))
    return out


def test_a_loop_is_predicted_move_by_move_and_when(shipped_roster: Roster) -> None:
    """Jab, jab, low kick, walk in, over and over: after two turns the next move is
    expected, of the kind the loop throws there, due when it came the last times."""
    bonbon = shipped_roster["bonbon"]
    moves = _loop(["jab_punch", "jab_punch", "low_kick", "walk_forward"], [12, 10, 14, 20], 3)
    last_tick = moves[-1][0]
    now = last_tick + FELT_FRAMES
    expected = sequences.expect(_record(moves), bonbon, now, FELT_FRAMES, 24, 2)
    assert expected, "nothing expected of a loop seen three times"
    first = expected[0]
    assert sequences.kind_of(bonbon, first.move) == "high"
    assert first.tick == first.latest == last_tick + 12
    # Two moves on: the chain takes the jab due before now as begun and expects the next.
    later = sequences.expect(_record(moves), bonbon, last_tick + 12 + 3, FELT_FRAMES, 24, 2)
    assert [sequences.kind_of(bonbon, e.move) for e in later][:2] == ["high", "high"]


def test_a_loop_seen_too_few_times_or_forgotten_is_not_expected(shipped_roster: Roster) -> None:
    bonbon = shipped_roster["bonbon"]
    moves = _loop(["jab_punch", "low_kick", "walk_forward"], [12, 14, 20], 3)
    now = moves[-1][0] + FELT_FRAMES
    # Three turns: each pair of moves was followed by the same third twice.
    assert sequences.expect(_record(moves), bonbon, now, FELT_FRAMES, 24, 2)
    # Needing three sightings of the same sequence, three turns are not enough.
    assert not sequences.expect(_record(moves), bonbon, now, FELT_FRAMES, 24, 3)
    # Keeping only the last two moves in mind is keeping no sequence at all.
    assert not sequences.expect(_record(moves), bonbon, now, FELT_FRAMES, 2, 1)


def test_a_mix_of_answers_expects_nothing(shipped_roster: Roster) -> None:
    """After jab, jab, a low kick as often as a mid: no kind is MOST_SHARE of what
    followed, so nothing is expected."""
    bonbon = shipped_roster["bonbon"]
    moves = _loop(
        ["jab_punch", "jab_punch", "low_kick", "jab_punch", "jab_punch", "front_kick"], [10] * 6, 2
    )
    moves.append((moves[-1][0] + 10, "jab_punch"))
    moves.append((moves[-1][0] + 10, "jab_punch"))
    assert sequences.kind_of(bonbon, "front_kick") == "mid"
    now = moves[-1][0] + 2 * FELT_FRAMES
    # The context (high, high) was followed by low twice and mid twice.
    assert all(
        sequences.kind_of(bonbon, e.move) not in ("low", "mid")
        for e in sequences.expect(_record(moves), bonbon, now, FELT_FRAMES, 24, 2)
    )


def test_a_move_younger_than_the_settled_ticks_changes_no_prediction(
    shipped_roster: Roster,
) -> None:
    """Rollback safety: a move begun in the last `settled` ticks (one a corrected remote
    input could take back) leaves every prediction and the mix as they were."""
    bonbon = shipped_roster["bonbon"]
    moves = _loop(["jab_punch", "jab_punch", "low_kick", "walk_back"], [12, 10, 14, 20], 3)
    for age in range(FELT_FRAMES):
        now = moves[-1][0] + 40
        fresh = [*moves, (now - age, "double_palm_punch")]
        for memory, repeats in ((24, 2), (8, 3)):
            before = sequences.expect(_record(moves), bonbon, now, FELT_FRAMES, memory, repeats)
            after = sequences.expect(_record(fresh), bonbon, now, FELT_FRAMES, memory, repeats)
            assert before == after, age
        assert sequences.mix(_record(moves), bonbon, now, FELT_FRAMES, 24) == sequences.mix(
            _record(fresh), bonbon, now, FELT_FRAMES, 24
        )


def test_the_mix_guards_what_they_throw(shipped_roster: Roster) -> None:
    """Highs and lows: crouching stops both (the highs pass over); mids three to one
    over the lows: standing; as many mids as lows: no lean (the posture it sees
    decides)."""
    bonbon = shipped_roster["bonbon"]
    highs_lows = _loop(["jab_punch", "low_kick"], [10, 10], 3)
    mix = sequences.mix(_record(highs_lows), bonbon, 1_000, FELT_FRAMES, 24)
    assert (mix.high, mix.low, mix.mid) == (3, 3, 0) and mix.lean() is True
    mids = _loop(["jab_punch", "front_kick", "front_kick", "front_kick", "low_kick"], [10] * 5, 2)
    mix = sequences.mix(_record(mids), bonbon, 1_000, FELT_FRAMES, 24)
    assert (mix.mid, mix.low) == (6, 2) and mix.lean() is False
    even = _loop(["front_kick", "low_kick"], [10, 10], 3)
    assert sequences.mix(_record(even), bonbon, 1_000, FELT_FRAMES, 24).lean() is None
    highs = _loop(["jab_punch"], [10], 4)
    assert sequences.mix(_record(highs), bonbon, 1_000, FELT_FRAMES, 24).lean() is True
    # 10 blows between tick 110 and 200, read at 1000: their pace over the whole span.
    assert mix.per_second == pytest.approx(10 * 60 / (1_000 - 110))


def test_the_record_keeps_moves_as_they_begin(roster: Roster) -> None:
    """Each fighter's record holds the opponent's moves as they began: a jab, a walk; a
    jab that became P+K (the kick pressed within a chord's ticks) is the P+K."""
    state = fight_state(roster, distance=1.4)
    p2_reads = state.world.component(state.fighters[1], Reads)
    begun = state.tick
    hold(state, PUNCH, 0, 1)
    hold(state, 0, 0, 30)
    hold(state, FORWARD, 0, 20)
    assert [name for _, name in p2_reads.moves] == ["jab_punch", "walk_forward"]
    assert p2_reads.moves[0][0] == begun
    hold(state, 0, 0, 40)
    hold(state, PUNCH, 0, 1)
    hold(state, PUNCH | KICK, 0, 1)
    hold(state, 0, 0, 60)
    assert p2_reads.moves[-1][1] == "double_palm_punch"
    assert [n for _, n in p2_reads.moves].count("jab_punch") == 1
    # Player 1 watched nothing of player 2, who did nothing.
    assert state.world.component(state.fighters[0], Reads).moves == ()


def test_a_charge_held_on_is_recorded_as_it_came_out(shipped_roster: Roster) -> None:
    """Tetsu's F+P+K held: one move, the full-power rocket punch, begun at the press."""
    state = fight_state(shipped_roster, ("tetsu", "kiko"), distance=2.0)
    begun = state.tick
    fpk = FORWARD | PUNCH | KICK
    hold(state, fpk, 0, 14)
    hold(state, 0, 0, 50)
    moves = state.world.component(state.fighters[1], Reads).moves
    assert moves == ((begun, "rocket_punch_max"),)


def test_a_sweep_repeated_from_the_mark_rings_nobody_out_in_three(shipped_roster: Roster) -> None:
    """Every low knockdown of every fighter, on every fighter standing on its starting
    mark: the fall carries it so little that three of them, each from where the last
    one left it, keep it on the ring (knockdown to standing again, measured)."""
    room = RING_HALF_SIZE_M - START_DISTANCE_M / 2.0
    for attacker_id, attacker in sorted(shipped_roster.items()):
        sweeps = [
            m
            for m in attacker.attacks
            if m.attack.knockdown
            and m.attack.level is Level.LOW
            and m.command is not None
            and not m.command.air
            and not m.command.motion
            and m.follows is None
        ]
        assert sweeps or attacker_id == "purin", attacker_id
        for defender_id in sorted(shipped_roster):
            for sweep in sweeps:
                carry = _carry(shipped_roster, attacker_id, defender_id, sweep.name)
                assert 3 * carry < room, (attacker_id, sweep.name, defender_id, carry)


def _carry(roster: Roster, attacker: str, defender: str, move: str) -> float:
    """How far a standing defender is moved from the sweep's hit to standing again."""
    from game.sim.components import Action, Transform
    from game.sim.cpu import hit_distances

    reach = hit_distances(roster[attacker], roster[defender])[(move, "stand")]
    state = fight_state(roster, (attacker, defender), distance=reach - 0.05)
    command = roster[attacker].moves[move].command
    assert command is not None
    buttons = command.buttons | (DOWN if command.direction == "D" else 0)
    hold(state, buttons, 0, 2)
    defender_t = state.world.component(state.fighters[1], Transform)
    action = state.world.component(state.fighters[1], Action)
    struck_at = None
    for _ in range(200):
        step(state, (0, 0))
        if struck_at is None and action.kind is ActionKind.LAUNCHED:
            struck_at = defender_t.x
        if struck_at is not None and action.kind is ActionKind.IDLE:
            return abs(defender_t.x - struck_at)
    raise AssertionError(f"{attacker}'s {move} never felled {defender}")


def test_a_cpu_that_has_seen_a_loop_guards_its_next_blow(shipped_roster: Roster) -> None:
    """Bonbon's jab, jab, low kick, a pause, four times over in Kiko's record: as the
    next jab is due, level 8 guards crouching under it (or steps aside), where with an
    empty record it does not; same state, ten seeds."""
    guarded = without = 0
    for seed in range(10):
        state = fight_state(shipped_roster, ("bonbon", "kiko"), distance=0.6)
        state.rng = seed_state(seed)
        now = state.tick
        moves = _loop(["jab_punch", "jab_punch", "low_kick"], [30, 10, 14], 4, now - 4 * 54 - 20)
        settled = tuple(m for m in moves if m[0] <= now - 12)
        assert settled[-1][1] == "low_kick"  # the next jab is due in a few ticks
        blind = cpu_input(state, 1, LEVELS["8"])
        state.world.component(state.fighters[1], Reads).moves = settled
        answer = cpu_input(state, 1, LEVELS["8"])
        guarded += bool(answer & GUARD and answer & (DOWN | UP))
        without += bool(blind & GUARD and blind & (DOWN | UP))
    assert guarded >= 8 and without <= 2, (guarded, without)


def test_the_cpu_reads_nothing_below_level_4() -> None:
    for n in range(1, 4):
        assert LEVELS[str(n)].memory == 0
    memories = [LEVELS[str(n)].memory for n in range(4, 9)]
    assert memories == sorted(memories) and memories[0] > 0


def test_the_cpu_answer_is_unchanged_by_a_fresh_move(shipped_roster: Roster) -> None:
    """The CPU's buttons, whatever the opponent began in the last FELT_FRAMES ticks
    (a rollback could take it back): only the record's settled moves and its sight."""
    state = new_game(shipped_roster, ("bonbon", "kiko"), seed=3)
    session_moves = _loop(["jab_punch", "jab_punch", "low_kick"], [12, 10, 14], 4)
    for _ in range(200):
        step(state, (0, 0))
    reads = state.world.component(state.fighters[1], Reads)
    reads.moves = tuple((t - 300 + state.tick, n) for t, n in session_moves)
    before = cpu_input(state, 1, LEVELS["8"])
    reads.moves = (*reads.moves, (state.tick - 3, "double_palm_punch"))
    assert cpu_input(state, 1, LEVELS["8"]) == before


def test_a_cpu_that_has_seen_jump_kicks_guards_one_from_a_jump_not_yet_seen(
    shipped_roster: Roster,
) -> None:
    """Tetsu's jump, kick on the way down, again and again in Kiko's record (found by the
    balance search: level 6, struck as it came out of a blow, never saw the next jump in
    time). A jump only a few ticks old, too young for level 6 to see, with the next kick
    due: it guards standing, where with an empty record it seldom does (a blind guard of
    its own); ten seeds."""
    guarded = without = 0
    level = LEVELS["6"]
    for seed in range(10):
        state = fight_state(shipped_roster, ("tetsu", "kiko"), distance=0.6)
        state.rng = seed_state(seed)
        hold(state, UP, 0, 6)  # the jump: crouched, just off the ground
        jump = state.world.component(state.fighters[0], Action)
        assert jump.kind is ActionKind.JUMP and jump.frame < level.jump_sight_frames
        now = state.tick
        # A kick every 39 ticks, the next due 8 ticks from now (live 5 ticks after that).
        moves = [(now + 8 - 39 * k, "jump_kick") for k in range(6, 0, -1)]
        blind = cpu_input(state, 1, level)
        state.world.component(state.fighters[1], Reads).moves = tuple(moves)
        answer = cpu_input(state, 1, level)
        guarded += answer == GUARD
        without += blind == GUARD
    assert guarded >= 8 and without <= 4, (guarded, without)


def test_a_model_that_keeps_guessing_wrong_expects_nothing(shipped_roster: Roster) -> None:
    """A fighter mixing it up (moves drawn at random: another CPU, a person who varies)
    leaves n-grams seen twice by chance: the model would guess, and has been wrong on
    this record in most of its guesses, so nothing is expected. A loop it predicts
    right every time, and expects."""
    bonbon = shipped_roster["bonbon"]
    draw = random.Random(14)
    names = ["jab_punch", "front_kick", "low_kick", "walk_forward"]
    varied = [(100 + 12 * i, draw.choice(names)) for i in range(20)]
    kinds = tuple(sequences.kind_of(bonbon, name) for _, name in varied)
    right, made = sequences.trust(kinds, 2)
    assert made >= sequences.TRUST_AFTER and right < sequences.TRUST_SHARE * made
    guess = sequences._likeliest(kinds, kinds[-2:], 2) or sequences._likeliest(kinds, kinds[-1:], 2)
    assert guess is not None  # without the trust, a guess
    assert sequences.expect(_record(varied), bonbon, 1_000, FELT_FRAMES, 24, 2) == ()
    loop = _loop(["jab_punch", "front_kick", "low_kick"], [12, 12, 12], 6)
    loop_kinds = tuple(sequences.kind_of(bonbon, name) for _, name in loop)
    right, made = sequences.trust(loop_kinds, 2)
    assert made > 0 and right == made
    assert sequences.expect(_record(loop), bonbon, loop[-1][0] + 11, FELT_FRAMES, 24, 2)
