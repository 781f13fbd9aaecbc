"""Throws: P+G at close range beats both guards, whiffs on an attack, a jump or a fighter
who is down, can be broken with P+G in time, and ends in a slam (or a ring-out)."""

from __future__ import annotations

from pathlib import Path

import pytest

from game.sim import events as ev
from game.sim.components import Action, Health, Transform
from game.sim.fighters import FighterDef
from game.sim.inputs import BACK, DOWN, FORWARD, GUARD, KICK, PUNCH, UP
from game.sim.kinds import ActionKind
from game.sim.state import GameState, checksum, load, new_game, save
from game.sim.step import step
from tests import fixtures
from tests.scenario import fight_state, hold, of_type, place

THROW = PUNCH | GUARD


def kind(state: GameState, player: int) -> ActionKind:
    return state.world.component(state.fighters[player], Action).kind


def hp(state: GameState, player: int) -> int:
    return state.world.component(state.fighters[player], Health).hp


@pytest.mark.parametrize("guard", [GUARD, GUARD | DOWN, 0, DOWN])
def test_a_throw_beats_both_guards_and_slams_with_a_ground_shock(
    roster: dict[str, FighterDef], guard: int
) -> None:
    state = fight_state(roster, distance=0.6)
    hold(state, 0, guard, 3)
    events = hold(state, THROW, guard, 1) + hold(state, 0, guard, 80)
    throws = of_type(events, ev.Throw)
    assert [(t.attacker, t.defender, t.move) for t in throws] == [(0, 1, "throw")]
    assert not of_type(events, ev.Block) and not of_type(events, ev.Hit)
    data = roster["kiko"].moves["throw"].throw
    (down,) = of_type(events, ev.Knockdown)
    assert down.player == 1 and down.tick == throws[0].tick + data.hold_frames
    shocks = [e for e in of_type(events, ev.ShockEvent) if e.player == 1]
    assert [s.cause for s in shocks] == ["ground"]
    assert hp(state, 1) == roster["tetsu"].health - data.damage
    # Counted as an attack for the time-over rule.
    assert state.match.attacks_started == (1, 0)


def test_the_victim_lands_where_the_move_data_says(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, distance=0.6)
    t1 = state.world.component(state.fighters[0], Transform)
    events = hold(state, THROW, 0, 1)
    data = roster["kiko"].moves["throw"].throw
    for _ in range(data.hold_frames + 5):
        events += hold(state, 0, 0, 1)
        if of_type(events, ev.Knockdown):
            break
    t2 = state.world.component(state.fighters[1], Transform)
    left, forward = data.land_offset_m
    assert t2.x == pytest.approx(t1.x + forward * t1.facing_x, abs=1e-9)
    assert t2.z == pytest.approx(t1.z - left * t1.facing_x, abs=1e-9)
    assert t2.y == 0.0 and kind(state, 1) is ActionKind.DOWN


@pytest.mark.parametrize(("first", "second", "apart"), [(PUNCH, GUARD, 1), (GUARD, PUNCH, 1)])
def test_punch_and_guard_a_tick_apart_count_as_pressed_together(
    roster: dict[str, FighterDef], first: int, second: int, apart: int
) -> None:
    state = fight_state(roster, distance=0.6)
    events = hold(state, first, 0, apart) + hold(state, first | second, 0, 1)
    events += hold(state, 0, 0, 20)
    assert of_type(events, ev.Throw)


def test_punch_then_guard_four_ticks_apart_is_a_jab(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, distance=0.6)
    events = hold(state, PUNCH, 0, 4) + hold(state, THROW, 0, 1) + hold(state, 0, 0, 20)
    assert not of_type(events, ev.Throw)
    assert [h.move for h in of_type(events, ev.Hit)] == ["jab_punch"]


def test_holding_guard_then_punching_is_a_jab_not_a_throw(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, distance=2.0)
    hold(state, GUARD, 0, 10)
    hold(state, THROW, 0, 1)
    assert state.world.component(state.fighters[0], Action).name == "jab_punch"


def test_a_throw_out_of_reach_whiffs_and_recovers_slowly(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, distance=1.2)
    data = roster["kiko"].moves["throw"].throw
    events = hold(state, THROW, 0, 1)
    frames = 1
    while kind(state, 0) is ActionKind.THROW:
        events += hold(state, 0, 0, 1)
        frames += 1
    assert not of_type(events, ev.Throw)
    assert frames == data.duration + 1  # the whole whiff, recovery included: punishable
    assert data.whiff_recovery_frames >= 15


@pytest.mark.parametrize("victim", ["attacking", "jumping", "down"])
def test_a_throw_whiffs_on_a_fighter_attacking_in_the_air_or_down(
    roster: dict[str, FighterDef], victim: str
) -> None:
    state = fight_state(roster, distance=0.6)
    if victim == "attacking":
        hold(state, 0, KICK, 1)  # the front kick's long startup
    elif victim == "jumping":
        hold(state, 0, UP, 8)  # in the air by now
    else:
        hold(state, PUNCH | KICK, 0, 1)
        while kind(state, 1) is not ActionKind.DOWN:
            hold(state, 0, 0, 1)
        place(state, -0.3, 0.3)
        hold(state, 0, 0, 1)
    assert kind(state, 1) in (ActionKind.ATTACK, ActionKind.JUMP, ActionKind.DOWN)
    events = hold(state, THROW, 0, 1) + hold(state, 0, 0, 8)
    assert not of_type(events, ev.Throw)


def test_pressing_punch_and_guard_in_time_breaks_the_throw(roster: dict[str, FighterDef]) -> None:
    data = roster["kiko"].moves["throw"].throw
    for late in (0, data.escape_frames - 1):
        state = fight_state(roster, distance=0.6)
        events = hold(state, THROW, 0, 1)
        while not of_type(events, ev.Throw):
            events += hold(state, 0, 0, 1)
        assert kind(state, 1) is ActionKind.THROWN
        # The grab was on the last tick: pressed `late` ticks on, the press is on hold
        # tick late + 1 of the escape window.
        events = hold(state, 0, 0, late) + hold(state, 0, THROW, 1) + hold(state, 0, 0, 60)
        escapes = of_type(events, ev.ThrowEscape)
        assert [(e.attacker, e.defender, e.move) for e in escapes] == [(0, 1, "throw")], late
        assert not of_type(events, ev.Knockdown)
        assert hp(state, 1) == roster["tetsu"].health
        assert kind(state, 1) is ActionKind.IDLE and kind(state, 0) is ActionKind.IDLE


def test_pressing_punch_and_guard_too_late_does_not_break_it(
    roster: dict[str, FighterDef],
) -> None:
    data = roster["kiko"].moves["throw"].throw
    state = fight_state(roster, distance=0.6)
    events = hold(state, THROW, 0, 1)
    while not of_type(events, ev.Throw):
        events += hold(state, 0, 0, 1)
    events = hold(state, 0, 0, data.escape_frames) + hold(state, 0, THROW, 1)
    events += hold(state, 0, 0, 60)
    assert not of_type(events, ev.ThrowEscape)
    assert [k.player for k in of_type(events, ev.Knockdown)] == [1]


def test_the_back_throw_lands_behind_in_a_pancake(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, distance=0.6)
    x1 = state.world.component(state.fighters[0], Transform).x
    events = hold(state, BACK | THROW, 0, 1) + hold(state, 0, 0, 80)
    assert [t.move for t in of_type(events, ev.Throw)] == ["back_throw"]
    assert state.world.component(state.fighters[1], Transform).x < x1  # behind the thrower
    shocks = [e for e in of_type(events, ev.ShockEvent) if e.player == 1]
    pancake = roster["kiko"].moves["back_throw"].throw.pancake
    assert pancake is not None and pancake[0] == 2
    assert [(s.cause, s.s0) for s in shocks] == [("ground", (pancake[1], pancake[1], 0.0))]


def test_a_throw_past_the_edge_is_a_ring_out(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, distance=0.6)
    half = state.config.ring_half_size_m
    place(state, -half + 0.3, -half + 0.9)  # the thrower's back to the edge
    events = hold(state, BACK | THROW, 0, 1) + hold(state, 0, 0, 80)
    assert of_type(events, ev.Throw)
    assert [r.player for r in of_type(events, ev.RingOut)] == [1]
    (end,) = of_type(events, ev.RoundEnd)
    assert (end.winner, end.reason) == ("p1", "ring_out")


def test_two_throws_on_the_same_tick_break_each_other(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, ("kiko", "kiko"), distance=0.6)
    events = hold(state, THROW, THROW, 1) + hold(state, 0, 0, 30)
    assert not of_type(events, ev.Throw) and not of_type(events, ev.Knockdown)
    assert sorted(e.defender for e in of_type(events, ev.ThrowEscape)) == [0, 1]


def test_a_throw_resimulated_from_a_snapshot_gives_the_same_states(
    roster: dict[str, FighterDef],
) -> None:
    inputs = [(THROW, 0)] + [(0, 0)] * 12 + [(0, THROW)] + [(0, 0)] * 60
    straight = fight_state(roster, distance=0.6)
    marks = []
    snapshots = []
    for i, tick_input in enumerate(inputs):
        snapshots.append(save(straight))
        hold(straight, *tick_input, 1)
        marks.append(checksum(straight))
        del i
    for start in (3, 11, 20):
        again = fight_state(roster, distance=0.6)
        load(again, snapshots[start])
        for i in range(start, len(inputs)):
            hold(again, *inputs[i], 1)
            assert checksum(again) == marks[i], (start, i)


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ('command = "P+G"', 'command = "P+K+G"', "moves.throw.command"),
        (
            "escape_frames = 10\nhold_frames = 34",
            "escape_frames = 34\nhold_frames = 34",
            "moves.throw.escape_frames",
        ),
        ("land_offset_m = [0.0, 0.95]", "land_offset_m = [0.0]", "moves.throw.land_offset_m"),
        ("range_m = 0.75             #", "range_m = -1             #", "moves.throw.range_m"),
    ],
)
def test_bad_throw_data_names_file_and_field(
    tmp_path: Path, old: str, new: str, field: str
) -> None:
    moveset, message = fixtures.moveset_error(tmp_path, old, new)
    assert message.startswith(f"{moveset}: {field}:")


def test_holding_guard_loses_a_match_to_throws(roster: dict[str, FighterDef]) -> None:
    """Walk in and throw, again and again, at a fighter who only holds guard."""
    state = new_game(roster, ("kiko", "tetsu"), seed=4)
    events: list[ev.Event] = []
    while state.match.phase != "match_over":
        assert state.tick < 20_000
        t1 = state.world.component(state.fighters[0], Transform)
        t2 = state.world.component(state.fighters[1], Transform)
        close = abs(t2.x - t1.x) < 0.7
        p1 = (THROW if state.tick % 2 == 0 else 0) if close else FORWARD
        events += step(state, (p1, GUARD))
    assert state.match.winner == "p1"
    assert of_type(events, ev.Throw) and not of_type(events, ev.Block)


def test_shipped_fighters_throw_forward_and_back_one_with_a_pancake(
    shipped_roster: dict[str, FighterDef],
) -> None:
    for fid, fighter in shipped_roster.items():
        throws = {m.command.text: m.throw for m in fighter.throws if m.command is not None}
        # Every fighter throws forward and back; some have a special throw besides.
        assert {"P+G", "B+P+G"} <= set(throws) <= {"P+G", "B+P+G", "F+P+G"}, fid
        assert throws["B+P+G"].pancake is not None, fid
        for data in throws.values():
            assert 8 <= data.escape_frames <= 12, fid
            assert data.range_m > fighter.push_radius_m * 2, fid
