"""A fighter's own moves and traits: moves beyond the shared move set with their own pose
library (`poses = "NAME"` in the fighter file), and how fast a fighter falls
(`[body] gravity_pct`). The loader tests use private copies of the fixture roster; the
last tests check the shipped fighters' own move lists."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from game.sim import inputs
from game.sim.components import Motion, Transform
from game.sim.fighters import FighterDef, Level, load_fighter, load_roster
from game.sim.kinds import ActionKind
from game.sim.tables import AssetError
from tests import fixtures
from tests.scenario import fight_state, hold

OWN_POSE = """
[spin_punch]
[[spin_punch.keys]]
at = 0
upper_arm_r = [-45.0, 0.0, -10.0]
[[spin_punch.keys]]
at = "active"
upper_arm_r = [-95.0, 0.0, -10.0]
lower_arm_r = [0.0, 0.0, 0.0]
[[spin_punch.keys]]
at = "end"
upper_arm_r = [-45.0, 0.0, -10.0]
"""

OWN_MOVE = """
[moves.spin_punch]
kind = "attack"
command = "F+P+K"
limb = "punch"
level = "mid"
startup_frames = 10
active_frames = 3
recovery_frames = 16
damage = 9
hitstun_frames = 16
blockstun_frames = 10
hitstop_frames = 8
blow = [0.0, 0.0, 1.0]
shock_peak_pct = 16
pushback_m = 0.3
lunge_m = 0.2
hitboxes = [{ joint = "fist_r", radius_m = 0.11 }]
"""


def _copy(tmp_path: Path, *, pose_text: str = OWN_POSE, move_text: str = OWN_MOVE) -> Path:
    """Kiko copied with an own move and an own pose library (`kiko_own.toml`) beside
    the fixture poses; returns the fighter file."""
    folders = {name: tmp_path / name for name in ("fighters", "poses")}
    for folder in folders.values():
        folder.mkdir()
    shutil.copyfile(fixtures.POSES_DIR / "standard.toml", folders["poses"] / "standard.toml")
    (folders["poses"] / "kiko_own.toml").write_text(pose_text, encoding="utf-8")
    fighter = folders["fighters"] / "kiko.toml"
    text = (fixtures.FIGHTERS_DIR / "kiko.toml").read_text(encoding="utf-8")
    text = text.replace('moveset = "standard"', 'moveset = "standard"\nposes = "kiko_own"', 1)
    fighter.write_text(text + move_text, encoding="utf-8")
    return fighter


def _load(fighter: Path) -> FighterDef:
    return load_fighter(
        fighter, moveset_dir=fixtures.MOVESETS_DIR, poses_dir=fighter.parent.parent / "poses"
    )


def _error(fighter: Path) -> str:
    with pytest.raises(AssetError) as info:
        _load(fighter)
    message = str(info.value)
    assert "\n" not in message
    return message


def test_an_own_move_takes_its_pose_from_the_fighters_own_library(tmp_path: Path) -> None:
    fighter = _load(_copy(tmp_path))
    assert fighter.commands[(False, "F", inputs.ATTACKS)] == "spin_punch"
    assert "spin_punch" in fighter.poses and "jab_punch" in fighter.poses
    # The pose places the hitbox: the fist straight out in front at the active frame.
    center = fighter.moves["spin_punch"].attack.hitboxes[0].centers[0]
    assert center[2] > 0.3
    # The own library is part of the fighter's digest: a replay notices it changed.
    other = tmp_path / "other"
    other.mkdir()
    changed = _load(_copy(other, pose_text=OWN_POSE.replace("-95.0", "-90.0")))
    assert changed.digest != fighter.digest


def test_an_own_move_with_no_pose_names_the_library(tmp_path: Path) -> None:
    fighter = _copy(tmp_path, pose_text=OWN_POSE.replace("spin_punch", "spun_punch"))
    message = _error(fighter)
    assert "kiko_own.toml: spin_punch: missing pose" in message


def test_an_own_pose_may_not_redraw_a_shared_move(tmp_path: Path) -> None:
    fighter = _copy(tmp_path, pose_text=OWN_POSE + OWN_POSE.replace("spin_punch", "jab_punch"))
    message = _error(fighter)
    assert "kiko_own.toml" in message and "jab_punch" in message and "standard.toml" in message


def test_a_missing_own_library_names_the_file(tmp_path: Path) -> None:
    fighter = _copy(tmp_path)
    (tmp_path / "poses" / "kiko_own.toml").unlink()
    assert "kiko_own.toml: file not found" in _error(fighter)


def test_an_own_library_name_is_a_plain_file_name(tmp_path: Path) -> None:
    fighter = _copy(tmp_path)
    text = fighter.read_text(encoding="utf-8").replace('"kiko_own"', '"../kiko_own"')
    fighter.write_text(text, encoding="utf-8")
    assert "poses" in _error(fighter)


def _airtime(roster: dict[str, FighterDef]) -> int:
    """Ticks Kiko spends off the floor in a jump straight up."""
    state = fight_state(roster, ("kiko", "tetsu"), 2.0)
    motion = state.world.component(state.fighters[0], Motion)
    hold(state, inputs.UP, 0, 8)
    ticks = 0
    while not motion.grounded and ticks < 300:
        hold(state, 0, 0, 1)
        ticks += 1
    return ticks


def _with_gravity(tmp_path: Path, percent: float) -> dict[str, FighterDef]:
    folder = tmp_path / f"g{percent:g}"
    shutil.copytree(fixtures.FIGHTERS_DIR, folder)
    kiko = folder / "kiko.toml"
    text = kiko.read_text(encoding="utf-8")
    kiko.write_text(text.replace("[body]", f"[body]\ngravity_pct = {percent}", 1), "utf-8")
    return load_roster(folder, moveset_dir=fixtures.MOVESETS_DIR, poses_dir=fixtures.POSES_DIR)


def test_a_light_fighter_stays_up_longer_and_a_heavy_one_drops(
    tmp_path: Path, roster: dict[str, FighterDef]
) -> None:
    normal = _airtime(roster)
    light, heavy = _airtime(_with_gravity(tmp_path, 80)), _airtime(_with_gravity(tmp_path, 125))
    # Time in the air goes as 1 / gravity for the same take-off speed.
    assert light == pytest.approx(normal / 0.8, abs=2)
    assert heavy == pytest.approx(normal / 1.25, abs=2)
    assert heavy < normal < light


def test_a_heavy_fighter_is_launched_lower(tmp_path: Path, roster: dict[str, FighterDef]) -> None:
    def peak(fighters: dict[str, FighterDef]) -> float:
        state = fight_state(fighters, ("tetsu", "kiko"), 0.62)
        t = state.world.component(state.fighters[1], Transform)
        hold(state, inputs.DOWN, 0, 2)
        hold(state, inputs.FORWARD | inputs.PUNCH, 0, 1)
        top = 0.0
        for _ in range(80):
            hold(state, 0, 0, 1)
            top = max(top, t.y)
        return top

    normal, heavy = peak(roster), peak(_with_gravity(tmp_path, 125))
    assert normal > 0.3  # the uppercut launched her
    assert heavy < normal * 0.9


@pytest.mark.parametrize("value", ["49", "201", '"heavy"'])
def test_gravity_out_of_range_names_the_field(tmp_path: Path, value: str) -> None:
    folder = tmp_path / "fighters"
    shutil.copytree(fixtures.FIGHTERS_DIR, folder)
    kiko = folder / "kiko.toml"
    text = kiko.read_text(encoding="utf-8")
    kiko.write_text(text.replace("[body]", f"[body]\ngravity_pct = {value}", 1), "utf-8")
    with pytest.raises(AssetError, match=r"kiko\.toml: body\.gravity_pct"):
        load_fighter(kiko, moveset_dir=fixtures.MOVESETS_DIR, poses_dir=fixtures.POSES_DIR)


# -- the shipped fighters' own moves -----------------------------------------------------


def _own_moves(fighter: FighterDef) -> list[str]:
    shared = load_roster()  # the moves every shipped fighter has are the shared set
    base = set.intersection(*(set(f.moves) for f in shared.values()))
    return [name for name in fighter.moves if name not in base]


NEW_FIGHTERS = ("purin", "gan")


def test_every_fighter_has_eight_moves_of_its_own(shipped_roster: dict[str, FighterDef]) -> None:
    assert len(shipped_roster) >= 5
    for fighter in shipped_roster.values():
        _check_own_moves(fighter)


def _check_own_moves(fighter: FighterDef) -> None:
    own = [fighter.moves[name] for name in _own_moves(fighter)]
    assert len(own) >= 8, (fighter.id, [m.name for m in own])
    attacks = [m for m in own if m.kind is ActionKind.ATTACK]
    # String enders, a launcher, a special throw, an overhead (a mid that falls from
    # above) or a low.
    assert sum(1 for m in attacks if m.follows is not None) >= 2
    assert any(m.attack.launch_per_tick > 0 for m in attacks)
    assert any(m.kind is ActionKind.THROW for m in own)
    assert any(
        m.attack.level is Level.LOW or (m.attack.level is Level.MID and m.attack.blow[1] < -0.5)
        for m in attacks
    )
    # Each own move is drawn by a pose of its own name (in the fighter's own library).
    assert all(m.pose_name == m.name for m in own)


def test_new_fighters_play_differently(shipped_roster: dict[str, FighterDef]) -> None:
    purin, gan = shipped_roster["purin"], shipped_roster["gan"]
    others = [f for fid, f in shipped_roster.items() if fid not in NEW_FIGHTERS]

    def reach(f: FighterDef) -> float:
        return max(m.attack.reach_m for m in f.openers if not (m.command and m.command.air))

    def speed(f: FighterDef) -> float:
        return f.moves["walk_forward"].walk.speed_per_tick

    # Purin: the longest reach, the lightest (falls slowest), little health.
    assert all(reach(purin) > reach(f) for f in others)
    assert all(purin.gravity_per_tick2 < f.gravity_per_tick2 for f in [gan, *others])
    # Gan: the most health, the heaviest, the slowest walker, the hardest blow.
    assert all(gan.health > f.health for f in [purin, *others])
    assert all(gan.gravity_per_tick2 > f.gravity_per_tick2 for f in [purin, *others])
    assert all(speed(gan) < speed(f) for f in [purin, *others])
    hardest = {fid: max(m.attack.damage for m in f.attacks) for fid, f in shipped_roster.items()}
    assert max(hardest, key=lambda fid: hardest[fid]) == "gan"
    # Their heads: the softest and the hardest material in the game.
    hardness = sorted(shipped_roster.values(), key=lambda f: f.material.hardness_hz)
    assert hardness[0] is purin and hardness[-1] is gan


def test_the_cpu_fights_with_each_fighters_own_moves(
    shipped_roster: dict[str, FighterDef],
) -> None:
    """CPU level 6 with each fighter, two matches against the next fighter in the roster:
    its own moves come out (struck or guarded) as well as the shared ones."""
    from game.sim import events as ev
    from tests.scenario import play_cpu

    ids = list(shipped_roster)
    for i, fid in enumerate(ids):
        own = set(_own_moves(shipped_roster[fid]))
        used: set[str] = set()
        for seed in (11, 12):
            run = play_cpu(shipped_roster, (fid, ids[(i + 1) % len(ids)]), ("6", "6"), seed=seed)
            used |= {
                e.move
                for e in run.session.events.all_events()
                if isinstance(e, ev.Hit | ev.Block | ev.Throw) and e.attacker == 0
            }
        assert len(used & own) >= 3, (fid, sorted(used & own))
