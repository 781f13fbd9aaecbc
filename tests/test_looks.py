"""Looks: descriptions and second colour schemes, and who wears which in a mirror match."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from game.looks import load_look, look_of
from game.render.hud import PLAYER_COLORS
from game.render.model import load_model, recolored
from game.render.renderer import DrawOptions
from game.sim.fighters import FighterDef
from game.sim.state import new_game
from game.sim.tables import AssetError
from game.sim.view import ShieldView, extract


def test_player_2_wears_the_second_colours_only_in_a_mirror_match(
    roster: dict[str, FighterDef],
) -> None:
    mirror = extract(new_game(roster, ("kiko", "kiko")))
    assert [f.palette for f in mirror.fighters] == [0, 1]
    mixed = extract(new_game(roster, ("kiko", "bonbon")))
    assert [f.palette for f in mixed.fighters] == [0, 0]


def test_every_shipped_fighter_has_a_description_and_a_second_scheme_that_changes_it(
    shipped_roster: dict[str, FighterDef],
) -> None:
    for fighter_id, fighter in shipped_roster.items():
        look = look_of(fighter_id)
        assert look.description
        model = load_model(fighter)
        alt = recolored(model, look.alt_colors)
        colors = {tuple(c) for c in np.rint(model.vertices[:, 6:9] * 255).astype(int)}
        # Each colour the scheme names is one the model has (not a typo that does nothing).
        assert set(look.alt_colors) <= colors, fighter_id
        changed = np.any(alt.vertices[:, 6:9] != model.vertices[:, 6:9], axis=1).mean()
        assert changed > 0.05, (fighter_id, changed)


def test_a_missing_look_is_plain_and_a_bad_one_names_file_and_field(tmp_path: Path) -> None:
    assert load_look(tmp_path / "nobody.toml").alt_colors == {}
    bad = tmp_path / "bad.toml"
    bad.write_text('[alt_colors]\n"345cc4" = "blue"\n', encoding="utf-8")
    with pytest.raises(AssetError, match=r"bad.toml: alt_colors.345cc4"):
        load_look(bad)
    typo = tmp_path / "typo.toml"
    typo.write_text('descripton = "x"\n', encoding="utf-8")
    with pytest.raises(AssetError, match="unknown field"):
        load_look(typo)


def _share(pixels: np.ndarray, color: tuple[float, float, float]) -> float:
    """Share of pixels within a small distance of `color` (0-1 RGB)."""
    rgb = pixels[..., :3].astype(float) / 255.0
    return float((np.abs(rgb - np.asarray(color)).max(axis=2) < 0.12).mean())


def test_markers_shields_and_second_colours_tell_the_players_apart(
    target: Any, roster: dict[str, FighterDef]
) -> None:
    view = extract(new_game(roster, ("kiko", "kiko")))
    shape = roster["kiko"].shield_shape(False)
    guarded = view._replace(
        fighters=(
            view.fighters[0]._replace(shield=ShieldView(shape, False, 0.0)),
            view.fighters[1],
        ),
    )
    hud = DrawOptions(markers=False)
    plain = np.asarray(target.frame(view, None, hud))
    marked = np.asarray(target.frame(view, None, DrawOptions()))
    shielded = np.asarray(target.frame(guarded, None, hud))
    red, blue = PLAYER_COLORS[0][:3], PLAYER_COLORS[1][:3]
    # The markers: P1 red on the left half, P2 blue on the right, nothing else changed below.
    half = plain.shape[1] // 2
    assert _share(marked[:, :half], red) > _share(plain[:, :half], red) + 1e-4
    assert _share(marked[:, half:], blue) > _share(plain[:, half:], blue) + 1e-4
    # Player 1's shield is drawn in player 1's colour.
    changed = np.abs(shielded.astype(int) - plain.astype(int)).max(axis=2) > 30
    assert changed.mean() > 0.002
    tint = shielded[changed][:, :3].astype(float).mean(axis=0)
    assert tint[0] > tint[2], tint  # red over blue
    # In the mirror match player 2 wears other colours: swap the palette and it changes.
    same = view._replace(fighters=(view.fighters[0], view.fighters[1]._replace(palette=0)))
    assert not np.array_equal(np.asarray(target.frame(same, None, hud)), plain)
