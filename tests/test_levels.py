"""High, mid and low, as in Virtua Fighter: which guard stops which blow, and what the move
data must say about it."""

from __future__ import annotations

from pathlib import Path

import pytest

from game.sim import events as ev
from game.sim import geometry
from game.sim.components import Health, Shield, Transform
from game.sim.fighters import FighterDef, Level, load_fighter
from game.sim.inputs import BACK, DOWN, FORWARD, GUARD, KICK, PUNCH
from game.sim.tables import AssetError
from tests import fixtures
from tests.scenario import fight_state, hold, of_type

# The ground attacks of the standard move set, by command.
COMMANDS = {
    "jab_punch": PUNCH,
    "straight_punch": FORWARD | PUNCH,
    "hook_punch": BACK | PUNCH,
    "low_punch": DOWN | PUNCH,
    "front_kick": KICK,
    "roundhouse_kick": FORWARD | KICK,
    "axe_kick": BACK | KICK,
    "low_kick": DOWN | KICK,
    "double_palm_punch": PUNCH | KICK,
}
# What the defender holds.
STANCES = {
    "standing": 0,
    "crouching": DOWN,
    "standing guard": GUARD,
    "crouching guard": GUARD | DOWN,
}
# The level rule: hit, blocked, or missed (a high blow over a crouch), per defender stance.
RULE = {
    Level.HIGH: {
        "standing": "hit",
        "crouching": "miss",
        "standing guard": "block",
        "crouching guard": "miss",
    },
    Level.MID: {
        "standing": "hit",
        "crouching": "hit",
        "standing guard": "block",
        "crouching guard": "hit",
    },
    Level.LOW: {
        "standing": "hit",
        "crouching": "hit",
        "standing guard": "hit",
        "crouching guard": "block",
    },
}


def outcome(roster: dict[str, FighterDef], move: str, defender: int) -> tuple[str, list[ev.Event]]:
    state = fight_state(roster, distance=0.6)
    hold(state, 0, defender, 3)
    events = hold(state, COMMANDS[move], defender, 1) + hold(state, 0, defender, 40)
    if of_type(events, ev.Hit):
        return "hit", events
    return ("block" if of_type(events, ev.Block) else "miss"), events


@pytest.mark.parametrize("stance", list(STANCES))
@pytest.mark.parametrize("move", list(COMMANDS))
def test_the_guard_stops_the_levels_it_covers(
    roster: dict[str, FighterDef], move: str, stance: str
) -> None:
    level = roster["kiko"].moves[move].attack.level
    got, events = outcome(roster, move, STANCES[stance])
    assert got == RULE[level][stance], f"{move} ({level}) against {stance}"
    if got == "block":
        assert not [e for e in of_type(events, ev.ShockEvent) if e.player == 1]


def test_holding_guard_does_not_stop_a_low_blow(roster: dict[str, FighterDef]) -> None:
    state = fight_state(roster, distance=0.6)
    hold(state, 0, GUARD, 3)
    events = hold(state, DOWN | KICK, GUARD, 1) + hold(state, 0, GUARD, 40)
    hits = of_type(events, ev.Hit)
    assert [h.move for h in hits] == ["low_kick"] and hits[0].part == "legs"
    hp = state.world.component(state.fighters[1], Health)
    assert hp.hp == hp.max_hp - roster["kiko"].moves["low_kick"].attack.damage


def test_a_crouching_guard_does_not_stop_the_overhead(roster: dict[str, FighterDef]) -> None:
    assert roster["kiko"].moves["axe_kick"].attack.level is Level.MID
    got, events = outcome(roster, "axe_kick", GUARD | DOWN)
    assert got == "hit"
    assert [h.part for h in of_type(events, ev.Hit)] == ["head"]


@pytest.mark.parametrize("move", ["jab_punch", "front_kick", "straight_punch", "double_palm_punch"])
def test_a_blocked_blow_stops_on_the_shield_disc(roster: dict[str, FighterDef], move: str) -> None:
    """Wherever the sphere touched (the disc or the body behind it), the spark is on the disc."""
    state = fight_state(roster, distance=0.6)
    hold(state, 0, GUARD, 3)
    blocks: list[ev.Block] = []
    for buttons in [COMMANDS[move]] + [0] * 40:
        blocks += of_type(hold(state, buttons, GUARD, 1), ev.Block)
        if blocks:
            break  # measured on the blocked tick, before the push-back moves the defender
    assert len(blocks) == 1
    td = state.world.component(state.fighters[1], Transform)
    crouching = state.world.component(state.fighters[1], Shield).crouching
    gap2, _ = geometry.shield_gap(blocks[0].point, td, roster["tetsu"].shield_shape(crouching))
    assert gap2 < 1e-12


def test_the_crouch_guard_has_its_own_pose(roster: dict[str, FighterDef]) -> None:
    fighter = roster["kiko"]
    move = fighter.moves["crouch_guard"]
    assert move.pose_name == "crouch_guard" and move.stance == "crouch"
    pose = fighter.poses["crouch_guard"]
    assert pose.keys != fighter.poses["crouch"].keys
    assert pose.keys != fighter.poses["guard"].keys


def test_every_fighter_has_a_move_of_each_level(roster: dict[str, FighterDef]) -> None:
    for fid, fighter in roster.items():
        levels = {m.attack.level for m in fighter.attacks}
        assert levels == set(Level), fid


def test_a_fighter_with_no_low_attack_is_refused(tmp_path: Path) -> None:
    movesets, moveset = fixtures.copy_moveset(tmp_path)
    text = moveset.read_text(encoding="utf-8")
    assert text.count('level = "low"') == 4
    moveset.write_text(text.replace('level = "low"', 'level = "mid"'), encoding="utf-8")
    fighter = fixtures.FIGHTERS_DIR / "kiko.toml"
    with pytest.raises(AssetError) as info:
        load_fighter(fighter, moveset_dir=movesets, poses_dir=fixtures.POSES_DIR)
    msg = str(info.value)
    assert msg.startswith(f"{fighter}: moves: no low attack")
    assert "\n" not in msg
