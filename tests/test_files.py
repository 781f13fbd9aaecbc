"""The one atomic-write helper: whole or nothing, through symlinks, never over a folder."""

from __future__ import annotations

import errno
import fnmatch
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

import game.files
from game.files import (
    STALE_TEMPORARY_S,
    TEMPORARY_NAME,
    atomic_write,
    check_folder,
    write_target,
)
from game.paths import ROOT


def test_a_write_replaces_the_file_whole_and_leaves_nothing_beside_it(tmp_path: Path) -> None:
    target = tmp_path / "out.bin"
    target.write_bytes(b"old")
    target.chmod(0o640)
    atomic_write(target, b"new")
    assert target.read_bytes() == b"new"
    assert target.stat().st_mode & 0o777 == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["out.bin"]


def test_a_symlink_is_written_through_not_replaced(tmp_path: Path) -> None:
    real = tmp_path / "real.json"
    real.write_bytes(b"old")
    link = tmp_path / "link.json"
    link.symlink_to(real)
    atomic_write(link, b"new")
    assert link.is_symlink() and real.read_bytes() == b"new"
    dangling = tmp_path / "dangling.json"
    dangling.symlink_to(tmp_path / "made.json")
    atomic_write(dangling, b"made")
    assert dangling.is_symlink() and (tmp_path / "made.json").read_bytes() == b"made"


def test_a_directory_is_refused_before_anything_is_written(tmp_path: Path) -> None:
    folder = tmp_path / "folder"
    folder.mkdir()
    with pytest.raises(IsADirectoryError):
        atomic_write(folder, b"x")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["folder"]
    assert list(folder.iterdir()) == []


def test_a_link_to_a_device_is_refused_not_renamed_over(tmp_path: Path) -> None:
    link = tmp_path / "out.png"
    link.symlink_to("/dev/null")
    with pytest.raises(OSError, match="not a regular file"):
        atomic_write(link, b"x")
    assert Path("/dev/null").is_char_device()
    assert [p.name for p in tmp_path.iterdir()] == ["out.png"]


def test_a_failed_write_leaves_the_old_file_and_no_temporary(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    target = tmp_path / "keep.json"
    target.write_bytes(b"old")

    def fail(fd: int) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", fail)
    with pytest.raises(OSError, match="No space"):
        atomic_write(target, b"new")
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["keep.json"]


def test_sigterm_during_a_write_cleans_up_like_ctrl_c(tmp_path: Path) -> None:
    """`python -m game` turns SIGTERM into an exit through every `finally`: a write
    interrupted by it removes its temporary file (status 128 + 15)."""
    script = (
        "import os, signal, sys, time\n"
        "from pathlib import Path\n"
        "import game.cli, game.files\n"
        "def slow(fd):\n"
        "    os.kill(os.getpid(), signal.SIGTERM)\n"
        "    time.sleep(5)\n"
        "game.files.os.fsync = slow\n"
        "sys.exit(game.cli.main(['sim', '--ticks', '10', '--record', sys.argv[1]]))\n"
    )
    out = tmp_path / "match.json"
    done = subprocess.run(
        [sys.executable, "-c", script, str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert done.returncode == 128 + 15, done.stderr
    assert list(tmp_path.iterdir()) == []


# -- issue 22 ---------------------------------------------------------------------------------


def test_a_symlink_loop_is_refused_before_anything_is_written(tmp_path: Path) -> None:
    """It raised Path.resolve's RuntimeError (a traceback wherever it was written)."""
    loop = tmp_path / "loop.json"
    loop.symlink_to("loop.json")
    with pytest.raises(OSError, match="symlink loop"):
        atomic_write(loop, b"x")
    other = tmp_path / "other.json"
    other.symlink_to("loop.json")  # a link into the loop
    with pytest.raises(OSError, match="symlink loop"):
        write_target(other)
    assert os.readlink(loop) == "loop.json"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["loop.json", "other.json"]


def test_the_temporary_is_named_as_the_readme_and_gitignore_say(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """`.NAME.*.tmp` (README, .gitignore's `.*.tmp`): it was `.NAME.xxxx.<suffix>`."""
    seen: list[str] = []
    fsync = os.fsync

    def look(fd: int) -> None:
        seen.extend(p.name for p in tmp_path.iterdir() if p.name != "match.json")
        fsync(fd)

    monkeypatch.setattr(os, "fsync", look)
    atomic_write(tmp_path / "match.json", b"x")
    assert len(seen) == 1 and TEMPORARY_NAME.fullmatch(seen[0]), seen
    assert fnmatch.fnmatch(seen[0], ".match.json.*.tmp"), seen
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "`.NAME.*.tmp`" in readme
    assert ".*.tmp" in (ROOT / ".gitignore").read_text(encoding="utf-8").splitlines()


def test_a_write_removes_the_stale_temporaries_a_kill_left_in_its_folder(tmp_path: Path) -> None:
    """A SIGKILL leaves its temporary; the next write of that file removes those of its
    name older than an hour, and nothing else: not another file's, nor another program's
    named alike (the folder may be any the player writes to)."""
    hours_ago = time.time() - 2 * STALE_TEMPORARY_S
    stale = [".new.json.k3j_9x0a.tmp", ".new.json.abcdefgh.tmp", ".chibi-shock-probe.a1b2c3d4.tmp"]
    kept = [
        ".new.json.fresh123.tmp",  # a write in progress (another process's)
        ".notes.tmp",  # not our pattern
        "new.json.abcdefgh.tmp",
        ".new.json.ABCDEFGH.tmp",
        ".thesis.docx.a1b2c3d4.tmp",  # another program's, named alike
        ".shot.png.abcdefgh.tmp",  # another file's: its own next write cleans it
        ".probe.abcdefgh.tmp",
        "keep.json",
    ]
    for name in stale + kept:
        (tmp_path / name).write_bytes(b"old")
    for name in stale + kept[1:]:
        os.utime(tmp_path / name, (hours_ago, hours_ago))
    old_dir = tmp_path / ".new.json.abcdefg0.tmp"  # a folder of that name is not ours
    old_dir.mkdir()
    os.utime(old_dir, (hours_ago, hours_ago))
    atomic_write(tmp_path / "new.json", b"new")
    left = sorted(p.name for p in tmp_path.iterdir())
    assert left == sorted([*kept, old_dir.name, "new.json"]), left


def test_a_killed_write_leaves_a_temporary_the_next_write_removes(tmp_path: Path) -> None:
    """The real thing: `sim --record` killed with SIGKILL in the middle of its write."""
    script = (
        "import os, signal, sys\n"
        "import game.cli, game.files\n"
        "def die(fd):\n"
        "    os.kill(os.getpid(), signal.SIGKILL)\n"
        "game.files.os.fsync = die\n"
        "sys.exit(game.cli.main(['sim', '--ticks', '10', '--record', sys.argv[1]]))\n"
    )
    out = tmp_path / "match.json"
    done = subprocess.run(
        [sys.executable, "-c", script, str(out)],
        cwd=ROOT,
        capture_output=True,
        timeout=60,
        check=False,
    )
    assert done.returncode == -9, done.stderr
    (left,) = tmp_path.iterdir()
    assert fnmatch.fnmatch(left.name, ".match.json.*.tmp"), left.name
    atomic_write(out, b"x")
    assert sorted(p.name for p in tmp_path.iterdir()) == [left.name, "match.json"]  # recent
    hours_ago = time.time() - 2 * STALE_TEMPORARY_S
    os.utime(left, (hours_ago, hours_ago))
    atomic_write(out, b"y")
    assert [p.name for p in tmp_path.iterdir()] == ["match.json"]


def test_write_target_names_what_stops_a_write(tmp_path: Path) -> None:
    (tmp_path / "folder").mkdir()
    (tmp_path / "file").write_bytes(b"")
    for path, words in [
        (Path("."), "is not a file name"),
        (Path("/"), "is not a file name"),
        (tmp_path / "..", "is not a file name"),
        (tmp_path / "folder", "is a directory"),
        (Path("/dev/null"), "is not a regular file"),
        (tmp_path / "missing" / "x.json", "no such folder"),
        (tmp_path / "file" / "x.json", "no such folder"),
    ]:
        with pytest.raises(OSError, match=words):
            write_target(path)
    assert write_target(tmp_path / "new.json") == tmp_path / "new.json"
    with pytest.raises(OSError, match="is not a folder"):
        check_folder(tmp_path / "file" / "desyncs")
    loop = tmp_path / "loop"
    loop.symlink_to("loop")
    with pytest.raises(OSError):
        check_folder(loop / "desyncs")
    check_folder(tmp_path / "not" / "made" / "yet")  # it can be made
    assert not (tmp_path / "not").exists()


def test_a_read_only_folder_is_found_by_making_a_temporary_there(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Permission bits do not tell a read-only or virtual file system (/proc, /sys):
    `probe` makes (and removes) a temporary there, as the write itself would."""
    assert write_target(tmp_path / "x.json", probe=True) == tmp_path / "x.json"
    check_folder(tmp_path / "later")
    assert list(tmp_path.iterdir()) == []  # the probes are gone

    def read_only(*args: object, **kwargs: object) -> tuple[int, str]:
        raise OSError(errno.EROFS, os.strerror(errno.EROFS))

    monkeypatch.setattr(game.files.tempfile, "mkstemp", read_only)
    write_target(tmp_path / "x.json")  # (without the probe: the bits say yes)
    with pytest.raises(OSError, match=r"cannot write in that folder \(Read-only file system\)"):
        write_target(tmp_path / "x.json", probe=True)
    with pytest.raises(OSError, match="Read-only"):
        check_folder(tmp_path / "later")
