"""Writing a file whole: the one atomic-write helper every file the game writes uses.

Replays, the default controls file, rendered PNGs and GIFs all go through
`atomic_write`: the bytes go to a temporary file of its own beside the target (so two
writers never share one), are flushed to the disk, and the file is renamed over the
target. A crash, a full disk or a kill leaves the old file or the new one, never half of
either, and the temporary file is removed when the write fails (or is interrupted:
`python -m game` turns SIGTERM and SIGHUP into an exit that runs the clean-up, as Ctrl+C
does).

A temporary file is named `.NAME.XXXXXXXX.tmp` (NAME the target's, X eight of mkstemp's
random characters). Only a SIGKILL (or a power cut) can leave one behind: the next write
of that same file removes those of its name older than `STALE_TEMPORARY_S`, which no
write in progress is. Only its own: a folder the player points an output at may hold
other programs' temporaries named alike (`.notes.txt.a1b2c3d4.tmp`), never ours to remove.

`write_target(path)` says what a write to `path` would replace, or raises the OSError that
would stop it (a symlink loop, a folder, a device, no such folder, a folder not writable),
and `check_folder(folder)` the same for a folder files will be written in: the command
line checks its output paths with them before any work starts.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import stat
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

NEW_FILE_MODE = 0o666  # before the umask, as open() would create it
TEMPORARY_SUFFIX = ".tmp"
# What mkstemp(prefix=".NAME.", suffix=".tmp") makes: its 8 random characters are these.
TEMPORARY_NAME = re.compile(r"\..+\.[a-z0-9_]{8}\.tmp")
_RANDOM_PART = re.compile(r"[a-z0-9_]{8}\.tmp")  # the rest of one, after ".NAME."
PROBE_PREFIX = ".chibi-shock-probe."  # write_target's probe: a temporary made and removed
# A temporary file this old is no write in progress: one a kill left behind.
STALE_TEMPORARY_S = 3600.0


def atomic_write(path: Path, data: bytes) -> None:
    """Replace `path` with `data`, whole or not at all. Raises OSError. An existing
    file keeps its permission bits; a new one gets the usual ones (not mkstemp's 0600).
    A symlink is written through (the file it points to is replaced, the link stays); a
    symlink loop, a directory, a device or a FIFO is refused before anything is written."""

    def write(tmp: Path) -> None:
        with tmp.open("wb") as f:
            f.write(data)

    atomic_write_with(path, write)


def atomic_write_with(path: Path, write: Callable[[Path], None]) -> None:
    """`atomic_write` for a file too big to hold in memory (a video): `write(tmp)` fills
    a temporary file beside `path` however it likes (another process may write it: the
    temporary's name ends in `.tmp`, so an encoder must be told the format), then it is
    flushed to the disk and renamed over `path`; on any failure it is gone."""
    path = write_target(path)
    directory = path.parent
    try:
        mode = stat.S_IMODE(path.stat().st_mode)
    except FileNotFoundError:
        mode = NEW_FILE_MODE & ~_umask()
    remove_stale_temporaries(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=TEMPORARY_SUFFIX, dir=directory)
    try:
        os.close(fd)
        write(Path(tmp))
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_target(path: Path, *, probe: bool = False) -> Path:
    """The file a write to `path` replaces: `path` itself, or the file its symlink names
    (a dangling one's too). Raises OSError if the write could not happen: not a file name
    (`.`, `..`, `/`, empty), a symlink loop, a directory, not a regular file (a device, a
    FIFO), a folder that does not exist or cannot be written in. With `probe`, a
    temporary file is made there and removed (what the permission bits do not say: a
    read-only or a virtual file system)."""
    if path.name in ("", ".", "..") or "\0" in str(path):
        raise OSError(errno.EINVAL, "is not a file name", str(path))
    # (Path.is_symlink and realpath raise OSError themselves for a name too long.)
    target = Path(os.path.realpath(path)) if path.is_symlink() else path
    try:
        mode: int | None = os.lstat(target).st_mode
    except (FileNotFoundError, NotADirectoryError):  # (the folder is checked below)
        mode = None
    if mode is not None and stat.S_ISLNK(mode):
        # realpath stops at a link it went round: a loop.
        raise OSError(errno.ELOOP, "is a symlink loop", str(path))
    if mode is not None and stat.S_ISDIR(mode):
        raise IsADirectoryError(errno.EISDIR, "is a directory, not a file", str(path))
    if mode is not None and not stat.S_ISREG(mode):
        # A device or a FIFO (a link to /dev/null): never renamed over.
        raise OSError(errno.EINVAL, "is not a regular file (a device or a FIFO)", str(path))
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise FileNotFoundError(errno.ENOENT, "no such folder", str(folder))
    if not os.access(folder, os.W_OK | os.X_OK):
        raise PermissionError(errno.EACCES, "cannot write in that folder", str(folder))
    if probe:
        _probe(folder)
    return target


def _probe(folder: Path) -> None:
    """Make a temporary file in `folder` (named as ours are) and remove it."""
    try:
        fd, tmp = tempfile.mkstemp(prefix=PROBE_PREFIX, suffix=TEMPORARY_SUFFIX, dir=folder)
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        reason = f"cannot write in that folder ({exc.strerror})"
        raise OSError(exc.errno, reason, str(folder)) from None


def check_folder(folder: Path) -> None:
    """Raises OSError unless files can be written in `folder`, or, where it does not exist
    yet, in the folder that making it would start from (a symlink loop, a file or a
    dangling link in the way, a folder not writable: a temporary file is made there and
    removed to be sure)."""
    probe = folder
    while True:
        try:
            os.stat(probe)
        except (FileNotFoundError, NotADirectoryError):
            if os.path.islink(probe):  # (mkdir would find it in the way)
                raise FileExistsError(errno.EEXIST, "is a dangling symlink", str(probe)) from None
            if probe.parent == probe:
                raise
            probe = probe.parent
            continue
        if not probe.is_dir():
            raise NotADirectoryError(errno.ENOTDIR, "is not a folder", str(probe))
        if not os.access(probe, os.W_OK | os.X_OK):
            raise PermissionError(errno.EACCES, "cannot write in that folder", str(probe))
        _probe(probe)
        return


def remove_stale_temporaries(target: Path, now: float | None = None) -> None:
    """Remove the temporaries a killed write of `target` left beside it (plain files named
    `.NAME.XXXXXXXX.tmp` with NAME `target`'s own name, or our probe's, older than
    STALE_TEMPORARY_S); anything else, and any failure, is left alone."""
    now = time.time() if now is None else now
    names = (f".{target.name}.", PROBE_PREFIX)
    with contextlib.suppress(OSError), os.scandir(target.parent) as entries:
        for entry in entries:
            name = entry.name
            prefix = next((p for p in names if name.startswith(p)), None)
            if prefix is None or not _RANDOM_PART.fullmatch(name[len(prefix) :]):
                continue
            with contextlib.suppress(OSError):
                info = entry.stat(follow_symlinks=False)
                if stat.S_ISREG(info.st_mode) and now - info.st_mtime > STALE_TEMPORARY_S:
                    os.unlink(entry.path)


def _umask() -> int:
    # The only way to read the umask is to set it; put it straight back.
    mask = os.umask(0)
    os.umask(mask)
    return mask
