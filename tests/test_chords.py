"""Chords: P+K, P+G, K+G and B+P+G pressed up to CHORD_TICKS (3) ticks apart, in either
order, are the chord's move; four ticks apart they are the single moves. When the first
button's move has come out, it turns into the chord's on the tick the second button
arrives. The rule is state: a rollback between the two presses gives the same move, and
the sync test passes with chords pressed at every spacing."""

from __future__ import annotations

from pathlib import Path

import pytest

from game.controllers import PatternController
from game.net.synctest import sync_test
from game.sim import events as ev
from game.sim.components import Action
from game.sim.events import Event
from game.sim.fighters import FighterDef, load_fighter
from game.sim.inputs import BACK, GUARD, KICK, PUNCH
from game.sim.state import GameState, checksum, load, save
from game.sim.step import step
from game.sim.systems.input import CHORD_TICKS
from tests.fixtures import FIGHTERS_DIR, MOVESETS_DIR, POSES_DIR
from tests.scenario import fight_state, of_type

FAR_M = 2.0  # nothing connects: the moves are seen whole
CLOSE_M = 0.6  # a throw grabs


def name(state: GameState) -> str:
    return state.world.component(state.fighters[0], Action).name


def press_apart(
    state: GameState, first: int, second: int, apart: int, held: int = 0, after: int = 40
) -> tuple[list[str], list[Event]]:
    """P1 presses `first`, then `second` `apart` ticks later (both held from their press
    for 2 ticks after the second), with `held` (a direction) held throughout; each
    tick's move name and every event."""
    names: list[str] = []
    events: list[Event] = []
    timeline = [first] * apart + [first | second] * 3 + [0] * after
    for buttons in timeline:
        events.extend(step(state, (buttons | held, 0)))
        names.append(name(state))
    return names, events


def kg_roster(tmp_path: Path) -> dict[str, FighterDef]:
    """The fixture Kiko with one more move on K+G (no shipped fighter has one)."""
    text = (FIGHTERS_DIR / "kiko.toml").read_text(encoding="utf-8")
    text += """
[moves.guard_knee]
kind = "attack"
command = "K+G"
pose = "front_kick"
limb = "kick"
level = "mid"
startup_frames = 10
active_frames = 3
recovery_frames = 14
damage = 10
hitstun_frames = 14
blockstun_frames = 10
hitstop_frames = 8
blow = [0.0, 0.3, 1.0]
shock_peak_pct = 20
pushback_m = 0.3
hitboxes = [{ joint = "foot_r", offset = [0.0, 0.0, 0.0], radius_m = 0.12 }]
"""
    path = tmp_path / "kiko.toml"
    path.write_text(text, encoding="utf-8")
    kiko = load_fighter(path, moveset_dir=MOVESETS_DIR, poses_dir=POSES_DIR)
    tetsu = load_fighter(FIGHTERS_DIR / "tetsu.toml", moveset_dir=MOVESETS_DIR, poses_dir=POSES_DIR)
    return {"kiko": kiko, "tetsu": tetsu}


ORDERS = [(PUNCH, KICK), (KICK, PUNCH)]


@pytest.mark.parametrize(("first", "second"), ORDERS)
@pytest.mark.parametrize("apart", range(CHORD_TICKS + 1))
def test_punch_and_kick_up_to_three_ticks_apart_are_p_plus_k(
    roster: dict[str, FighterDef], first: int, second: int, apart: int
) -> None:
    state = fight_state(roster, distance=FAR_M)
    names, _ = press_apart(state, first, second, apart)
    assert names[apart] == "double_palm_punch"
    assert {"jab_punch", "front_kick"}.isdisjoint(names[apart:])


@pytest.mark.parametrize(
    ("first", "second", "singles"),
    [(PUNCH, KICK, ["jab_punch", "front_kick"]), (KICK, PUNCH, ["front_kick", "jab_punch"])],
)
def test_punch_and_kick_four_ticks_apart_are_two_moves(
    roster: dict[str, FighterDef], first: int, second: int, singles: list[str]
) -> None:
    state = fight_state(roster, distance=FAR_M)
    names, _ = press_apart(state, first, second, CHORD_TICKS + 1)
    assert "double_palm_punch" not in names
    assert names[: CHORD_TICKS + 3] == [singles[0]] * (CHORD_TICKS + 3)


@pytest.mark.parametrize(("first", "second"), [(PUNCH, GUARD), (GUARD, PUNCH)])
@pytest.mark.parametrize("apart", range(CHORD_TICKS + 2))
def test_punch_and_guard_up_to_three_ticks_apart_throw(
    roster: dict[str, FighterDef], first: int, second: int, apart: int
) -> None:
    state = fight_state(roster, distance=CLOSE_M)
    names, events = press_apart(state, first, second, apart)
    if apart <= CHORD_TICKS:
        assert names[apart] == "throw"
        assert [t.move for t in of_type(events, ev.Throw)] == ["throw"]
        assert not of_type(events, ev.Hit)
    else:
        assert "throw" not in names and not of_type(events, ev.Throw)
        assert [h.move for h in of_type(events, ev.Hit)] == ["jab_punch"]


@pytest.mark.parametrize(("first", "second"), [(PUNCH, GUARD), (GUARD, PUNCH)])
@pytest.mark.parametrize("apart", range(CHORD_TICKS + 2))
def test_back_punch_and_guard_up_to_three_ticks_apart_is_the_back_throw(
    roster: dict[str, FighterDef], first: int, second: int, apart: int
) -> None:
    state = fight_state(roster, distance=FAR_M)
    names, _ = press_apart(state, first, second, apart, held=BACK)
    if apart <= CHORD_TICKS:
        assert names[apart] == "back_throw"
        assert "hook_punch" not in names[apart:]
    else:
        assert "back_throw" not in names and "hook_punch" in names


@pytest.mark.parametrize(("first", "second"), [(KICK, GUARD), (GUARD, KICK)])
@pytest.mark.parametrize("apart", range(CHORD_TICKS + 2))
def test_kick_and_guard_up_to_three_ticks_apart_are_k_plus_g(
    tmp_path: Path, first: int, second: int, apart: int
) -> None:
    roster = kg_roster(tmp_path)
    state = fight_state(roster, distance=FAR_M)
    names, _ = press_apart(state, first, second, apart)
    if apart <= CHORD_TICKS:
        assert names[apart] == "guard_knee"
        assert "front_kick" not in names[apart:]
    else:
        assert "guard_knee" not in names and "front_kick" in names


def test_a_fighter_without_a_k_plus_g_move_kicks(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, distance=FAR_M)
    names, _ = press_apart(state, GUARD, KICK, 2)
    assert names[2] == "front_kick"


def test_three_buttons_without_a_move_are_the_two_that_have_one(
    roster: dict[str, FighterDef],
) -> None:
    """P, then K and G together two ticks later: no P+K+G move, so P+K; P+G first, then K:
    the throw stays (P+K is not made of it)."""
    state = fight_state(roster, distance=FAR_M)
    names, _ = press_apart(state, PUNCH, KICK | GUARD, 2)
    assert names[2] == "double_palm_punch"
    state = fight_state(roster, distance=FAR_M)
    names, _ = press_apart(state, PUNCH | GUARD, KICK, 2)
    assert names[:5] == ["throw"] * 5


def test_a_chord_does_not_take_over_a_move_that_has_struck(
    roster: dict[str, FighterDef],
) -> None:
    """Bonbon's jab strikes on frame 4: K pressed on that tick still turns it into P+K
    (the move is chosen before the blow), never once it has struck."""
    bonbon = roster["bonbon"].moves["jab_punch"].attack
    assert bonbon.first_active == CHORD_TICKS + 1
    state = fight_state(roster, ("bonbon", "tetsu"), distance=0.62)
    names, events = press_apart(state, PUNCH, KICK, CHORD_TICKS)
    assert names[CHORD_TICKS] == "double_palm_punch"
    assert "jab_punch" not in [h.move for h in of_type(events, ev.Hit)]


def test_a_chord_mashed_into_a_string_keeps_the_string(roster: dict[str, FighterDef]) -> None:
    """P, P, then K two ticks after the second P (a fast P, P, K): the second punch does not
    turn into P+K, the kick comes out as the string's ender."""
    state = fight_state(roster, distance=0.62)
    window = roster["kiko"].moves["one_two"].follows
    assert window is not None
    taps = {0: PUNCH}
    trail = []
    for t in range(60):
        step(state, (taps.get(t, 0), 0))
        trail.append(name(state))
        jab = state.world.component(state.fighters[0], Action)
        if jab.name == "jab_punch" and jab.connected and jab.frame == window.first:
            taps[t + 1], taps[t + 3] = PUNCH, KICK  # not buffered: out at once
    second = trail.index("one_two")
    assert taps.get(second) == PUNCH and taps.get(second + 2) == KICK
    assert "double_palm_punch" not in trail
    assert trail[second + 2] == "one_two"
    assert "one_two_kick" in trail


def test_a_rollback_between_the_two_presses_gives_the_same_chord(
    roster: dict[str, FighterDef],
) -> None:
    state = fight_state(roster, distance=FAR_M)
    step(state, (PUNCH, 0))
    step(state, (PUNCH, 0))
    snapshot = save(state)
    step(state, (PUNCH | KICK, 0))
    first = (name(state), checksum(state))
    load(state, snapshot)
    step(state, (PUNCH | KICK, 0))
    assert (name(state), checksum(state)) == first == ("double_palm_punch", first[1])


@pytest.mark.parametrize("distance", [1, 8])
def test_chords_at_every_spacing_pass_the_sync_test(
    roster: dict[str, FighterDef], distance: int
) -> None:
    # P+K, P+G and B+P+G, each 0 to 4 ticks apart in both orders, looped against a CPU.
    steps = []
    for a, b in (("P", "K"), ("K", "P"), ("P", "G"), ("G", "P"), ("BP", "BG"), ("BG", "BP")):
        for apart in range(CHORD_TICKS + 2):
            steps.append(f"{a}*{apart}," if apart else "")
            steps.append(f"{''.join(sorted(set(a + b)))}*2,.*30,")
    pattern = "".join(steps).rstrip(",")
    result = sync_test(
        roster,
        ("kiko", "tetsu"),
        [PatternController.looping(pattern), PatternController.looping("F*20,.*20")],
        ticks=900,
        distance=distance,
        seed=5,
    )
    assert result.mismatch_tick is None and result.effects_replayed == 0
