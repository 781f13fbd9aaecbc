"""The CPU fighter: a deterministic policy (state, player) -> input bitmask.

It reads only the game state and draws randomness only from the state's RNG, and it
keeps no memory of its own (what it has learnt of the opponent's sequences is the
state's, `components.Reads`), so the same seed always gives the same match and a replay
of its recorded inputs needs no CPU at all. Plans that must last a while ("walk in for
a moment", "guard this attack or not") are drawn from the RNG state at the start of a
time window or of the opponent's move, which the state lets us recover exactly.

What it sees. A move the opponent started (an attack, a walk, a jump) it knows only once
that move is `reaction_frames` old: until then it sees the fighter as it stood when the
move began (the lunge, the steps, the take-off taken back), so a quick jab is never
blocked on sight, only guarded against by anticipation, or kept out of by spacing. A
jump, the biggest motion there is, it sees sooner (`jump_sight_frames` old: 20 ticks
at level 1 down to 10 at 8); its age is read from its arc, so an attack thrown in a
jump too young to be seen is not seen either. Stance (standing or crouching) it sees
at once, as the posture the move left; a landing too, the end of a jump begun long
before. A blow that touched it (blocked, or struck) it knows from the blow's
FELT_FRAMES-th frame: it felt it. Nothing it reads about the opponent is fresher than
that, so a rollback correcting up to 8 ticks of a remote player's input leaves its
choices as they were. A held move (a charge) it counts from its press, as a person
would (`actions.move_age`), not from the frame it turned into its held variant; until
the turn is FELT_FRAMES old it looks like the plain move still winding up (`as_seen`).

How it decides, by the move data (AttackData frame data, and how far each move reaches
against each stance, worked out once per fighter pair from the hitboxes and hurt
volumes):
- block an attack it has seen if the shield can rise before the move's last active
  frame, at the attack's level (crouching against lows, standing against highs and mids);
- punish a move still recovering (after a block, or a whiff) when one of its own moves
  reaches and lands before the opponent can act again, with PUNISH_SLACK_TICKS to spare
  (timed by the first frame of the move that reaches that far: a lunge reaches farther
  on its later frames);
- guard a jump it has seen (one answer per jump, drawn when it began, so the guard is
  held until it comes down), leave one whose attack is spent unguarded, and punish the
  landing: with a throw when the lander comes down in a throw's range;
- take its turn after a block that leaves the attacker recovering last: a blow that
  lands before the attacker's quickest could (with the edge behind, a throw over the
  shoulder as it recovers);
- guard blind by the posture it sees (low against a crouch), come out of a stun guarding
  (low if a low or a high put it there), and hold a guard it raised until it could see
  what the opponent began since;
- keep its distance: hover just outside the opponent's reach, step in with a move that
  reaches from there, step back out of contact while there is room behind it;
- against a fighter who keeps guarding, keep the pressure on: throw when in a throw's
  range, else mix in lows against a standing guard and mids against a crouching one;
- when thrown, break free (P+G within the throw's escape window) at its level's rate;
- strings: go on with its own once it knows how the last blow landed (`confirm_frames`),
  or blind at `blind_chance`; never take its turn or punish while the opponent's string
  may go on from a blow it blocked, and guard its next blow (`_string_guard`);
- punish with what a blow is worth to it (`punish_value`: a string it can confirm, a
  launcher's juggle), juggle a fighter sent up, strike a move it sees winding up before
  it is live (a counter-hit), and wait out a jump close by rather than start a blow under
  it;
- lying down, choose how to get up: in place, a roll, or a rising attack in reach;
- late in the round, when time-over would not give it the round (behind on health, or
  level with a fighter walking away), press in and strike (`presses_late`);
- from level 4 up, predict the opponent's next move from what followed what before
  (`sequences.expect`, from moves it has seen) and answer it: step aside from a straight
  blow that always comes on time, strike first in its startup, else guard it at its
  level; strike first against or step out of an expected throw; follow in a walk back;
  guard a masher by the mix of its blows (`sequences.mix`) rather than strike into it;
- never press P a tick after G or G a tick after P unless it means a throw.

The levels 1 to 8 differ by reaction delay (40 ticks at 1 down to 10 at 8), how often
they guard, anticipate and punish, how well they keep their distance and how willing
they are to attack (the low levels wait more: a beginner's CPU that kept pressing in
beat the level two above it in a third of matches); never by damage or speed. Levels 1
and 2 are a newcomer's (`NEWCOMER_LEVELS`): level 1 never punishes, throws or goes on
with a string, so a child pressing buttons at random or mashing one beats it. Each
player's plan windows start half a window apart, so two CPUs never decide on the
same tick.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

from game.sim import inputs, rng, sequences
from game.sim.actions import move_age, stance
from game.sim.components import (
    Action,
    Controls,
    Health,
    Motion,
    Reads,
    Shield,
    Struck,
    Transform,
)
from game.sim.constants import GROUND_FRICTION_PER_TICK, INPUT_BUFFER_TICKS, TICK_HZ
from game.sim.fighters import (
    DIRECTION_KEYS,
    AttackData,
    FighterDef,
    Follow,
    JumpData,
    Level,
    Move,
)
from game.sim.geometry import floor_distance, sphere_hits_volume, to_world
from game.sim.kinds import (
    AIRBORNE,
    ATTACK,
    BLOCKSTUN,
    DOWN,
    GETUP,
    GUARD,
    HITSTUN,
    JUGGLED,
    JUMP,
    LAND,
    RULES,
    THROW,
    THROWN,
    WALK,
)
from game.sim.state import DRAW, PLAYER_NAMES, GameState
from game.sim.systems.input import CHORD_BUTTONS, CHORD_TICKS, DOUBLE_TAP_TICKS
from game.sim.systems.match_rules import time_over_winner
from game.sim.systems.moves import MOTION_TICKS

PLAN_WINDOW_TICKS = 14
EDGE_MARGIN_M = 0.6
# It steps back to keep its distance only with at least this much ring behind it.
ROOM_BEHIND_M = 1.2
KNOCKDOWN_WEIGHT = 0.3
# How much a cautious level keeps to quick blows (a slow one pressed into a quick one is
# counter-hit): a move's weight is (quickest startup / its startup) ** (this * caution).
SLOW_POKE_POWER = 2.0
# The shield rises the tick after guard is pressed, and blocks from the tick after that.
GUARD_RISE_TICKS = 2
# Presses this many ticks before it can act come out the first tick it can (the input
# buffer, constants.INPUT_BUFFER_TICKS, less a tick of margin).
BUFFER_AHEAD_TICKS = 4
# A fighter guarding this long (after the reaction delay) is "only guarding".
TURTLE_TICKS = 30
# Slack on reach tables (metres): pokes from a little inside their range, and
# hovering a little outside the opponent's.
POKE_MARGIN_M = 0.04
HOVER_MARGIN_M = 0.06
REACH_STEP_M = 0.02
REACH_MAX_M = 2.0
STANCES = ("stand", "crouch")
# An opponent in the air this close may come down on it with a jump attack.
ANTI_AIR_M = 1.4
# The longest flight it follows tick by tick (each fighter's own gravity).
MAX_AIR_TICKS = 120

# Where a fighter stands to work out reaches: at the origin, facing +x.
_ORIGIN = Transform(0.0, 0.0, 0.0, 1.0, 0.0)

# Salts: each decision draws from its own stream.
(
    _GUARD,
    _PLAN,
    _MOVE,
    _PUNISH,
    _JUMP_ATTACK,
    _ANTI_AIR,
    _HOVER,
    _MISJUDGE,
    _ESCAPE,
    _THROW,
    _RECOVER,
    _TURN,
    _HOLD,
    _HABIT,
    _STRING,
    _ENDER,
    _JUGGLE,
    _INTERRUPT,
    _GETUP,
    _GETUP_PICK,
    _CLOSE_IN,
    _COMMANDS,
    _SIDESTEP,
    _STEP_SIDE,
    _HOLD_ON,
    _LATE,
    _EXPECT,
    _MASHING,
    _EDGE,
) = range(29)
# A blow that touched it (blocked, or struck) it knows from this frame of the blow on,
# however slow its reaction: never sooner, as online play may correct a remote player's
# input up to 8 ticks late, and a move settles what it is by its second frame.
FELT_FRAMES = 10
# A blow meant to land before the opponent can act (or answer) it presses only with
# this many ticks to spare: a fighter pushed back by a block is still sliding, and a
# blow timed to the last frame of a recovery is as often a whiff; without the slack the
# quicker-sighted levels chose tight punishes that failed (level 8 beat level 6 in 72 %
# of 160 matches with none, 93 % with two ticks).
PUNISH_SLACK_TICKS = 2
# Of the moves with a held variant it starts, the share it holds on (times its
# command_chance): the variant is slower and punished harder when guarded.
HOLD_SHARE = 0.3
# How much it keeps to quick blows when it must strike now.
HURRY_CAUTION = 0.8
# With this little of the round left it stops waiting for the clock (no blind guarding
# or stepping back: it presses in) when time-over would not give it the round: behind on
# health (time-over's measure), or level with a fighter it sees backing away (a draw
# played for by walking off). `CpuLevel.late_press` says how often.
LATE_TICKS = 12 * TICK_HZ
# Coming out of hitstun or a get-up, it decides this many ticks before it can act
# whether to come out guarding (G held as the stun ends raises the shield at once).
RECOVER_GUARD_TICKS = 2
# A habit: this many moves in a row touching it that the same defence stops (highs,
# mids, lows, throws: components.Struck), the last no longer ago than HABIT_TICKS. A
# touch younger than FELT_FRAMES is read as the record before it (Struck.previous), so a
# rollback never changes the read.
HABIT_STREAK = 2
HABIT_TICKS = 2 * TICK_HZ
# Lying down, it chooses how to get up this many ticks before it can (the buffer keeps a
# rising attack's press), and gets up in place this share of the time.
GETUP_DECIDE_TICKS = 3
GETUP_IN_PLACE = 0.5
# What a launcher's juggle adds to its worth at a level that always juggles (the shipped
# uppercut's: jab, second punch and an ender in the air, 4 + 3 + 5).
JUGGLE_VALUE = 12.0
# A juggled fighter is struck once it comes down below this height (feet, metres).
JUGGLE_STRIKE_HEIGHT_M = 0.7
# A blow it expects (`sequences.expect`) and cannot beat to the punch it guards from
# this many ticks before the blow is due live: a blow of its own started then would be
# struck in its startup.
EXPECT_GUARD_TICKS = PLAN_WINDOW_TICKS
# A blow meant to land in an expected move's startup it presses only with this many
# ticks to spare: the move comes when it came the last time, give or take a few ticks.
EXPECT_SLACK_TICKS = 5
# Guarding blind, it goes by the mix of the opponent's blows once it has seen this many.
MIX_BLOWS = 3
# An opponent whose blows and throws come this often (a second, over the moves it keeps
# in mind) is pressing buttons as fast as they come out: within their reach it guards
# (by their mix) rather than start a blow of its own into theirs, and strikes when they
# recover (the punishes and answers above), at its `foresight`.
MASHING_PER_SECOND = 2.5
# A sidestep is a double tap: pressed, let go, pressed, the step beginning on the
# second press this many ticks after the first.
SIDESTEP_TAP_TICKS = 2
# It steps aside from an expected blow only if the blow has come within this many ticks
# of the same time after the move before it every time.
STEP_ASIDE_SPREAD_TICKS = 2
# Stepping in to throw: a throw's range less this margin counts as in range.
THROW_MARGIN_M = 0.03


@dataclass(frozen=True, slots=True)
class CpuLevel:
    name: str
    reaction_frames: int  # how old the opponent's move must be before it is seen
    jump_sight_frames: int  # how old a jump must be before it is seen (it is big: sooner)
    guard_chance: float  # guards an attack it has seen and can still block
    anticipate_chance: float  # share of windows in the opponent's reach spent guarding
    punish_chance: float  # punishes a move still recovering within its reach
    aggression: float  # share of plan windows spent attacking when in range
    spacing: float  # share of windows it steps back to just outside the opponent's reach
    pressure: float  # share of windows it attacks a fighter who only guards
    # How much it avoids pokes unsafe on block and slow ones (0: not at all, 1: never);
    # below 0 it favours them, as a beginner reaches for the big blows.
    caution: float
    reach_error_m: float  # up to how far beyond a blow's reach it may think it lands
    jump_chance: float  # share of approach windows that become a jump-in
    escape_chance: float  # breaks free of a throw (a guess: escapes are faster than sight)
    read_chance: float  # share of windows it answers a habit (two in a row; more, more often)
    # How old its own blow's touch must be before it knows whether it hit or was blocked
    # (never under FELT_FRAMES): a string goes on by that, while its window is open.
    confirm_frames: int
    blind_chance: float  # share of its strings it plays on without waiting to see
    # Share of plan windows it thinks of its harder commands (motions such as D,F+P, and
    # presses of P and K together): a beginner keeps to one button and a direction.
    command_chance: float
    # Share of the linear strings it blocked part of that it steps aside from (the rest
    # it guards): the next blow, a straight one, misses a sidestep.
    sidestep_chance: float
    # Share of plan windows late in a round (LATE_TICKS) it presses in when behind on
    # health; level on health against a fighter backing away, this squared (a beginner
    # waits for the clock more often).
    late_press: float
    # Whether it throws at all (a throw on a guarding fighter, a lander, one recovering).
    throws: bool = True
    # Whether it goes on with its strings (a newcomer's CPU strikes one blow at a time).
    strings: bool = True
    # Share of its idle windows out of poking range it walks in (else it waits there).
    approach: float = 0.6
    # The opponent's moves it keeps in mind to predict the next by (`sequences.expect`:
    # 0, it predicts nothing), and how many times it must have seen two moves followed
    # by the same third before it expects it: a lower level learns slower and forgets
    # sooner. `foresight`: the share of expected moves it answers (and of its windows
    # it guards a masher, MASHING_PER_SECOND).
    memory: int = 0
    repeats: int = 3
    foresight: float = 0.0


# Levels 1 and 2: a child's first matches, set by hand, not on the line from level 1 to
# 8 that levels 3 to 8 keep. On that line level 1 beat random presses in 9 of 10
# matches and the jab and kick mashes in all 10 (scripts/balance.py's fixed rows): it
# punished, threw and went on with strings, and a child mashing never won. Here level 1
# reacts late, seldom guards, never punishes, throws or chains, and strikes seldom,
# single blows (with caution below 0 it reaches for the slow, big ones a beginner likes,
# the ones a masher's jab stuffs), misjudging its reach, walking in at a gentle pace.
# Level 2 does a little of each.
NEWCOMER_LEVELS: dict[int, CpuLevel] = {
    1: CpuLevel(
        name="1",
        reaction_frames=40,
        jump_sight_frames=20,
        guard_chance=0.12,
        anticipate_chance=0.06,
        punish_chance=0.0,
        aggression=0.12,
        spacing=0.02,
        pressure=0.1,
        caution=-0.5,
        reach_error_m=0.3,
        jump_chance=0.05,
        escape_chance=0.02,
        read_chance=0.0,
        confirm_frames=24,
        blind_chance=0.0,
        command_chance=0.0,
        sidestep_chance=0.0,
        late_press=0.2,
        throws=False,
        strings=False,
        approach=0.3,
    ),
    2: CpuLevel(
        name="2",
        reaction_frames=36,
        jump_sight_frames=18,
        guard_chance=0.2,
        anticipate_chance=0.08,
        punish_chance=0.04,
        aggression=0.15,
        spacing=0.04,
        pressure=0.15,
        caution=-0.35,
        reach_error_m=0.3,
        jump_chance=0.06,
        escape_chance=0.03,
        read_chance=0.03,
        confirm_frames=24,
        blind_chance=0.08,
        command_chance=0.05,
        sidestep_chance=0.0,
        late_press=0.25,
        throws=True,
        strings=True,
        approach=0.4,
    ),
}


def _level(number: int) -> CpuLevel:
    """Level 1 to 8: 1 and 2 by hand (NEWCOMER_LEVELS); from 3 on, each parameter
    moving evenly from the line's level-1 value to level 8's."""
    if number in NEWCOMER_LEVELS:
        return NEWCOMER_LEVELS[number]
    t = (number - 1) / (LEVEL_COUNT - 1)

    def between(low: float, high: float) -> float:
        return round(low + (high - low) * t, 3)

    return CpuLevel(
        name=str(number),
        reaction_frames=round(between(30, 10)),
        jump_sight_frames=round(between(16, FELT_FRAMES)),
        guard_chance=between(0.25, 0.97),
        anticipate_chance=between(0.10, 0.45),
        punish_chance=between(0.15, 0.97),
        aggression=between(0.35, 0.45),
        spacing=between(0.10, 0.25),
        pressure=between(0.30, 0.90),
        caution=between(0.0, 0.8),
        reach_error_m=between(0.2, 0.0),
        jump_chance=between(0.12, 0.05),
        escape_chance=between(0.05, 0.6),
        read_chance=between(0.1, 0.9),
        confirm_frames=round(between(24, FELT_FRAMES)),
        blind_chance=between(0.5, 0.1),
        command_chance=between(0.15, 1.0),
        sidestep_chance=between(0.0, 0.7),
        late_press=between(0.4, 1.0),
        # From level 4 up: 20 moves at 4 to 32 at 8, a sequence expected once seen
        # twice (three times at 4 and 5 let the search's loops win 39 of 100 matches
        # against level 4 where twice let 20 win, with foresight 0.80 there; see README).
        memory=0 if number < 4 else 20 + 3 * (number - 4),
        repeats=2,
        foresight=between(0.88, 0.97),
    )


LEVEL_COUNT = 8
LEVELS: dict[str, CpuLevel] = {str(n): _level(n) for n in range(1, LEVEL_COUNT + 1)}
# The old names, kept: easy, normal and hard are levels 2, 4 and 6.
LEVEL_ALIASES: dict[str, str] = {"easy": "2", "normal": "4", "hard": "6"}


def level_named(name: str) -> CpuLevel:
    """A level by its number ("1" to "8") or name (easy, normal, hard); KeyError if none."""
    return LEVELS[LEVEL_ALIASES.get(name, name)]


def is_low(attack: AttackData) -> bool:
    """Whether an attack must be crouch-guarded: its level, from the move data."""
    return attack.level is Level.LOW


# A move's reach frame by frame: (frame of the move, metres apart it still strikes at
# on that frame, 0.0 if not at all), for each frame a hitbox is live, in frame order.
FrameReach = tuple[tuple[int, float], ...]
# (attacker's id and digest, defender's id and digest) -> ((move, stance) -> reach frame
# by frame, (move, stance) -> farthest reach on any frame).
_REACH_CACHE: dict[
    tuple[str, str, str, str],
    tuple[dict[tuple[str, str], FrameReach], dict[tuple[str, str], float]],
] = {}


def hit_distances(attacker: FighterDef, defender: FighterDef) -> Mapping[tuple[str, str], float]:
    """How far apart (feet centre to feet centre) each of the attacker's ground attacks
    (a string's later moves too) still strikes the defender standing or crouching, on
    any of its live frames: (move, stance) -> metres, 0.0 if never."""
    return _reaches(attacker, defender)[1]


def frame_reaches(
    attacker: FighterDef, defender: FighterDef
) -> Mapping[tuple[str, str], FrameReach]:
    """How far apart each of the attacker's ground attacks strikes the defender standing
    or crouching on each of its live frames (the lunge counted to that frame)."""
    return _reaches(attacker, defender)[0]


def _reaches(
    attacker: FighterDef, defender: FighterDef
) -> tuple[dict[tuple[str, str], FrameReach], dict[tuple[str, str], float]]:
    """Both reach tables, worked out from the hitboxes against the stance's hurt volumes
    once per pair of fighter data: a pure function of immutable data, so the cache
    changes no result."""
    key = (attacker.id, attacker.digest, defender.id, defender.digest)
    tables = _REACH_CACHE.get(key)
    if tables is None:
        frames = {
            (move.name, where): _frame_reach(move, defender, where)
            for move in attacker.attacks
            if move.command is not None and not move.command.air
            for where in STANCES
        }
        farthest = {k: max((m for _, m in f), default=0.0) for k, f in frames.items()}
        tables = _REACH_CACHE[key] = (frames, farthest)
    return tables


def _frame_reach(move: Move, defender: FighterDef, where: str) -> FrameReach:
    attack = move.attack
    frames = sorted(
        {f for box in attack.hitboxes for f in range(box.first_frame, box.last_frame + 1)}
    )
    if attack.level is Level.HIGH and where == "crouch":
        return tuple((f, 0.0) for f in frames)  # the rules' duck: a high passes over a crouch
    volumes = defender.hurt[where]
    # Nothing can strike farther than the hitboxes' own reach plus the defender's
    # deepest volume: start each scan there.
    depth = max(max(abs(v.a[2]), abs(v.b[2])) + v.radius for v in volumes)
    farthest = min(REACH_MAX_M, attack.reach_m + depth + REACH_STEP_M)
    steps = round(farthest / REACH_STEP_M)
    reaches = []
    for frame in frames:
        me = Transform(attack.lunge_per_tick * frame, 0.0, 0.0, 1.0, 0.0)
        centers = [
            (to_world(me, box.centers[frame - box.first_frame]), box.radius)
            for box in attack.hitboxes
            if box.first_frame <= frame <= box.last_frame
        ]
        metres = 0.0
        for i in range(steps, 0, -1):
            target = Transform(i * REACH_STEP_M, 0.0, 0.0, -1.0, 0.0)
            if any(sphere_hits_volume(c, r, target, v) for c, r in centers for v in volumes):
                metres = i * REACH_STEP_M
                break
        reaches.append((frame, metres))
    return tuple(reaches)


def lands_after(frames: FrameReach, distance: float, step_m: float) -> tuple[int, int] | None:
    """The soonest a move strikes a fighter `distance` away: (ticks walked in first at
    `step_m` a tick, the frame of the move that strikes), the fewest ticks in all; None
    if it cannot (out of its reach, and no walking)."""
    best: tuple[int, int] | None = None
    for frame, metres in frames:
        if metres <= 0.0:
            continue
        short = distance - metres
        if short > 0.0 and step_m <= 0.0:
            continue
        walk = 0 if short <= 0.0 else int(short / step_m) + 1
        if best is None or walk + frame < sum(best):
            best = (walk, frame)
    return best


def cpu_input(state: GameState, player: int, level: CpuLevel) -> int:
    """This tick's buttons for the CPU playing `player` (0 or 1)."""
    buttons = _decide(state, player, level)
    controls = state.world.component(state.fighters[player], Controls)
    fighter = state.fighter_def(state.fighters[player])
    buttons = _apart_from_chord(buttons, controls, state.tick)
    buttons = _apart_from_tap(buttons, controls, state.tick)
    return _apart_from_motion(buttons, controls, fighter, state.tick)


def _apart_from_tap(buttons: int, controls: Controls, tick: int) -> int:
    """Up or down pressed again within a double tap's ticks of its last press is a
    sidestep by the rules: a crouching guard dropped for a tick and raised again, or a
    jump given up and tried again, would step. A press that would finish a double tap
    waits until the tap's time is past, unless it is the second tap of a step it means:
    the guard held through it and the first press a tap (`_step_aside`, and from
    blockstun, tap for a tick), not a crouch held (a guard that stood for a tick between
    two crouching ones, against a masher's jabs, stepped into the next jab)."""
    fresh = buttons & ~controls.held & (inputs.UP | inputs.DOWN)
    if not fresh:
        return buttons
    stick = controls.stick_ticks[:2]  # the last ticks up and down were held
    for bit, last, held_to in zip((inputs.UP, inputs.DOWN), controls.tap_ticks, stick, strict=True):
        tapped = held_to - last < SIDESTEP_TAP_TICKS
        if controls.held & inputs.GUARD and tapped:
            continue
        if fresh & bit and tick - last <= DOUBLE_TAP_TICKS:
            buttons &= ~bit
    return buttons


def _apart_from_motion(buttons: int, controls: Controls, fighter: FighterDef, tick: int) -> int:
    """A press with a direction that a motion would take (B, F+P is Kiko's thrust, not
    her straight) only because that motion's first direction was held a few ticks ago
    for something else (a step back, say): held back, the direction alone, until the
    motion's time is past. A motion it means has its first direction pressed for the
    tick before (`_press`), or held now; one held longer was held for something else (a
    crouching guard, then F+P, came out as the rising uppercut: D, F+P)."""
    if not buttons & ~controls.held & inputs.ATTACKS:
        return buttons
    for first, then, needs in fighter.motions:
        first_bit = DIRECTION_KEYS[first]
        if needs != buttons & inputs.ATTACKS or not buttons & DIRECTION_KEYS[then]:
            continue
        if buttons & first_bit or controls.held & first_bit & ~controls.previous:
            continue  # meant: it is the motion
        last = controls.stick_ticks[inputs.STICK_BITS.index(first_bit)]
        if tick - MOTION_TICKS <= last:
            return buttons & inputs.DIRECTIONS
    return buttons


def _apart_from_chord(buttons: int, controls: Controls, tick: int) -> int:
    """P, K and G pressed up to CHORD_TICKS apart are a chord by the rules (P+K, a throw
    or an escape, K+G): a press of one of them soon after another was pressed waits
    until that chord's window is past, so a guard dropped for a jab never turns into a
    throw, nor a kick after a jab into P+K. Buttons pressed together (a chord it chose)
    are left as they are."""
    fresh = buttons & ~controls.held & CHORD_BUTTONS
    if not fresh:
        return buttons
    last_presses = (
        (inputs.PUNCH, controls.punch_tick),
        (inputs.KICK, controls.kick_tick),
        (inputs.GUARD, controls.guard_tick),
    )
    if any(not fresh & bit and tick - last <= CHORD_TICKS for bit, last in last_presses):
        return buttons & ~fresh
    return buttons


def _decide(state: GameState, player: int, level: CpuLevel) -> int:
    if state.match.phase != "fight":
        if state.match.phase == "intro":
            # Work out the reach tables while the round is announced, not on its
            # first fighting tick (once per pair of fighter data; cached after).
            me, them = state.fighters[player], state.fighters[1 - player]
            hit_distances(state.fighter_def(me), state.fighter_def(them))
            hit_distances(state.fighter_def(them), state.fighter_def(me))
        return 0
    world = state.world
    me, them = state.fighters[player], state.fighters[1 - player]
    my_action = world.component(me, Action)
    fighter = state.fighter_def(me)
    opponent = state.fighter_def(them)
    # The move as it looks: a held variant counts from its press (`move_age`), and one
    # turned less than FELT_FRAMES ago still looks like the move it was held on from.
    their_action = as_seen(world.component(them, Action), opponent)
    held_before = world.component(me, Controls).held
    tm, tt = world.component(me, Transform), world.component(them, Transform)
    their_motion = world.component(them, Motion)
    seen = move_age(their_action) >= level.reaction_frames
    # Where it sees them: where they stood before a move it has not seen yet.
    seen_x, seen_z, airborne = _seen_place(
        world.component(them, Action),
        opponent,
        tt,
        their_motion,
        level.reaction_frames,
        level.jump_sight_frames,
    )
    distance = floor_distance(tm.x, tm.z, seen_x, seen_z)
    their_shield = world.component(them, Shield)
    their_stance = stance(their_action, opponent, their_shield.crouching)
    my_frames = frame_reaches(fighter, opponent)
    mine = hit_distances(fighter, opponent)
    theirs = hit_distances(opponent, fighter)
    their_reach = max((theirs[(m.name, "stand")] for m in _ground_attacks(opponent)), default=0.0)
    # Within this the opponent can strike before the CPU could see it start.
    danger = _jump_in_reach(opponent, their_reach)

    def window_chance(salt: int, window: int = PLAN_WINDOW_TICKS) -> float:
        # The RNG state at the start of this window: the same for every tick in it.
        # Each player's windows start half a window apart: two CPUs do not decide
        # on the same ticks, so neither is always answering the other's fresh plan.
        back = (state.tick + player * (window // 2)) % window
        start = (state.rng - back * rng.GOLDEN) & rng.MASK64
        return rng.draw(start, player, salt, state.tick - back)

    def my_move_chance(salt: int) -> float:
        # Drawn when its own current action began: one answer per action.
        started = state.tick - my_action.frame
        start = (state.rng - my_action.frame * rng.GOLDEN) & rng.MASK64
        return rng.draw(start, player, salt, started)

    def their_move_chance(salt: int) -> float:
        # Drawn when the opponent's current action began: one answer per move (a held
        # variant's is its press's, so a guard chosen against it holds through the turn).
        age = move_age(their_action)
        start = (state.rng - age * rng.GOLDEN) & rng.MASK64
        return rng.draw(start, player, salt, state.tick - age)

    # A jump still crouching to spring: up held through it (let go, there is no jump).
    if my_action.kind is JUMP and world.component(me, Motion).grounded:
        return held_before & (inputs.UP | inputs.FORWARD | inputs.BACK)
    # A jump in progress: strike on the way down once close enough.
    if my_action.kind is JUMP and not world.component(me, Motion).grounded:
        air = [m for m in fighter.attacks if m.command is not None and m.command.air]
        if air and distance < 1.2 and world.component(me, Motion).vy < 0.02:
            pick = air[int(window_chance(_JUMP_ATTACK) * len(air)) % len(air)]
            return _press(pick, held_before)
        return 0

    if my_action.kind is THROWN:
        return _escape(state, player, my_action, opponent, held_before, level)

    if my_action.kind is DOWN:
        return _get_up(state, player, level, my_action, distance, mine, held_before, my_move_chance)

    if my_action.kind is ATTACK and my_action.name in fighter.holds:
        # A move with a held variant: held on through its frame (a harder, slower blow),
        # as often as it thinks of its harder commands, decided once per move.
        frame, _ = fighter.holds[my_action.name]
        command = fighter.moves[my_action.name].command
        keep = my_move_chance(_HOLD_ON) < level.command_chance * HOLD_SHARE
        if command is not None and my_action.frame < frame and keep:
            return command.direction_bit | command.buttons
    if my_action.kind is ATTACK and my_action.name in fighter.next_moves and level.strings:
        go_on = _go_on(state, player, level, my_move_chance, held_before)
        if go_on is not None:
            return go_on

    free = RULES[my_action.kind].can_act
    # A juggle: sent up (by its own launcher, most likely), it comes down within reach:
    # the quickest blow that reaches, pressed as it comes down (and the string goes on
    # from it in the air), at its punish rate, one answer per pop.
    juggling = their_action.kind is JUGGLED and free
    if juggling and their_move_chance(_JUGGLE) < level.punish_chance:
        t_them = world.component(them, Transform)
        falling = their_motion.vy < 0.0 and t_them.y < JUGGLE_STRIKE_HEIGHT_M
        reaching = [m for m in _ground_attacks(fighter) if distance <= mine[(m.name, "stand")]]
        first = _quickest(reaching)
        if first is None:
            return inputs.FORWARD
        return _press(first, held_before) if falling else 0
    # Guard held while blocking or landing counts too: it holds or rises as they end.
    can_guard = free or my_action.kind in (BLOCKSTUN, LAND)
    attack = opponent.moves[their_action.name].attack if their_action.kind is ATTACK else None
    # A blow that touched it it knows sooner than it sees one start: it felt it.
    felt = attack is not None and their_action.connected and their_action.frame >= FELT_FRAMES

    # An attack it has seen still winding up, and a blow of its own that lands before
    # the attack is live: strike first (a counter-hit), at its punish rate. Only the
    # quick-sighted levels see a move early enough for this. (Not one thrown in the air:
    # that is the anti-air's, below.)
    winding_up = attack is not None and seen and their_action.frame < attack.first_active
    if attack is not None and winding_up and free and their_motion.grounded:
        where = their_stance if their_stance in STANCES else "stand"
        live_in = attack.first_active - their_action.frame
        first = _quickest(
            [
                m
                for m in _ground_attacks(fighter)
                if m.attack.startup_frames + PUNISH_SLACK_TICKS <= live_in
                and distance <= mine[(m.name, where)] - POKE_MARGIN_M
            ]
        )
        if first is not None and their_move_chance(_INTERRUPT) < level.punish_chance:
            return _press(first, held_before)

    # Defence by sight: an attack it has seen, that can still hit, and that it can
    # still block (the shield is up before the move's last active frame).
    if attack is not None and seen and can_guard and not their_action.connected:
        reach = theirs.get((their_action.name, "stand"), attack.reach_m + 0.3)
        in_time = their_action.frame + GUARD_RISE_TICKS <= attack.last_active
        close = distance <= reach + HOVER_MARGIN_M
        if in_time and close and their_move_chance(_GUARD) < level.guard_chance:
            return _guard(attack)

    # Anti-air: a fighter in the air close by comes down with a jump attack. Knock it
    # out of the air with a blow that meets its arc (any blow that lands on a fighter
    # in the air knocks it down), or guard it.
    if airborne and distance < ANTI_AIR_M:
        # One answer per jump, drawn when it began (its age read from the arc): a guard
        # chosen against it is held until it comes down, not dropped mid-flight.
        age = _jump_age(their_action, opponent, their_motion)
        start = (state.rng - age * rng.GOLDEN) & rng.MASK64
        roll = rng.draw(start, player, _ANTI_AIR, state.tick - age)
        # Strike only a jump that has thrown nothing yet (or nothing left): into a
        # jump attack on its way, guard.
        striking = their_action.kind is ATTACK and not (
            seen and their_action.frame > opponent.moves[their_action.name].attack.last_active
        )
        if free and not striking and roll < level.punish_chance:
            # A jump that can still throw an attack: strike before one could come out.
            spent = their_action.kind is not JUMP
            within = MAX_AIR_TICKS if spent else _fastest_air_startup(opponent)
            blow = _anti_air(fighter, tm, opponent, tt, their_motion, within)
            if blow is not None:
                return _press(blow, held_before)
        # A jump with its attack spent cannot strike again: leave its landing to the
        # landing punish below rather than guard it.
        spent_attack = their_action.kind is AIRBORNE or (
            their_action.kind is ATTACK and not striking
        )
        if can_guard and roll < level.guard_chance and not spent_attack:
            return inputs.GUARD

    # Punish: a move it has seen still recovering (blocked, or whiffed out of reach),
    # and a move of its own that lands before the opponent can act again: after its
    # own blockstun if it is blocking, after a few steps in if it is out of reach.
    recovering = attack is not None and seen and their_action.frame > attack.last_active
    # A move a string may still go on from is not over: the next blow comes before any
    # punish or turn would (the second punch meets a guard still in blockstun).
    # (Read off the move it has seen: a string's next move not yet seen is still the
    # one before, whose window it is in.)
    string_move = _seen_string_move(opponent, their_action, seen)
    going_on = string_move is not None and _string_may_go_on(opponent, string_move, their_action)
    if attack is not None and (recovering or felt) and not going_on:
        left = attack.duration - their_action.frame
        busy = 0 if free else _ticks_until_free(my_action)
        if busy <= BUFFER_AHEAD_TICKS and (free or my_action.kind is BLOCKSTUN):
            step = fighter.moves["walk_forward"].walk.speed_per_tick if free else 0.0
            # Measured from where its block's push-back stops it: a punish chosen
            # mid-slide stays the same one (a kick pressed, then a punch, is P+K).
            stopped = stopped_distance(tm, world.component(me, Motion), seen_x, seen_z)
            punish = _best_punish(
                fighter, my_frames, stopped, their_stance, left - busy, step, held_before, level
            )
            if punish is not None and their_move_chance(_PUNISH) < level.punish_chance:
                blow, walk = punish
                if walk:
                    return inputs.FORWARD  # in reach in a step or two
                return _press(blow, held_before)
            if felt and their_move_chance(_TURN) < level.punish_chance:
                # Nothing lands before they can act again, but it recovers first: its
                # turn. A blow that lands before their quickest could, pressed the
                # moment they can; with the edge behind, a throw over the shoulder
                # grabbing them as they recover (it wins the ground back).
                reply = left - busy + fastest_startup(opponent)
                back = _near_edge_behind(tm, state.config.ring_half_size_m)
                grab = (
                    _turn_throw(fighter, distance, left - busy, held_before)
                    if back and level.throws
                    else None
                )
                answer = _best_punish(
                    fighter, my_frames, stopped, their_stance, reply, 0.0, held_before, level
                )
                turn = grab or (answer[0] if answer is not None else None)
                if turn is not None:
                    return _press(turn, held_before)
    # A jump's arc is seen, not read: where and when a fighter in the air comes down,
    # and the landing frames after it, are a punish window like a move's recovery.
    landing = _landing_window(state, them, opponent, their_action, seen)
    half = state.config.ring_half_size_m
    if landing is not None:
        lands_in, open_for, where_x, where_z = landing
        busy = 0 if free else _ticks_until_free(my_action)
        if busy <= BUFFER_AHEAD_TICKS and (free or my_action.kind is BLOCKSTUN):
            at = floor_distance(tm.x, tm.z, where_x, where_z)
            on_landing = _landing_punish(
                fighter, my_frames, at, lands_in - busy, open_for, held_before
            )
            # A lander is on its feet and not attacking: a throw grabs it, and slams it
            # away from the edge behind (over the shoulder when that is the edge's side).
            edge_behind = _near_edge_behind(tm, half)
            grab = (
                _landing_throw(fighter, at, lands_in - busy, open_for, edge_behind, held_before)
                if level.throws
                else None
            )
            if grab is not None and (
                on_landing is None or grab.throw.damage > on_landing.attack.damage
            ):
                on_landing = grab
            # A landing is long in view (the jump began well before): easier to punish
            # than a recovery read off a move.
            easy = level.punish_chance**0.5
            if on_landing is not None and window_chance(_PUNISH, 2 * PLAN_WINDOW_TICKS) < easy:
                return _press(on_landing, held_before)
    crouching = world.component(me, Shield).crouching
    pressing_late = presses_late(
        state, player, level, their_action, seen, window_chance(_LATE, PLAN_WINDOW_TICKS)
    )
    # What they did after what, as it learnt it: the moves it expects next, and when.
    # It learns a move once it has seen it (never sooner than FELT_FRAMES).
    reads = world.component(me, Reads)
    sight = max(FELT_FRAMES, level.reaction_frames)
    expected = sequences.expect(reads, opponent, state.tick, sight, level.memory, level.repeats)
    blows = sequences.mix(reads, opponent, state.tick, sight, level.memory)
    # Soonest first; a walk back only while no blow is expected before it (following
    # one who backs away must not walk into a blow begun unseen).
    for coming in expected if not pressing_late else ():
        if opponent.moves[coming.move].kind is WALK and coming is not expected[0]:
            break
        foreseen = _answer_expected(
            state, player, level, coming, distance, free, can_guard, my_action, held_before
        )
        if foreseen is None:
            continue
        # One answer per expected move, drawn for the tick it is due.
        due = (state.rng + (coming.tick - state.tick) * rng.GOLDEN) & rng.MASK64
        if rng.draw(due, player, _EXPECT, coming.tick) < level.foresight:
            return foreseen
        break
    # Their string may go on from a blow it just blocked: guard its next blow (one answer
    # per move of theirs), standing or crouching as its next moves need; between a mid
    # and a low, a guess, or what they keep ending with (the habit read, below).
    # (Its own blockstun says the blow touched it: nothing fresh.)
    string_guard = (
        string_move is not None
        and going_on
        and not pressing_late
        and can_guard
        and my_action.kind in (BLOCKSTUN, GUARD)
        and world.component(me, Struck).move in opponent.string_of(string_move)
    )
    stepping = their_move_chance(_SIDESTEP) < level.sidestep_chance
    if string_move is not None and string_guard and stepping:
        # All that may follow is straight: step aside from it (it misses a sidestep and
        # is left to punish), tapped while the shield is still up in blockstun.
        side = inputs.UP if their_move_chance(_STEP_SIDE) < 0.5 else inputs.DOWN
        aside = _sidestep_against(fighter, opponent, string_move, their_action, my_action, side)
        if aside is not None:
            return inputs.GUARD | (side if not held_before & side else 0)
    if string_move is not None and string_guard and their_move_chance(_STRING) < level.guard_chance:
        # How the string has been going on from this move, as it learnt it.
        enders = sequences.followed(reads, state.tick, sight, level.memory, string_move)
        crouch = _string_guard(opponent, string_move, their_move_chance(_ENDER), enders)
        habit = _habit(state, me, opponent)
        read = habit is not None and their_move_chance(_HABIT) < _expectation(level, habit[1])
        if habit is not None and read and habit[0].kind is ATTACK:
            crouch = is_low(habit[0].attack)
        return inputs.GUARD | (inputs.DOWN if crouch else 0)
    if my_action.kind is BLOCKSTUN:
        # Hold the shield through blockstun (it stays up, crouching as it was).
        return inputs.GUARD | (inputs.DOWN if crouching else 0)
    if my_action.kind in (HITSTUN, GETUP):
        # Coming out of a blow, or getting up, next to the one who struck it: what they
        # do meanwhile it sees too late, so it may come out guarding (one answer per
        # stun, drawn as it ends; G held then raises the shield on its first free tick).
        left = _ticks_until_free(my_action)
        if left < RECOVER_GUARD_TICKS and distance <= danger:
            ends = state.tick + left
            start = (state.rng + left * rng.GOLDEN) & rng.MASK64
            if rng.draw(start, player, _RECOVER, ends) < level.guard_chance**2:
                # The same blow again is the likeliest: crouching against a low (it
                # blocks it) or a high (it ducks it), standing against a mid.
                struck_by = opponent.moves.get(my_action.cause)
                crouch = (
                    struck_by is not None
                    and struck_by.kind is ATTACK
                    and struck_by.attack.level is not Level.MID
                )
                return inputs.GUARD | (inputs.DOWN if crouch else 0)
        return 0
    if not free:
        return 0
    if (
        my_action.kind is GUARD
        and not pressing_late
        and (my_action.frame <= level.reaction_frames or felt)
        and distance <= danger
        and my_move_chance(_HOLD) < level.guard_chance
    ):
        # A guard it raised it holds until it could see what the opponent has begun
        # since, and through the rest of a blow it felt: dropped blind, a jump-in or a
        # quick poke lands. Low or high by the posture it sees, as the opponent drops
        # into a crouch or rises from one.
        return _guard_against(their_stance, blows)

    if airborne and distance < ANTI_AIR_M:
        # In the air close by, and neither knocked out of it nor guarded above: a blow
        # started now is caught in its startup by the jump attack (a counter-hit). Wait
        # for the landing.
        return 0
    plan = window_chance(_PLAN)
    back_to_edge = _near_edge_behind(tm, half)
    if back_to_edge and distance <= danger and their_action.kind not in (ATTACK, THROW):
        # The edge behind and the opponent close: a knockdown or a throw rings it out.
        # Step along the edge towards the centre (at its sidestep rate, a plan each
        # window): the fight turns with it, and the edge is no longer behind.
        side = _centre_side(tm, player)
        key = "U" if side == inputs.UP else "D"
        if fighter.motions.get((key, key, 0)) and window_chance(_EDGE) < level.sidestep_chance:
            step_out = _tap_step(state, player, side, held_before)
            if step_out is not None:
                return step_out
    where = their_stance if their_stance in STANCES else "stand"
    # Lower levels misjudge their reach a little, and whiff.
    misjudged = level.reach_error_m * window_chance(_MISJUDGE)
    knows_all = window_chance(_COMMANDS) < level.command_chance
    pokes = [
        m
        for m in _ground_attacks(fighter)
        if distance <= mine[(m.name, where)] - POKE_MARGIN_M + misjudged
        and (knows_all or not _hard_command(m))
    ]
    poke_range = max((mine[(m.name, where)] for m in _ground_attacks(fighter)), default=0.0)
    if pressing_late:
        # Behind as the clock runs out: press in and strike. Slow blows get stuffed:
        # quick ones, from a crouch where it can (under a high; a low must be guarded low).
        quick = [m for m in pokes if m.stance == "crouch"] or pokes
        if quick:
            return _press(
                _pick(quick, window_chance(_MOVE, 3), opponent, HURRY_CAUTION), held_before
            )
        return inputs.FORWARD

    # What they keep using at it: expected again the likelier the longer the habit.
    habit = _habit(state, me, opponent)
    expects = 0.0 if habit is None else _expectation(level, habit[1])
    if habit is not None and window_chance(_HABIT) < expects:
        move = habit[0]
        if move.kind is THROW:
            # A throw they keep going for: strike first where a quick blow reaches (a
            # throw whiffs on a fighter attacking), else keep out of its range.
            if distance <= move.throw.range_m + HOVER_MARGIN_M:
                first = _quickest(pokes)
                if first is not None:
                    return _press(first, held_before)
                if not back_to_edge:
                    return inputs.BACK
        elif distance <= theirs[(move.name, "stand")] + HOVER_MARGIN_M:
            # The blow they keep throwing, from within its reach: guard it before it
            # comes, at its level (blocked, it is punished; a guard can be thrown).
            return _guard(move.attack)

    # Someone pressing buttons as fast as they come out: guard what they throw, strike
    # as they recover (the punishes above), never into their next blow.
    mashing = blows.per_second >= MASHING_PER_SECOND
    if mashing and distance <= danger and window_chance(_MASHING) < level.foresight:
        return _guard_against(their_stance, blows)

    # Someone who only guards: press in, mix lows (overheads against a crouching guard),
    # and throw once throws exist.
    turtling = their_action.kind in (GUARD, BLOCKSTUN) and their_action.frame >= max(
        TURTLE_TICKS, level.reaction_frames
    )
    if turtling and plan < level.pressure:
        throw = (
            _throw_option(fighter, distance, window_chance(_THROW, 3), held_before)
            if level.throws
            else None
        )
        if throw is not None:
            return throw
        if pokes:
            mix = _mixups(pokes, crouching=their_shield.crouching)
            return _press(
                _pick(mix or pokes, window_chance(_MOVE, 3), opponent, level.caution), held_before
            )
        return inputs.FORWARD

    # Neutral: one plan per window.
    if plan < level.aggression:
        lone_risks = all(unsafe_on_block(m.attack, opponent) for m in pokes)
        if pokes and lone_risks and window_chance(_CLOSE_IN) < level.caution:
            # Only blows it would be punished for if guarded reach from here (a long
            # low, a lunge): the more cautious, the more it walks in for its safer ones.
            return inputs.FORWARD
        if pokes:
            pick = _pick(pokes, window_chance(_MOVE, 3), opponent, level.caution)
            return _press(pick, held_before)
        if plan > level.aggression * (1.0 - level.jump_chance) and distance < 2.0:
            return inputs.UP | inputs.FORWARD
        return inputs.FORWARD
    plan -= level.aggression
    if plan < level.spacing:
        # Hover just outside its reach, ready to step in.
        hover = max(their_reach, poke_range) + HOVER_MARGIN_M * window_chance(_HOVER)
        room = not _near_edge_behind(tm, half, ROOM_BEHIND_M)
        if distance < hover and room:
            return inputs.BACK
        if not room and distance <= their_reach + HOVER_MARGIN_M:
            # No room to step back: pinned at the edge, a knockdown or a throw rings it
            # out. Win the ground back: strike first, or guard and let the punishes do it.
            if pokes:
                return _press(
                    _pick(pokes, window_chance(_MOVE, 3), opponent, level.caution), held_before
                )
            return _guard_against(their_stance, blows)
        return inputs.FORWARD if distance > hover + 0.15 else 0
    plan -= level.spacing
    if plan < level.anticipate_chance and distance <= danger:
        return _guard_against(their_stance, blows)
    # The rest: walk in to poking range, or wait and watch.
    if distance > poke_range - POKE_MARGIN_M:
        return inputs.FORWARD if plan < level.approach or back_to_edge else 0
    if back_to_edge:
        return inputs.FORWARD
    return 0


def _answer_expected(
    state: GameState,
    player: int,
    level: CpuLevel,
    expected: sequences.Expected,
    distance: float,
    free: bool,
    can_guard: bool,
    my_action: Action,
    held_before: int,
) -> int | None:
    """The answer to a move it expects (`sequences.expect`) while that move is due, or
    None. A blow: a straight one it steps aside from (at `sidestep_chance`) where the
    step's evasive frames cover all its live frames; else strike first with a blow of
    its own that lands after theirs begins and before it is live (a counter-hit in its
    startup), else guard it at its level as it comes (crouching under a high: it passes
    over, and is left to punish), and punish its recovery where its timing is sure; a
    throw: strike first, else step back out of its range; a walk back after a blow (hit
    and run): walk in after it; a blow from a jump: guard it as it comes down."""
    world = state.world
    me, them = state.fighters[player], state.fighters[1 - player]
    fighter, opponent = state.fighter_def(me), state.fighter_def(them)
    move = opponent.moves[expected.move]
    now = state.tick
    if move.kind is ATTACK and move.command is not None and move.command.air:
        # Thrown as the jump comes down: a standing guard stops it, held from before it
        # is live to after its latest (the jump itself is the anti-air's to meet).
        attack = move.attack
        live = expected.tick + attack.first_active - 1
        over = expected.latest + attack.last_active - 1 + EXPECT_SLACK_TICKS
        coming = live - EXPECT_GUARD_TICKS <= now <= over
        return inputs.GUARD if can_guard and coming and distance <= ANTI_AIR_M else None
    if move.kind is ATTACK and move.command is not None and not move.command.air:
        attack = move.attack
        # Frame f of a move begun on tick T is tick T + f - 1: live from the soonest it
        # may begin, over by the latest.
        held = sequences.held_offset(move)
        live = expected.tick + held + attack.first_active - 1
        over = expected.latest + held + attack.last_active - 1
        recovered = expected.tick + held + attack.duration - 1
        reach = hit_distances(opponent, fighter)[(move.name, "stand")]
        if now >= max(recovered, over) or distance > reach + HOVER_MARGIN_M:
            return None
        # A blow of its own that lands once theirs has begun meets them in that move's
        # stance (a high passes over a crouching punch).
        where = move.stance if move.stance in STANCES else "stand"
        mine = hit_distances(fighter, opponent)
        sure = expected.latest - expected.tick <= EXPECT_SLACK_TICKS
        if free and now > over and sure:
            # Its live frames are past (it whiffed over a crouch, or out of reach): a
            # blow that lands while it still recovers.
            first = _quickest(
                [
                    m
                    for m in _ground_attacks(fighter)
                    if distance <= mine[(m.name, where)] - POKE_MARGIN_M
                    and now + m.attack.first_active - 1 + EXPECT_SLACK_TICKS <= recovered
                ]
            )
            return _press(first, held_before) if first is not None else None
        if now > over:
            # Over, if it came when expected: held guarded a little longer if not.
            late = can_guard and now <= over + EXPECT_SLACK_TICKS
            return _guard(attack) if late and my_action.kind is GUARD else None
        step_aside = _step_aside(state, player, level, expected, attack, live, over, held_before)
        if free and step_aside is not None:
            return step_aside
        if free:
            # Its quickest blow that lands (walking in first if it must) after theirs
            # begins and before it is live: struck in its startup.
            step = fighter.moves["walk_forward"].walk.speed_per_tick
            frames = frame_reaches(fighter, opponent)
            best: tuple[int, int, Move] | None = None
            for mine_move in _ground_attacks(fighter):
                soonest = lands_after(frames[(mine_move.name, where)], distance, step)
                if soonest is None:
                    continue
                walk, frame = soonest
                lands = now + walk + _release_ticks(mine_move, held_before) + frame - 1
                in_time = expected.tick <= lands and lands + EXPECT_SLACK_TICKS <= live
                if in_time and (best is None or lands < best[0]):
                    best = (lands, walk, mine_move)
            if best is not None:
                return inputs.FORWARD if best[1] else _press(best[2], held_before)
        if can_guard and now >= live - EXPECT_GUARD_TICKS:
            # Nothing of its own lands first: a blow started now would be stuffed.
            crouch = attack.level is not Level.MID
            return inputs.GUARD | (inputs.DOWN if crouch else 0)
        return None
    if move.kind is THROW and free:
        if (
            now > expected.latest + move.throw.first_active
            or now < expected.tick - PLAN_WINDOW_TICKS
        ):
            return None
        if distance > move.throw.range_m + HOVER_MARGIN_M:
            return None
        where = stance(world.component(them, Action), opponent, False)
        mine = hit_distances(fighter, opponent)
        first = _quickest(
            [
                m
                for m in _ground_attacks(fighter)
                if distance
                <= mine[(m.name, where if where in STANCES else "stand")] - POKE_MARGIN_M
            ]
        )
        if first is not None:
            return _press(first, held_before)
        half = state.config.ring_half_size_m
        if not _near_edge_behind(world.component(me, Transform), half):
            return inputs.BACK
        return None
    backing = move.kind is WALK and move.walk.speed_per_tick < 0.0
    if backing and free and expected.tick - PLAN_WINDOW_TICKS <= now <= expected.latest:
        return inputs.FORWARD  # they will back away: follow them in
    return None


def _step_aside(
    state: GameState,
    player: int,
    level: CpuLevel,
    expected: sequences.Expected,
    attack: AttackData,
    live: int,
    over: int,
    held_before: int,
) -> int | None:
    """The double tap of a sidestep whose evasive frames cover an expected straight blow
    from its soonest live frame to its latest (one answer per expected blow, at
    `sidestep_chance`), the guard held through it. None: no step (or not in time)."""
    # Only a blow that comes when it always came: a step begun too early or too late is
    # struck in its first frames, or its double tap's (a jump's start).
    if attack.circular or expected.latest - expected.tick > STEP_ASIDE_SPREAD_TICKS:
        return None
    me = state.fighters[player]
    fighter = state.fighter_def(me)
    due = (state.rng + (expected.tick - state.tick) * rng.GOLDEN) & rng.MASK64
    side = inputs.UP if rng.draw(due, player, _STEP_SIDE, expected.tick) < 0.5 else inputs.DOWN
    key = "U" if side == inputs.UP else "D"
    name = fighter.motions.get((key, key, 0))
    if name is None or rng.draw(due, player, _SIDESTEP, expected.tick) >= level.sidestep_chance:
        return None
    tapped = state.world.component(me, Controls).tap_ticks[0 if side == inputs.UP else 1]
    now = state.tick
    # Tapped, let go, tapped again (the guard held through it): the step begins on the
    # second tap, SIDESTEP_TAP_TICKS after the first.
    first = tapped if now - tapped <= SIDESTEP_TAP_TICKS else now
    step = fighter.moves[name].sidestep
    begins = first + SIDESTEP_TAP_TICKS
    if not (begins + step.evade_first - 1 <= live and over <= begins + step.evade_last - 1):
        return None
    return _tap_step(state, player, side, held_before)


def _go_on(
    state: GameState,
    player: int,
    level: CpuLevel,
    my_move_chance: Callable[[int], float],
    held_before: int,
) -> int | None:
    """Its own string, while a window to go on is open: the next move pressed once it
    knows how the last landed (its touch `confirm_frames` old): on hit always worth it
    (every link combos), at `punish_chance`; on block at half its `pressure` (the enders
    are punished when blocked), the ender of the level the guard it sees does not stop.
    Or, at `blind_chance` (one answer per move), pressed blind as the window opens:
    whether it connected it has not waited to see. None: nothing to press now."""
    world = state.world
    me, them = state.fighters[player], state.fighters[1 - player]
    action = world.component(me, Action)
    fighter = state.fighter_def(me)
    nexts = [fighter.moves[name] for name in fighter.next_moves[action.name]]
    opens = min(_link(m).first for m in nexts)
    closes = max(_link(m).last for m in nexts)
    if action.frame > closes:
        return None
    roll = my_move_chance(_STRING)
    # Which of several enders: drawn once per move as well.
    pick = nexts[int(my_move_chance(_ENDER) * len(nexts)) % len(nexts)]
    if roll < level.blind_chance:
        # Pressed a tick before the window opens: the buffer holds it.
        return _press(pick, held_before) if action.frame >= opens - 1 else 0
    struck = world.component(them, Struck)
    touched = action.connected and struck.move == action.name
    if not touched or state.tick - struck.tick < level.confirm_frames:
        return 0  # waiting to see how it landed (a whiff: it has nothing to see)
    their_action = world.component(them, Action)
    hit = their_action.kind in (HITSTUN, JUGGLED) and their_action.cause == action.name
    if hit:
        choice = pick
        if roll >= level.punish_chance:
            return None
    else:
        if roll >= level.pressure * 0.5:
            return None
        # The guard it sees: a crouching one does not stop a mid, a standing one a low.
        beats = _mixups(nexts, crouching=world.component(them, Shield).crouching)
        choice = beats[0] if beats else pick
    if not _link(choice).first - 1 <= action.frame <= _link(choice).last:
        return 0
    return _press(choice, held_before)


def _get_up(
    state: GameState,
    player: int,
    level: CpuLevel,
    action: Action,
    distance: float,
    mine: Mapping[tuple[str, str], float],
    held_before: int,
    my_move_chance: Callable[[int], float],
) -> int:
    """Lying down, how it gets up (one answer per fall, held or pressed in its last
    ticks down): with the edge close behind, a roll along it towards the ring's centre
    at its `sidestep_chance` (got up in place there, the next knockdown or throw rings
    it out); else in place half the time, else a roll (back only with room behind it),
    or a rising attack when the opponent stands within its reach."""
    if _ticks_until_free(action) > GETUP_DECIDE_TICKS:
        return 0
    me = state.fighters[player]
    fighter = state.fighter_def(me)
    t = state.world.component(me, Transform)
    back = _near_edge_behind(t, state.config.ring_half_size_m, ROOM_BEHIND_M)
    # Along the edge, the way to the centre ("U" or "D"): the other way is no way out.
    centre = "U" if _centre_side(t, player) == inputs.UP else "D"
    rolls_out = back and (centre, 0) in fighter.getups
    if rolls_out and my_move_chance(_EDGE) < level.sidestep_chance:
        return inputs.UP if centre == "U" else inputs.DOWN
    if my_move_chance(_GETUP) < GETUP_IN_PLACE:
        return 0
    options = [
        move
        for move in (fighter.moves[name] for name in fighter.getups.values())
        if (move.kind is not ATTACK or distance <= mine[(move.name, "stand")])
        and not (move.kind is GETUP and move.getup.travel_m[1] < 0.0 and back)
        and not (back and move.kind is GETUP and move.getup.travel_m[0] and _away(move, centre))
    ]
    if not options:
        return 0
    pick = options[int(my_move_chance(_GETUP_PICK) * len(options)) % len(options)]
    if pick.kind is ATTACK:
        return _press(pick, held_before)
    assert pick.command is not None  # an option has one
    return pick.command.direction_bit


def _away(roll: Move, centre: str) -> bool:
    """Whether a get-up roll goes sideways away from `centre` ("U" or "D")."""
    assert roll.command is not None  # a get-up option has one
    return roll.command.direction in ("U", "D") and roll.command.direction != centre


def _centre_side(t: Transform, player: int) -> int:
    """UP or DOWN: the side (into the screen, or out of it) a sidestep or a roll takes
    the fighter towards the ring's centre (`motion._roll`: up is player 1's left, player
    2's right)."""
    left_x, left_z = t.facing_z, -t.facing_x
    sign = 1.0 if player == 0 else -1.0
    towards = -(t.x * left_x + t.z * left_z) * sign
    return inputs.UP if towards >= 0.0 else inputs.DOWN


def _tap_step(state: GameState, player: int, side: int, held_before: int) -> int | None:
    """The double tap of a sidestep to `side` (UP or DOWN), the guard held through it:
    the first tap now, let go, the second SIDESTEP_TAP_TICKS after the first. None: a
    direction held (a crouch), no clean first tap."""
    controls = state.world.component(state.fighters[player], Controls)
    tapped = controls.tap_ticks[0 if side == inputs.UP else 1]
    if state.tick - tapped > SIDESTEP_TAP_TICKS and held_before & (inputs.UP | inputs.DOWN):
        return None
    return inputs.GUARD | (0 if held_before & side else side)


def _link(move: Move) -> Follow:
    assert move.follows is not None  # a string's later move
    return move.follows


def _seen_string_move(fighter: FighterDef, action: Action, seen: bool) -> str | None:
    """The opponent's attack as it sees it, when it is part of a string: the move itself
    once seen; a string's next move not yet seen is the move before it (whose window it
    came out in); None for anything else."""
    if action.kind is not ATTACK:
        return None
    move = fighter.moves[action.name]
    if seen:
        return action.name if action.name in fighter.next_moves or move.follows else None
    return move.follows.after if move.follows is not None else None


def _string_may_go_on(fighter: FighterDef, name: str, action: Action) -> bool:
    """Whether a string may still go on from the opponent's move `name` as it sees it
    (its window open or yet to open; a next move not yet seen has come out of it).
    Whether it touched anything is read only once it could have felt it (FELT_FRAMES):
    one that touched nothing goes on to nothing, and its recovery is there to punish."""
    nexts = fighter.next_moves.get(name)
    if not nexts:
        return False
    if name != action.name:
        return True
    if action.frame >= FELT_FRAMES and not action.connected:
        return False
    return action.frame <= max(_link(fighter.moves[n]).last for n in nexts)


def _sidestep_against(
    fighter: FighterDef,
    opponent: FighterDef,
    name: str,
    their_action: Action,
    my_action: Action,
    side: int,
) -> Move | None:
    """The sidestep (into the screen for UP, out for DOWN) that lets every blow the
    opponent's string may go on with from `name` pass by: all of them straight (not
    circular), and the quickest live while the step evades, stepping on the first tick
    it is free. Only within the input buffer's reach of that tick (a double tap is
    three ticks: tap, let go, tap), so it guards until then. None if no such step."""
    key = "U" if side == inputs.UP else "D"
    step_name = fighter.motions.get((key, key, 0))
    nexts = [opponent.moves[n] for n in opponent.next_moves.get(name, ())]
    if step_name is None or not nexts or any(m.attack.circular for m in nexts):
        return None
    step = fighter.moves[step_name].sidestep
    free_in = _ticks_until_free(my_action)
    if free_in > INPUT_BUFFER_TICKS - 3:
        return None
    if name != their_action.name:
        # The next blow has begun (unseen): it is live this many ticks from now.
        coming = opponent.moves[their_action.name].attack
        earliest = coming.first_active - their_action.frame
    else:
        earliest = min(
            max(1, _link(m).first - their_action.frame) + m.attack.startup_frames for m in nexts
        )
    if not free_in + step.evade_first <= earliest <= free_in + step.evade_last:
        return None
    return fighter.moves[step_name]


def _string_guard(
    fighter: FighterDef, name: str, roll: float, enders: Mapping[str, int] | None = None
) -> bool:
    """Whether to guard crouching against what may follow this move: a crouching guard
    stops lows and ducks highs, a standing one stops highs and mids; when no one guard
    does for all that may come, the one that stops more of what came after this move
    before (`enders`: move -> times), else a guess (crouching if `roll` < 0.5)."""
    nexts = fighter.next_moves[name]
    levels = {fighter.moves[n].attack.level for n in nexts}
    if Level.MID not in levels:
        return True  # highs and lows: a crouching guard takes both
    if Level.LOW not in levels:
        return False
    seen = {n: times for n, times in (enders or {}).items() if n in nexts}
    lows = sum(t for n, t in seen.items() if fighter.moves[n].attack.level is Level.LOW)
    mids = sum(t for n, t in seen.items() if fighter.moves[n].attack.level is Level.MID)
    if lows != mids:
        return lows > mids
    return roll < 0.5


def _habit(state: GameState, me: int, opponent: FighterDef) -> tuple[Move, int] | None:
    """What the opponent keeps using at it: the last of HABIT_STREAK or more moves in a
    row, lately, that the same defence stops (highs, mids, lows or throws), and how many
    in a row; None when there is no such habit, or the last was thrown in the air."""
    struck = state.world.component(me, Struck)
    name, tick, streak = struck.move, struck.tick, struck.streak
    if state.tick - tick < FELT_FRAMES:
        # Too fresh to be sure of (a corrected input may take it back): the record as
        # it stood before it, the same whether or not that touch happened.
        name, _, tick, streak = struck.previous
    if streak < HABIT_STREAK or state.tick - tick > HABIT_TICKS:
        return None
    move = opponent.moves.get(name)
    if move is None or move.command is None or move.command.air:
        return None
    if move.kind is not ATTACK and move.kind is not THROW:
        return None
    return move, streak


def _hard_command(move: Move) -> bool:
    """A command a beginner seldom thinks of: a motion, or P and K pressed together."""
    command = move.command
    return command is not None and (
        bool(command.motion) or command.buttons & inputs.ATTACKS == inputs.ATTACKS
    )


def _quickest(moves: list[Move]) -> Move | None:
    """The move that strikes soonest (by name among equals), or None."""
    return min(moves, key=lambda m: (m.attack.first_active, m.name), default=None)


def _expectation(level: CpuLevel, streak: int) -> float:
    """How likely it expects a move that touched it `streak` times in a row: read_chance
    at HABIT_STREAK, and each one more takes away that share of what is left."""
    return 1.0 - (1.0 - level.read_chance) ** (streak - HABIT_STREAK + 1)


def presses_late(
    state: GameState, player: int, level: CpuLevel, their_action: Action, seen: bool, roll: float
) -> bool:
    """The late push, a tactic of its own: with LATE_TICKS or less of the round left,
    whether `player` stops waiting and presses in (this plan window, `roll` drawn once
    for it). Behind on health (time-over's rule, `match_rules.time_over_winner`) at its
    `late_press` rate; level on health against a fighter it sees walking away at that
    rate squared (a draw is no win; a beginner waits more); ahead, never. Not while
    either is reeling or blocking: a blow just landed or blocked is news it takes in
    once both are free (by then the blow is older than online play corrects)."""
    if state.match.timer_ticks > LATE_TICKS:
        return False
    world = state.world
    for entity in state.fighters:
        kind = world.component(entity, Action).kind
        if RULES[kind].reeling or kind is BLOCKSTUN:
            return False
    healths = [world.component(e, Health) for e in state.fighters]
    verdict = time_over_winner(healths)
    if verdict == PLAYER_NAMES[player]:
        return False
    if verdict != DRAW:
        return roll < level.late_press
    opponent = state.fighter_def(state.fighters[1 - player])
    move = opponent.moves.get(their_action.name)
    backing = (
        seen and their_action.kind is WALK and move is not None and move.walk.speed_per_tick < 0.0
    )
    return backing and roll < level.late_press**2


def _throw_option(fighter: FighterDef, distance: float, roll: float, held: int) -> int | None:
    """The buttons of a throw (P+G, or B+P+G) on a fighter who keeps guarding, when it is
    within a throw's range; None when none reaches."""
    throws = sorted(
        (m for m in fighter.moves.values() if m.kind is THROW and m.command is not None),
        key=lambda m: m.name,
    )
    reach = [m for m in throws if distance <= m.throw.range_m - THROW_MARGIN_M]
    if not reach:
        return None
    return _press(reach[int(roll * len(reach)) % len(reach)], held)


def _escape(
    state: GameState,
    player: int,
    action: Action,
    thrower: FighterDef,
    held: int,
    level: CpuLevel,
) -> int:
    """Thrown: press P+G within the escape window at the level's rate (one guess per
    throw, drawn when the grab began), releasing first what is still held. A throw that
    grabbed it before, again and again, it expects: it escapes that one at least as
    often as it would expect it."""
    move = thrower.moves.get(action.cause)
    if move is None or move.kind is not THROW or action.frame > move.throw.escape_frames:
        return 0
    struck = state.world.component(state.fighters[player], Struck)
    chance = level.escape_chance
    if struck.level == "throw" and struck.streak >= HABIT_STREAK:
        chance = max(chance, _expectation(level, struck.streak))
    began = state.tick - action.frame
    start = (state.rng - action.frame * rng.GOLDEN) & rng.MASK64
    if rng.draw(start, player, _ESCAPE, began) >= chance:
        return 0
    both = inputs.PUNCH | inputs.GUARD
    return 0 if held & both else both


def _guard(attack: AttackData) -> int:
    return inputs.GUARD | (inputs.DOWN if is_low(attack) else 0)


def _guard_against(their_stance: str, blows: sequences.Mix | None = None) -> int:
    """Guard without having seen what comes: by what they have been throwing where it
    has seen MIX_BLOWS of their blows and they lean clearly one way (`Mix.lean`: their
    lows, or their mids), else by the posture it sees: low against a crouching fighter
    (its blows from a crouch are lows), else standing (it stops highs and mids, the
    overhead among them)."""
    lean = blows.lean() if blows is not None and blows.blows >= MIX_BLOWS else None
    crouch = their_stance == "crouch" if lean is None else lean
    return inputs.GUARD | (inputs.DOWN if crouch else 0)


def _ticks_until_free(action: Action) -> int:
    return max(0, action.duration - action.frame) if action.duration else 0


def _ground_attacks(fighter: FighterDef) -> list[Move]:
    """The attacks it can start standing (a string's later moves come only after one)."""
    return [m for m in fighter.openers if m.command is not None and not m.command.air]


def _best_punish(
    fighter: FighterDef,
    reach: Mapping[tuple[str, str], FrameReach],
    distance: float,
    where: str,
    window: int,
    step_m: float,
    held: int,
    level: CpuLevel,
) -> tuple[Move, int] | None:
    """The move worth most (`punish_value`) that strikes within `window` ticks, and the
    ticks to walk in first: from here, or after walking into its reach at `step_m` a tick
    (0: it cannot walk), on the first frame of the move that reaches; a press of a button
    still held takes a tick more (`_press` lets go first)."""
    if where not in STANCES:
        return None
    best: tuple[Move, int] | None = None
    for move in _ground_attacks(fighter):
        soonest = lands_after(reach[(move.name, where)], distance, step_m)
        if soonest is None:
            continue
        walk, frame = soonest
        if walk + _release_ticks(move, held) + frame + PUNISH_SLACK_TICKS > window:
            continue
        if best is None or punish_value(fighter, move, level) > punish_value(
            fighter, best[0], level
        ):
            best = (move, walk)
    return best


def punish_value(fighter: FighterDef, move: Move, level: CpuLevel) -> float:
    """What a blow that lands is worth to this level: its damage, and what it expects to
    follow it: a string it can confirm in time (or the share it plays on blind), a juggle
    after a launcher at its punish rate."""
    attack = move.attack
    value = float(attack.damage)
    if attack.launch_per_tick > 0.0:
        value += level.punish_chance**2 * JUGGLE_VALUE
    nexts = fighter.next_moves.get(move.name, ()) if level.strings else ()
    if nexts:
        # Its window closes this many ticks after the blow lands (hitstop included).
        seen_in_time = (
            max(
                attack.hitstop_frames + _link(fighter.moves[n]).last - attack.first_active
                for n in nexts
            )
            >= level.confirm_frames
        )
        share = 1.0 if seen_in_time else level.blind_chance
        value += share * max(punish_value(fighter, fighter.moves[n], level) for n in nexts)
    return value


def as_seen(action: Action, fighter: FighterDef) -> Action:
    """The opponent's action as the CPU reads it. A held variant turned less than
    FELT_FRAMES ago looks like the plain move it was held on from, still winding up (a
    charge: its frame held at the plain move's last startup frame, its age from the
    press kept by `move_age`): whether the buttons were still held on the hold frame is
    as fresh as that frame, and nothing the CPU reads is fresher than FELT_FRAMES (a
    corrected online input must not change its choices). Older, it is the variant,
    counted from the press by `move_age`. Anything else: as it is."""
    move = fighter.moves.get(action.name)
    if move is None or move.hold is None or action.frame >= FELT_FRAMES:
        return action
    plain = fighter.moves[move.hold.of]
    age = move_age(action)
    frame = min(age, plain.attack.startup_frames)
    return Action(
        name=plain.name,
        kind=plain.kind,
        frame=frame,
        duration=plain.duration,
        connected=action.connected,
        held_frames=age - frame,
    )


def _seen_place(
    action: Action,
    fighter: FighterDef,
    t: Transform,
    motion: Motion,
    reaction: int,
    jump_reaction: int,
) -> tuple[float, float, bool]:
    """Where the CPU sees a fighter (x, z) and whether in the air: where it is, except
    that a move it has not seen yet has not moved it (its lunge, walk or jump taken back:
    the fighter as it stood when the move began). So the CPU answers nothing less than
    `reaction_frames` old (a jump, `jump_reaction` old), and a rollback that corrects
    fewer ticks of a remote player's input than that leaves its choices as they were."""
    in_air = not motion.grounded and action.kind in (JUMP, ATTACK)
    if move_age(action) >= (jump_reaction if action.kind is JUMP else reaction):
        return t.x, t.z, in_air
    moved = 0.0
    move = fighter.moves.get(action.name)
    if move is None:
        return t.x, t.z, in_air  # a built-in state: nothing it chose
    if in_air and action.kind is ATTACK:
        # An attack thrown in a jump: the jump is seen if it began long enough ago
        # (its age read from the arc), the attack not yet.
        jump = _jump_of(fighter)
        if jump is None:
            return t.x, t.z, in_air
        airtime = max(0, round((jump.rise_per_tick - motion.vy) / fighter.gravity_per_tick2))
        if airtime + jump.startup_frames >= jump_reaction:
            return t.x, t.z, True
        return t.x - motion.vx * airtime, t.z - motion.vz * airtime, False
    if action.kind is ATTACK and motion.grounded:
        moved = move.attack.lunge_per_tick * min(action.frame, move.attack.last_active)
        if move.hold is not None:
            # A held variant: its plain move's lunge before the turn too.
            plain = fighter.moves[move.hold.of].attack
            moved += plain.lunge_per_tick * min(action.held_frames, plain.last_active)
    elif action.kind is WALK:
        moved = move.walk.speed_per_tick * action.frame
    elif action.kind is JUMP:
        takeoff = move.jump.startup_frames
        # Back to the take-off spot (the travel is along the velocity, not the facing).
        airtime = max(0, action.frame - takeoff)
        return t.x - motion.vx * airtime, t.z - motion.vz * airtime, False
    return t.x - t.facing_x * moved, t.z - t.facing_z * moved, in_air


def _jump_age(action: Action, fighter: FighterDef, motion: Motion) -> int:
    """Ticks since a fighter in the air pressed jump: its action's age while still in the
    jump, else read from its arc (take-off speed less what gravity has taken since)."""
    if action.kind is JUMP:
        return action.frame
    jump = _jump_of(fighter)
    if jump is None:
        return action.frame
    airtime = max(0, round((jump.rise_per_tick - motion.vy) / fighter.gravity_per_tick2))
    return airtime + jump.startup_frames


def _jump_in_reach(fighter: FighterDef, ground_reach: float) -> float:
    """How far away a jump-in can still strike: its travel over the whole flight, then a
    ground blow's reach (a fair stand-in for an air attack's)."""
    jump = _jump_of(fighter)
    if jump is None:
        return ground_reach
    flight = 2.0 * jump.rise_per_tick / fighter.gravity_per_tick2
    return ground_reach + jump.travel_per_tick * flight


def _jump_of(fighter: FighterDef) -> JumpData | None:
    return next((m.jump for m in fighter.moves.values() if m.kind is JUMP), None)


def _fastest_air_startup(fighter: FighterDef) -> int:
    air = [m.attack.startup_frames for m in fighter.attacks if m.command and m.command.air]
    return min(air, default=MAX_AIR_TICKS)


def _anti_air(
    fighter: FighterDef,
    me: Transform,
    opponent: FighterDef,
    them: Transform,
    motion: Motion,
    within: int,
) -> Move | None:
    """The quickest ground attack that, pressed now, meets the airborne fighter on its
    arc during its live frames, at most `within` ticks from now: their flight predicted
    tick by tick (gravity, and the push that keeps two fighters' bodies apart), along
    the line between the two."""
    volumes = opponent.hurt["air"]
    apart = fighter.push_radius_m + opponent.push_radius_m
    gap = floor_distance(me.x, me.z, them.x, them.z)
    # Their speed towards me, along my facing.
    closing = -(motion.vx * me.facing_x + motion.vz * me.facing_z)
    moves = sorted(_ground_attacks(fighter), key=lambda m: (m.attack.startup_frames, m.name))
    for move in moves:
        attack = move.attack
        for box in attack.hitboxes:
            for frame in range(box.first_frame, min(box.last_frame, within) + 1):
                y, vy = them.y, motion.vy
                for _ in range(frame):
                    vy -= opponent.gravity_per_tick2
                    y += vy
                if y <= 0.0:
                    break  # landed by then: the landing punish's business
                lunge = attack.lunge_per_tick * frame
                ahead = max(apart, gap - closing * frame - lunge)
                target = Transform(ahead, y, 0.0, -1.0, 0.0)
                center = to_world(_ORIGIN, box.centers[frame - box.first_frame])
                if any(sphere_hits_volume(center, box.radius, target, v) for v in volumes):
                    return move
    return None


def _landing_window(
    state: GameState, them: int, opponent: FighterDef, action: Action, seen: bool
) -> tuple[int, int, float, float] | None:
    """For a fighter coming down from a jump with no attack left to throw (or landing
    now): (ticks until it lands, ticks it stays stuck after, and where it lands), else
    None."""
    landing_frames = max(
        (m.jump.landing_frames for m in opponent.moves.values() if m.kind is JUMP), default=0
    )
    if action.kind is LAND:
        return 0, max(0, action.duration - action.frame), *_floor_xz(state, them)
    motion = state.world.component(them, Motion)
    if motion.grounded:
        return None
    spent = action.kind is AIRBORNE or (
        action.kind is ATTACK
        and seen
        and action.frame > opponent.moves[action.name].attack.last_active
    )
    if not spent:
        return None
    t = state.world.component(them, Transform)
    y, vy = t.y, motion.vy
    for ticks in range(1, MAX_AIR_TICKS):
        vy -= opponent.gravity_per_tick2
        y += vy
        if y <= 0.0:
            return ticks, landing_frames, t.x + motion.vx * ticks, t.z + motion.vz * ticks
    return None


def stopped_distance(t: Transform, motion: Motion, x: float, z: float) -> float:
    """The floor distance to (x, z) from where a fighter sliding on the ground (pushed
    back) comes to rest: friction keeps GROUND_FRICTION_PER_TICK of the speed each tick,
    so it slides on by speed * f / (1 - f)."""
    if not motion.grounded:
        return floor_distance(t.x, t.z, x, z)
    on = GROUND_FRICTION_PER_TICK / (1.0 - GROUND_FRICTION_PER_TICK)
    return floor_distance(t.x + motion.vx * on, t.z + motion.vz * on, x, z)


def _floor_xz(state: GameState, entity: int) -> tuple[float, float]:
    t = state.world.component(entity, Transform)
    return t.x, t.z


def _landing_punish(
    fighter: FighterDef,
    reach: Mapping[tuple[str, str], FrameReach],
    distance: float,
    lands_in: int,
    open_for: int,
    held: int,
) -> Move | None:
    """The most damaging move pressed now that strikes where the lander comes down on a
    frame after the landing, while the lander is still stuck."""
    best: Move | None = None
    for move in _ground_attacks(fighter):
        release = _release_ticks(move, held)
        if not any(
            lands_in < release + frame <= lands_in + open_for and distance <= metres - POKE_MARGIN_M
            for frame, metres in reach[(move.name, "stand")]
        ):
            continue
        if best is None or move.attack.damage > best.attack.damage:
            best = move
    return best


def _landing_throw(
    fighter: FighterDef,
    distance: float,
    lands_in: int,
    open_for: int,
    edge_behind: bool,
    held: int,
) -> Move | None:
    """A throw pressed now that grabs the lander on the ground by the first tick it can
    act again (a lander who waits is still there; one who acts at once escapes it), when
    it lands within the throw's range: over the shoulder with the edge behind (the lander
    lands past it), else in front."""
    best: Move | None = None
    for move in sorted(fighter.moves.values(), key=lambda m: m.name):
        if move.kind is not THROW or move.command is None:
            continue
        throw = move.throw
        first = _release_ticks(move, held) + throw.startup_frames + 1
        last = first + throw.active_frames - 1
        if not (last > lands_in and first <= lands_in + open_for + 1):
            continue
        if distance > throw.range_m - THROW_MARGIN_M:
            continue
        behind = throw.land_offset_m[1] < 0.0
        if best is None or behind == edge_behind:
            best = move
    return best


def _turn_throw(fighter: FighterDef, distance: float, free_in: int, held: int) -> Move | None:
    """A throw over the shoulder (its victim lands behind the thrower) pressed now that
    grabs the opponent on the first ticks it is free again, `free_in` ticks from now,
    when it stands within the throw's range."""
    for move in sorted(fighter.moves.values(), key=lambda m: m.name):
        if move.kind is not THROW or move.command is None or move.throw.land_offset_m[1] >= 0:
            continue
        throw = move.throw
        first = _release_ticks(move, held) + throw.startup_frames + 1
        last = first + throw.active_frames - 1
        if first > free_in and last <= free_in + 2 and distance <= throw.range_m - THROW_MARGIN_M:
            return move
    return None


def block_disadvantage(attack: AttackData) -> int:
    """Ticks the attacker is still recovering once the defender's blockstun ends, when
    the first active frame is blocked (hitstop freezes both alike)."""
    return attack.active_frames - 1 + attack.recovery_frames - attack.blockstun_frames


def fastest_startup(fighter: FighterDef) -> int:
    return min((m.attack.startup_frames for m in _ground_attacks(fighter)), default=99)


def unsafe_on_block(attack: AttackData, opponent: FighterDef) -> bool:
    """Whether the opponent's fastest attack lands in the time the attacker is still
    recovering after blockstun: a move to punish, and one to poke with only carefully."""
    return block_disadvantage(attack) > fastest_startup(opponent)


def _mixups(moves: list[Move], *, crouching: bool) -> list[Move]:
    """What each guard does not stop: mids against a crouching guard (the overhead among
    them), lows against a standing one."""
    if crouching:
        return [m for m in moves if m.attack.level is Level.MID]
    return [m for m in moves if is_low(m.attack)]


def _pick(moves: list[Move], roll: float, opponent: FighterDef, caution: float) -> Move:
    """A move at random; the slow, risky knockdown blow comes out less often, and slow
    moves and moves unsafe on block less often the more cautious the level."""
    quickest = min(m.attack.startup_frames for m in moves)
    weights = [
        (KNOCKDOWN_WEIGHT if m.attack.knockdown else 1.0)
        * (1.0 - caution if unsafe_on_block(m.attack, opponent) else 1.0)
        # Slow pokes get stuffed: the more cautious, the more it keeps to quick ones.
        * (quickest / m.attack.startup_frames) ** (SLOW_POKE_POWER * caution)
        + 1e-6
        for m in moves
    ]
    target = roll * sum(weights)
    for move, weight in zip(moves, weights, strict=True):
        target -= weight
        if target < 0.0:
            return move
    return moves[-1]


def _near_edge_behind(t: Transform, half: float, margin: float = EDGE_MARGIN_M) -> bool:
    # Behind me is -facing: is the edge within `margin` of me?
    bx, bz = t.x - t.facing_x * margin, t.z - t.facing_z * margin
    return abs(bx) > half or abs(bz) > half


def _release_ticks(move: Move, held: int) -> int:
    """Ticks before `_press` can press the move's buttons: one if some are still held."""
    assert move.command is not None
    return 1 if held & move.command.buttons else 0


def _press(move: Move, held_before: int) -> int:
    """The move's command, released for one tick if its buttons are still held; for a
    motion (D, then F+P), its first direction for a tick first, or, where that is still
    held (a crouch), kept held with the press (D+F+P is the motion too): what
    `_apart_from_motion` reads as a motion meant."""
    assert move.command is not None
    command = move.command
    direction = command.direction_bit
    kept = 0
    if command.motion:
        first = DIRECTION_KEYS[command.motion]
        if not held_before & first:
            return first
        kept = first
    if held_before & command.buttons:
        return direction | kept
    return direction | command.buttons | kept
