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

    def crouch_stops_more(self) -> bool:
        """A crouching guard stops lows and lets highs pass over; a standing one stops
        highs, mids and blows from a jump: whether crouching stops as many of these.
        Between equals, crouching: a high that passes over is left recovering, and a
        string cannot go on from a blow that touched nothing."""
        return self.low >= self.mid + self.air


def mix(reads: Reads, fighter: FighterDef, now: int, settled: int, memory: int) -> Mix:
    """The kinds of the opponent's last `memory` moves begun at least `settled` ticks
    before `now` (`fighter`: the opponent's data), and how many blows and throws a second
    they came at, from the first of them to `now`."""
    moves = [m for m in reads.moves if now - m[0] >= settled][-memory:] if memory else []
    counts = {"high": 0, "mid": 0, "low": 0, "air": 0, "throw": 0}
    for _, name in moves:
        kind = kind_of(fighter, name)
        if kind in counts:
            counts[kind] += 1
    span = now - moves[0][0] if moves else 0
    pace = sum(counts.values()) * TICK_HZ / span if span > 0 else 0.0
    return Mix(**counts, per_second=pace)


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
    moves = [m for m in reads.moves if now - m[0] >= settled][-memory:]
    kinds = [kind_of(fighter, name) for _, name in moves]
    if len(moves) <= CONTEXT:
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
    counts: dict[str, int] = {}
    last: dict[str, str] = {}
    delays: dict[str, tuple[int, int]] = {}
    size = len(context)
    for i in range(len(moves) - size):
        if tuple(kinds[i : i + size]) != context:
            continue
        kind = kinds[i + size]
        tick, name = moves[i + size]
        delay = max(1, tick - moves[i + size - 1][0])
        counts[kind] = counts.get(kind, 0) + 1
        last[kind] = name  # the latest time wins
        shortest, longest = delays.get(kind, (delay, delay))
        delays[kind] = (min(shortest, delay), max(longest, delay))
    if not counts:
        return None
    # The most common; between equals, the one that first followed the context latest
    # (a dict keeps its keys in the order they first came).
    kind = max(reversed(counts), key=counts.__getitem__)
    seen = counts[kind]
    if seen < repeats or seen < MOST_SHARE * sum(counts.values()):
        return None
    return last[kind], *delays[kind], seen
