"""Launchers and juggles: a launcher sends the fighter it hits up into the juggled state;
blows that reach it in the air do less and less damage (JUGGLE_DAMAGE_PCT) and pop it up
a little; the JUGGLE_LIMIT-th knocks it out of reach, so every juggle ends, lying down."""

from __future__ import annotations

from pathlib import Path

from game.sim import actions
from game.sim.components import Action, Health, Juggle, Motion, Transform
from game.sim.events import Block, Hit
from game.sim.fighters import FighterDef
from game.sim.inputs import DOWN, FORWARD, GUARD, PUNCH
from game.sim.kinds import ActionKind
from game.sim.state import GameState
from game.sim.step import step
from game.sim.systems.combat import JUGGLE_DAMAGE_PCT, JUGGLE_LIMIT
from tests import fixtures
from tests.scenario import fight_state

# The rising uppercut's motion: down, then forward + punch (a tick each).
MOTION = {0: DOWN, 1: FORWARD | PUNCH}


def kind(state: GameState, player: int) -> ActionKind:
    return state.world.component(state.fighters[player], Action).kind


def hits(events: list) -> list[Hit]:  # type: ignore[type-arg]
    return [e for e in events if isinstance(e, Hit)]


def test_a_launcher_sends_the_fighter_up_and_a_juggle_follows(
    roster: dict[str, FighterDef],
) -> None:
    """The uppercut (D, then F+P) lands: the fighter goes up juggled; a jab as it comes
    down hits it in the air for 70 % of its damage, the second punch (the string goes on
    in the air) for 50 %; it lands lying down."""
    state = fight_state(roster, distance=0.62)
    uppercut = roster["kiko"].moves["rising_uppercut"].attack
    jab, one_two = (roster["kiko"].moves[n].attack for n in ("jab_punch", "one_two"))
    taps = {**MOTION, 37: PUNCH, 43: PUNCH}
    events = []
    kinds = []
    for t in range(110):
        events += step(state, (taps.get(t, 0), 0))
        kinds.append(kind(state, 1))
    struck = hits(events)
    assert [h.move for h in struck] == ["rising_uppercut", "jab_punch", "one_two"]
    assert [h.damage for h in struck] == [
        uppercut.damage,
        (jab.damage * JUGGLE_DAMAGE_PCT[0] + 50) // 100,
        (one_two.damage * JUGGLE_DAMAGE_PCT[1] + 50) // 100,
    ]
    assert ActionKind.JUGGLED in kinds and kinds[-1] in (ActionKind.DOWN, ActionKind.GETUP)
    # Juggled from the launcher's hit to the landing: never standing in between.
    first = kinds.index(ActionKind.JUGGLED)
    landed = kinds.index(ActionKind.DOWN)
    assert set(kinds[first:landed]) == {ActionKind.JUGGLED}


def _juggled(roster: dict[str, FighterDef], taken: int) -> GameState:
    """Player 2 in the air in front of player 1, juggled, `taken` blows already."""
    state = fight_state(roster, distance=0.55)
    them = state.fighters[1]
    actions.enter(state.world.component(them, Action), ActionKind.JUGGLED, 0, "rising_uppercut")
    state.world.component(them, Transform).y = 0.35
    motion = state.world.component(them, Motion)
    motion.vy, motion.grounded = 0.06, False
    state.world.component(them, Juggle).hits = taken
    return state


def test_the_juggles_last_blow_leaves_it_out_of_reach(roster: dict[str, FighterDef]) -> None:
    """With JUGGLE_LIMIT - 1 blows taken, one more lands (for the last share) and sends it
    out of reach: the next blow passes through it until it lands."""
    state = _juggled(roster, JUGGLE_LIMIT - 1)
    before = state.world.component(state.fighters[1], Health).hp
    events = []
    for t in range(12):
        events += step(state, (PUNCH if t == 0 else 0, 0))
    struck = hits(events)
    jab = roster["kiko"].moves["jab_punch"].attack
    assert len(struck) == 1
    assert struck[0].damage == (jab.damage * JUGGLE_DAMAGE_PCT[-1] + 50) // 100
    assert before - state.world.component(state.fighters[1], Health).hp == struck[0].damage
    assert kind(state, 1) is ActionKind.LAUNCHED
    events = []
    for t in range(12):
        events += step(state, (PUNCH if t == 0 else 0, 0))
    assert hits(events) == []


def test_every_juggle_ends(roster: dict[str, FighterDef]) -> None:
    """Jabs as fast as they come out, at a juggled fighter: at most JUGGLE_LIMIT land,
    and it is down within two seconds."""
    state = _juggled(roster, 0)
    events = []
    for t in range(120):
        events += step(state, (PUNCH if t % 2 == 0 else 0, 0))
    assert 1 <= len(hits(events)) <= JUGGLE_LIMIT
    assert kind(state, 1) in (ActionKind.DOWN, ActionKind.GETUP, ActionKind.IDLE)


def test_a_blocked_launcher_launches_nothing(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, distance=0.62)
    events = []
    for t in range(40):
        events += step(state, (MOTION.get(t, 0), GUARD))
        assert kind(state, 1) is not ActionKind.JUGGLED
    assert [e.move for e in events if isinstance(e, Block)] == ["rising_uppercut"]


def test_a_launcher_cannot_also_knock_down(tmp_path: Path) -> None:
    moveset, message = fixtures.moveset_error(
        tmp_path, "launch_mps = 5.5", "launch_mps = 5.5\nknockdown = true"
    )
    assert message.startswith(f"{moveset}: moves.rising_uppercut.launch_mps:")
