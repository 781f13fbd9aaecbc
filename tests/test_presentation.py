"""Presentation: effects keyed by their events, and a presentation that reads views only."""

from __future__ import annotations

import ast
import re
from pathlib import Path

from game.render.presentation import Presentation
from game.sim import events as ev
from game.sim.fighters import FighterDef
from game.sim.state import new_game
from game.sim.view import extract

GAME = Path(__file__).resolve().parent.parent / "game"
# Modules that draw a match: they take views, never the state itself.
VIEW_ONLY = ("render/renderer.py", "render/hud.py", "render/presentation.py")
VIEW_ONLY += ("render/offscreen.py", "render/bench.py", "app/screens.py")


def hit(tick: int, attacker: int) -> ev.Hit:
    return ev.Hit(tick, attacker, 1 - attacker, "jab_punch", "head", (0, 1, 0), (0, 0, 1), 8, False)


def test_a_cancelled_event_takes_its_particles_and_leaves_the_rest(
    roster: dict[str, FighterDef],
) -> None:
    view = extract(new_game(roster, ("kiko", "bonbon")))
    presentation = Presentation()
    taken_back, kept = hit(40, 0), ev.Block(40, 1, 0, "front_kick", (0.2, 0.9, 0.0))
    presentation.update(view, [taken_back, kept], ())
    keys = [p.key for p in presentation.particles]
    assert keys.count(taken_back.key) > 0 and keys.count(kept.key) > 0
    survivors = [p for p in presentation.particles if p.key == kept.key]

    presentation.update(view, (), [taken_back])
    assert all(p.key == kept.key for p in presentation.particles)
    assert presentation.particles == survivors  # the same particles, one tick older
    assert all(p.age == 2 for p in presentation.particles)


def test_a_re_fired_event_spawns_afresh_after_its_cancel(roster: dict[str, FighterDef]) -> None:
    """A rollback replaced the event (cancelled, and fired again by the re-simulated tick):
    its old particles go, new ones start."""
    view = extract(new_game(roster, ("kiko", "bonbon")))
    presentation = Presentation()
    blow = hit(12, 1)
    presentation.update(view, [blow], ())
    count = len(presentation.particles)
    presentation.update(view, [blow], [blow])
    assert len(presentation.particles) == count
    assert all(p.age == 1 for p in presentation.particles)


def test_render_and_app_never_read_sim_components() -> None:
    files = sorted((GAME / "render").glob("*.py")) + sorted((GAME / "app").glob("*.py"))
    assert len(files) > 10
    for path in files:
        source = path.read_text(encoding="utf-8")
        assert ".component(" not in source, f"{path.name} reads a component"
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module, *(f"{node.module}.{a.name}" for a in node.names)]
            else:
                continue
            assert "game.sim.components" not in names, f"{path.name} imports sim components"


def test_drawing_modules_take_no_game_state() -> None:
    for name in VIEW_ONLY:
        source = (GAME / name).read_text(encoding="utf-8")
        assert not re.search(r"\bGameState\b", source), f"{name} mentions GameState"
