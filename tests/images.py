"""Golden images: how each is drawn, the comparison with a stated tolerance, and what a
failure leaves behind.

Tolerance: a pixel differs when any channel is off by more than CHANNEL_TOLERANCE (of 255);
an image matches when at most SHARE_TOLERANCE of its pixels differ. Two renders on Mesa
llvmpipe are byte-identical; the slack is for other Mesa builds. A failure writes the
actual image and a diff (differing pixels in red over a dimmed copy) to tests/output/.

The shock scenes' goldens test the struck head, so they are drawn without the HUD and
with no presentation state: no impact stars (drawn over everything, the head included),
no camera shake, and the camera where `camera_target(state)` puts it. The other scenes
are drawn as the game draws them. `draw_golden` is the one way both the golden tests and
scripts/update_goldens.py draw them.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image

from game.render.renderer import DrawOptions
from game.render.scenes import SCENES
from game.sim.fighters import FighterDef

GOLDEN_DIR = Path(__file__).resolve().parent / "golden"
OUTPUT_DIR = Path(__file__).resolve().parent / "output"
GOLDEN_SIZE = (640, 360)
CHANNEL_TOLERANCE = 16
SHARE_TOLERANCE = 0.002
# Scenes whose golden shows the struck head alone: no HUD, no effects.
HEAD_SCENES = ("shock-top", "shock-side", "shock-front")


def draw_golden(
    target: Any, roster: Mapping[str, FighterDef], scene: str, **changes: bool
) -> Image.Image:
    """The scene's golden picture on `target` (an OffscreenTarget); `changes` switch
    DrawOptions fields (`shock_scale=False`) for the tests that prove the tolerance."""
    director = SCENES[scene](roster)
    head_only = scene in HEAD_SCENES
    options = dataclasses.replace(DrawOptions(overlay=not head_only), **changes)
    presentation = None if head_only else director.presentation
    image: Image.Image = target.frame(director.view, presentation, options)
    return image


def differing_share(actual: Image.Image, expected: Image.Image) -> tuple[float, np.ndarray]:
    a = np.asarray(actual.convert("RGB"), dtype=np.int16)
    b = np.asarray(expected.convert("RGB"), dtype=np.int16)
    if a.shape != b.shape:
        return 1.0, np.ones(a.shape[:2], dtype=bool)
    mask = np.abs(a - b).max(axis=2) > CHANNEL_TOLERANCE
    return float(mask.mean()), mask


def matches(actual: Image.Image, expected: Image.Image) -> bool:
    share, _ = differing_share(actual, expected)
    return share <= SHARE_TOLERANCE


def write_failure(name: str, actual: Image.Image, expected: Image.Image) -> Path:
    """Save `name.actual.png` and `name.diff.png`; returns the diff's path."""
    OUTPUT_DIR.mkdir(exist_ok=True)
    actual.save(OUTPUT_DIR / f"{name}.actual.png")
    _, mask = differing_share(actual, expected)
    base = np.asarray(actual.convert("RGB"), dtype=np.float32) * 0.35
    if mask.shape == base.shape[:2]:
        base[mask] = (255.0, 0.0, 0.0)
    diff_path = OUTPUT_DIR / f"{name}.diff.png"
    Image.fromarray(base.astype(np.uint8)).save(diff_path)
    return diff_path
