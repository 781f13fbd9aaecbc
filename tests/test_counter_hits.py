"""Counter-hits: a blow that lands on a fighter winding up its own attack or throw does
COUNTER_DAMAGE_PCT more damage and COUNTER_HITSTUN_FRAMES more hitstun, and says so."""

from __future__ import annotations

import pytest

from game.sim.components import Action, Health
from game.sim.events import Hit
from game.sim.fighters import FighterDef
from game.sim.inputs import GUARD, KICK, PUNCH
from game.sim.kinds import ActionKind
from game.sim.step import step
from game.sim.systems.combat import COUNTER_DAMAGE_PCT, COUNTER_HITSTUN_FRAMES
from tests.scenario import fight_state, place

CLOSE_M = 0.62


def _jab_into(roster: dict[str, FighterDef], p2: int, lead: int) -> tuple[Hit, int, int]:
    """Player 2 presses `p2` (0: nothing) `lead` ticks before player 1's jab, which lands
    four ticks after its press. The jab's Hit, player 2's health lost, and how long its
    hitstun lasts."""
    state = fight_state(roster, distance=CLOSE_M)
    start = state.world.component(state.fighters[1], Health).hp
    struck: list[Hit] = []
    stun = 0
    for t in range(-lead, 60):
        events = step(state, (PUNCH if t == 0 else 0, p2 if t == -lead else 0))
        struck += [e for e in events if isinstance(e, Hit) and e.attacker == 0]
        action = state.world.component(state.fighters[1], Action)
        if struck and action.kind is ActionKind.HITSTUN:
            stun = max(stun, action.duration)
    lost = start - state.world.component(state.fighters[1], Health).hp
    assert len(struck) == 1
    return struck[0], lost, stun


def test_a_blow_into_an_attacks_startup_is_a_counter_hit(roster: dict[str, FighterDef]) -> None:
    """The jab (5 damage, 12 hitstun) lands on a fighter three frames into its front kick
    (8 frames of startup): 6 damage (25 % more, rounded), 16 hitstun. On a fighter
    standing still, on one guarding... none of it."""
    jab = roster["kiko"].moves["jab_punch"].attack
    plain, plain_lost, plain_stun = _jab_into(roster, 0, 0)
    counter, lost, stun = _jab_into(roster, KICK, 1)
    assert not plain.counter and plain_lost == plain.damage == jab.damage
    assert plain_stun == jab.hitstun_frames
    assert counter.counter
    assert lost == counter.damage == jab.damage + (jab.damage * COUNTER_DAMAGE_PCT + 50) // 100
    assert lost == 6
    assert stun == jab.hitstun_frames + COUNTER_HITSTUN_FRAMES


def test_a_throw_winding_up_is_counter_hit_too(roster: dict[str, FighterDef]) -> None:
    counter, _, _ = _jab_into(roster, PUNCH | GUARD, 0)
    assert counter.counter


@pytest.mark.parametrize("frames_in", [12, 20])
def test_a_blow_on_an_attack_past_its_startup_is_not_a_counter_hit(
    roster: dict[str, FighterDef], frames_in: int
) -> None:
    """The front kick is live on frames 9 to 11 and recovers after: a jab landing in the
    recovery (a punish) is an ordinary hit."""
    state = fight_state(roster, distance=2.0)
    step(state, (0, KICK))
    for _ in range(frames_in - 1):
        step(state, (0, 0))
    kick = state.world.component(state.fighters[1], Action)
    assert kick.name == "front_kick" and kick.frame == frames_in
    place(state, -0.31, 0.31)
    struck: list[Hit] = []
    for t in range(8):
        struck += [
            e
            for e in step(state, (PUNCH if t == 0 else 0, 0))
            if isinstance(e, Hit) and e.attacker == 0
        ]
    assert struck and not struck[0].counter


def test_a_jump_attack_never_counter_hits(roster: dict[str, FighterDef]) -> None:
    """Player 1 jumps in and kicks; player 2 starts a front kick under it and is struck
    four frames into its startup: by a blow thrown from the air, an ordinary hit."""
    from game.sim.inputs import FORWARD, UP

    state = fight_state(roster, distance=1.1)
    struck: list[tuple[Hit, str, int]] = []
    for t in range(40):
        p1 = UP | FORWARD if t < 7 else (KICK if 12 <= t < 14 else 0)
        before = state.world.component(state.fighters[1], Action)
        name, frame = before.name, before.frame
        for e in step(state, (p1, KICK if t == 14 else 0)):
            if isinstance(e, Hit) and e.attacker == 0:
                struck.append((e, name, frame))
    hit, name, frame = struck[0]
    assert hit.move == "jump_kick" and name == "front_kick"
    assert frame < roster["tetsu"].moves["front_kick"].attack.first_active
    assert not hit.counter


@pytest.mark.parametrize(
    ("dx", "dz", "flank", "extra"), [(0.6, 0.0, "back", 6), (0.0, 0.6, "side", 3)]
)
def test_a_blow_from_behind_or_the_side_says_so_and_holds_longer(
    roster: dict[str, FighterDef], dx: float, dz: float, flank: str, extra: int
) -> None:
    """Player 2 whiffs a front kick facing -x and cannot turn in its recovery; player 1
    stands behind it (or off to its side) and jabs: the Hit says from where, and the
    hitstun is the jab's and FLANK_HITSTUN_FRAMES more."""
    from game.sim.components import Transform
    from game.sim.systems.combat import FLANK_HITSTUN_FRAMES

    state = fight_state(roster, distance=2.0)
    step(state, (0, KICK))
    for _ in range(9):
        step(state, (0, 0))  # into its recovery
    t2 = state.world.component(state.fighters[1], Transform)
    t1 = state.world.component(state.fighters[0], Transform)
    t1.x, t1.z = t2.x + dx, t2.z + dz
    step(state, (0, 0))  # player 1 turns to face it; player 2 does not
    struck: list[Hit] = []
    stun = 0
    for t in range(20):
        struck += [e for e in step(state, (PUNCH if t == 0 else 0, 0)) if isinstance(e, Hit)]
        action = state.world.component(state.fighters[1], Action)
        if struck and action.kind is ActionKind.HITSTUN:
            stun = max(stun, action.duration)
    assert struck and struck[0].flank == flank
    assert FLANK_HITSTUN_FRAMES[flank] == extra
    assert stun == roster["kiko"].moves["jab_punch"].attack.hitstun_frames + extra
