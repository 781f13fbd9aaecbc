"""The sidestep: a double tap of up (or down) steps into (or out of) the screen; on its
evading frames a straight blow misses it and a circular one (a hook, a roundhouse, a
sweep) still hits. Jumping stays on up, held through the jump's crouch."""

from __future__ import annotations

import pytest

from game.sim.components import Action, Transform
from game.sim.events import Hit, TakeOff
from game.sim.fighters import FighterDef
from game.sim.inputs import BACK, DOWN, PUNCH, UP
from game.sim.kinds import ActionKind
from game.sim.state import GameState
from game.sim.step import step
from tests.scenario import fight_state

DOUBLE_UP = {0: UP, 1: UP, 4: UP, 5: UP}  # two taps of up, two ticks each


def action(state: GameState, player: int) -> Action:
    return state.world.component(state.fighters[player], Action)


@pytest.mark.parametrize(
    ("tap", "name", "sign"), [(UP, "sidestep_in", -1), (DOWN, "sidestep_out", 1)]
)
def test_a_double_tap_steps_into_or_out_of_the_screen(
    roster: dict[str, FighterDef], tap: int, name: str, sign: int
) -> None:
    """Player 1 (facing +x; the camera on the +z side): up, up steps to -z (into the
    screen), down, down to +z, by the step's travel."""
    state = fight_state(roster, distance=2.0)
    taps = {0: tap, 1: tap, 4: tap, 5: tap}
    names = []
    for t in range(40):
        step(state, (taps.get(t, 0), 0))
        names.append(action(state, 0).name)
    assert name in names
    z = state.world.component(state.fighters[0], Transform).z
    travel = abs(roster["kiko"].moves[name].sidestep.travel_m)
    assert sign * z == pytest.approx(travel, abs=0.1)


@pytest.mark.parametrize(
    ("blow", "move", "lands"),
    [
        (PUNCH, "jab_punch", False),  # straight: misses
        (BACK | PUNCH, "hook_punch", True),  # circular: still hits
    ],
)
def test_a_straight_blow_misses_a_sidestep_a_circular_one_hits(
    roster: dict[str, FighterDef], blow: int, move: str, lands: bool
) -> None:
    """Player 2 steps in as player 1's blow comes: the jab passes it by, the hook does not.
    (The attacker aims where the defender stood: the step has not carried it out of
    reach when the blow is live.)"""
    state = fight_state(roster, distance=0.62)
    attack = roster["kiko"].moves[move].attack
    step_move = roster["tetsu"].moves["sidestep_in"].sidestep
    # Tap-tap so that the blow is live inside the evading frames.
    live = attack.first_active
    start = live - step_move.evade_first - 1  # the step's first frame, in P1's ticks
    p2 = {start - 5: UP, start - 4: UP, start - 1: UP, start: UP}
    offset = -min(0, start - 5)
    events = []
    frames = []
    for t in range(-offset, 40):
        events += step(state, (blow if t == 0 else 0, p2.get(t, 0)))
        frames.append((action(state, 1).name, action(state, 1).frame))
    assert any(name == "sidestep_in" for name, _ in frames)
    struck = [e for e in events if isinstance(e, Hit) and e.attacker == 0]
    assert bool(struck) == lands, (frames, struck)


def test_up_held_jumps_and_a_tap_does_not(roster: dict[str, FighterDef]) -> None:
    jump = roster["kiko"].moves["jump"].jump
    state = fight_state(roster, distance=2.0)
    events = []
    for _ in range(jump.startup_frames + 3):
        events += step(state, (UP, 0))
    assert action(state, 0).kind is ActionKind.JUMP
    assert state.world.component(state.fighters[0], Transform).y > 0.0
    # The take-off is an event (its sound), once, on the tick the feet leave the floor.
    take_offs = [e for e in events if isinstance(e, TakeOff)]
    assert [(e.player, e.tick - take_offs[0].tick) for e in take_offs] == [(0, 0)]
    state = fight_state(roster, distance=2.0)
    events = []
    for t in range(20):
        events += step(state, (UP if t < 2 else 0, 0))
    assert action(state, 0).kind is ActionKind.IDLE
    assert state.world.component(state.fighters[0], Transform).y == 0.0
    assert not any(isinstance(e, TakeOff) for e in events)
