"""The renderer draws between two views: position, facing and head scale S' blended.

Each check draws a blend at alpha 0.5 and the view it should equal (the midpoint, built
by hand from values exact in binary), under one fixed camera, and demands identical
bytes; and that the blend differs from both ends, so the check can fail.
"""

from __future__ import annotations

import math
from typing import Any

import pytest
from PIL import Image

from game.render.presentation import CameraRig, Presentation
from game.render.renderer import DrawOptions
from game.sim.fighters import FighterDef
from game.sim.state import new_game
from game.sim.view import FighterView, MatchView, extract

WORLD = DrawOptions(overlay=False)
# One camera for every picture here: the default one follows the view's own positions.
CAMERA = CameraRig((0.0, 1.3, 4.6), (0.0, 0.62, 0.0))


@pytest.fixture(scope="module")
def base(roster: dict[str, FighterDef]) -> MatchView:
    return extract(new_game(roster, ("kiko", "bonbon"), seed=3))


def with_p1(view: MatchView, **changes: Any) -> MatchView:
    fighter: FighterView = view.fighters[0]._replace(**changes)
    return view._replace(fighters=(fighter, view.fighters[1]))


def picture(
    target: Any, view: MatchView, previous: MatchView | None = None, alpha: float = 1.0
) -> bytes:
    image: Image.Image = target.frame(
        view, Presentation(camera=CAMERA), WORLD, alpha=alpha, previous=previous
    )
    return image.tobytes()


def test_half_way_between_two_views_is_the_midpoint(target: Any, base: MatchView) -> None:
    before = with_p1(base, position=(-0.75, 0.0, 0.0), head_scale=(1.0, 1.0, 1.0))
    after = with_p1(base, position=(-0.25, 0.5, 0.0), head_scale=(1.5, 0.5, 1.25))
    mid = with_p1(base, position=(-0.5, 0.25, 0.0), head_scale=(1.25, 0.75, 1.125))
    # The pose is sampled half a frame back in both pictures (mid blended with itself).
    blended = picture(target, after, before, 0.5)
    assert blended == picture(target, mid, mid, 0.5)
    assert blended != picture(target, after, after, 0.5)
    assert blended != picture(target, before, before, 0.5)


def test_head_scale_is_blended(target: Any, base: MatchView) -> None:
    """Same place, only S' differs: the head is drawn half squashed half way."""
    round_head = with_p1(base, head_scale=(1.0, 1.0, 1.0))
    squashed = with_p1(base, head_scale=(1.5, 0.5, 1.5))
    half = with_p1(base, head_scale=(1.25, 0.75, 1.25))
    blended = picture(target, squashed, round_head, 0.5)
    assert blended == picture(target, half, half, 0.5)
    assert blended != picture(target, squashed, squashed, 0.5)


def test_facing_is_a_normalised_blend(target: Any, base: MatchView) -> None:
    east = with_p1(base, facing=(1.0, 0.0))
    north = with_p1(base, facing=(0.0, 1.0))
    length = math.hypot(0.5, 0.5)  # the blend's length before it is normalised
    between = with_p1(base, facing=(0.5 / length, 0.5 / length))
    blended = picture(target, north, east, 0.5)
    assert blended == picture(target, between, between, 0.5)
    assert blended != picture(target, north, north, 0.5)


def test_alpha_one_or_no_previous_draws_the_view_itself(target: Any, base: MatchView) -> None:
    before = with_p1(base, position=(-0.75, 0.0, 0.0))
    exact = picture(target, base)
    assert picture(target, base, before, 1.0) == exact
    # With nothing to blend from, alpha changes nothing (not even the pose's frame).
    assert picture(target, base, None, 0.3) == exact
    assert picture(target, base, before, 0.3) != exact


def _fighter_pixels(target: Any, view: MatchView, player: int, rig: CameraRig) -> Any:
    """Where player's fighter is drawn: the pixels that change when it is taken away."""
    import numpy as np

    away = view.fighters[player]._replace(position=(0.0, -40.0, 0.0))
    fighters = list(view.fighters)
    fighters[player] = away
    gone = view._replace(fighters=(fighters[0], fighters[1]))
    shown = np.asarray(target.frame(view, Presentation(camera=rig), WORLD), dtype=np.int16)
    hidden = np.asarray(target.frame(gone, Presentation(camera=rig), WORLD), dtype=np.int16)
    return np.abs(shown - hidden).max(axis=2) > 8


@pytest.mark.parametrize("pair", [("purin", "tetsu"), ("tetsu", "purin")])
def test_the_markers_know_the_highest_point_of_each_head(
    target: Any, shipped_roster: dict[str, FighterDef], pair: tuple[str, str]
) -> None:
    """Purin's cherry and Tetsu's antenna included: the head's highest point on screen
    is the topmost drawn pixel of that fighter (read from the picture), in its column,
    and the head's reach left and right lies within the fighter's drawn columns."""
    import numpy as np

    from game.render.presentation import camera_target
    from game.render.renderer import view_projection

    view = extract(new_game(shipped_roster, pair))
    rig = camera_target(view)
    size = target.size
    for player in (0, 1):
        spot = target.renderer.head_on_screen(
            view.fighters[player], 1.0, view_projection(rig, size), size
        )
        assert spot is not None
        drawn = _fighter_pixels(target, view, player, rig)
        rows, columns = np.nonzero(drawn.any(axis=1))[0], np.nonzero(drawn.any(axis=0))[0]
        top = rows.min()
        assert top - 2 <= spot.y <= top + 2, (pair[player], spot, top)
        top_columns = np.nonzero(drawn[top])[0]
        assert top_columns.min() - 3 <= spot.x <= top_columns.max() + 3, (spot, top_columns)
        assert columns.min() - 2 <= spot.left < spot.x < spot.right <= columns.max() + 2


def test_a_taller_hat_raises_the_head_top(shipped_roster: dict[str, FighterDef]) -> None:
    """Nothing per fighter: the head's highest point is the model's own, so a new model
    with something taller on its head joint (a hat's point, 30 cm up) reaches that high;
    what hangs on another joint does not count."""
    import numpy as np

    from game.render.model import FighterModel, load_model
    from game.sim.skeleton import JOINT_INDEX

    model = load_model(shipped_roster["kiko"])
    top = float(model.head_points[:, 1].max())
    assert 0.25 < top < 0.35  # a round head, nothing on it
    hat, hand = np.zeros((1, 10), dtype=np.float32), np.zeros((1, 10), dtype=np.float32)
    hat[0, 1], hat[0, 9] = top + 0.3, JOINT_INDEX["head"]
    hand[0, 1], hand[0, 9] = 2.0, JOINT_INDEX[next(j for j in JOINT_INDEX if j != "head")]
    tall = FighterModel(np.concatenate([model.vertices, hat, hand]), model.indices, model.source)
    assert float(tall.head_points[:, 1].max()) == pytest.approx(top + 0.3)
    assert len(tall.head_points) == len(model.head_points) + 1
