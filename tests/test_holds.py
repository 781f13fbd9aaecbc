"""Held variants: an attack whose buttons are still held on a frame of its startup turns
into its held variant (`hold_of`, `hold_frame` in the move data); a tap stays the plain
move. Played on a private copy of the fixture Kiko with a held straight punch."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from game.sim import inputs
from game.sim.actions import move_age
from game.sim.components import Action
from game.sim.cpu import FELT_FRAMES, as_seen
from game.sim.events import Hit, Swing
from game.sim.fighters import FighterDef, load_fighter, load_roster
from game.sim.tables import AssetError
from tests import fixtures
from tests.scenario import fight_state, hold

HELD = """
[moves.straight_held]
kind = "attack"
command = "F+P"
hold_of = "straight_punch"
hold_frame = 5
pose = "straight_punch"
limb = "punch"
level = "mid"
startup_frames = 9
active_frames = 3
recovery_frames = 18
damage = 15
hitstun_frames = 20
blockstun_frames = 10
hitstop_frames = 10
blow = [0.0, 0.0, 1.0]
shock_peak_pct = 20
knockdown = true
pushback_m = 0.4
lunge_m = 0.2
hitboxes = [{ joint = "fist_r", radius_m = 0.11 }]
"""


def _roster(tmp_path: Path, extra: str = HELD) -> dict[str, FighterDef]:
    folder = tmp_path / "fighters"
    shutil.copytree(fixtures.FIGHTERS_DIR, folder)
    kiko = folder / "kiko.toml"
    kiko.write_text(kiko.read_text(encoding="utf-8") + extra, encoding="utf-8")
    return load_roster(folder, moveset_dir=fixtures.MOVESETS_DIR, poses_dir=fixtures.POSES_DIR)


def _struck(roster: dict[str, FighterDef], held_ticks: int) -> list[str]:
    """Kiko presses F+P and keeps it held `held_ticks` ticks: the moves that struck."""
    state = fight_state(roster, ("kiko", "tetsu"), 0.62)
    events = hold(state, inputs.FORWARD | inputs.PUNCH, 0, held_ticks)
    events += hold(state, 0, 0, 60)
    return [e.move for e in events if isinstance(e, Hit) and e.attacker == 0]


def test_held_on_the_frame_it_names_the_variant_comes_out(tmp_path: Path) -> None:
    roster = _roster(tmp_path)
    assert roster["kiko"].holds == {"straight_punch": (5, "straight_held")}
    # To the tick: held through frame 5 it is the variant, let go after frame 4 it is not.
    assert _struck(roster, 5) == ["straight_held"]
    assert _struck(roster, 30) == ["straight_held"]
    assert _struck(roster, 4) == ["straight_punch"]
    assert _struck(roster, 1) == ["straight_punch"]


def test_the_variant_starts_where_the_move_was(tmp_path: Path) -> None:
    """It is one attack turning into another (counted once as an attack started), and
    its own frames count from the turn."""
    roster = _roster(tmp_path)
    state = fight_state(roster, ("kiko", "tetsu"), 2.0)
    hold(state, inputs.FORWARD | inputs.PUNCH, 0, 5)
    action = state.world.component(state.fighters[0], Action)
    assert (action.name, action.frame) == ("straight_held", 1)
    assert state.match.attacks_started[0] == 1


def test_a_held_variant_is_not_a_move_of_its_own(tmp_path: Path) -> None:
    """It has no command of its own (the CPU and the command table never start it)."""
    kiko = _roster(tmp_path)["kiko"]
    assert "straight_held" not in [m.name for m in kiko.openers]
    assert kiko.commands[(False, "F", inputs.PUNCH)] == "straight_punch"


@pytest.mark.parametrize(
    ("old", "new", "says"),
    [
        ("hold_frame = 5", "hold_frame = 8", "hold_frame: 8 must lie in straight_punch's startup"),
        ("hold_frame = 5", "hold_frame = 0", "hold_frame"),
        ('hold_of = "straight_punch"', 'hold_of = "nothing"', "hold_of: nothing is not an attack"),
        ('hold_of = "straight_punch"', 'hold_of = "guard"', "hold_of: guard is not an attack"),
        ('command = "F+P"', 'command = "B+P"', "command: a held variant has the command"),
    ],
)
def test_bad_held_variants_name_the_field(tmp_path: Path, old: str, new: str, says: str) -> None:
    folder = tmp_path / "fighters"
    shutil.copytree(fixtures.FIGHTERS_DIR, folder)
    kiko = folder / "kiko.toml"
    kiko.write_text(kiko.read_text(encoding="utf-8") + HELD.replace(old, new), "utf-8")
    with pytest.raises(AssetError) as info:
        load_fighter(kiko, moveset_dir=fixtures.MOVESETS_DIR, poses_dir=fixtures.POSES_DIR)
    message = str(info.value)
    assert "\n" not in message and "moves.straight_held" in message and says in message


def test_one_held_variant_a_move(tmp_path: Path) -> None:
    second = HELD.replace("straight_held", "straight_held_too")
    folder = tmp_path / "fighters"
    shutil.copytree(fixtures.FIGHTERS_DIR, folder)
    kiko = folder / "kiko.toml"
    kiko.write_text(kiko.read_text(encoding="utf-8") + HELD + second, "utf-8")
    with pytest.raises(AssetError, match="already has a held variant"):
        load_fighter(kiko, moveset_dir=fixtures.MOVESETS_DIR, poses_dir=fixtures.POSES_DIR)


def test_tetsus_rocket_punch_held_fires_at_full_power(
    shipped_roster: dict[str, FighterDef],
) -> None:
    tetsu = shipped_roster["tetsu"]
    frame, variant = tetsu.holds["rocket_punch"]
    held, tapped = tetsu.moves[variant].attack, tetsu.moves["rocket_punch"].attack
    assert held.damage > tapped.damage and held.knockdown and not tapped.knockdown
    assert frame + held.startup_frames > tapped.startup_frames  # slower: it is the risk


def _cpu_holds_on(shipped: dict[str, FighterDef], level: str, seeds: int) -> int:
    """Tetsu's rocket punch started by a press, then the CPU at `level` plays him: in how
    many of `seeds` tries it held the buttons on into the full-power one."""
    from game.sim.cpu import LEVELS, cpu_input
    from game.sim.rng import seed_state
    from game.sim.step import step

    held = 0
    for seed in range(seeds):
        state = fight_state(shipped, ("tetsu", "kiko"), 2.5)
        state.rng = seed_state(seed)
        step(state, (inputs.FORWARD | inputs.PUNCH | inputs.KICK, 0))
        for _ in range(12):
            step(state, (cpu_input(state, 0, LEVELS[level]), 0))
        held += state.world.component(state.fighters[0], Action).name == "rocket_punch_max"
    return held


def test_the_cpu_holds_on_more_the_higher_its_level(shipped_roster: dict[str, FighterDef]) -> None:
    top, bottom = _cpu_holds_on(shipped_roster, "8", 60), _cpu_holds_on(shipped_roster, "1", 60)
    assert 10 <= top <= 40, top
    assert bottom < top / 2, (bottom, top)


def test_a_held_move_swings_once(tmp_path: Path) -> None:
    """The sound of a blow beginning (a Swing event) comes once for the press: the turn
    into the held variant is the same swing going on."""
    roster = _roster(tmp_path)
    for held_ticks in (1, 12):
        state = fight_state(roster, ("kiko", "tetsu"), 2.5)
        events = hold(state, inputs.FORWARD | inputs.PUNCH, 0, held_ticks)
        events += hold(state, 0, 0, 30)
        swings = [e for e in events if isinstance(e, Swing) and e.player == 0]
        assert [s.move for s in swings] == ["straight_punch"], held_ticks


def test_one_watching_counts_a_held_move_from_its_press(tmp_path: Path) -> None:
    """A charge held on is one move from its press: `move_age` counts through the turn
    (the variant's own `frame` starts again at 1, its frame data unchanged), and so does
    the CPU's view of it (`as_seen`), which shows the plain move still winding up until
    the turn is FELT_FRAMES old, then the variant."""
    roster = _roster(tmp_path)
    kiko = roster["kiko"]
    state = fight_state(roster, ("kiko", "tetsu"), 2.5)
    for ticks in range(1, 25):
        hold(state, inputs.FORWARD | inputs.PUNCH, 0, 1)
        action = state.world.component(state.fighters[0], Action)
        seen = as_seen(action, kiko)
        assert move_age(action) == move_age(seen) == ticks
        if ticks < 5:
            assert (action.name, action.frame) == ("straight_punch", ticks)
            assert seen is action
            continue
        assert (action.name, action.frame) == ("straight_held", ticks - 4)
        if action.frame < FELT_FRAMES:
            startup = kiko.moves["straight_punch"].attack.startup_frames
            assert (seen.name, seen.frame) == ("straight_punch", min(ticks, startup))
        else:
            assert seen is action
    # Let go, a new move: counted from its own first frame again.
    hold(state, 0, 0, 40)
    hold(state, inputs.PUNCH, 0, 1)
    action = state.world.component(state.fighters[0], Action)
    assert (action.name, move_age(action)) == ("jab_punch", 1)


def _held_blocked(roster: dict[str, FighterDef], level: str, seeds: int) -> int:
    """Kiko's held straight thrown at the CPU (Tetsu, standing in its reach): in how
    many of `seeds` tries the CPU blocked it."""
    from game.sim.cpu import LEVELS, cpu_input
    from game.sim.events import Block
    from game.sim.rng import seed_state
    from game.sim.step import step

    blocked = 0
    for seed in range(seeds):
        state = fight_state(roster, ("kiko", "tetsu"), 0.8)
        state.rng = seed_state(seed)
        for tick in range(40):
            kiko = inputs.FORWARD | inputs.PUNCH if tick < 20 else 0
            events = step(state, (kiko, cpu_input(state, 1, LEVELS[level])))
            blocked += any(isinstance(e, Block) and e.move == "straight_held" for e in events)
    return blocked


def test_the_cpu_sees_a_held_move_from_its_press(tmp_path: Path) -> None:
    """Level 8 sees a move 10 ticks old: the held straight (live 14 ticks after the
    press) it sees in time to block, as it would were the turn not a new start."""
    assert _held_blocked(_roster(tmp_path), "8", 10) >= 8
