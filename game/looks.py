"""How a fighter looks and is described on screen: `assets/looks/ID.toml`, presentation only.

The simulation never reads these files (a replay does not depend on them), so they live
apart from the fighter files. Each is optional, and so is each field:

    description = "one line for the select screen"
    [alt_colors]            # the second colour scheme (player 2 in a mirror match)
    "345cc4" = "2e8c4a"     # a model vertex colour (hex RGB) = what it becomes

A file that cannot be used raises `AssetError` naming the file and field, as the fighter
files do.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass, field
from pathlib import Path

from game.paths import LOOKS_DIR
from game.sim.tables import AssetError, Table, load_toml

MAX_LOOK_BYTES = 64 * 1024
MAX_DESCRIPTION_CHARS = 90  # one line on the select screen
HEX_COLOR = re.compile(r"[0-9a-fA-F]{6}")

RGB = tuple[int, int, int]


@dataclass(frozen=True)
class Look:
    description: str = ""
    # The second colour scheme: model vertex colour (0-255 RGB) -> its replacement.
    alt_colors: dict[RGB, RGB] = field(default_factory=dict)


def _rgb(path: Path, where: str, text: object) -> RGB:
    if not isinstance(text, str) or not HEX_COLOR.fullmatch(text):
        raise AssetError(f'{path}: {where}: expected a hex colour like "345cc4", got {text!r}')
    return (int(text[0:2], 16), int(text[2:4], 16), int(text[4:6], 16))


def load_look(path: Path) -> Look:
    """Read and check one look file; a missing file is the plain look (no description,
    no second scheme)."""
    if not path.is_file():
        return Look()
    if path.stat().st_size > MAX_LOOK_BYTES:
        raise AssetError(f"{path}: larger than {MAX_LOOK_BYTES} bytes")
    top = Table(path, "", load_toml(path))
    description = top.string("description").strip() if top.has("description") else ""
    if len(description) > MAX_DESCRIPTION_CHARS:
        raise top.error("description", f"longer than {MAX_DESCRIPTION_CHARS} characters")
    colors: dict[RGB, RGB] = {}
    if top.has("alt_colors"):
        table = top.table("alt_colors")
        for key, value in table.data.items():
            where = f"alt_colors.{key}"
            colors[_rgb(path, where, key)] = _rgb(path, where, value)
    top.finish()
    return Look(description, colors)


@functools.cache
def look_of(fighter_id: str, looks_dir: Path = LOOKS_DIR) -> Look:
    """The look of fighter `fighter_id` (read once: the files do not change while the
    game runs)."""
    return load_look(looks_dir / f"{fighter_id}.toml")
