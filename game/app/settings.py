"""The player's settings files (controls.toml, sound.toml): one reader for all of them.

They live in `$XDG_CONFIG_HOME/chibi-shock/` (or `~/.config/chibi-shock/`). The first run
writes a file with its defaults. A file that cannot be used is never rewritten: the
game warns in one line naming the file (and the line and field where it can; escaped and
clipped as an error line is) and runs with the defaults. A file that is not there (or a
dangling symlink) gets the defaults written; one that cannot be read (a symlink loop,
no permission) is a warning and is left alone.
"""

from __future__ import annotations

import os
import re
import stat
import tomllib
from dataclasses import dataclass
from pathlib import Path

from game.files import atomic_write
from game.sim.tables import FIELD_CHARS, clip, one_line

# A settings file is a page of text; anything bigger is not one.
MAX_BYTES = 64 << 10


def config_path(name: str, environ: dict[str, str] | os._Environ[str] = os.environ) -> Path:
    base = environ.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base) / "chibi-shock" / name


@dataclass(frozen=True)
class Read:
    """What `read` found: the parsed table and its text, or None and why not."""

    data: dict[str, object] | None
    text: str = ""
    warning: str | None = None


def read(path: Path, default_text: str, *, what: str, noun: str) -> Read:
    """`path`'s TOML, writing `default_text` there first if there is no file. `what`
    names the defaults in a warning ("controls": "using the default controls"), `noun`
    the kind of file ("not a controls file"). Any warning is one line (`one_line`)."""
    found = _read(path, default_text, what=what, noun=noun)
    if found.warning is None:
        return found
    return Read(found.data, found.text, one_line(found.warning))


def _read(path: Path, default_text: str, *, what: str, noun: str) -> Read:
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:  # (a dangling symlink too: the file it names is written)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            atomic_write(path, default_text.encode("utf-8"))
        except OSError as exc:
            return Read(None, warning=f"{path}: cannot write the default {what}: {exc}")
        return Read(None)
    except OSError as exc:  # a symlink loop, a name too long, no permission
        return Read(None, warning=f"{path}: cannot read ({exc.strerror}); using the defaults")
    try:
        if not stat.S_ISREG(mode):
            # A FIFO could block forever, a device never end.
            return Read(None, warning=f"{path}: not a regular file; using the defaults")
        with path.open("rb") as f:
            raw = f.read(MAX_BYTES + 1)
    except OSError as exc:
        return Read(None, warning=f"{path}: cannot read ({exc.strerror}); using the defaults")
    if len(raw) > MAX_BYTES:
        return Read(
            None,
            warning=f"{path}: larger than {MAX_BYTES >> 10} KiB, not a {noun} file; "
            "using the defaults",
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        bad_line = raw[: exc.start].count(b"\n") + 1
        return Read(
            None, warning=f"{path}: line {bad_line}: not UTF-8 text; using the default {what}"
        )
    try:
        data = tomllib.loads(text)
    except RecursionError:
        return Read(None, warning=f"{path}: nested too deep; using the default {what}")
    except tomllib.TOMLDecodeError as exc:
        message = str(exc)
        if "end of document" in message:
            # A file cut short: the trouble is on its last line.
            message += f" (line {max(1, len(text.splitlines()))})"
        return Read(None, warning=f"{path}: {message}; using the default {what}")
    except ValueError:  # an integer past Python's digit limit (4,300)
        return Read(None, warning=f"{path}: a number too long; using the default {what}")
    return Read(data, text)


class BadField(Exception):
    """A field that cannot be used: `section.key`, and what is wrong with it."""

    def __init__(self, section: str, key: str, message: str) -> None:
        super().__init__(message)
        self.section, self.key, self.message = section, key, message
        # A key is the file's own text: a quoted one can hold anything (a newline, an
        # escape sequence, 60,000 characters), so it is shown escaped and clipped.
        self.field = clip(f"{section}.{key}" if key else section, FIELD_CHARS)

    def warning(self, path: Path, text: str, what: str) -> str:
        """One line (`one_line`), naming the file, the line where it can, and the field."""
        line = line_of(text, self.section, self.key)
        where = f"line {line}: " if line else ""
        return one_line(f"{path}: {where}{self.field}: {self.message}; using the default {what}")


def line_of(text: str, section: str, key: str) -> int | None:
    """The line of `key` inside `[section]` (or of the section header), 1-based."""
    current = ""
    header = re.compile(r"^\s*\[([^\]]+)\]\s*(#.*)?$")
    for number, line in enumerate(text.splitlines(), start=1):
        m = header.match(line)
        if m:
            current = m.group(1).strip()
            if current == section and not key:
                return number
            continue
        if key and current == section and re.match(rf"^\s*{re.escape(key)}\s*=", line):
            return number
    return None
