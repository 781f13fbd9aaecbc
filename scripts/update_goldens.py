"""Regenerate the golden screenshots in tests/golden/ from the named scenes.

Run `.venv/bin/python scripts/update_goldens.py`, then look at every PNG it wrote before
committing them: a golden is only as good as the picture in it. Each is drawn as the golden
tests draw it (`tests.images.draw_golden`: the shock scenes without the HUD and effects).
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from game.render.offscreen import OffscreenTarget, save_png  # noqa: E402
from game.render.scenes import SCENES  # noqa: E402
from game.sim.fighters import load_roster  # noqa: E402
from tests.images import GOLDEN_DIR, GOLDEN_SIZE, draw_golden  # noqa: E402


def main() -> None:
    roster = load_roster()
    target = OffscreenTarget(roster, GOLDEN_SIZE)
    GOLDEN_DIR.mkdir(exist_ok=True)
    for name in SCENES:
        path = GOLDEN_DIR / f"{name}.png"
        save_png(draw_golden(target, roster, name), path)
        print(f"wrote {path.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
