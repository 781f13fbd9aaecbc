"""Golden screenshots of the named scenes, and proof that the tolerance can catch a change.

Tolerance (tests/images.py): a pixel differs when a channel is off by more than 16/255;
at most 0.2% of the pixels may differ. On failure the actual image and a diff image are
written to tests/output/. The shock scenes are drawn without the HUD and effects, so that
their goldens show the struck head (tests/images.py, `draw_golden`). Regenerate with
`.venv/bin/python scripts/update_goldens.py`.
"""

from __future__ import annotations

from typing import Any

import pytest
from PIL import Image

from game.render.scenes import SCENES
from game.sim.fighters import FighterDef
from tests.images import (
    GOLDEN_DIR,
    HEAD_SCENES,
    SHARE_TOLERANCE,
    differing_share,
    draw_golden,
    matches,
    write_failure,
)


def render(
    target: Any, shipped_roster: dict[str, FighterDef], scene: str, **changes: bool
) -> Image.Image:
    return draw_golden(target, shipped_roster, scene, **changes)


@pytest.mark.parametrize("scene", list(SCENES))
def test_scene_matches_its_golden(
    target: Any, shipped_roster: dict[str, FighterDef], scene: str
) -> None:
    golden = Image.open(GOLDEN_DIR / f"{scene}.png")
    actual = render(target, shipped_roster, scene)
    if not matches(actual, golden):
        diff = write_failure(scene, actual, golden)
        share, _ = differing_share(actual, golden)
        pytest.fail(
            f"{scene}: {share:.2%} of pixels differ (allowed {SHARE_TOLERANCE:.2%}); see {diff}"
        )


def test_rendering_is_deterministic(target: Any, shipped_roster: dict[str, FighterDef]) -> None:
    a = render(target, shipped_roster, "shock-front")
    b = render(target, shipped_roster, "shock-front")
    assert a.tobytes() == b.tobytes()


@pytest.mark.parametrize("scene", HEAD_SCENES)
def test_tolerance_catches_a_head_that_does_not_squash(
    target: Any, shipped_roster: dict[str, FighterDef], scene: str
) -> None:
    golden = Image.open(GOLDEN_DIR / f"{scene}.png")
    flat = render(target, shipped_roster, scene, shock_scale=False)
    share, _ = differing_share(flat, golden)
    assert share > SHARE_TOLERANCE * 5, share


def test_head_scenes_show_no_hud_or_effects(
    target: Any, shipped_roster: dict[str, FighterDef]
) -> None:
    """The shock goldens are drawn bare: with the HUD and the impact stars, the very same
    moment would not match them."""
    for scene in HEAD_SCENES:
        director = SCENES[scene](shipped_roster)
        assert director.presentation.particles, f"{scene}: no stars to leave out"
        full = target.frame(director.view, director.presentation)
        share, _ = differing_share(full, Image.open(GOLDEN_DIR / f"{scene}.png"))
        assert share > SHARE_TOLERANCE * 5, (scene, share)


def test_tolerance_catches_a_missing_shield(
    target: Any, shipped_roster: dict[str, FighterDef]
) -> None:
    golden = Image.open(GOLDEN_DIR / "shield.png")
    bare = render(target, shipped_roster, "shield", shields=False)
    share, _ = differing_share(bare, golden)
    assert share > SHARE_TOLERANCE * 5, share


def test_shield_is_screen_door_dithered_not_blended(
    target: Any, shipped_roster: dict[str, FighterDef]
) -> None:
    """Where the shield covers the defender, about half the pixels are the defender's own."""
    import numpy as np

    with_shield = np.asarray(render(target, shipped_roster, "shield"), dtype=np.int16)
    without = np.asarray(render(target, shipped_roster, "shield", shields=False), dtype=np.int16)
    changed = np.abs(with_shield - without).max(axis=2) > 0
    ys, xs = np.nonzero(changed)
    assert len(xs) > 500  # the shield is there
    # Inside the shield's bounding box, a 4x4 ordered pattern keeps some pixels untouched.
    box = changed[ys.min() : ys.max() + 1, xs.min() : xs.max() + 1]
    kept = 1.0 - box.mean()
    assert 0.25 < kept < 0.85, kept
    # And the touched pixels are shield-coloured, not a blend of shield and fighter.
    touched = with_shield[changed]
    assert (touched[:, 2] >= touched[:, 0]).mean() > 0.9  # blue-white, not the fighter's
