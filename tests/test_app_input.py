"""The front end's input path, headless: control bindings from TOML, device readers on
fake queries, the fixed-timestep clock, and the latency from a press to the simulation."""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import fields
from pathlib import Path
from types import SimpleNamespace

import glfw
import pytest

from game.app.controls import (
    ACTIONS,
    DEFAULT_KEYS,
    WINDOW_KEYS,
    Bindings,
    controls_path,
    default_bindings,
    default_text,
    key_code,
    load_bindings,
)
from game.app.devices import (
    MENU_CONFIRM_KEYS,
    NEUTRAL_PAD,
    NO_PRESS,
    STICK_DEADZONE,
    Gamepad,
    KeyboardHalf,
    MenuPress,
    Pad,
    menu_press,
    newly_pressed,
    to_buttons,
)
from game.app.flow import Flow, Side
from game.app.loop import MAX_TICKS_PER_FRAME, FixedStep
from game.app.menus import TITLE_ITEMS
from game.app.press_queue import MAX_PENDING, ControlQueue
from game.app.window_input import WindowInput
from game.sim import inputs
from game.sim.components import Action, Controls
from game.sim.constants import ROUND_INTRO_TICKS, TICK_SECONDS
from game.sim.fighters import FighterDef
from game.sim.kinds import ActionKind

OLD_MTIME_NS = 1_000_000_000 * 1_000_000_000  # 2001-09-09: any rewrite would change it


# -- bindings: where the file lives ------------------------------------------------------


def test_controls_path_uses_xdg_config_home() -> None:
    path = controls_path({"XDG_CONFIG_HOME": "/some/config"})
    assert path == Path("/some/config") / "chibi-shock" / "controls.toml"


@pytest.mark.parametrize("environ", [{}, {"XDG_CONFIG_HOME": ""}])
def test_controls_path_falls_back_to_dot_config(environ: dict[str, str]) -> None:
    assert controls_path(environ) == Path.home() / ".config" / "chibi-shock" / "controls.toml"


# -- bindings: first run -----------------------------------------------------------------


def test_first_run_writes_the_defaults(tmp_path: Path) -> None:
    path = tmp_path / "deep" / "config" / "chibi-shock" / "controls.toml"
    bindings, warnings = load_bindings(path)
    assert warnings == []
    assert bindings == default_bindings()
    assert path.is_file()
    assert path.read_text(encoding="utf-8") == default_text()
    # No temp file is left behind next to it.
    assert sorted(p.name for p in path.parent.iterdir()) == ["controls.toml"]
    # The written file is itself a valid controls file giving the same bindings.
    again, warnings = load_bindings(path)
    assert warnings == []
    assert again == default_bindings()


def test_default_bindings_match_the_default_key_names() -> None:
    bindings = default_bindings()
    assert bindings.keys[0]["punch"] == (glfw.KEY_F,)
    assert bindings.keys[1]["punch"] == (glfw.KEY_KP_1, glfw.KEY_J)
    assert bindings.keys[1]["left"] == (glfw.KEY_LEFT,)
    assert bindings.pad["guard"] == (glfw.GAMEPAD_BUTTON_B, glfw.GAMEPAD_BUTTON_RIGHT_BUMPER)
    for player in (0, 1):
        assert set(bindings.keys[player]) == set(ACTIONS)
        for action, names in DEFAULT_KEYS[player].items():
            assert bindings.keys[player][action] == tuple(key_code(n) for n in names)


# -- bindings: a valid custom file --------------------------------------------------------


def _write(path: Path, text: str | bytes) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    if isinstance(text, str):
        path.write_text(text, encoding="utf-8")
    else:
        path.write_bytes(text)
    os.utime(path, ns=(OLD_MTIME_NS, OLD_MTIME_NS))
    return path


def _assert_defaults_except(bindings: Bindings, changed: set[tuple[str, str]]) -> None:
    defaults = default_bindings()
    for player, name in ((0, "p1"), (1, "p2")):
        for action in ACTIONS:
            if (name, action) not in changed:
                assert bindings.keys[player][action] == defaults.keys[player][action], (
                    name,
                    action,
                )
    for action, buttons in defaults.pad.items():
        if ("gamepad", action) not in changed:
            assert bindings.pad[action] == buttons, action


def test_a_custom_file_is_honoured(tmp_path: Path) -> None:
    path = _write(
        tmp_path / "controls.toml",
        '[keyboard.p1]\npunch = ["J"]\n\n'
        '[keyboard.p2]\nup = ["KP_8"]\n\n'
        '[gamepad]\npunch = ["y"]\n',
    )
    bindings, warnings = load_bindings(path)
    assert warnings == []
    assert bindings.keys[0]["punch"] == (glfw.KEY_J,)
    assert bindings.keys[1]["up"] == (glfw.KEY_KP_8,)
    assert bindings.pad["punch"] == (glfw.GAMEPAD_BUTTON_Y,)
    assert bindings.key_names[0]["punch"] == ("J",)
    _assert_defaults_except(bindings, {("p1", "punch"), ("p2", "up"), ("gamepad", "punch")})
    assert bindings != default_bindings()
    # Reading a valid file does not touch it.
    assert path.stat().st_mtime_ns == OLD_MTIME_NS


def test_several_keys_for_one_action(tmp_path: Path) -> None:
    path = _write(tmp_path / "controls.toml", '[keyboard.p1]\nkick = ["G", "LEFT_SHIFT"]\n')
    bindings, warnings = load_bindings(path)
    assert warnings == []
    assert bindings.keys[0]["kick"] == (glfw.KEY_G, glfw.KEY_LEFT_SHIFT)


def test_a_single_string_is_accepted_for_a_list(tmp_path: Path) -> None:
    path = _write(
        tmp_path / "controls.toml", '[keyboard.p1]\npunch = "J"\n\n[gamepad]\nkick = "y"\n'
    )
    bindings, warnings = load_bindings(path)
    assert warnings == []
    assert bindings.keys[0]["punch"] == (glfw.KEY_J,)
    assert bindings.pad["kick"] == (glfw.GAMEPAD_BUTTON_Y,)
    _assert_defaults_except(bindings, {("p1", "punch"), ("gamepad", "kick")})


# -- bindings: malformed files -------------------------------------------------------------

P1_HEAD = '# my controls\n[keyboard.p1]\nup = ["W"]\ndown = ["S"]\nleft = ["A"]\n'  # 5 lines
P2_HEAD = '# my controls\n[keyboard.p1]\npunch = ["F"]\n\n[keyboard.p2]\n'  # 5 lines

MALFORMED = {
    "unknown key": (P1_HEAD + 'punch = ["NOT_A_KEY"]\n', 6, "keyboard.p1.punch"),
    "unknown action": (P1_HEAD + 'jump_hard = ["J"]\n', 6, "keyboard.p1.jump_hard"),
    "wrong type": (P1_HEAD + "punch = 5\n", 6, "keyboard.p1.punch"),
    "list of numbers": (P1_HEAD + "punch = [5]\n", 6, "keyboard.p1.punch"),
    "empty list": (P1_HEAD + "punch = []\n", 6, "keyboard.p1.punch"),
    "second player": (P2_HEAD + 'punch = ["NOT_A_KEY"]\n', 6, "keyboard.p2.punch"),
    "unknown button": (
        P1_HEAD + 'punch = ["J"]\n\n[gamepad]\npunch = ["z"]\n',
        9,
        "gamepad.punch",
    ),
    "unknown pad action": (
        P1_HEAD + '\n\n[gamepad]\nup = ["a"]\n',
        9,
        "gamepad.up",
    ),
    "unknown section": (P1_HEAD + '[mouse]\nfire = ["left"]\n', 6, "mouse"),
    "unknown player": (P1_HEAD + '[keyboard.p3]\npunch = ["J"]\n', 6, "keyboard.p3"),
    # The window's own keys (fullscreen, mute, the network panel) are nobody's action.
    "window key m": (P1_HEAD + 'punch = ["M"]\n', 6, "keyboard.p1.punch"),
    "window key f11": (P2_HEAD + 'kick = ["K", "F11"]\n', 6, "keyboard.p2.kick"),
    "window key f1": (P1_HEAD + 'start = ["f1"]\n', 6, "keyboard.p1.start"),
}


@pytest.mark.parametrize("case", list(MALFORMED))
def test_a_malformed_file_gives_defaults_and_one_warning(tmp_path: Path, case: str) -> None:
    text, line, field_name = MALFORMED[case]
    path = _write(tmp_path / "controls.toml", text)
    before = path.read_bytes()
    bindings, warnings = load_bindings(path)
    assert bindings == default_bindings()
    assert len(warnings) == 1, warnings
    warning = warnings[0]
    assert str(path) in warning
    assert f"line {line}:" in warning or warning.endswith(f"line {line}"), warning
    assert field_name in warning
    # The file is left exactly as it was.
    assert path.read_bytes() == before
    assert path.stat().st_mtime_ns == OLD_MTIME_NS
    assert sorted(p.name for p in tmp_path.iterdir()) == ["controls.toml"]


def _assert_untouched_with_one_warning(path: Path, before: bytes) -> str:
    bindings, warnings = load_bindings(path)
    assert bindings == default_bindings()
    assert len(warnings) == 1, warnings
    assert str(path) in warnings[0]
    assert path.read_bytes() == before
    assert path.stat().st_mtime_ns == OLD_MTIME_NS
    assert sorted(p.name for p in path.parent.iterdir()) == ["controls.toml"]
    return warnings[0]


def test_invalid_toml_names_the_file_and_the_line(tmp_path: Path) -> None:
    # Line 6 cut short mid-write, the rest of the file after it.
    text = P1_HEAD + 'punch =\nkick = ["G"]\n'
    path = _write(tmp_path / "controls.toml", text)
    warning = _assert_untouched_with_one_warning(path, text.encode())
    assert "line 6" in warning, warning


def test_invalid_toml_truncated_at_the_end_names_the_line(tmp_path: Path) -> None:
    # A partial write: the file stops inside line 6 (tomllib says "at end of document").
    text = P1_HEAD + 'punch = ["F'
    path = _write(tmp_path / "controls.toml", text)
    warning = _assert_untouched_with_one_warning(path, text.encode())
    assert "line 6" in warning, warning


def test_non_utf8_bytes_name_the_file_and_the_line(tmp_path: Path) -> None:
    data = P1_HEAD.encode() + b'punch = ["\xff\xfe"]\n'
    path = _write(tmp_path / "controls.toml", data)
    warning = _assert_untouched_with_one_warning(path, data)
    assert "line 6" in warning, warning


def test_a_hostile_controls_file_gives_defaults_and_one_warning(tmp_path: Path) -> None:
    """A FIFO (which would block), a link to /dev/zero (which never ends), a huge file
    or deep nesting: the defaults, one warning naming the file, nothing written."""
    cases = {
        "deep": lambda p: p.write_text("x = " + "[" * 5000 + "]" * 5000 + "\n"),
        "huge": lambda p: p.write_text("# padding\n" * 20_000),
        "fifo": os.mkfifo,
        "zero": lambda p: p.symlink_to("/dev/zero"),
    }
    for name, make in cases.items():
        folder = tmp_path / name
        folder.mkdir()
        path = folder / "controls.toml"
        make(path)
        bindings, warnings = load_bindings(path)
        assert bindings == default_bindings(), name
        assert len(warnings) == 1 and str(path) in warnings[0], (name, warnings)
        assert [p.name for p in folder.iterdir()] == ["controls.toml"], name


def test_a_dangling_controls_link_is_written_through(tmp_path: Path) -> None:
    """A controls file that is a symlink to a file not made yet: the defaults are
    written where it points, and the link stays a link."""
    real = tmp_path / "dotfiles" / "controls.toml"
    real.parent.mkdir()
    link = tmp_path / "controls.toml"
    link.symlink_to(real)
    bindings, warnings = load_bindings(link)
    assert bindings == default_bindings() and warnings == []
    assert link.is_symlink() and real.is_file()
    assert load_bindings(link) == (default_bindings(), [])


# -- devices: the keyboard -----------------------------------------------------------------


def _keyboard(player: int, pressed: set[int]) -> KeyboardHalf:
    return KeyboardHalf(
        f"keyboard p{player + 1}", pressed.__contains__, default_bindings().keys[player]
    )


@pytest.mark.parametrize("player", [0, 1])
def test_keyboard_half_reads_each_default_key(player: int) -> None:
    keys = default_bindings().keys[player]
    assert _keyboard(player, set()).read() == NEUTRAL_PAD
    for action in ACTIONS:
        for code in keys[action]:
            pad = _keyboard(player, {code}).read()
            assert pad == Pad(**{action: True}), (player, action, code)


def test_keyboard_halves_do_not_read_each_other() -> None:
    p1_keys = {c for codes in default_bindings().keys[0].values() for c in codes}
    assert _keyboard(1, p1_keys).read() == NEUTRAL_PAD
    p2_keys = {c for codes in default_bindings().keys[1].values() for c in codes}
    assert _keyboard(0, p2_keys).read() == NEUTRAL_PAD


def test_keyboard_several_keys_for_one_action_both_work() -> None:
    assert _keyboard(1, {glfw.KEY_KP_1}).read() == Pad(punch=True)
    assert _keyboard(1, {glfw.KEY_J}).read() == Pad(punch=True)
    assert _keyboard(1, {glfw.KEY_KP_1, glfw.KEY_J}).read() == Pad(punch=True)
    pad = _keyboard(0, {glfw.KEY_D, glfw.KEY_W, glfw.KEY_F}).read()
    assert pad == Pad(up=True, right=True, punch=True)


# -- devices: the gamepad ------------------------------------------------------------------


def _state(buttons: tuple[int, ...] = (), **axes: float) -> SimpleNamespace:
    """A glfw gamepad state: 15 buttons, 6 axes (triggers rest at -1)."""
    b = [0] * 15
    for index in buttons:
        b[index] = 1
    a = [0.0, 0.0, 0.0, 0.0, -1.0, -1.0]
    a[glfw.GAMEPAD_AXIS_LEFT_X] = axes.get("x", 0.0)
    a[glfw.GAMEPAD_AXIS_LEFT_Y] = axes.get("y", 0.0)
    return SimpleNamespace(buttons=b, axes=a)


def _pad(state: SimpleNamespace | None, jid: int = 3) -> Pad | None:
    asked: list[int] = []

    def query(j: int) -> SimpleNamespace | None:
        asked.append(j)
        return state

    pad = Gamepad(jid, "test pad", query, default_bindings().pad).read()
    assert asked == [jid]
    return pad


@pytest.mark.parametrize(
    ("button", "expected"),
    [
        (glfw.GAMEPAD_BUTTON_X, Pad(punch=True)),
        (glfw.GAMEPAD_BUTTON_A, Pad(kick=True)),
        (glfw.GAMEPAD_BUTTON_B, Pad(guard=True)),
        (glfw.GAMEPAD_BUTTON_RIGHT_BUMPER, Pad(guard=True)),
        (glfw.GAMEPAD_BUTTON_START, Pad(start=True)),
        (glfw.GAMEPAD_BUTTON_Y, Pad()),
        (glfw.GAMEPAD_BUTTON_BACK, Pad()),
        (glfw.GAMEPAD_BUTTON_DPAD_UP, Pad(up=True)),
        (glfw.GAMEPAD_BUTTON_DPAD_DOWN, Pad(down=True)),
        (glfw.GAMEPAD_BUTTON_DPAD_LEFT, Pad(left=True)),
        (glfw.GAMEPAD_BUTTON_DPAD_RIGHT, Pad(right=True)),
    ],
)
def test_gamepad_buttons(button: int, expected: Pad) -> None:
    assert _pad(_state((button,))) == expected


def test_gamepad_at_rest_is_neutral() -> None:
    assert _pad(_state()) == NEUTRAL_PAD


@pytest.mark.parametrize(
    ("axes", "expected"),
    [
        ({"x": 1.0}, Pad(right=True)),
        ({"x": -1.0}, Pad(left=True)),
        ({"y": -1.0}, Pad(up=True)),
        ({"y": 1.0}, Pad(down=True)),
        ({"x": 0.8, "y": 0.8}, Pad(down=True, right=True)),
        ({"x": -0.7, "y": -0.9}, Pad(up=True, left=True)),
    ],
)
def test_gamepad_left_stick(axes: dict[str, float], expected: Pad) -> None:
    assert _pad(_state(**axes)) == expected


@pytest.mark.parametrize("value", [0.0, 0.2, -0.3, STICK_DEADZONE * 0.9, -STICK_DEADZONE * 0.9])
def test_gamepad_stick_inside_the_deadzone_gives_no_direction(value: float) -> None:
    assert _pad(_state(x=value, y=value)) == NEUTRAL_PAD
    assert _pad(_state(x=value)) == NEUTRAL_PAD
    assert _pad(_state(y=-value)) == NEUTRAL_PAD


def test_gamepad_buttons_and_stick_together() -> None:
    pad = _pad(_state((glfw.GAMEPAD_BUTTON_X, glfw.GAMEPAD_BUTTON_B), x=1.0))
    assert pad == Pad(right=True, punch=True, guard=True)


def test_unplugged_gamepad_reads_none() -> None:
    assert _pad(None) is None


# -- to_buttons ----------------------------------------------------------------------------


def test_to_buttons_player_one_faces_right() -> None:
    assert to_buttons(Pad(right=True), 0) == inputs.FORWARD
    assert to_buttons(Pad(left=True), 0) == inputs.BACK


def test_to_buttons_player_two_faces_left() -> None:
    assert to_buttons(Pad(left=True), 1) == inputs.FORWARD
    assert to_buttons(Pad(right=True), 1) == inputs.BACK


@pytest.mark.parametrize("player", [0, 1])
def test_to_buttons_left_and_right_cancel(player: int) -> None:
    assert to_buttons(Pad(left=True, right=True), player) == 0
    assert to_buttons(Pad(left=True, right=True, punch=True), player) == inputs.PUNCH


@pytest.mark.parametrize("player", [0, 1])
@pytest.mark.parametrize(
    ("action", "bit"),
    [
        ("up", inputs.UP),
        ("down", inputs.DOWN),
        ("punch", inputs.PUNCH),
        ("kick", inputs.KICK),
        ("guard", inputs.GUARD),
        ("start", inputs.START),
    ],
)
def test_to_buttons_other_controls(player: int, action: str, bit: int) -> None:
    assert to_buttons(Pad(**{action: True}), player) == bit


def test_to_buttons_everything_at_once() -> None:
    pad = Pad(up=True, down=True, right=True, punch=True, kick=True, guard=True, start=True)
    everything_but_back = inputs.ALL_BUTTONS & ~inputs.BACK
    assert to_buttons(pad, 0) == everything_but_back
    assert to_buttons(pad, 1) == inputs.ALL_BUTTONS & ~inputs.FORWARD
    assert to_buttons(NEUTRAL_PAD, 0) == to_buttons(NEUTRAL_PAD, 1) == 0


# -- menu presses --------------------------------------------------------------------------


def test_menu_press_gives_edges_only() -> None:
    held = Pad(punch=True, down=True)
    first = menu_press(held, NEUTRAL_PAD)
    assert first == MenuPress(down=True, confirm=True)
    assert menu_press(held, held) == NO_PRESS  # still held on the second tick
    assert menu_press(NEUTRAL_PAD, held) == NO_PRESS  # the release is not a press
    assert menu_press(held, NEUTRAL_PAD) == first  # pressed again after the release


@pytest.mark.parametrize(
    ("pad", "expected"),
    [
        (Pad(up=True), MenuPress(up=True)),
        (Pad(down=True), MenuPress(down=True)),
        (Pad(left=True), MenuPress(left=True)),
        (Pad(right=True), MenuPress(right=True)),
        (Pad(punch=True), MenuPress(confirm=True)),
        (Pad(kick=True), MenuPress(back=True)),
        (Pad(start=True), MenuPress(start=True)),
    ],
)
def test_menu_press_mapping(pad: Pad, expected: MenuPress) -> None:
    assert menu_press(pad, NEUTRAL_PAD) == expected
    assert menu_press(pad, pad) == NO_PRESS


def test_newly_pressed_counts_guard_and_every_control() -> None:
    assert newly_pressed(Pad(guard=True), NEUTRAL_PAD)
    assert not newly_pressed(Pad(guard=True), Pad(guard=True))
    assert not newly_pressed(NEUTRAL_PAD, Pad(guard=True))
    assert not newly_pressed(NEUTRAL_PAD, NEUTRAL_PAD)
    for f in fields(Pad):
        pad = Pad(**{f.name: True})
        assert newly_pressed(pad, NEUTRAL_PAD), f.name
        assert not newly_pressed(pad, pad), f.name
    # A new press counts even while something else is held.
    assert newly_pressed(Pad(guard=True, right=True), Pad(right=True))


# -- the fixed-timestep clock --------------------------------------------------------------


def test_one_tick_of_time_gives_one_tick() -> None:
    clock = FixedStep()
    assert clock.advance(1 / 60) == 1
    assert clock.accumulator < clock.tick_seconds


def test_half_ticks_add_up() -> None:
    clock = FixedStep()
    assert clock.advance(0.5 / 60) == 0
    assert clock.advance(0.5 / 60) == 1


def test_alpha_is_the_leftover_fraction() -> None:
    clock = FixedStep()
    assert clock.alpha == 0.0
    assert clock.advance(1.5 / 60) == 1
    assert clock.alpha == pytest.approx(0.5)
    assert clock.advance(0.25 / 60) == 0
    assert clock.alpha == pytest.approx(0.75)
    assert clock.advance(0.5 / 60) == 1
    assert clock.alpha == pytest.approx(0.25)


def test_a_stall_is_capped_and_the_rest_dropped() -> None:
    clock = FixedStep()
    assert clock.advance(2.0) == MAX_TICKS_PER_FRAME
    assert clock.accumulator < clock.tick_seconds
    assert clock.dropped_seconds == pytest.approx(
        2.0 - MAX_TICKS_PER_FRAME * TICK_SECONDS, abs=TICK_SECONDS
    )
    assert clock.dropped_seconds > 2.0 - (MAX_TICKS_PER_FRAME + 1) * TICK_SECONDS
    dropped = clock.dropped_seconds
    # Nothing owed and nothing borrowed: the clock is not left behind by rounding.
    assert clock.accumulator >= 0.0
    assert 0.0 <= clock.alpha < 1.0
    # No burst afterwards, no lost tick either: the next normal frame is one tick.
    assert clock.advance(1 / 60) == 1
    assert clock.dropped_seconds == dropped
    assert clock.advance(3.0) == MAX_TICKS_PER_FRAME
    assert clock.dropped_seconds > dropped + 2.5
    assert clock.accumulator < clock.tick_seconds


def test_negative_elapsed_counts_as_zero() -> None:
    clock = FixedStep()
    assert clock.advance(-1.0) == 0
    assert clock.accumulator == 0.0
    assert clock.advance(0.5 / 60) == 0
    assert clock.advance(-5.0) == 0
    assert clock.accumulator == pytest.approx(0.5 / 60)
    assert clock.advance(0.5 / 60) == 1
    assert clock.dropped_seconds == 0.0


def test_ten_seconds_of_frames_give_exactly_600_ticks() -> None:
    clock = FixedStep()
    total = sum(clock.advance(1 / 60) for _ in range(600))
    assert total in (599, 600)
    if total == 599:  # floating error left the last tick a hair short
        total += clock.advance(1e-9)
    assert total == 600
    assert clock.dropped_seconds == 0.0


def test_uneven_frames_lose_no_time() -> None:
    clock = FixedStep()
    frames = [0.007, 0.019, 0.0161, 0.033, 0.001] * 200  # 15.3 s, no frame over the cap
    total = sum(clock.advance(f) for f in frames)
    assert clock.dropped_seconds == 0.0
    assert total == int(sum(frames) / TICK_SECONDS + 1e-6)
    assert 0.0 <= clock.alpha < 1.0


# -- latency: a press reaches the simulation on the tick it is made ------------------------


def _fight(roster: dict[str, FighterDef], sides: list[Side], devices: int) -> Flow:
    flow = Flow(roster)
    flow.start_match(sides)
    assert flow.match is not None
    for _ in range(ROUND_INTRO_TICKS):
        flow.tick([NEUTRAL_PAD] * devices)
    assert flow.screen == "match"
    assert flow.match.match.phase == "fight"
    return flow


def _action(flow: Flow, player: int) -> Action:
    assert flow.match is not None
    return flow.match.world.component(flow.match.fighters[player], Action)


def _one_player(roster: dict[str, FighterDef]) -> Flow:
    return _fight(
        roster,
        [
            Side(cpu=False, device=0, ready=True),
            Side(cpu=True, device=-1, fighter=1, ready=True),
        ],
        devices=1,
    )


def test_punch_is_an_attack_on_the_tick_it_is_pressed(roster: dict[str, FighterDef]) -> None:
    flow = _one_player(roster)
    assert _action(flow, 0).kind is not ActionKind.ATTACK
    assert flow.match is not None
    tick = flow.match.tick
    flow.tick([Pad(punch=True)])
    assert flow.match.tick == tick + 1
    action = _action(flow, 0)
    assert action.kind is ActionKind.ATTACK
    assert action.frame == 1


def test_right_walks_player_one_forward_on_that_tick(roster: dict[str, FighterDef]) -> None:
    flow = _one_player(roster)
    assert _action(flow, 0).kind is not ActionKind.WALK
    flow.tick([Pad(right=True)])
    action = _action(flow, 0)
    assert action.kind is ActionKind.WALK
    assert action.name == "walk_forward"


def test_left_walks_player_two_forward_on_that_tick(roster: dict[str, FighterDef]) -> None:
    flow = _fight(
        roster,
        [
            Side(cpu=False, device=0, ready=True),
            Side(cpu=False, device=1, fighter=1, ready=True),
        ],
        devices=2,
    )
    flow.tick([Pad(left=True), Pad(left=True)])
    assert _action(flow, 0).name == "walk_back"
    assert _action(flow, 1).name == "walk_forward"
    flow.tick([NEUTRAL_PAD, Pad(kick=True)])
    assert _action(flow, 1).kind is ActionKind.ATTACK


def test_enter_and_space_confirm_in_menus_but_never_fight() -> None:
    for code in MENU_CONFIRM_KEYS:
        half = KeyboardHalf(
            "p1", {code}.__contains__, default_bindings().keys[0], MENU_CONFIRM_KEYS
        )
        pad = half.read()
        assert menu_press(pad, NEUTRAL_PAD).confirm
        assert not menu_press(pad, pad).confirm  # an edge, as punch is
        assert to_buttons(pad, 0) == 0


# -- queued input: every press counts, and the window's keys stay the window's -----------


def test_no_default_binding_takes_a_window_key() -> None:
    bound = {k for player in DEFAULT_KEYS for names in player.values() for k in names}
    assert bound.isdisjoint(WINDOW_KEYS)
    assert all(f"KEY_{name}" in dir(glfw) for name in WINDOW_KEYS)


def test_the_queue_hands_out_one_change_per_control_per_tick() -> None:
    queue = ControlQueue()
    for down in (True, False, True, False):  # two taps between two ticks
        queue.push("a", down)
    queue.push("b", True)  # after both taps: it must not come before them
    seen = []
    for _ in range(5):
        queue.tick()
        seen.append((queue.is_down("a"), queue.is_down("b")))
    assert seen == [(True, False), (False, False), (True, False), (False, True), (False, True)]


def test_the_queue_merges_what_it_cannot_hand_out_in_time() -> None:
    queue = ControlQueue()
    for _ in range(MAX_PENDING):
        queue.push("a", True)
        queue.push("a", False)
    queue.push("b", True)
    queue.tick()
    # Never more than MAX_PENDING events behind: the oldest taps were merged.
    ticks = 1
    while not queue.is_down("b"):
        queue.tick()
        ticks += 1
    assert ticks <= MAX_PENDING


class _Window:
    """The window's input loop without the window: key events and pad states arrive
    between frames; each frame runs the ticks its time makes due, and each tick hands the
    queued input to the flow, as `GameWindow.run` does."""

    def __init__(self, flow: Flow, bindings: Bindings | None = None) -> None:
        self.flow = flow
        self.pads: dict[int, SimpleNamespace] = {}
        self.input = WindowInput(bindings or default_bindings(), self.pads.get, slots=2)
        self.clock = FixedStep()
        self.commands: list[str] = []

    def frame(self, seconds: float, keys: Sequence[tuple[int, int, int]] = ()) -> None:
        for key, action, mods in keys:
            command = self.input.key(key, action, mods)
            if command is not None:
                self.commands.append(command)
        due = self.clock.advance(seconds)
        self.input.poll()
        for _ in range(due):
            self.input.poll()
            self.input.hand_typing(self.flow)
            self.flow.tick(self.input.read_pads(), key=self.input.take_any_key())


def _taps(key: int, times: int, mods: int = 0) -> list[tuple[int, int, int]]:
    return [(key, action, mods) for _ in range(times) for action in (glfw.PRESS, glfw.RELEASE)]


SLOW_FRAME_S = 0.1  # six ticks' time (five run: the catch-up cap)
FAST_FRAME_S = TICK_SECONDS


@pytest.mark.parametrize("taps", [1, 2, 3])
def test_taps_inside_one_slow_frame_each_move_the_cursor(
    roster: dict[str, FighterDef], taps: int
) -> None:
    window = _Window(Flow(roster))
    window.frame(FAST_FRAME_S)
    window.frame(SLOW_FRAME_S, _taps(glfw.KEY_S, taps))
    window.frame(SLOW_FRAME_S)
    assert window.flow.screen == "title" and window.flow.cursor == taps


def test_a_gamepad_press_between_two_ticks_still_counts(roster: dict[str, FighterDef]) -> None:
    """Seen down by the poll of a frame that runs no tick, and up by the next poll: the
    tick still gets the press (the title's 1P VS CPU opens character select)."""
    window = _Window(Flow(roster))
    window.frame(FAST_FRAME_S)
    window.pads[0] = _state()
    window.frame(FAST_FRAME_S)
    window.pads[0] = _state((glfw.GAMEPAD_BUTTON_X,))
    window.frame(TICK_SECONDS / 4)
    assert window.clock.accumulator < TICK_SECONDS  # that frame ran no tick
    window.pads[0] = _state()
    window.frame(FAST_FRAME_S)
    assert window.flow.screen == "select"


def _window_fight(roster: dict[str, FighterDef], bindings: Bindings | None = None) -> _Window:
    flow = Flow(roster)
    flow.start_match(
        [Side(cpu=False, device=0, ready=True), Side(cpu=True, device=-1, fighter=1, ready=True)]
    )
    window = _Window(flow, bindings)
    while flow.match is not None and flow.match.match.phase != "fight":
        window.frame(FAST_FRAME_S)
    return window


def _moves(window: _Window, frames: int, seconds: float) -> list[str]:
    names = []
    for _ in range(frames):
        window.frame(seconds)
        names.append(_action(window.flow, 0).name)
    return names


def test_a_double_tap_inside_one_slow_frame_still_sidesteps(roster: dict[str, FighterDef]) -> None:
    window = _window_fight(roster)
    window.frame(SLOW_FRAME_S, _taps(glfw.KEY_W, 2))
    names = [_action(window.flow, 0).name, *_moves(window, 3, SLOW_FRAME_S)]
    assert "sidestep_in" in names


def test_punch_and_kick_tapped_inside_one_slow_frame_are_p_plus_k(
    roster: dict[str, FighterDef],
) -> None:
    window = _window_fight(roster)
    window.frame(SLOW_FRAME_S, _taps(glfw.KEY_F, 1) + _taps(glfw.KEY_G, 1))
    assert _action(window.flow, 0).name == "double_palm_punch"


def test_two_punches_tapped_inside_one_slow_frame_are_two_presses(
    roster: dict[str, FighterDef],
) -> None:
    """The second tap reaches the simulation as a press of its own (two ticks later), not
    merged into the first: the fighter's controls saw two punch presses."""
    window = _window_fight(roster)
    assert window.flow.match is not None
    controls = window.flow.match.world.component(window.flow.match.fighters[0], Controls)
    start = window.flow.match.tick
    window.frame(SLOW_FRAME_S, _taps(glfw.KEY_F, 2))
    assert controls.punch_tick == start + 2  # the second press, on the third tick
    assert _action(window.flow, 0).name == "jab_punch"


ALT_ENTER = (glfw.KEY_ENTER, glfw.PRESS, glfw.MOD_ALT)
ALT_ENTER_UP = (glfw.KEY_ENTER, glfw.RELEASE, glfw.MOD_ALT)


@pytest.mark.parametrize(
    ("keys", "command"),
    [
        ([ALT_ENTER, ALT_ENTER_UP], "fullscreen"),
        (_taps(glfw.KEY_F11, 1), "fullscreen"),
        (_taps(glfw.KEY_M, 1), "mute"),
        (_taps(glfw.KEY_F1, 1), "panel"),
    ],
)
def test_the_window_keys_never_reach_the_menus(
    roster: dict[str, FighterDef], keys: list[tuple[int, int, int]], command: str
) -> None:
    """On the title (1P VS CPU under the cursor, then QUIT) and in pause, the window's keys
    do what the window does with them and nothing else; Enter alone still confirms."""
    window = _Window(Flow(roster))
    for key, action, mods in keys:
        window.input.key(key, action, mods)
    assert not window.input.take_any_key()  # not even the key that ends the attract mode
    # F1 and M: the flow's, by name (its network panel; SOUND OFF / ON).
    assert window.input.take_typed() == {"panel": ["f1"], "mute": ["mute"]}.get(command, [])
    window.frame(FAST_FRAME_S, keys)
    window.frame(SLOW_FRAME_S)
    assert window.commands == [command]
    assert window.flow.screen == "title"
    window.flow.cursor = TITLE_ITEMS.index("QUIT")
    window.frame(FAST_FRAME_S, keys)
    window.frame(SLOW_FRAME_S)
    assert not window.flow.quit and window.flow.screen == "title"
    window.frame(FAST_FRAME_S, _taps(glfw.KEY_ENTER, 1))
    window.frame(SLOW_FRAME_S)
    assert window.flow.confirming == "QUIT"  # Enter alone: the menu's (are you sure?)

    window = _window_fight(roster)
    window.frame(FAST_FRAME_S, _taps(glfw.KEY_ESCAPE, 1))
    window.frame(SLOW_FRAME_S)
    assert window.flow.screen == "pause" and window.flow.cursor == 0  # on RESUME
    window.frame(FAST_FRAME_S, keys)
    window.frame(SLOW_FRAME_S)
    assert window.flow.screen == "pause"


def test_alt_enter_never_reaches_the_fight_even_with_enter_bound(
    roster: dict[str, FighterDef], tmp_path: Path
) -> None:
    path = _write(tmp_path / "controls.toml", '[keyboard.p1]\npunch = ["ENTER"]\n')
    bindings, warnings = load_bindings(path)
    assert warnings == []
    window = _window_fight(roster, bindings)
    window.frame(FAST_FRAME_S, [ALT_ENTER])
    window.frame(FAST_FRAME_S, [ALT_ENTER_UP])
    assert window.commands == ["fullscreen"]
    assert _action(window.flow, 0).kind is not ActionKind.ATTACK
    window.frame(FAST_FRAME_S, [(glfw.KEY_ENTER, glfw.PRESS, 0)])
    assert _action(window.flow, 0).name == "jab_punch"  # Enter alone: player 1's punch


def test_the_address_field_gets_no_enter_from_alt_enter(roster: dict[str, FighterDef]) -> None:
    window = _Window(Flow(roster))
    window.flow.screen, window.flow.address = "address", "127.0.0.1:7500"
    window.frame(FAST_FRAME_S, [ALT_ENTER, ALT_ENTER_UP])
    window.frame(FAST_FRAME_S)
    assert window.flow.screen == "address" and window.flow.message == ""  # no join tried
    window.frame(FAST_FRAME_S, _taps(glfw.KEY_ENTER, 1))
    window.frame(FAST_FRAME_S)
    assert window.flow.message == "ONLINE PLAY IS OFF IN THIS RUN"  # Enter alone joins


def test_m_in_the_window_mutes_through_the_flow_and_types_in_an_address(
    roster: dict[str, FighterDef],
) -> None:
    """M is the window's key: it reaches no keyboard half, and the flow hears it by name
    (SOUND OFF / ON). It once reached the flow as the text "mute": nothing muted, and on
    the JOIN address it would have typed those letters."""
    window = _Window(Flow(roster))
    window.frame(FAST_FRAME_S, _taps(glfw.KEY_M, 1))
    window.frame(SLOW_FRAME_S)
    assert window.commands == ["mute"]
    assert window.flow.muted and window.flow.notice == "SOUND OFF"
    window.flow.screen, window.flow.address, window.flow.address_fresh = "address", "", False
    window.frame(FAST_FRAME_S, [(glfw.KEY_M, glfw.PRESS, 0)])
    window.input.char(ord("m"))  # (glfw's char callback follows the key's)
    window.frame(FAST_FRAME_S, [(glfw.KEY_M, glfw.RELEASE, 0)])
    window.frame(SLOW_FRAME_S)
    assert window.flow.address == "m" and window.flow.muted  # a letter there, not a mute
