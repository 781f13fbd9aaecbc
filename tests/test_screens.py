"""The screens around the fight, drawn offscreen as the window draws them."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from game.app.controls import default_bindings
from game.app.devices import Pad
from game.app.flow import Flow
from game.app.screens import (
    draw_screen,
    letterbox,
    menu_key,
    preview,
    title_camera,
    title_hint,
)
from game.render.overlay import OverlayRenderer
from game.render.presentation import camera_target
from game.sim.fighters import FighterDef
from game.sim.state import new_game
from game.sim.view import extract

GOLD = np.array([255, 214, 51])


def test_letterbox_keeps_16_by_9_and_survives_minimising() -> None:
    assert letterbox(1280, 720) == (0, 0, 1280, 720)
    assert letterbox(1000, 1000) == (0, 219, 1000, 562)
    assert letterbox(2000, 720) == (360, 0, 1280, 720)
    assert letterbox(0, 0) is None
    assert letterbox(640, 0) is None


def draw(target: Any, flow: Flow) -> np.ndarray:
    menus = OverlayRenderer(target.ctx, target.renderer.overlay.atlas)
    target.fbo.use()
    view = flow.session.view if flow.session is not None else None
    draw_screen(target.renderer, menus, default_bindings(), flow, (0, 0, 640, 360), 40, view=view)
    data = target.fbo.read(components=3, alignment=1)
    image = Image.frombytes("RGB", (640, 360), data).transpose(Image.Transpose.FLIP_TOP_BOTTOM)
    return np.asarray(image, dtype=np.int16)


def gold_share(frame: np.ndarray, rows: slice) -> float:
    return float((np.abs(frame[rows] - GOLD).max(axis=2) < 30).mean())


def step(flow: Flow, pad: Pad, device: int = 0) -> None:
    pads = [Pad(), Pad()]
    pads[device] = pad
    flow.tick(pads)
    flow.tick([Pad(), Pad()])


@pytest.mark.parametrize(
    "screen", ["title", "select", "pause", "results", "controls", "attract", "replays"]
)
def test_every_screen_draws_its_menu_over_the_scene(
    target: Any, shipped_roster: dict[str, FighterDef], screen: str
) -> None:
    flow = Flow(shipped_roster)
    if screen == "attract":
        flow.start_attract()
        for _ in range(200):
            flow.tick([Pad(), Pad()])
    elif screen == "replays":
        flow.screen = "replays"
        flow.replay_files = [
            Path(f"2026-12-{day:02d}_1530-00_kiko-vs-tetsu_kiko-wins.replay.json")
            for day in range(14, 2, -1)
        ]
        flow.cursor = 9
    elif screen != "title":
        step(flow, Pad(punch=True))
        if screen != "select":
            step(flow, Pad(punch=True))
            step(flow, Pad(punch=True))
            assert flow.screen == "match"
            flow.screen = screen
    frame = draw(target, flow)
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 300  # a 3D scene behind
    # Each screen's heading is gold, in the upper part of the frame.
    assert gold_share(frame, slice(0, 160)) > 0.004, screen
    if screen in ("pause", "results", "controls"):
        # Behind a menu the match is dimmed.
        flow_match = Flow(shipped_roster)
        flow_match.session, flow_match.screen = flow.session, "match"
        assert draw(target, flow_match).mean() > frame.mean() + 10


def test_the_title_hint_names_the_bound_keys() -> None:
    bindings = default_bindings()
    hint = title_hint(bindings)
    assert "F / KP_1 / ENTER: choose" in hint and "G / KP_2: back" in hint
    names = ({**bindings.key_names[0], "punch": ("Q",)}, bindings.key_names[1])
    assert "Q / KP_1 / ENTER: choose" in title_hint(dataclasses.replace(bindings, key_names=names))


def test_the_title_fighters_idle_rather_than_stand_frozen(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    frames = {preview(flow, t).fighters[0].frame for t in range(0, 40, 7)}
    assert len(frames) > 3


def test_the_results_menu_is_redrawn_for_each_match(roster: dict[str, FighterDef]) -> None:
    """A rematch with another outcome never shows the last match's winner and rounds."""
    flow = Flow(roster, screen="results")
    bindings = default_bindings()
    first = extract(new_game(roster, ("kiko", "bonbon")))
    second = first._replace(winner="p2", results=first.results)
    won = first._replace(winner="p1")
    assert menu_key(flow, bindings, True, won) != menu_key(flow, bindings, True, second)


def test_the_title_camera_stands_back_so_the_name_is_not_over_the_heads(
    roster: dict[str, FighterDef],
) -> None:
    view = preview(Flow(roster), 0)
    match, title = camera_target(view), title_camera(view)
    assert math.dist(title.eye, title.target) > 1.3 * math.dist(match.eye, match.target)
    assert title.target[1] > match.target[1]  # aimed above them: they stand low on screen


def test_a_mirror_match_names_the_winning_player(roster: dict[str, FighterDef]) -> None:
    from game.app.screens import _results

    view = extract(new_game(roster, ("kiko", "kiko")))._replace(winner="p2")
    texts: list[str] = []

    class Batch:
        def text(self, text: str, *args: object, **kwargs: object) -> float:
            texts.append(text)
            return 0.0

    _results(Batch(), view, 1280, 1.0)  # type: ignore[arg-type]
    assert texts[0] == "P2 KIKO WINS"


def test_a_mirror_match_banner_says_which_side_won(roster: dict[str, FighterDef]) -> None:
    from game.app.flow import Side
    from game.sim.components import Health

    flow = Flow(roster)
    flow.start_match([Side(cpu=True, device=-1), Side(cpu=True, device=-1)])
    assert flow.session is not None and flow.match is not None
    name = flow.session.view.fighters[0].name.upper()
    said: set[str] = set()
    for _ in range(3000):
        if flow.match.match.phase == "fight":
            flow.match.world.component(flow.match.fighters[1], Health).hp = 0
        flow.tick([Pad(), Pad()])
        said.add(flow.session.view.banner)
        if flow.screen == "results":
            break
    assert f"P1 {name} WINS" in said and f"P1 {name} WINS THE MATCH" in said
    assert f"{name} WINS" not in said


def test_a_mirror_match_replay_is_named_for_the_side_that_won(
    roster: dict[str, FighterDef], tmp_path: Path
) -> None:
    import datetime

    from game.app.replays import ReplayStore, title_of
    from game.controllers import CpuController
    from game.session import MatchSession

    session = MatchSession(roster, ("kiko", "kiko"), [CpuController("4"), CpuController("4")])
    store = ReplayStore(tmp_path, now=lambda: datetime.datetime(2026, 12, 14, 15, 30, 12))
    path = store.save(session.to_replay(), ("Kiko", "Kiko"), "p2")
    assert path.name == "2026-12-14_1530-12_kiko-vs-kiko_kiko-p2-wins.replay.json"
    assert title_of(path) == "2026-12-14 15:30  KIKO VS KIKO, P2 KIKO WINS"
    other = store.save(session.to_replay(), ("Kiko", "Tetsu"), "p2")
    assert other.name.endswith("_kiko-vs-tetsu_tetsu-wins.replay.json")
    assert title_of(other).endswith("KIKO VS TETSU, TETSU WINS")


RED = np.array([235, 41, 46])


def red_share(frame: np.ndarray, rows: slice) -> float:
    return float((np.abs(frame[rows] - RED).max(axis=2) < 50).mean())


@pytest.mark.parametrize("screen", ["address", "hosting", "connecting", "rematch", "cut_short"])
def test_the_online_screens_say_where_they_stand(
    target: Any, shipped_roster: dict[str, FighterDef], screen: str, tmp_path: Path
) -> None:
    """The address (the last one selected, a bad one's reason), the host's pick (it
    listens already), a guest still trying, a rematch's countdown, a match cut short."""
    from game.app.online import NetHooks, OnlineLink
    from game.net.fakenet import FakeNetwork

    net = FakeNetwork.preset("lan", 1)
    hooks = NetHooks(host=lambda port: net.endpoint(0), join=lambda a: net.endpoint(1),
                     clock=lambda: net.now_ms)  # fmt: skip
    flow = Flow(shipped_roster, net=hooks)
    rows = slice(0, 360)
    if screen == "address":
        flow.screen, flow.address_for, flow.address_fresh = "address", "join", True
        flow.message = "'999.1.1.1:70000' IS NOT AN ADDRESS LIKE 192.168.1.20:7500"
        rows = slice(185, 215)  # the reason, under the field
    elif screen == "hosting":
        flow.start_online(0)
        assert flow.screen == "online_select"
    else:
        flow.online = OnlineLink(role=1, where="10.0.0.9:7500")
        flow.screen = "connecting"
        if screen == "connecting":
            flow.online.hint = "NO ANSWER YET AFTER 12 S: IS THE OTHER SIDE HOSTING? STILL TRYING"
            rows = slice(185, 215)
        elif screen == "rematch":
            flow.online.rematch = True
        else:
            flow.screen, flow.online.ended_why = "results", "OPPONENT LEFT"
            flow.message = "NO REPLAY: THE MATCH DID NOT FINISH"
            rows = slice(50, 80)  # the heading, in red
    frame = draw(target, flow)
    Image.fromarray(frame.astype(np.uint8)).save(tmp_path / f"{screen}.png")
    if screen in ("address", "connecting", "cut_short"):
        assert red_share(frame, rows) > 0.005, screen
    else:
        assert gold_share(frame, slice(0, 160)) > 0.004, screen


def test_the_online_menu_keeps_the_match_and_its_health_bars_in_view(
    target: Any, shipped_roster: dict[str, FighterDef]
) -> None:
    """START online opens a menu over a match that runs on: its HUD stays readable."""
    flow = Flow(shipped_roster)
    for _ in range(3):
        step(flow, Pad(punch=True))
    assert flow.screen == "match"
    flow.screen = "online_pause"
    frame = draw(target, flow)
    yellow = (np.abs(frame[:45] - np.array([250, 209, 46])).max(axis=2) < 40).mean()
    assert yellow > 0.05, f"no health bars above the menu (yellow share {yellow:.3f})"
    assert gold_share(frame, slice(50, 110)) > 0.004  # MENU


def _laid_out(flow: Flow, width: int = 1280, height: int = 720, atlas: Any = None) -> Any:
    """What the flow's screen lays over the scene, recorded (no GL; with `atlas`, text
    measured as the game's font draws it)."""
    from game.app.screens import draw_menu
    from tests.recording import Recording

    batch = Recording(atlas) if atlas is not None else Recording()
    view = flow.session.view if flow.session is not None else None
    draw_menu(batch, flow, default_bindings(), width, height, True, view)
    return batch


@pytest.mark.parametrize("fighter", range(5))
def test_the_select_descriptions_read_at_960x540_on_a_dark_panel(
    target: Any, shipped_roster: dict[str, FighterDef], fighter: int
) -> None:
    from game.looks import look_of

    flow = Flow(shipped_roster)
    step(flow, Pad(punch=True))  # 1P VS CPU
    flow.sides[0].fighter = fighter
    flow.sides[1].fighter = (fighter + 1) % len(shipped_roster)
    batch = _laid_out(flow, 960, 540, target.renderer.overlay.atlas)
    for side in flow.sides:
        fighter_id = flow.fighter_ids[side.fighter]
        words = look_of(fighter_id).description.split()
        assert words, fighter_id
        lines = [t for t in batch.texts if t[0].split() and t[0].split()[0] in words]
        lines = [t for t in lines if " ".join(t[0].split()) in " ".join(words)]
        assert lines, fighter_id
        for text, x, y, size in lines:
            assert size >= 20, (text, size)  # pixels, at 960x540
            behind = batch.boxes_behind(x, y + size / 2)
            dark = [b for b in behind if sum(b[4][:3]) < 0.5 and b[4][3] >= 0.6]
            assert dark, f"no dark band behind {text!r}"


def test_watch_does_not_say_choose_your_fighter(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    step(flow, Pad(down=True))
    step(flow, Pad(down=True))
    step(flow, Pad(punch=True))  # WATCH
    assert all(s.cpu for s in flow.sides)
    said = [t[0] for t in _laid_out(flow).texts]
    assert "CHOOSE YOUR FIGHTER" not in said and any("CPU VS CPU" in t for t in said)
    flow = Flow(roster)
    step(flow, Pad(punch=True))  # 1P VS CPU: the player chooses theirs
    assert "CHOOSE YOUR FIGHTER" in [t[0] for t in _laid_out(flow).texts]


def test_a_select_screen_line_keeps_off_the_side_labels(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    step(flow, Pad(punch=True))
    flow.message = "HERE COMES A NEW CHALLENGER!"
    batch = _laid_out(flow)
    (_, _, my, msize), *_ = [t for t in batch.texts if t[0] == flow.message]
    band = [b for b in batch.boxes_behind(640, my + msize / 2)]
    bottom = max([my + msize * 1.2, *(b[1] + b[3] for b in band)])
    label_top = min(t[2] for t in batch.texts if t[0] in ("P1", "CPU"))
    assert bottom <= label_top, (bottom, label_top)


def test_the_controls_heading_stands_clear_of_the_key_headers(
    roster: dict[str, FighterDef],
) -> None:
    flow = Flow(roster, screen="controls")
    texts = {t[0]: t for t in _laid_out(flow).texts}
    _, _, heading_y, heading_size = texts["CONTROLS"]
    _, _, keys_y, keys_size = texts["P1 KEYS"]
    assert keys_y >= heading_y + heading_size + 4  # a line's height and a gap
    assert texts["UP"][2] >= keys_y + keys_size + 4


def test_are_you_sure_is_drawn_with_no_chosen(roster: dict[str, FighterDef]) -> None:
    bindings = default_bindings()
    for screen, item, question in (
        ("title", "QUIT", "QUIT THE GAME?"),
        ("pause", "QUIT TO TITLE", "QUIT THE MATCH?"),
        ("online_pause", "LEAVE MATCH", "LEAVE THE MATCH?"),
    ):
        flow = Flow(roster, screen=screen)
        asked = menu_key(flow, bindings, True)
        flow.ask(item)
        assert menu_key(flow, bindings, True) != asked
        said = [t[0] for t in _laid_out(flow).texts]
        assert question in said and "> NO <" in said and "YES" in said, screen


def test_m_says_sound_off_on_screen(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    flow.key_named("mute")
    assert "SOUND OFF" in [t[0] for t in _laid_out(flow).texts]
