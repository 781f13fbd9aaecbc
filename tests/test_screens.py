"""The screens around the fight, drawn offscreen as the window draws them."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from game.app.controls import default_bindings
from game.app.devices import Pad
from game.app.flow import Flow
from game.app.screens import draw_screen, letterbox
from game.render.overlay import OverlayRenderer
from game.sim.fighters import FighterDef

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
