"""The status line a scripted window run prints (`--status`): it says what the screen
shows and changes only when that does, so tests can wait on it."""

from __future__ import annotations

import io

from game.app.flow import Flow
from game.app.menus import TITLE_ITEMS
from game.app.status import StatusReport, status_line
from game.sim.fighters import FighterDef
from tests.pads import DOWN, NONE, PUNCH
from tests.test_flow import press


def test_the_status_line_follows_the_screens(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    assert status_line(flow).startswith("screen=title cursor=0 picked=- round=- phase=-")
    press(flow, PUNCH)  # 1P VS CPU
    assert status_line(flow).startswith("screen=select cursor=0 picked=00 ")
    press(flow, PUNCH)  # player 1 ready
    assert " picked=10 " in status_line(flow)
    press(flow, PUNCH)  # the CPU's side too: the match
    assert status_line(flow).startswith("screen=match cursor=0 picked=11 round=1 phase=intro")


def test_an_are_you_sure_is_in_the_status_line(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    for _ in range(TITLE_ITEMS.index("QUIT")):
        press(flow, DOWN)
    press(flow, PUNCH)
    assert status_line(flow).startswith("screen=title cursor=7 confirm=QUIT:NO ")


def test_a_line_is_written_only_when_the_screen_changes(roster: dict[str, FighterDef]) -> None:
    flow = Flow(roster)
    out = io.StringIO()
    report = StatusReport(out)
    for _ in range(30):
        flow.tick([NONE, NONE])
        report.update(flow)
    press(flow, DOWN)
    report.update(flow)
    lines = out.getvalue().splitlines()
    assert lines == [
        "status screen=title cursor=0 picked=- round=- phase=- attract=0 message=-",
        "status screen=title cursor=1 picked=- round=- phase=- attract=0 message=-",
    ]
