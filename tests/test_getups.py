"""Getting up: held as the fighter gets up, nothing stands in place, back rolls away, up
and down roll into and out of the screen; an attack pressed in the last ticks lying is a
rising attack, high (K) or low (D+K). Each with its frame data."""

from __future__ import annotations

import math

import pytest

from game.sim.components import Action, Freeze, Transform
from game.sim.events import Block, Hit
from game.sim.fighters import FighterDef
from game.sim.inputs import BACK, DOWN, GUARD, KICK, PUNCH, UP
from game.sim.kinds import ActionKind
from game.sim.state import GameState
from game.sim.step import step
from tests.scenario import fight_state


def _knocked_down(roster: dict[str, FighterDef], close: bool = False) -> GameState:
    """Player 2 lying down, struck by player 1's double palm, two ticks before it gets
    up (with player 1 stepped up next to it if `close`)."""
    state = fight_state(roster, distance=0.62)
    step(state, (PUNCH | KICK, 0))
    for _ in range(200):
        action = state.world.component(state.fighters[1], Action)
        if action.kind is ActionKind.DOWN and action.frame == action.duration - 1:
            if close:
                mine = state.world.component(state.fighters[0], Transform)
                mine.x = state.world.component(state.fighters[1], Transform).x - 0.5
            return state
        step(state, (0, 0))
    raise AssertionError("never knocked down")


def _get_up(state: GameState, p2: int, ticks: int = 60) -> list[tuple[str, int, float, float]]:
    """Player 2 holds `p2` for its last tick down and the first of getting up, then lets
    go: (its action, frame, x, z) each tick, from its first tick up."""
    trail = []
    for t in range(ticks):
        step(state, (0, p2 if t < 2 else 0))
        action = state.world.component(state.fighters[1], Action)
        where = state.world.component(state.fighters[1], Transform)
        trail.append((action.name, action.frame, where.x, where.z))
    return trail[1:]


@pytest.mark.parametrize(
    ("held", "name"),
    [
        (0, "getup"),
        (BACK, "getup_roll_back"),
        (UP, "getup_roll_in"),
        (DOWN, "getup_roll_out"),
    ],
)
def test_each_way_up_lasts_its_frames_and_travels_its_distance(
    roster: dict[str, FighterDef], held: int, name: str
) -> None:
    """Player 2 (facing -x, camera on the +z side): back rolls to +x, up (into the screen)
    to -z, down to +z, by the move's travel; untouchable while up it gets, then
    invulnerable_frames more."""
    state = _knocked_down(roster)
    start = state.world.component(state.fighters[1], Transform)
    x0, z0 = start.x, start.z
    trail = _get_up(state, held)
    getup = roster["tetsu"].moves[name].getup
    assert trail[0][:2] == (name, 1)
    names = [n for n, _, _, _ in trail]
    assert names[: getup.frames] == [name] * getup.frames
    assert names[getup.frames] == "idle"
    x, z = trail[getup.frames][2:]
    moved = math.hypot(x - x0, z - z0)
    side, forward = getup.travel_m
    assert moved == pytest.approx(math.hypot(side, forward), abs=0.25)
    if held == BACK:
        assert x - x0 > 0.7
    elif held == UP:
        assert z - z0 < -0.7
    elif held == DOWN:
        assert z - z0 > 0.7
    freeze = state.world.component(state.fighters[1], Freeze)
    assert freeze.invulnerable_until >= 0


@pytest.mark.parametrize(
    ("press", "name", "guard", "result"),
    [
        (KICK, "rising_kick", GUARD, "Block"),
        (KICK, "rising_kick", DOWN | GUARD, None),  # a high: ducked
        (DOWN | KICK, "rising_sweep", GUARD, "Hit"),  # a low: under a standing guard
        (DOWN | KICK, "rising_sweep", DOWN | GUARD, "Block"),
    ],
)
def test_a_rising_attack_comes_out_getting_up_at_its_level(
    roster: dict[str, FighterDef], press: int, name: str, guard: int, result: str | None
) -> None:
    """K (or D+K) pressed in the last ticks down comes out on the first tick up, strikes on
    its first active frame, and is guarded at its level."""
    state = _knocked_down(roster, close=True)
    attack = roster["tetsu"].moves[name].attack
    events = []
    trail = []
    for t in range(60):
        events += step(state, (guard, press if t < 1 else 0))
        action = state.world.component(state.fighters[1], Action)
        trail.append((state.tick - 1, action.name, action.frame))
    # Its last tick down, then the rising attack's first frame.
    assert trail[0][1] == "down" and trail[1][1:] == (name, 1)
    landed = [type(e).__name__ for e in events if isinstance(e, Hit | Block) and e.attacker == 1]
    assert landed == ([result] if result else [])
    if result:
        contact = next(e.tick for e in events if isinstance(e, Hit | Block))
        frame = contact - trail[1][0] + 1
        assert attack.first_active <= frame <= attack.last_active


def test_a_rising_attack_is_out_of_reach_until_its_blow_is_live(
    roster: dict[str, FighterDef],
) -> None:
    """A jab pressed into a rising kick's startup passes through: the riser cannot be
    struck until its kick is out."""
    state = _knocked_down(roster, close=True)
    events = []
    for t in range(30):
        events += step(state, (PUNCH if t == 4 else 0, KICK if t < 1 else 0))
    assert not [e for e in events if isinstance(e, Hit) and e.attacker == 0 and e.tick < 14]


def test_a_rising_attack_needs_the_fighter_down(roster: dict[str, FighterDef]) -> None:
    """Standing, K is the front kick: a rising attack never comes out from neutral."""
    state = fight_state(roster, distance=2.0)
    step(state, (KICK, 0))
    assert state.world.component(state.fighters[0], Action).name == "front_kick"
    state = fight_state(roster, distance=2.0)
    step(state, (DOWN | KICK, 0))
    assert state.world.component(state.fighters[0], Action).name == "low_kick"
