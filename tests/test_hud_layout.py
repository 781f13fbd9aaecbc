"""The HUD's layout, read from the boxes and text it lays out (no GL: a recording batch)."""

from __future__ import annotations

from game.render.hud import (
    BAR_HEALTH,
    BAR_LOST,
    BAR_LOW,
    HeadSpot,
    draw_hud,
    draw_markers,
    hud_boxes,
)
from game.sim.fighters import FighterDef
from game.sim.state import new_game
from game.sim.view import MatchView, extract
from tests.recording import Atlas, Recording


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


def test_a_marker_keeps_off_the_hud_and_off_the_head(roster: dict[str, FighterDef]) -> None:
    """Over a head in the open: drawn over its highest point. Just beside a round win
    square: moved clear of it. A head up among the bars: beside the head, on the outer
    side (player 1 left, player 2 right). Nowhere clear: left out."""
    view = extract(new_game(roster, ("kiko", "bonbon")))
    width, height = 1280, 720
    boxes = hud_boxes(view, width, height, Atlas().measure)

    def drawn(spot: HeadSpot, player: int = 0) -> list[tuple[float, float, float, float]]:
        batch = Recording()
        spots = (spot, None) if player == 0 else (None, spot)
        draw_markers(batch, view, spots, width, height)  # type: ignore[arg-type]
        return [marker_box(t) for t in batch.texts]

    def marker_box(text: tuple[str, float, float, float]) -> tuple[float, float, float, float]:
        label, x, y, size = text
        w = Atlas().measure(label, size)
        return (x - w / 2, y, w, size)

    def overlaps(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
        across = a[0] < b[0] + b[2] and b[0] < a[0] + a[2]
        return across and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]

    (x, y, w, size), *more = drawn(HeadSpot(640, 400, 560, 720))
    assert not more and x + w / 2 == 640 and y + size <= 400  # above the highest point
    pip = boxes[2]  # player 1's first round win square, at its bar's inner end
    beside_pip = HeadSpot(round(pip[0] + pip[2] + 10), 122, 400, 620)
    (marker,) = drawn(beside_pip)
    assert not any(overlaps(marker, b) for b in boxes) and marker[1] + marker[3] <= 122
    for player, head in ((0, HeadSpot(300, 70, 220, 380)), (1, HeadSpot(900, 70, 820, 980))):
        (marker,) = drawn(head, player)  # up among the bars: beside the head
        assert not any(overlaps(marker, b) for b in boxes)
        assert not overlaps(marker, (head.left, head.y, head.right - head.left, 300))
        assert (marker[0] + marker[2] <= head.left) if player == 0 else (marker[0] >= head.right)
    assert drawn(HeadSpot(300, 40, 10, 600)) == []  # in the bar, the head as wide as it
    assert drawn(HeadSpot(640, 10, 500, 780)) == []  # off the top, the bars either side
