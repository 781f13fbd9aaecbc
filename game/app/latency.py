"""`bench --latency`: how long the engine takes from a key going down to the frame that
shows its move, in the real window loop.

A stand-in keyboard reports player 1's punch key down from a known instant (spread over
every phase of the frame), the real loop runs (poll, tick, draw, swap, frame cap), and the
probe notes when the first frame with the jab on screen was presented. What the OS and
the display add is outside: this is the engine's own share, which should be at most one
tick of waiting for the next poll plus drawing one frame.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Mapping

from game.app.controls import Bindings
from game.app.devices import KeyboardHalf
from game.app.flow import Flow, Side
from game.app.window import GameWindow, RunOptions
from game.sim.constants import ROUND_INTRO_TICKS, TICK_SECONDS
from game.sim.fighters import FighterDef

PRESS_EVERY_S = 0.7  # long enough for the jab to end and the fighter to be free again
HOLD_S = 0.05


def measure_latency(
    roster: Mapping[str, FighterDef], bindings: Bindings, *, presses: int = 24
) -> dict[str, float]:
    window = GameWindow(roster, bindings, RunOptions(size=(640, 360)))
    punch_keys = set(bindings.keys[0]["punch"])
    clock = time.perf_counter
    start = clock() + ROUND_INTRO_TICKS * TICK_SECONDS + 0.5
    # Press instants spread evenly over the phases of a 60 Hz frame.
    instants = [start + i * PRESS_EVERY_S + (i * 0.37 % 1.0) * TICK_SECONDS for i in range(presses)]
    pending = list(instants)
    results: list[float] = []
    ticks_after: list[int] = []

    def is_down(code: int) -> bool:
        now = clock()
        return code in punch_keys and any(t <= now < t + HOLD_S for t in instants)

    window.input.keyboard[0] = KeyboardHalf("latency probe", is_down, bindings.keys[0])
    flow = Flow(roster)
    flow.start_match(
        [Side(cpu=False, device=0, ready=True), Side(cpu=False, device=1, fighter=1, ready=True)]
    )

    def probe(flow: Flow, presented: float) -> None:
        if not pending or clock() > instants[-1] + 2.0:
            flow.quit = True
            return
        if flow.session is None:
            return
        # The frame just presented showed the match as it stands (the window extracts its
        # view after every tick that stepped it).
        fighter = flow.session.view.fighters[0]
        if fighter.pose == "jab_punch" and presented >= pending[0]:
            results.append(presented - pending.pop(0))
            ticks_after.append(fighter.frame - 1)

    try:
        window.run(flow, probe)
    finally:
        window.close()
    if not results:
        raise RuntimeError("no press was seen on screen")
    return {
        "presses": float(len(results)),
        "median_ms": round(statistics.median(results) * 1e3, 2),
        "max_ms": round(max(results) * 1e3, 2),
        # Ticks the move had already run when first shown: 0 = shown on its first tick.
        "ticks_late": float(max(ticks_after)),
    }
