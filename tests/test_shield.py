"""The guard shield: patent embodiment 2 (Fig. 11, steps 221-228)."""

from __future__ import annotations

from game.sim import events as ev
from game.sim.components import Action, Health, Shield, Shock
from game.sim.fighters import FighterDef
from game.sim.inputs import DOWN, GUARD, KICK, PUNCH
from game.sim.kinds import ActionKind
from game.sim.state import GameState
from tests.scenario import fight_state, hold, of_type


def shield(state: GameState, player: int) -> Shield:
    return state.world.component(state.fighters[player], Shield)


def test_guard_before_the_hit_blocks_with_no_shock_and_a_head_shake(
    roster: dict[str, FighterDef],
) -> None:
    state = fight_state(roster)
    hold(state, 0, GUARD, 3)
    assert shield(state, 1).up
    events = hold(state, PUNCH, GUARD, 1) + hold(state, 0, GUARD, 30)
    blocks = of_type(events, ev.Block)
    assert len(blocks) == 1 and blocks[0].defender == 1 and blocks[0].move == "jab_punch"
    assert not of_type(events, ev.Hit)
    assert not [e for e in of_type(events, ev.ShockEvent) if e.player == 1]
    assert state.world.component(state.fighters[1], Shock).s == (0.0, 0.0, 0.0)
    hp = state.world.component(state.fighters[1], Health)
    assert hp.hp == hp.max_hp


def test_blocked_blow_shakes_the_head_a_set_number_of_swings(
    roster: dict[str, FighterDef],
) -> None:
    state = fight_state(roster)
    tetsu = roster["tetsu"]
    hold(state, 0, GUARD, 3)
    shakes = []
    for buttons in [PUNCH] + [0] * 30:
        events = hold(state, buttons, GUARD, 1)
        shakes.append(shield(state, 1).shake_ticks)
        if of_type(events, ev.Block):
            block_index = len(shakes) - 1
    total = tetsu.head_shake_swings * tetsu.head_shake_swing_frames
    assert max(shakes) == total - 1  # set on the blocked tick, counting down from it
    assert shakes[block_index] == total - 1
    assert shakes[block_index + total - 1] == 0
    assert shakes[-1] == 0


def test_shield_up_never_shocks_or_knocks_down_whatever_the_blow(
    roster: dict[str, FighterDef],
) -> None:
    # Each blow against the guard that stops its level (the low kick: a crouching guard).
    for command, guard in ((KICK, GUARD), (PUNCH | KICK, GUARD), (DOWN | KICK, GUARD | DOWN)):
        state = fight_state(roster, distance=0.62)
        hold(state, 0, guard, 3)
        events = hold(state, command, guard, 1) + hold(state, 0, guard, 60)
        assert of_type(events, ev.Block), command
        assert not of_type(events, ev.Hit)
        assert not of_type(events, ev.Knockdown)
        assert not [e for e in of_type(events, ev.ShockEvent) if e.player == 1]


def test_guard_pressed_while_reeling_raises_nothing(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster)
    # The jab comes out on frame 5 (4 startup frames); guard pressed only after it lands.
    events = hold(state, PUNCH, 0, 1) + hold(state, 0, 0, 4)
    assert of_type(events, ev.Hit)
    reeling = []
    for _ in range(40):
        hold(state, 0, GUARD, 1)
        action = state.world.component(state.fighters[1], Action)
        reeling.append((action.kind, shield(state, 1).up))
    assert all(not up for kind, up in reeling if kind is ActionKind.HITSTUN)
    assert any(kind is ActionKind.HITSTUN for kind, _ in reeling)
    # Patent: every tick it looks again; once the reel is over, the held guard takes effect.
    assert reeling[-1] == (ActionKind.GUARD, True)


def test_guard_released_drops_the_shield(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster)
    hold(state, 0, GUARD, 3)
    assert shield(state, 1).up
    hold(state, 0, 0, 1)
    assert not shield(state, 1).up


def test_crouching_guard_raises_a_low_shield(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster)
    hold(state, 0, GUARD | DOWN, 3)
    assert shield(state, 1).up and shield(state, 1).crouching


def test_the_hit_test_includes_the_shield_volume(roster: dict[str, FighterDef]) -> None:
    """A jab that falls short of the body still meets the shield standing in front of it."""
    distance = 0.85
    open_state = fight_state(roster, distance=distance)
    events = hold(open_state, PUNCH, 0, 1) + hold(open_state, 0, 0, 20)
    assert not of_type(events, ev.Hit) and not of_type(events, ev.Block)

    guarded = fight_state(roster, distance=distance)
    hold(guarded, 0, GUARD, 3)
    events = hold(guarded, PUNCH, GUARD, 1) + hold(guarded, 0, GUARD, 20)
    assert of_type(events, ev.Block)
