"""Action kinds: every kind has its row of rules, and kinds are stable strings."""

from __future__ import annotations

from game.sim.encoding import encode
from game.sim.fighters import FighterDef
from game.sim.kinds import BUILT_IN_STATES, MOVE_KINDS, RULES, ActionKind, StanceRule


def test_every_kind_has_its_rules() -> None:
    assert set(RULES) == set(ActionKind)


def test_kind_values_are_the_strings_files_and_replays_use() -> None:
    assert [k.value for k in MOVE_KINDS] == [
        "attack",
        "walk",
        "crouch",
        "guard",
        "jump",
        "getup",
        "throw",
        "sidestep",
    ]
    assert [k.value for k in BUILT_IN_STATES] == [
        "idle",
        "hitstun",
        "blockstun",
        "launched",
        "juggled",
        "down",
        "land",
        "airborne",
        "thrown",
    ]


def test_a_kind_is_encoded_by_its_value_not_its_class() -> None:
    # The canonical encoding writes an Enum member by its value, tagged as an Enum.
    assert encode(ActionKind.IDLE) == b"E" + encode("idle")
    assert encode((ActionKind.ATTACK, 1)) != encode(("attack", 1))


def test_only_moves_come_out_on_commands() -> None:
    for kind, rules in RULES.items():
        assert not rules.command or rules.move, kind
        # Built-in states are not open-ended moves; moves never take the shield's stance.
        assert rules.move or not rules.open_ended, kind
        assert not (rules.move and rules.stance is StanceRule.SHIELD), kind


def test_every_move_has_a_move_kind(roster: dict[str, FighterDef]) -> None:
    for fighter in roster.values():
        for move in fighter.moves.values():
            assert RULES[move.kind].move, f"{fighter.id}: {move.name} is a {move.kind}"
            rules = RULES[move.kind]
            if move.command is None:
                assert not rules.command, move.name
            else:
                assert rules.command or rules.optional_command, move.name
