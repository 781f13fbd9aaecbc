"""The real window under Xvfb: start the game, press keys, read back a frame of the match.

Needs Xvfb and xdotool (scripts/test installs them with apt-get where they are missing);
skips, saying why, where they cannot be had.
"""

from __future__ import annotations

import os
import random
import select
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import IO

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
    """A fresh Xvfb server (see `xvfb`)."""
    server, name = xvfb()
    yield name
    server.terminate()
    server.wait(timeout=10)


@pytest.fixture
def two_displays() -> object:
    """Two Xvfb servers: two machines' screens, for online play."""
    first, a = xvfb()
    second, b = xvfb()
    yield a, b
    for server in (first, second):
        server.terminate()
        server.wait(timeout=10)


def xvfb() -> tuple[subprocess.Popen[bytes], str]:
    """A fresh Xvfb server on a display number drawn at random from a high range, which it
    writes to a pipe once it accepts connections (-displayfd). Another X server may already
    answer at a low number (CI once could not open :0 of a server -displayfd had just
    picked, while a second one probed it): numbers with a lock file or socket are never
    tried, a server that cannot take its number exits, and one that started must answer
    xdotool with its own screen size, else another number is tried."""
    draw = random.Random()
    failures: list[str] = []
    for _ in range(8):
        number = draw.randrange(200, 30000)
        if Path(f"/tmp/.X{number}-lock").exists() or Path(f"/tmp/.X11-unix/X{number}").exists():
            continue  # another server's (or one left behind): never probe a number in use
        with tempfile.TemporaryFile() as log:
            server, written = start_xvfb(number, log)
            if written == str(number) and answers(f":{number}"):
                return server, f":{number}"
            server.kill()
            server.wait(timeout=10)
            log.seek(0)
            lines = log.read().decode(errors="replace").strip().splitlines()
        failures.append(f":{number}: {lines[-1] if lines else 'no answer'}")
    pytest.skip(f"Xvfb did not start ({'; '.join(failures)})")


def start_xvfb(number: int, log: IO[bytes]) -> tuple[subprocess.Popen[bytes], str]:
    """Xvfb on display `number`, its messages to `log`; returns it and what it wrote to
    -displayfd within 10 s (its number once it accepts connections; '' if it exited)."""
    read_end, write_end = os.pipe()
    command = ["Xvfb", f":{number}", "-displayfd", str(write_end), "-nolisten", "tcp"]
    server = subprocess.Popen(
        [*command, "-screen", "0", "1280x720x24"],
        pass_fds=(write_end,),
        stdout=subprocess.DEVNULL,
        stderr=log,
    )
    os.close(write_end)
    written = b""
    deadline = time.monotonic() + 10
    while not written.endswith(b"\n") and time.monotonic() < deadline:
        ready, _, _ = select.select([read_end], [], [], max(0.0, deadline - time.monotonic()))
        chunk = os.read(read_end, 16) if ready else b""
        if not chunk:
            break
        written += chunk
    os.close(read_end)
    return server, written.decode(errors="replace").strip()


def answers(display: str) -> bool:
    """Whether an X server answers on `display` with the screen our Xvfb was given."""
    shown = xdotool(display, "getdisplaygeometry")
    return shown.returncode == 0 and shown.stdout.split() == ["1280", "720"]


def xdotool(display: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        ["xdotool", *args],
        env={**os.environ, "DISPLAY": display},
        capture_output=True,
        text=True,
        timeout=10,
        check=False,
    )


def start_game(
    display: str,
    tmp_path: Path,
    quit_after: float,
    command: tuple[str, ...] = (),
    frame: str = "frame.png",
) -> subprocess.Popen[str]:
    """The game at 640x360 on `display` (running `command`, else the title), closing
    after `quit_after` s and saving its last frame as tmp_path/FRAME; returns once its
    window is up (focus under the pointer)."""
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
            str(tmp_path / frame),
            *command,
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
        said = game.stderr.read() if game.stderr else ""
        shown = "answers" if answers(display) else "does not answer"
        pytest.fail(f"no game window appeared (X server {display} {shown}): {said}")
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


@pytest.mark.parametrize("keys", ["F11", "alt+Return"])
def test_f11_makes_the_window_fill_the_screen(display: str, tmp_path: Path, keys: str) -> None:
    game = start_game(display, tmp_path, quit_after=6)
    xdotool(display, "key", keys)
    finish(game)
    # The screen is 1280x720: full screen, the frame read back is that size.
    assert Image.open(tmp_path / "frame.png").size == (1280, 720)


def test_two_windows_play_online_through_a_damaged_network(
    two_displays: tuple[str, str], tmp_path: Path
) -> None:
    """Two windows, two displays: one hosts, the other joins through the damage proxy
    (poor). Both get into the match; the guest closes first and the host is told."""
    import socket
    import threading

    from game.net.proxy import DamageProxy

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    proxy = DamageProxy.open(0, ("127.0.0.1", port), "poor", seed=2)
    stop = threading.Event()
    thread = threading.Thread(target=lambda: [proxy.step(0.001) for _ in iter(stop.is_set, True)])
    thread.start()
    host_display, guest_display = two_displays
    try:
        host = start_game(
            host_display, tmp_path, 22, ("netplay", "host", "--port", str(port)), "host.png"
        )
        guest = start_game(
            guest_display,
            tmp_path,
            16,
            ("netplay", "join", f"127.0.0.1:{proxy.port}", "--fighter", "tetsu"),
            "guest.png",
        )
        for shown in (host_display, guest_display):
            xdotool(shown, "key", "--delay", "100", "f")  # ready: the fighter is picked
        time.sleep(6)
        xdotool(guest_display, "keydown", "a")  # the guest walks in (p2, from the right)
        time.sleep(0.6)
        xdotool(guest_display, "keyup", "a")
        xdotool(guest_display, "key", "f")
        finish(guest)
        finish(host)
    finally:
        stop.set()
        thread.join()
        proxy.close()
    guest_frame = np.asarray(Image.open(tmp_path / "guest.png").convert("RGB"), dtype=np.int16)
    top = guest_frame[: guest_frame.shape[0] // 8]
    yellow = (np.abs(top - HEALTH_YELLOW).max(axis=2) < 40).mean()
    assert yellow > 0.05, f"the guest's last frame is not of a match (yellow {yellow:.3f})"
    # The host's last frame: the results screen, its heading in red (OPPONENT LEFT).
    host_frame = np.asarray(Image.open(tmp_path / "host.png").convert("RGB"), dtype=np.int16)
    heading = host_frame[30:90]
    red = (np.abs(heading - np.array([235, 41, 46])).max(axis=2) < 50).mean()
    assert red > 0.01, f"no red heading on the host's results (red {red:.3f})"
    assert proxy.forwarded[0] > 100 and proxy.forwarded[1] > 100
