"""Writing a file whole: the one atomic-write helper every file the game writes uses.

Replays, the default controls file, rendered PNGs and GIFs all go through
`atomic_write`: the bytes go to a temporary file of its own beside the target (so two
writers never share one), are flushed to the disk, and the file is renamed over the
target. A crash, a full disk or a kill leaves the old file or the new one, never half of
either, and the temporary file is removed when the write fails (or is interrupted:
`python -m game` turns SIGTERM and SIGHUP into an exit that runs the clean-up, as Ctrl+C
does).
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from collections.abc import Callable
from pathlib import Path

NEW_FILE_MODE = 0o666  # before the umask, as open() would create it


def atomic_write(path: Path, data: bytes) -> None:
    """Replace `path` with `data`, whole or not at all. Raises OSError. An existing
    file keeps its permission bits; a new one gets the usual ones (not mkstemp's 0600).
    A symlink is written through (the file it points to is replaced, the link stays); a
    directory, a device or a FIFO is refused before anything is written."""

    def write(tmp: Path) -> None:
        with tmp.open("wb") as f:
            f.write(data)

    atomic_write_with(path, write)


def atomic_write_with(path: Path, write: Callable[[Path], None]) -> None:
    """`atomic_write` for a file too big to hold in memory (a video): `write(tmp)` fills
    a temporary file beside `path` however it likes (another process may write it),
    then it is flushed to the disk and renamed over `path`; on any failure it is gone."""
    if path.is_symlink():
        path = path.resolve()
    if path.is_dir():
        raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), str(path))
    if path.exists() and not path.is_file():
        # A device or a FIFO (a link to /dev/null): never renamed over.
        raise OSError(errno.EINVAL, "not a regular file", str(path))
    directory = path.parent if str(path.parent) else Path(".")
    try:
        mode = stat.S_IMODE(path.stat().st_mode)
    except FileNotFoundError:
        mode = NEW_FILE_MODE & ~_umask()
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=directory)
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


def _umask() -> int:
    # The only way to read the umask is to set it; put it straight back.
    mask = os.umask(0)
    os.umask(mask)
    return mask
