"""What the screen shows, as one line of text: for scripts and tests that drive the real
window (`--status`), so that they wait for the game to show something instead of
sleeping a fixed time and hoping it has.

The window writes a line each time it changes (never once per frame): the screen, the
cursor, who has picked on the select screen, the match's round and phase, the attract
matches played so far, and the screen's message. Read-only: it looks at the flow and
the match's view after a tick, as the screens do.
"""

from __future__ import annotations

from typing import TextIO

from game.app.flow import Flow
from game.app.menus import CONFIRM_ITEMS


def status_line(flow: Flow) -> str:
    """`screen=select cursor=0 picked=10 round=- phase=- attract=0 message=...`, with
    `confirm=QUIT:NO` after the cursor while an "are you sure" is open."""
    picked = "".join("1" if side.ready else "0" for side in flow.sides) or "-"
    view = flow.session.view if flow.session is not None else None
    round_ = str(view.round) if view is not None else "-"
    phase = view.phase if view is not None else "-"
    message = " ".join(flow.message.split()) or "-"
    # An "are you sure" open over the screen: the item that asked, and the answer chosen.
    asking = (
        f" confirm={flow.confirming.replace(' ', '_')}:{CONFIRM_ITEMS[flow.confirm_answer]}"
        if flow.confirming
        else ""
    )
    return (
        f"screen={flow.screen} cursor={flow.cursor}{asking} picked={picked} round={round_} "
        f"phase={phase} attract={flow.attract_count} message={message}"
    )


class StatusReport:
    """Writes `status_line(flow)` to `stream` whenever it differs from the last one."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream
        self.last = ""

    def update(self, flow: Flow) -> None:
        line = status_line(flow)
        if line != self.last:
            self.last = line
            self.stream.write(f"status {line}\n")
            self.stream.flush()
