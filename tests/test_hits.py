"""Hits in 3D: live frames, hurt volumes by stance, the blow's direction in the head's axes."""

from __future__ import annotations

from game.sim import events as ev
from game.sim.components import Action, Shock, Struck, Transform
from game.sim.fighters import FighterDef
from game.sim.inputs import BACK, DOWN, FORWARD, GUARD, KICK, PUNCH, UP
from game.sim.kinds import ActionKind
from game.sim.shock import FIG6_SIGNS, dominant_axis
from tests.scenario import fight_state, hold, of_type, place, press


def sign_row(v0: tuple[float, float, float]) -> tuple[float, float, float]:
    return (
        1.0 if v0[0] > 0 else -1.0,
        1.0 if v0[1] > 0 else -1.0,
        1.0 if v0[2] > 0 else -1.0,
    )


def land(
    roster: dict[str, FighterDef], command: int, distance: float = 0.62, p2: int = 0
) -> list[ev.Event]:
    state = fight_state(roster, distance=distance)
    hold(state, 0, p2, 2)
    return hold(state, command, p2, 1) + hold(state, 0, p2, 40)


def test_attack_is_live_only_in_its_active_frames(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster)
    jab = roster["kiko"].moves["jab_punch"].attack
    first_tick = state.tick
    events = hold(state, PUNCH, 0, 1) + hold(state, 0, 0, 20)
    hits = of_type(events, ev.Hit)
    assert len(hits) == 1
    # Frame 1 is the press tick, so the first live frame is tick + startup_frames.
    assert hits[0].tick == first_tick + jab.startup_frames


def test_a_move_hits_once(roster: dict[str, FighterDef]) -> None:
    events = land(roster, PUNCH)
    assert len(of_type(events, ev.Hit)) == 1


def test_crouch_ducks_a_high_blow_but_not_a_low_one(roster: dict[str, FighterDef]) -> None:
    standing = land(roster, PUNCH)
    assert [h.part for h in of_type(standing, ev.Hit)] == ["head"]
    ducked = land(roster, PUNCH, p2=DOWN)
    assert not of_type(ducked, ev.Hit)
    low = land(roster, DOWN | KICK)
    assert [h.part for h in of_type(low, ev.Hit)] == ["legs"]
    assert [h.move for h in of_type(land(roster, DOWN | KICK, p2=DOWN), ev.Hit)] == ["low_kick"]


def test_overhead_hits_a_crouching_fighter(roster: dict[str, FighterDef]) -> None:
    hits = of_type(land(roster, BACK | KICK, p2=DOWN), ev.Hit)
    assert [h.move for h in hits] == ["axe_kick"]


def test_blow_direction_in_the_head_axes_picks_the_fig6_row(
    roster: dict[str, FighterDef],
) -> None:
    cases = {
        FORWARD | PUNCH: ("straight_punch", 2),  # a straight: from the front, Z
        BACK | PUNCH: ("hook_punch", 0),  # a hook: from the side, X
        BACK | KICK: ("axe_kick", 1),  # the overhead: from the top, Y
        FORWARD | KICK: ("roundhouse_kick", 0),
    }
    for command, (name, axis) in cases.items():
        events = land(roster, command)
        hits = of_type(events, ev.Hit)
        assert [h.move for h in hits] == [name]
        assert dominant_axis(hits[0].head_direction) == axis, name
        shocks = [e for e in of_type(events, ev.ShockEvent) if e.player == 1]
        assert shocks and shocks[0].cause == "blow"
        assert sign_row(shocks[0].v0) == FIG6_SIGNS[axis], name
        assert shocks[0].tick == hits[0].tick


def test_hit_reports_the_contact_point_near_the_defender(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster)
    events = hold(state, PUNCH, 0, 1) + hold(state, 0, 0, 10)
    hit = of_type(events, ev.Hit)[0]
    t2 = state.world.component(state.fighters[1], Transform)
    assert hit.attacker == 0 and hit.defender == 1 and hit.damage > 0
    assert abs(hit.point[1] - 0.95) < 0.3  # head height
    assert abs(hit.point[0] - t2.x) < 0.35


def test_knockdown_lands_with_a_ground_contact_shock(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster)
    events = hold(state, PUNCH | KICK, 0, 1) + hold(state, 0, 0, 80)
    hits = of_type(events, ev.Hit)
    assert [h.move for h in hits] == ["double_palm_punch"] and hits[0].knockdown
    downs = of_type(events, ev.Knockdown)
    assert len(downs) == 1 and downs[0].player == 1
    shocks = [e for e in of_type(events, ev.ShockEvent) if e.player == 1]
    assert [s.cause for s in shocks] == ["blow", "ground"]
    # The pancake blow: flattened along Z ([0044]).
    c = roster["tetsu"].moves["double_palm_punch"].attack.pancake
    assert c is not None
    assert shocks[0].s0 == (c[1], c[1], 0.0)
    # The floor strikes the back of the head of a fighter lying on its back: Z row.
    assert sign_row(shocks[1].v0) == FIG6_SIGNS[2]


def test_jump_landing_is_a_pancake_along_y(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, distance=2.0)
    events = hold(state, UP, 0, 6) + hold(state, 0, 0, 50)  # held through the crouch
    landings = [e for e in of_type(events, ev.ShockEvent) if e.player == 0]
    assert [e.cause for e in landings] == ["landing"]
    c = roster["kiko"].landing_pancake_c
    assert landings[0].s0 == (c, 0.0, c)
    landed = state.world.component(state.fighters[0], Action).kind
    assert landed in (ActionKind.IDLE, ActionKind.LAND)


def test_oscillation_runs_through_hitstop(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster)
    events = hold(state, PUNCH, 0, 1) + hold(state, 0, 0, 4)
    assert of_type(events, ev.Hit)
    t = state.world.component(state.fighters[1], Transform)
    frozen_at = (t.x, t.y)
    values = []
    for _ in range(3):
        hold(state, 0, 0, 1)
        values.append(state.world.component(state.fighters[1], Shock).s)
        assert (t.x, t.y) == frozen_at
    assert len(set(values)) == 3


def test_punch_and_kick_a_tick_apart_count_as_pressed_together(
    roster: dict[str, FighterDef],
) -> None:
    for first, second in ((PUNCH, KICK), (KICK, PUNCH)):
        state = fight_state(roster, distance=2.0)
        hold(state, first, 0, 1)
        hold(state, first | second, 0, 1)
        assert state.world.component(state.fighters[0], Action).name == "double_palm_punch"
    # Four ticks apart is two moves: the first one stays (tests/test_chords.py has more).
    state = fight_state(roster, distance=2.0)
    hold(state, PUNCH, 0, 4)
    hold(state, PUNCH | KICK, 0, 1)
    assert state.world.component(state.fighters[0], Action).name == "jab_punch"


def test_the_defender_remembers_what_touched_it_and_how_often_in_a_row(
    roster: dict[str, FighterDef],
) -> None:
    """Each blow struck or blocked, and each throw that grabs, is remembered by the one it
    touched: the move, the tick, and how many in a row the same defence stops (highs,
    mids, lows or throws: what the CPU reads a habit by)."""
    state = fight_state(roster, distance=0.7)
    struck = state.world.component(state.fighters[1], Struck)
    assert (struck.move, struck.streak) == ("", 0)
    hits = of_type(press(state, FORWARD | PUNCH, 0), ev.Hit)
    assert [h.move for h in hits] == ["straight_punch"]
    assert (struck.move, struck.level, struck.tick) == ("straight_punch", "high", hits[0].tick)
    assert struck.streak == 1
    place(state, -0.35, 0.35)
    hold(state, 0, GUARD, 5)
    blocks = of_type(hold(state, FORWARD | PUNCH, GUARD, 1) + hold(state, 0, GUARD, 40), ev.Block)
    assert blocks and (struck.move, struck.streak) == ("straight_punch", 2)
    place(state, -0.3, 0.3)
    assert of_type(press(state, PUNCH, 0), ev.Hit)  # the jab: a high too
    assert (struck.move, struck.level, struck.streak) == ("jab_punch", "high", 3)
    place(state, -0.3, 0.3)
    assert of_type(press(state, DOWN | KICK, 0), ev.Hit)
    assert (struck.move, struck.level, struck.streak) == ("low_kick", "low", 1)
    place(state, -0.3, 0.3)
    grabs = of_type(press(state, PUNCH | GUARD, 0, ticks=90), ev.Throw)
    assert grabs and (struck.move, struck.level, struck.tick) == ("throw", "throw", grabs[0].tick)
    assert struck.streak == 1
    # The attacker remembers nothing of its own blows.
    assert state.world.component(state.fighters[0], Struck).streak == 0
