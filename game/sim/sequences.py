"""The opponent's sequences: what a fighter does next after what, learnt as it plays.

Each fighter keeps the opponent's last moves as they began (`components.Reads`, in the
checksummed state, so a rollback re-simulates it and a replay rebuilds it): blows,
throws, sidesteps and walks, not stances or guards. `remember` is called by the moves
system the tick a move begins. From that record `expect` predicts the next move as an
n-gram does: the moves that followed the last two the other times those two came one
after the other, and when (after as many ticks as the last time). A looped pattern is
the easiest thing there is to predict: after two or three turns of the loop, every move
of it is expected, and when.

What `expect` reads is never fresher than `settled` ticks (the CPU passes its reaction
delay, never under FELT_FRAMES):
online play may correct a remote player's input up to 8 ticks late, and a prediction
made from older moves stays the same whatever the correction. How much of the record a
reader keeps in mind (`memory`, in moves) and how many times it must have seen a
sequence go on the same way before it expects it (`repeats`) are the reader's: the CPU's
lower levels learn slower and forget sooner.
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass

from game.sim.components import Action, Reads
from game.sim.constants import TICK_HZ
from game.sim.fighters import FighterDef, Move
from game.sim.kinds import ATTACK, SIDESTEP, THROW, WALK

# Moves kept in the record: enough for the CPU level with the longest memory.
KEPT_MOVES = 32
# The kinds of action a fighter chooses and a watcher learns: blows, throws, sidesteps
# and walks. Guarding, crouching and standing are the absence of a choice here.
WATCHED = frozenset({ATTACK, THROW, SIDESTEP, WALK})
# The last two moves are the context a prediction is keyed by.
CONTEXT = 2
# The most common next move is expected only when it is at least this share of what
# followed the context (a real habit, not one of two guesses).
MOST_SHARE = 0.6
# A move due before now may have begun unseen: the one after it is predicted too, up to
# this many in a row.
CHAIN = 3
# The guard the mix leans to (`Mix.lean`): the lows' share of what a crouch or a standing
# guard stops differently, at least this (crouching) or at most 1 - this (standing).
LEAN_SHARE = 0.75
# Nothing is expected once the model has made this many predictions on the record
# (`trust`) and been right in less than this share of them.
TRUST_AFTER = 3
TRUST_SHARE = 0.6


@dataclass(frozen=True, slots=True)
class Expected:
    """The move a reader expects next: its name, the soonest and the latest tick it
    should begin on, and how many times the reader has seen the same two moves followed
    by it."""

    move: str
    tick: int
    latest: int
    seen: int


def remember(reads: Reads, tick: int, action: Action, merge_ticks: int) -> None:
    """The opponent began `action` this tick: in the record, if a watched kind. A held
    variant's turn is not a new move: the move it was held on from becomes it (begun at
    its press); a move replacing one begun no more than `merge_ticks` ago (a chord)
    takes its place."""
    if action.kind not in WATCHED or action.frame != 1:
        return
    if action.held_frames:
        reads.turned(tick - action.held_frames, action.name)
        return
    reads.remember(tick, action.name, KEPT_MOVES, merge_ticks)


def held_offset(move: Move) -> int:
    """Ticks from the press of a move to its own frame 1: a held variant's frames count
    from the turn (`Hold.frame` - 1 after the press), any other move's from the press."""
    return move.hold.frame - 1 if move.hold is not None else 0


@dataclass(frozen=True, slots=True)
class Mix:
    """The opponent's recent blows by what stops them, and how fast they come: a guard
    chosen by it stops the most of what they have been throwing."""

    high: int = 0
    mid: int = 0
    low: int = 0
    air: int = 0
    throw: int = 0
    per_second: float = 0.0

    @property
    def blows(self) -> int:
        return self.high + self.mid + self.low + self.air

    def lean(self) -> bool | None:
        """The guard that clearly stops more of their blows: crouching (True) where their
        lows are at least LEAN_SHARE of their lows, mids and blows from a jump, or they
        threw none of those (highs pass over a crouch, and a string cannot go on from a
        blow that touched nothing); standing (False) where the lows are at most
        1 - LEAN_SHARE of them; None between (a mix of both: no guard reads it)."""
        against = self.low + self.mid + self.air
        if not against:
            return True
        share = self.low / against
        if share >= LEAN_SHARE:
            return True
        return False if share <= 1.0 - LEAN_SHARE else None


def mix(reads: Reads, fighter: FighterDef, now: int, settled: int, memory: int) -> Mix:
    """The kinds of the opponent's last `memory` moves begun at least `settled` ticks
    before `now` (`fighter`: the opponent's data), and how many blows and throws a second
    they came at, from the first of them to `now`."""
    moves = _kept(reads, now, settled, memory)
    counts = {"high": 0, "mid": 0, "low": 0, "air": 0, "throw": 0}
    for _, name in moves:
        kind = kind_of(fighter, name)
        if kind in counts:
            counts[kind] += 1
    span = now - moves[0][0] if moves else 0
    pace = sum(counts.values()) * TICK_HZ / span if span > 0 else 0.0
    return Mix(**counts, per_second=pace)


def _kept(reads: Reads, now: int, settled: int, memory: int) -> list[tuple[int, str]]:
    """The last `memory` moves of the record begun at least `settled` ticks before `now`:
    what a reader keeps in mind and may read (none with no memory)."""
    return [m for m in reads.moves if now - m[0] >= settled][-memory:] if memory else []


def followed(reads: Reads, now: int, settled: int, memory: int, name: str) -> dict[str, int]:
    """What the opponent began right after `name` each time, in its last `memory` moves
    begun at least `settled` ticks before `now`: move -> times (how a string of theirs
    has been ending, say)."""
    moves = _kept(reads, now, settled, memory)
    after: dict[str, int] = {}
    for (_, first), (_, then) in itertools.pairwise(moves):
        if first == name:
            after[then] = after.get(then, 0) + 1
    return after


def kind_of(fighter: FighterDef, name: str) -> str:
    """What a move is to one defending against it, the alphabet predictions are made in:
    a blow by its level ("high", "mid", "low"; "air" thrown in a jump), "throw",
    "sidestep", and a walk "in" or "back". A jab and the string's second punch are both
    a high: the defence is the same, and a loop that lands one and whiffs the other is
    the same loop."""
    move = fighter.moves[name]
    if move.kind is ATTACK:
        command = move.command
        return "air" if command is not None and command.air else move.attack.level.value
    if move.kind is WALK:
        return "in" if move.walk.speed_per_tick > 0.0 else "back"
    return move.kind.value


def expect(
    reads: Reads, fighter: FighterDef, now: int, settled: int, memory: int, repeats: int
) -> tuple[Expected, ...]:
    """The opponent's next moves as the record predicts them (`fighter` is the opponent's
    data) from the moves begun at least `settled` ticks before `now`, the last `memory`
    of them: the kind of move (`kind_of`) that most often followed the last CONTEXT
    kinds (at least `repeats` times, MOST_SHARE of the time; the last kind alone where
    the last two never came together before), as the move of that kind that came the
    last time, due between as soon and as long after the move before it as it ever came.
    A move that may be due by `now` may have begun unseen (younger than `settled`): it
    is taken as begun, and the one after it predicted too, up to the first not yet due.
    Soonest first; empty if nothing is expected."""
    if memory <= CONTEXT:
        return ()
    moves = _kept(reads, now, settled, memory)
    kinds = [kind_of(fighter, name) for _, name in moves]
    if len(moves) <= CONTEXT:
        return ()
    # A model that has been guessing wrong on this opponent is not acted on.
    right, made = trust(tuple(kinds), repeats)
    if made >= TRUST_AFTER and right < TRUST_SHARE * made:
        return ()
    context = tuple(kinds[-CONTEXT:])
    soonest = latest = moves[-1][0]
    found: list[Expected] = []
    while len(found) < CHAIN:
        # The last two moves; if they never came together before, the last one alone.
        guess = _next(moves, kinds, context, repeats) or _next(moves, kinds, context[-1:], repeats)
        if guess is None:
            break
        name, shortest, longest, seen = guess
        soonest += shortest
        latest += longest
        found.append(Expected(name, soonest, latest, seen))
        if soonest > now:
            break
        context = (*context[1:], kind_of(fighter, name))
    return tuple(found)


def _next(
    moves: list[tuple[int, str]], kinds: list[str], context: tuple[str, ...], repeats: int
) -> tuple[str, int, int, int] | None:
    """What followed `context` in the record: (the move of the most common kind that
    came the last time, its shortest and longest delay after the move before it, times
    seen)."""
    kind = _likeliest(tuple(kinds), context, repeats)
    if kind is None:
        return None
    name, seen = "", 0
    delays = (0, 0)
    size = len(context)
    for i in range(len(moves) - size):
        if kinds[i + size] != kind or tuple(kinds[i : i + size]) != context:
            continue
        tick, name = moves[i + size]  # the latest time wins
        delay = max(1, tick - moves[i + size - 1][0])
        delays = (min(delays[0], delay), max(delays[1], delay)) if seen else (delay, delay)
        seen += 1
    return name, *delays, seen


def _likeliest(kinds: tuple[str, ...], context: tuple[str, ...], repeats: int) -> str | None:
    """The kind that most often followed `context` in `kinds` (between equals, the one
    that first followed it latest), if seen at least `repeats` times and MOST_SHARE of
    the times; else None."""
    counts: dict[str, int] = {}
    size = len(context)
    for i in range(len(kinds) - size):
        if kinds[i : i + size] == context:
            counts[kinds[i + size]] = counts.get(kinds[i + size], 0) + 1
    if not counts:
        return None
    # (A dict keeps its keys in the order they first came.)
    kind = max(reversed(counts), key=counts.__getitem__)
    seen = counts[kind]
    if seen < repeats or seen < MOST_SHARE * sum(counts.values()):
        return None
    return kind


@functools.lru_cache(maxsize=1024)
def trust(kinds: tuple[str, ...], repeats: int) -> tuple[int, int]:
    """How the model would have done on this record: (right, made), predicting each move
    from the moves before it as `expect` does (the last CONTEXT kinds, else the last
    one). A loop is predicted right nearly every time; a fighter who varies what it does
    (another CPU, a person mixing it up) makes the model guess, and wrong. (A pure
    function of the record, cached: it changes only as a move settles.)"""
    right = made = 0
    for i in range(CONTEXT + 1, len(kinds)):
        before = kinds[:i]
        guess = _likeliest(before, before[-CONTEXT:], repeats) or _likeliest(
            before, before[-1:], repeats
        )
        if guess is not None:
            made += 1
            right += guess == kinds[i]
    return right, made
