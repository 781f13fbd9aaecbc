"""Kids mode (as in Virtua Fighter Kids): one attack button pressed three times in a row
plays the fighter's showcase combo, the rules pressing its buttons in place of the
player's; on by default for a person against the CPU at level 1 or 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from game.app.devices import Pad
from game.app.flow import Flow, level_index
from game.sim.components import Action, Controls
from game.sim.events import Hit
from game.sim.fighters import FighterDef, load_fighter
from game.sim.inputs import KICK, PUNCH
from game.sim.state import MatchConfig
from game.sim.step import step
from game.sim.systems.input import KIDS_REPEAT_TICKS
from game.sim.tables import AssetError
from tests import fixtures
from tests.scenario import fight_state

THREE_JABS = {0: PUNCH, 1: PUNCH, 8: PUNCH, 9: PUNCH, 16: PUNCH, 17: PUNCH}


def _play(roster: dict[str, FighterDef], taps: dict[int, int], kids: int) -> list[str]:
    """Kiko (player 1) presses `taps`; the moves of hers that struck, in order."""
    state = fight_state(roster, ("kiko", "tetsu"), config=MatchConfig(kids=kids))
    struck = []
    for t in range(160):
        for e in step(state, (taps.get(t, 0), 0)):
            if isinstance(e, Hit) and e.attacker == 0:
                struck.append(e.move)
    return struck


def test_three_presses_play_the_showcase_combo(roster: dict[str, FighterDef]) -> None:
    """Kiko's showcase is a step in and P, P, K: the three jab presses give the jab and
    the second punch of the first two presses, then the whole string once she is free.
    Without Kids mode the third press is a third jab."""
    assert _play(roster, THREE_JABS, kids=1) == [
        "jab_punch",
        "one_two",
        "jab_punch",
        "one_two",
        "one_two_kick",
    ]
    assert "one_two_kick" not in _play(roster, THREE_JABS, kids=0)
    assert "one_two_kick" not in _play(roster, THREE_JABS, kids=2)  # player 2's only


def test_presses_too_far_apart_or_of_two_buttons_are_not_three_in_a_row(
    roster: dict[str, FighterDef],
) -> None:
    gap = KIDS_REPEAT_TICKS + 20
    slow = {0: PUNCH, gap: PUNCH, 2 * gap: PUNCH}
    assert "one_two_kick" not in _play(roster, slow, kids=1)
    mixed = {0: PUNCH, 8: KICK, 16: PUNCH}
    assert "one_two_kick" not in _play(roster, mixed, kids=1)


def test_the_showcase_waits_for_the_fighter_and_owns_the_buttons_meanwhile(
    roster: dict[str, FighterDef],
) -> None:
    """It starts once the fighter can act, and while it plays, what the player presses
    changes nothing."""
    state = fight_state(roster, ("kiko", "tetsu"), config=MatchConfig(kids=1))
    for t in range(18):
        step(state, (THREE_JABS.get(t, 0), 0))
    controls = state.world.component(state.fighters[0], Controls)
    assert controls.showcase_armed or controls.showcase_tick > 0
    started = None
    for _ in range(40):
        step(state, (0, 0))
        if started is None and controls.showcase_tick > 0:
            started = state.world.component(state.fighters[0], Action).name
    assert started in ("idle", "walk_forward")
    plain = _play(roster, THREE_JABS, kids=1)
    noisy = dict(THREE_JABS)
    noisy.update({t: KICK for t in range(40, 70, 3)})  # mashing kick during the combo
    assert _play(roster, noisy, kids=1)[: len(plain)] == plain


def test_kids_mode_is_on_against_an_easy_cpu_and_the_player_may_turn_it_off(
    roster: dict[str, FighterDef],
) -> None:
    flow = Flow(roster)
    flow.tick([Pad(punch=True), Pad()])  # 1P VS CPU
    flow.tick([Pad(), Pad()])
    assert flow.screen == "select"
    flow.sides[1].level = level_index("easy")
    assert flow.kids_on(0) and not flow.kids_on(1)
    flow.sides[1].level = level_index("normal")
    assert not flow.kids_on(0)
    flow.tick([Pad(up=True), Pad()])  # player 1 turns it on
    flow.tick([Pad(), Pad()])
    assert flow.kids_on(0)
    flow.tick([Pad(punch=True), Pad()])  # ready
    flow.tick([Pad(), Pad()])
    flow.tick([Pad(punch=True), Pad()])  # the CPU side ready: the match
    assert flow.screen == "match" and flow.session is not None
    assert flow.session.config.kids == 1


@pytest.mark.parametrize(
    ("showcase", "message"),
    [('"X*2"', "'X' is not a button"), ('"P*2,.*400"', "at most 300"), ("3", "expected")],
)
def test_a_bad_showcase_names_file_and_field(tmp_path: Path, showcase: str, message: str) -> None:
    fighter = tmp_path / "kiko.toml"
    text = (fixtures.FIGHTERS_DIR / "kiko.toml").read_text(encoding="utf-8")
    old = 'showcase = "F*4,P*2,.*4,P*2,.*8,K*2,.*20"'
    assert text.count(old) == 1
    fighter.write_text(text.replace(old, f"showcase = {showcase}"), encoding="utf-8")
    with pytest.raises(AssetError) as info:
        load_fighter(fighter, moveset_dir=fixtures.MOVESETS_DIR, poses_dir=fixtures.POSES_DIR)
    assert str(info.value).startswith(f"{fighter}: kids.showcase:")
    assert message in str(info.value)


def test_a_showcase_resimulated_from_a_snapshot_gives_the_same_states(
    roster: dict[str, FighterDef],
) -> None:
    """The presses counted and the combo playing are state: rolled back mid-combo and
    played again, every tick's checksum is the same."""
    from game.sim.state import checksum, load, save

    state = fight_state(roster, ("tetsu", "kiko"), config=MatchConfig(kids=3))
    for t in range(30):
        step(state, (THREE_JABS.get(t, 0), THREE_JABS.get(t, 0)))
    assert state.world.component(state.fighters[0], Controls).showcase_tick > 0
    saved = save(state)
    straight = []
    for _ in range(80):
        step(state, (KICK, 0))  # pressed during the combo: ignored, but input all the same
        straight.append(checksum(state))
    load(state, saved)
    again = []
    for _ in range(80):
        step(state, (KICK, 0))
        again.append(checksum(state))
    assert again == straight
