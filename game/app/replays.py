"""Saved replays: every match played in the window can be kept and watched again.

Replays go to `$XDG_DATA_HOME/chibi-shock/replays/` (`~/.local/share/chibi-shock/...`
when unset), one file per match, named for when it was played, who fought and who won:
`2026-12-14_1530-12_kiko-vs-tetsu_kiko-wins.replay.json`; in a mirror match the winner
is named with its side, `kiko-vs-kiko_kiko-p2-wins`. Writing goes through
`replay.save_replay` (a temporary file renamed into place), so a crash leaves no half
file; a name already taken gets a counter rather than replacing an older match.
"""

from __future__ import annotations

import datetime
import os
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from game.replay import Replay, ReplayError, load_replay, save_replay

SUFFIX = ".replay.json"
LIST_LIMIT = 200  # newest first; older files stay on disk, unlisted


def replays_dir(environ: dict[str, str] | os._Environ[str] = os.environ) -> Path:
    base = environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(base) / "chibi-shock" / "replays"


@dataclass
class ReplayStore:
    folder: Path
    now: Callable[[], datetime.datetime] = field(default=datetime.datetime.now)

    def save(self, replay: Replay, names: tuple[str, str], winner: str) -> Path:
        """Write `replay` under a new name; `names` are the fighters' display names and
        `winner` the match result ("p1", "p2", "draw" or "" if unfinished)."""
        stamp = self.now().strftime("%Y-%m-%d_%H%M-%S")
        mirror = names[0].lower() == names[1].lower()
        result = {
            "p1": f"{names[0]}-p1-wins" if mirror else f"{names[0]}-wins",
            "p2": f"{names[1]}-p2-wins" if mirror else f"{names[1]}-wins",
            "draw": "draw",
        }.get(winner, "unfinished")
        stem = _slug(f"{stamp}_{names[0]}-vs-{names[1]}_{result}")
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:  # (a file, a dangling link or a symlink loop in the way)
            raise ReplayError(f"{self.folder}: cannot write: {exc.strerror}") from None
        path = self.folder / f"{stem}{SUFFIX}"
        count = 2
        while path.exists():
            path = self.folder / f"{stem}-{count}{SUFFIX}"
            count += 1
        save_replay(path, replay)
        return path

    def listing(self) -> list[Path]:
        """Saved replays, newest first (by name: names start with the date)."""
        try:
            paths = [p for p in self.folder.iterdir() if p.name.endswith(SUFFIX)]
        except OSError:
            return []
        return sorted(paths, key=lambda p: p.name, reverse=True)[:LIST_LIMIT]

    def load(self, path: Path) -> Replay:
        return load_replay(path)


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9_.-]+", "-", text.lower()).strip("-")


def title_of(path: Path) -> str:
    """A listing line: 2026-12-14 15:30 KIKO VS TETSU, KIKO WINS (a mirror match's
    winner with its side: KIKO VS KIKO, P2 KIKO WINS)."""
    stem = path.name[: -len(SUFFIX)] if path.name.endswith(SUFFIX) else path.stem
    parts = stem.split("_")
    if len(parts) >= 4 and re.fullmatch(r"\d{4}-\d{2}-\d{2}", parts[0]):
        when = f"{parts[0]} {parts[1][:2]}:{parts[1][2:4]}"
        fight = parts[2].replace("-vs-", " VS ").upper()
        side = re.fullmatch(r"(.+)-(p[12])-wins(-\d+)?", parts[3])
        if side:  # a mirror match: kiko-p2-wins
            result = f"{side[2]} {side[1]} wins".replace("-", " ").upper()
        else:
            result = parts[3].replace("-", " ").upper()
        return f"{when}  {fight}, {result}"
    return stem.upper()
