"""The HUD's layout, read from the boxes and text it lays out (no GL: a recording batch)."""

from __future__ import annotations

from dataclasses import dataclass, field

from game.render.hud import BAR_HEALTH, BAR_LOST, BAR_LOW, draw_hud
from game.sim.fighters import FighterDef
from game.sim.state import new_game
from game.sim.view import MatchView, extract


@dataclass
class Recording:
    """Stands in for an OverlayBatch: keeps every box and text line laid out."""

    boxes: list[tuple[float, float, float, float, tuple[float, ...]]] = field(default_factory=list)
    texts: list[tuple[str, float, float, float]] = field(default_factory=list)

    def box(self, x: float, y: float, w: float, h: float, color: tuple[float, ...]) -> None:
        self.boxes.append((x, y, w, h, color))

    def text(
        self, text: str, x: float, y: float, size: float, *args: object, **kw: object
    ) -> float:
        self.texts.append((text, x, y, size))
        return 0.0


def with_health(view: MatchView, shares: tuple[float, float]) -> MatchView:
    fighters = tuple(
        f._replace(health=round(f.max_health * share))
        for f, share in zip(view.fighters, shares, strict=True)
    )
    return view._replace(fighters=(fighters[0], fighters[1]))


def test_what_is_left_of_a_health_bar_stays_at_the_outer_edge(
    roster: dict[str, FighterDef],
) -> None:
    """Half health: P1's yellow segment starts at its bar's left end, P2's ends at its
    bar's right end; the red (lost) part lies towards the timer."""
    view = with_health(extract(new_game(roster, ("kiko", "bonbon"))), (0.5, 0.5))
    width = 1280
    batch = Recording()
    draw_hud(batch, view, width, 720)  # type: ignore[arg-type]
    lost = [b for b in batch.boxes if b[4] == BAR_LOST]
    left = [b for b in batch.boxes if b[4] in (BAR_HEALTH, BAR_LOW)]
    assert len(lost) == 2 and len(left) == 2
    for player, ((bx, _, bw, _, _), (fx, _, fw, _, _)) in enumerate(zip(lost, left, strict=True)):
        assert abs(fw - bw / 2) < 1e-6
        if player == 0:
            assert fx == bx  # touches the left (outer) edge
            assert fx + fw < width / 2
        else:
            assert abs((fx + fw) - (bx + bw)) < 1e-6  # touches the right (outer) edge
            assert fx > width / 2
