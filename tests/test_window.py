"""The real window under Xvfb: start the game, press keys, read back a frame of the match.

Needs Xvfb and xdotool (scripts/test installs them with apt-get where they are missing);
skips, saying why, where they cannot be had.
"""

from __future__ import annotations

import os
import select
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
HEALTH_YELLOW = np.array([250, 209, 46])

pytestmark = pytest.mark.skipif(
    not (shutil.which("Xvfb") and shutil.which("xdotool")),
    reason="Xvfb and xdotool are needed for the window test (scripts/test installs them)",
)


@pytest.fixture
def display() -> object:
    """A fresh Xvfb server. It picks a free display number itself and writes it to a pipe
    once it accepts connections (-displayfd), so tests running side by side on one
    machine (or a display left behind) never collide, and no socket file is guessed at."""
    read_end, write_end = os.pipe()
    server = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write_end), "-screen", "0", "1280x720x24", "-nolisten", "tcp"],
        pass_fds=(write_end,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(write_end)
    number = b""
    deadline = time.monotonic() + 10
    while not number.endswith(b"\n") and time.monotonic() < deadline:
        ready, _, _ = select.select([read_end], [], [], max(0.0, deadline - time.monotonic()))
        chunk = os.read(read_end, 16) if ready else b""
        if not chunk:
            break
        number += chunk
    os.close(read_end)
    if not number.strip().isdigit():
        server.kill()
        server.wait(timeout=10)
        pytest.skip("Xvfb did not start")
    yield f":{number.strip().decode()}"
    server.terminate()
    server.wait(timeout=10)


def xdotool(display: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        ["xdotool", *args],
        env={**os.environ, "DISPLAY": display},
        capture_output=True,
        text=True,
        timeout=10,
        check=False,
    )


def start_game(display: str, tmp_path: Path, quit_after: float) -> subprocess.Popen[str]:
    """The game at 640x360 on `display`, closing after `quit_after` s and saving its last
    frame as tmp_path/frame.png; returns once its window is up (focus under the pointer)."""
    # Without WAYLAND_DISPLAY, so that glfw opens the window on Xvfb on any machine.
    env = {k: v for k, v in os.environ.items() if k != "WAYLAND_DISPLAY"}
    env.update(DISPLAY=display, XDG_CONFIG_HOME=str(tmp_path / "config"))
    game = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "game",
            "--size",
            "640x360",
            "--quit-after",
            str(quit_after),
            "--capture",
            str(tmp_path / "frame.png"),
        ],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and game.poll() is None:
        if xdotool(display, "search", "--name", "Chibi Shock").stdout.strip():
            break
        time.sleep(0.2)
    else:
        game.kill()
        pytest.fail(f"no game window appeared: {game.stderr.read() if game.stderr else ''}")
    xdotool(display, "mousemove", "320", "180")
    time.sleep(1.0)
    return game


def finish(game: subprocess.Popen[str]) -> str:
    try:
        _, err = game.communicate(timeout=60)
    finally:
        if game.poll() is None:
            game.kill()
    assert game.returncode == 0, err
    assert "Traceback" not in err
    return err


def test_game_window_plays_a_match_from_the_title(display: str, tmp_path: Path) -> None:
    game = start_game(display, tmp_path, quit_after=14)
    # Title: 1P VS CPU; select: ready; CPU side: ready. Punch is F for player 1.
    for _ in range(3):
        xdotool(display, "key", "--delay", "100", "f")
        time.sleep(0.5)
    # Walk in and throw a punch once the fight has started.
    time.sleep(2.5)
    xdotool(display, "keydown", "d")
    time.sleep(0.6)
    xdotool(display, "keyup", "d")
    xdotool(display, "key", "f")
    finish(game)
    frame = np.asarray(Image.open(tmp_path / "frame.png").convert("RGB"), dtype=np.int16)
    assert frame.shape == (360, 640, 3)
    # The match's health bars (not the title or the select screen) fill the top band.
    top = frame[: frame.shape[0] // 8]
    yellow = (np.abs(top - HEALTH_YELLOW).max(axis=2) < 40).mean()
    assert yellow > 0.05, f"no health bars in the frame (yellow share {yellow:.3f})"
    # And the 3D scene is there below them: many colours, not a blank or a menu card.
    colors = len(np.unique(frame.reshape(-1, 3), axis=0))
    assert colors > 500


def test_f11_makes_the_window_fill_the_screen(display: str, tmp_path: Path) -> None:
    game = start_game(display, tmp_path, quit_after=6)
    xdotool(display, "key", "F11")
    finish(game)
    # The screen is 1280x720: full screen, the frame read back is that size.
    assert Image.open(tmp_path / "frame.png").size == (1280, 720)
