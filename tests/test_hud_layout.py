"""The HUD's layout, read from the boxes and text it lays out (no GL: a recording batch)."""

from __future__ import annotations

from game.render.hud import (
    BAR_HEALTH,
    BAR_LOST,
    BAR_LOW,
    MARKER_SIZE_PX,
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


def test_a_marker_keeps_off_the_hud(roster: dict[str, FighterDef]) -> None:
    """Over a head in the open: drawn where asked. Just beside a round win square: moved
    clear of it. Under a health bar or the timer: left out (not pushed onto the head)."""
    view = extract(new_game(roster, ("kiko", "bonbon")))
    width, height = 1280, 720
    boxes = hud_boxes(view, width, height, Atlas().measure)
    bar_top = 34
    timer_x = width / 2

    def drawn(spot: tuple[float, float]) -> list[tuple[str, float, float, float]]:
        batch = Recording()
        draw_markers(batch, view, (spot, None), width, height)  # type: ignore[arg-type]
        return batch.texts

    assert [(t, x) for t, x, _, _ in drawn((640.0, 400.0))] == [("P1", 640.0)]
    pip = boxes[2]  # player 1's first round win square, at its bar's inner end
    beside = drawn((pip[0] + pip[2] + 10.0, bar_top + 26 + 14 + MARKER_SIZE_PX + 10 + 8))
    assert len(beside) == 1
    label, x, y, size = beside[0]
    w = Atlas().measure(label, size)
    marker = (x - w / 2, y, w, size)
    assert not any(
        marker[0] < b[0] + b[2] and b[0] < marker[0] + w and y < b[1] + b[3] and b[1] < y + size
        for b in boxes
    )
    assert drawn((200.0, 90.0)) == []  # the marker would be on player 1's bar
    assert drawn((timer_x, 120.0)) == []  # on the timer
    assert drawn((640.0, 20.0)) == []  # off the top
