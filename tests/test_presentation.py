"""Presentation: effects keyed by their events, and a presentation that reads views only."""

from __future__ import annotations

import ast
import dataclasses
import math
import re
from pathlib import Path

from game.render.presentation import (
    CAPTION_TICKS,
    COUNTER_WORD,
    ESCAPE_WORD,
    MAX_OFF_SIDE_DEG,
    THROW_WORD,
    CameraRig,
    Presentation,
    camera_target,
)
from game.sim import events as ev
from game.sim.fighters import FighterDef
from game.sim.state import new_game
from game.sim.view import MatchView, extract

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


def test_a_throw_and_an_escape_are_captioned_on_their_players_sides(
    roster: dict[str, FighterDef],
) -> None:
    view = extract(new_game(roster, ("kiko", "bonbon")))
    presentation = Presentation()
    grab = ev.Throw(50, 1, 0, "throw", (0.0, 0.0, 0.0))
    presentation.update(view, [grab], ())
    assert [(c.text, c.player) for c in presentation.captions] == [(THROW_WORD, 1)]
    broke = ev.ThrowEscape(55, 1, 0, "throw")
    presentation.update(view, [broke], ())
    words = {(c.text, c.player) for c in presentation.captions}
    assert words == {(THROW_WORD, 1), (ESCAPE_WORD, 0)}
    # A rollback that takes the escape back takes its word; the throw's fades out.
    presentation.update(view, (), [broke])
    assert [(c.text, c.player) for c in presentation.captions] == [(THROW_WORD, 1)]
    alphas = []
    for _ in range(CAPTION_TICKS):
        alphas += [c.alpha() for c in presentation.captions]
        presentation.update(view, (), ())
    assert presentation.captions == []
    assert alphas[0] == 1.0 and alphas[-1] < 1.0
    assert alphas == sorted(alphas, reverse=True)


def test_a_counter_hit_is_captioned_and_rings_red_and_a_rollback_takes_both(
    roster: dict[str, FighterDef],
) -> None:
    view = extract(new_game(roster, ("kiko", "bonbon")))
    plain, counter = Presentation(), Presentation()
    plain.update(view, [hit(30, 0)], ())
    blow = dataclasses.replace(hit(30, 0), counter=True)
    counter.update(view, [blow], ())
    assert plain.captions == []
    assert [(c.text, c.player) for c in counter.captions] == [(COUNTER_WORD, 0)]
    red = [p for p in counter.particles if p.color[0] > 0.9 and p.color[1] < 0.5]
    assert red and len(counter.particles) == len(plain.particles) + len(red)
    counter.update(view, (), [blow])
    assert counter.captions == [] and counter.particles == []
    behind = Presentation()
    behind.update(view, [dataclasses.replace(hit(31, 1), flank="back")], ())
    assert [(c.text, c.player) for c in behind.captions] == [("BACK HIT", 1)]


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


def _placed(view: MatchView, a: tuple[float, float], b: tuple[float, float]) -> MatchView:
    """The fighters at `a` and `b` on the floor, facing each other (as the sim keeps them)."""
    p1, p2 = view.fighters
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    fx, fz = (b[0] - a[0]) / length, (b[1] - a[1]) / length
    return view._replace(
        fighters=(
            p1._replace(position=(a[0], 0.0, a[1]), facing=(fx, fz)),
            p2._replace(position=(b[0], 0.0, b[1]), facing=(-fx, -fz)),
        ),
    )


def _along_and_side(rig: CameraRig, view: MatchView) -> tuple[float, float, float]:
    """The eye's offset from the fighters' midpoint along the line P1 -> P2 and across it,
    and half the separation."""
    (ax, _, az), (bx, _, bz) = (f.position for f in view.fighters)
    sep = math.hypot(bx - ax, bz - az)
    dx, dz = (bx - ax) / sep, (bz - az) / sep
    ex, ez = rig.eye[0] - (ax + bx) / 2, rig.eye[2] - (az + bz) / 2
    return ex * dx + ez * dz, ex * -dz + ez * dx, sep / 2


def test_the_camera_looks_from_the_side_never_over_a_shoulder(
    roster: dict[str, FighterDef],
) -> None:
    base = extract(new_game(roster, ("kiko", "bonbon")))
    for a, b in (((-1.0, 0.0), (1.0, 0.0)), ((-0.3, 0.1), (0.4, -0.2)), ((1.0, 1.0), (-1.0, 0.5))):
        view = _placed(base, a, b)
        rig = camera_target(view)
        along, side, _ = _along_and_side(rig, view)
        assert side > 2.5  # well out to the side: player 1 on the left of the screen
        # Turned towards player 1 enough to see the shields, never round behind anyone.
        off_side = math.degrees(math.atan2(along, side))
        assert -MAX_OFF_SIDE_DEG < off_side < -10.0, off_side
        # Aimed at the point between them, at the height blows land.
        assert math.isclose(rig.target[0], (a[0] + b[0]) / 2)
        assert 0.4 < rig.target[1] < 0.9


def test_the_camera_pulls_out_when_a_ring_out_is_near(roster: dict[str, FighterDef]) -> None:
    base = extract(new_game(roster, ("kiko", "bonbon")))
    edge = base.ring_half_size_m
    middle = camera_target(_placed(base, (-0.4, 0.0), (0.4, 0.0)))
    at_edge = camera_target(_placed(base, (edge - 1.0, 0.0), (edge - 0.2, 0.0)))

    def distance(rig: CameraRig) -> float:
        return math.dist(rig.eye, rig.target)

    assert distance(at_edge) > distance(middle) + 1.0


def test_the_camera_moves_smoothly_even_when_the_fighters_swap_sides(
    roster: dict[str, FighterDef],
) -> None:
    base = extract(new_game(roster, ("kiko", "bonbon")))
    presentation = Presentation()
    presentation.update(_placed(base, (-0.5, 0.0), (0.5, 0.0)), (), ())
    swapped = _placed(base, (0.5, 0.0), (-0.5, 0.0))
    last = presentation.camera
    assert last is not None
    for _ in range(200):
        presentation.update(swapped, (), ())
        rig = presentation.camera
        assert rig is not None
        assert math.dist(rig.eye, last.eye) < 0.25  # no jump from one tick to the next
        # It orbits: the eye keeps its distance instead of cutting through the fighters.
        assert math.dist(rig.eye[::2], rig.target[::2]) > 2.5
        last = rig
    _, side, _ = _along_and_side(last, swapped)
    assert side > 2.5  # settled on the side where player 1 is on the left again


def test_fighters_on_top_of_each_other_keep_the_camera_on_its_side(
    roster: dict[str, FighterDef],
) -> None:
    """A cross-up or a fall can put one almost on the other: the way they face decides."""
    base = extract(new_game(roster, ("kiko", "bonbon")))
    apart = camera_target(_placed(base, (-0.5, 0.0), (0.5, 0.0)))
    p1, p2 = base.fighters
    overlapping = base._replace(
        fighters=(
            p1._replace(position=(0.0, 0.0, 0.0), facing=(1.0, 0.0)),
            p2._replace(position=(-0.01, 0.0, 0.004), facing=(-1.0, 0.0)),
        ),
    )
    close = camera_target(overlapping)
    assert close.eye[2] > 2.5 and apart.eye[2] > 2.5  # both from +z: player 1 still left
