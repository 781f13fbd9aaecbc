"""Strings and the input buffer: P, P, K combos on hit and can be blocked partway; the
enders mix a mid and a low; a whiff does not go on; a press comes out up to
INPUT_BUFFER_TICKS early, to the tick, and hitstop does not use the buffer up; the latest
press is the one that comes out, with the direction held when it was pressed."""

from __future__ import annotations

from pathlib import Path

import pytest

from game.sim.components import Action
from game.sim.constants import INPUT_BUFFER_TICKS
from game.sim.events import Block, Event, Hit, Swing
from game.sim.fighters import FighterDef
from game.sim.inputs import DOWN, FORWARD, GUARD, KICK, PUNCH
from game.sim.kinds import ActionKind
from game.sim.state import GameState, checksum, load, save
from game.sim.step import step
from game.sim.systems.moves import MOTION_TICKS
from tests import fixtures
from tests.scenario import fight_state

CLOSE_M = 0.62


def action(state: GameState, player: int) -> Action:
    return state.world.component(state.fighters[player], Action)


def run(
    state: GameState, taps: dict[int, int], p2: dict[int, int] | int = 0, ticks: int = 80
) -> tuple[list[Event], list[tuple[str, int, ActionKind]]]:
    """P1 presses each tick's buttons of `taps` for that one tick; P2 holds `p2` (or, a
    dict, from each tick on the buttons given). The events, and each tick's (P1's action,
    its frame, P2's action kind)."""
    events: list[Event] = []
    trail: list[tuple[str, int, ActionKind]] = []
    held2 = p2 if isinstance(p2, int) else 0
    for t in range(ticks):
        if isinstance(p2, dict):
            held2 = p2.get(t, held2)
        events.extend(step(state, (taps.get(t, 0), held2)))
        mine = action(state, 0)
        trail.append((mine.name, mine.frame, action(state, 1).kind))
    return events, trail


def landed(events: list[Event]) -> list[tuple[str, str]]:
    return [(type(e).__name__, e.move) for e in events if isinstance(e, Hit | Block)]


@pytest.mark.parametrize(
    ("ender", "name"), [(KICK, "one_two_kick"), (DOWN | KICK, "one_two_sweep")]
)
def test_a_string_combos_on_hit(roster: dict[str, FighterDef], ender: int, name: str) -> None:
    """P, P, ender pressed early (the buffer waits for each window): every link strikes
    before the hitstun of the one before ends, so the struck fighter never gets to act."""
    state = fight_state(roster, distance=CLOSE_M)
    events, trail = run(state, {0: PUNCH, 3: PUNCH, 14: ender})
    assert landed(events) == [("Hit", "jab_punch"), ("Hit", "one_two"), ("Hit", name)]
    # From the first hit to the last, the struck fighter is reeling on every tick.
    first = next(i for i, (_, _, kind) in enumerate(trail) if kind is ActionKind.HITSTUN)
    last = next(i for i, (mine, frame, _) in enumerate(trail) if mine == name and frame > 1)
    last += roster["kiko"].moves[name].attack.startup_frames
    assert all(kind is ActionKind.HITSTUN for _, _, kind in trail[first:last])
    # Each link came out on its window's first frame: the tick after the frame before it.
    starts = [
        trail[i - 1][:2]
        for i in range(1, len(trail))
        if trail[i][1] == 1 and trail[i][0] in ("one_two", name)
    ]
    assert starts == [("jab_punch", 6), ("one_two", 7)]
    # Each blow of the string begins with its own swing (its whoosh), on its frame 1.
    first_tick = state.tick - len(trail)
    swings = [(e.move, trail[e.tick - first_tick][:2]) for e in events if isinstance(e, Swing)]
    assert swings == [(m, (m, 1)) for m in ("jab_punch", "one_two", name)]


@pytest.mark.parametrize(
    ("ender", "guard", "result"),
    [
        (KICK, GUARD, "Block"),
        (KICK, DOWN | GUARD, "Hit"),  # a mid: a crouching guard does not stop it
        (DOWN | KICK, GUARD, "Hit"),  # a low: a standing guard does not
        (DOWN | KICK, DOWN | GUARD, "Block"),
    ],
)
def test_a_string_is_blocked_partway_and_its_enders_mix_levels(
    roster: dict[str, FighterDef], ender: int, guard: int, result: str
) -> None:
    """Against a standing guard the first two punches are blocked, and the second meets
    the guard before it can drop; the guard chosen after that decides the ender."""
    state = fight_state(roster, distance=CLOSE_M)
    events, trail = run(state, {0: PUNCH, 3: PUNCH, 14: ender}, {0: GUARD, 16: guard})
    ender_name = "one_two_kick" if ender == KICK else "one_two_sweep"
    assert landed(events) == [("Block", "jab_punch"), ("Block", "one_two"), (result, ender_name)]
    first = next(i for i, (_, _, kind) in enumerate(trail) if kind is ActionKind.BLOCKSTUN)
    second = next(i for i, (name, frame, _) in enumerate(trail) if name == "one_two" and frame > 6)
    assert all(kind is ActionKind.BLOCKSTUN for _, _, kind in trail[first:second])


def test_a_whiffed_move_does_not_go_on(roster: dict[str, FighterDef]) -> None:
    """Out of reach the jab touches nothing: P again inside the window is a second jab
    once the first has recovered, not the string's next punch."""
    state = fight_state(roster, distance=2.0)
    _, trail = run(state, {0: PUNCH, 7: PUNCH}, ticks=30)
    names = [name for name, _, _ in trail]
    assert "one_two" not in names
    jab = roster["kiko"].moves["jab_punch"].duration
    assert trail[jab][:2] == ("jab_punch", 1)  # the second jab, on the first free tick


def test_a_press_after_the_window_is_not_a_string(roster: dict[str, FighterDef]) -> None:
    """The jab's window is frames 7-12: P on frame 13 waits for the jab to end and is a
    new jab (too late to combo)."""
    state = fight_state(roster, distance=CLOSE_M)
    frames = {}
    for t in range(40):
        mine = action(state, 0)
        if mine.name == "jab_punch" and mine.frame == 12 and t not in frames.values():
            frames[13] = t + 1  # the tick after frame 12: its frame 13
            break
        step(state, (PUNCH if t == 0 else 0, 0))
    tick = frames[13]
    events, trail = run(state, {0: PUNCH}, ticks=20)
    assert "one_two" not in {name for name, _, _ in trail}
    assert tick > 0 and landed(events) == [("Hit", "jab_punch")]


@pytest.mark.parametrize("early", range(1, INPUT_BUFFER_TICKS + 2))
def test_a_press_comes_out_up_to_the_buffer_early_to_the_tick(
    roster: dict[str, FighterDef], early: int
) -> None:
    """A front kick whiffs; P pressed `early` ticks before its first free tick is a jab
    on exactly that tick while `early` <= INPUT_BUFFER_TICKS, and nothing at all after."""
    state = fight_state(roster, distance=2.5)
    kick = roster["kiko"].moves["front_kick"].duration
    free = kick  # pressed on tick 0 (frame 1): frame `kick` on tick kick - 1
    _, trail = run(state, {0: KICK, free - early: PUNCH}, ticks=free + 12)
    names = [name for name, _, _ in trail]
    if early <= INPUT_BUFFER_TICKS:
        assert trail[free][:2] == ("jab_punch", 1)
        assert names[:free] == ["front_kick"] * free
    else:
        assert "jab_punch" not in names


def test_hitstop_does_not_use_the_buffer_up(roster: dict[str, FighterDef]) -> None:
    """P pressed on the jab's frame 3 waits through the hit's hitstop for the window:
    more ticks than the buffer holds go by, but frozen ones do not count."""
    jab = roster["kiko"].moves["jab_punch"].attack
    # Pressed on frame 3, the window opens on frame 7: 4 ticks and the hitstop later.
    assert 4 + jab.hitstop_frames > INPUT_BUFFER_TICKS
    state = fight_state(roster, distance=CLOSE_M)
    events, _ = run(state, {0: PUNCH, 2: PUNCH}, ticks=40)
    assert landed(events)[:2] == [("Hit", "jab_punch"), ("Hit", "one_two")]


def test_the_latest_press_is_the_one_that_comes_out(roster: dict[str, FighterDef]) -> None:
    """P, then K four ticks later, during a recovery: the kick comes out (not P+K);
    P and K up to three ticks apart are still pressed together, the P+K move."""
    kick = roster["kiko"].moves["front_kick"].duration
    state = fight_state(roster, distance=2.5)
    _, trail = run(state, {0: KICK, kick - 7: PUNCH, kick - 3: KICK}, ticks=kick + 2)
    assert trail[kick][:2] == ("front_kick", 1)
    state = fight_state(roster, distance=2.5)
    _, trail = run(state, {0: KICK, kick - 6: PUNCH, kick - 3: KICK}, ticks=kick + 2)
    assert trail[kick][:2] == ("double_palm_punch", 1)


def test_a_buffered_press_keeps_the_direction_held_with_it(
    roster: dict[str, FighterDef],
) -> None:
    """D+K pressed for one tick during a recovery, the stick back at neutral by the time
    the fighter is free: the low kick comes out, not the front kick."""
    kick = roster["kiko"].moves["front_kick"].duration
    state = fight_state(roster, distance=2.5)
    _, trail = run(state, {0: KICK, kick - 4: DOWN | KICK}, ticks=kick + 2)
    assert trail[kick][:2] == ("low_kick", 1)


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ('follows = "jab_punch"', 'follows = "no_such_move"', "moves.one_two.follows"),
        ('follows = "jab_punch"', 'follows = "jump"', "moves.one_two.follows"),
        ('follows = "jab_punch"', 'follows = "jump_kick"', "moves.one_two.follows"),
        ("window = [7, 12]", "window = [2, 12]", "moves.one_two.window"),
        ("window = [7, 12]", "window = [7, 99]", "moves.one_two.window"),
        ("window = [7, 12]", "window = [12, 7]", "moves.one_two.window"),
        ("window = [7, 12]", "window = 7", "moves.one_two.window"),
        ('command = "D,F+P"', 'command = "D,D+P"', "moves.rising_uppercut.command"),
        ('command = "D,F+P"', 'command = "D,F"', "moves.rising_uppercut.command"),
        ('command = "D,F+P"', 'command = "D,F,B+P"', "moves.rising_uppercut.command"),
        ('command = "U,U"', 'command = "F,F"', "moves.sidestep_in.command"),
        ('command = "U,U"', 'command = "U"', "moves.sidestep_in.command"),
        (
            'kind = "crouch"\ncommand = "D"',
            'kind = "crouch"\ncommand = "B,B"',
            "moves.crouch.command",
        ),
        (
            "evade_frames = [3, 12]     #",
            "evade_frames = [3, 30]     #",
            "moves.sidestep_in.evade_frames",
        ),
        (
            'follows = "jab_punch"\nwindow = [7, 12]',
            'follows = "one_two_kick"\nwindow = [12, 14]',
            "moves.one_two.follows: the string one_two <- one_two_kick <- one_two never ends",
        ),
    ],
)
def test_bad_string_data_names_file_and_field(
    tmp_path: Path, old: str, new: str, field: str
) -> None:
    moveset, message = fixtures.moveset_error(tmp_path, old, new)
    assert message.startswith(f"{moveset}: {field}")


def test_only_an_attack_can_follow(tmp_path: Path) -> None:
    old = 'kind = "crouch"\ncommand = "D"'
    moveset, message = fixtures.moveset_error(
        tmp_path, old, old + '\nfollows = "jab_punch"\nwindow = [7, 12]'
    )
    assert message.startswith(f"{moveset}: moves.crouch.follows: only an attack")


def test_a_string_resimulated_from_a_snapshot_gives_the_same_states(
    roster: dict[str, FighterDef],
) -> None:
    """The buffer and a string in progress are state: saved mid-string, the rest plays
    out the same."""
    taps = {0: PUNCH, 3: PUNCH, 14: KICK}
    state = fight_state(roster, distance=CLOSE_M)
    for t in range(5):
        step(state, (taps.get(t, 0), 0))
    saved = save(state)
    straight = []
    for t in range(5, 60):
        step(state, (taps.get(t, 0), 0))
        straight.append(checksum(state))
    again = fight_state(roster, distance=CLOSE_M)
    load(again, saved)
    replayed = []
    for t in range(5, 60):
        step(again, (taps.get(t, 0), 0))
        replayed.append(checksum(again))
    assert replayed == straight


@pytest.mark.parametrize(
    ("taps", "name"),
    [
        ({0: DOWN, 1: FORWARD | PUNCH}, "rising_uppercut"),  # the motion
        ({0: DOWN, 1: DOWN | FORWARD, 2: FORWARD | PUNCH}, "rising_uppercut"),  # rolled
        ({0: DOWN, MOTION_TICKS + 1: FORWARD | PUNCH}, "straight_punch"),  # too slow
        ({0: FORWARD | PUNCH}, "straight_punch"),  # no down first
        ({0: DOWN, 1: PUNCH}, "jab_punch"),  # no forward with the punch
    ],
)
def test_a_motion_is_down_then_forward_and_punch_in_time(
    roster: dict[str, FighterDef], taps: dict[int, int], name: str
) -> None:
    """D, then F+P within MOTION_TICKS: the rising uppercut; too slow, or a step
    missing, the plain command's move."""
    state = fight_state(roster, distance=2.0)
    press = max(taps)
    for t in range(press + 1):
        step(state, (taps.get(t, 0), 0))
    assert action(state, 0).name == name
