"""The real window under Xvfb: start the game, press keys, read back a frame of the match.

Needs Xvfb and xdotool (scripts/test installs them with apt-get where they are missing);
skips, saying why, where they cannot be had.
"""

from __future__ import annotations

import logging
import os
import random
import re
import select
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import IO

import numpy as np
import pytest
from PIL import ImageGrab

from game.app.menus import LEAVING_ITEMS, PAUSE_ITEMS, TITLE_ITEMS

ROOT = Path(__file__).resolve().parent.parent
HEALTH_YELLOW = np.array([250, 209, 46])
# How long a test waits for the game to show something before it fails: long, since it
# only ever runs out when something is wrong (a busy machine just takes longer).
WAIT_S = 120.0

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


class Game:
    """The game running in a window on an Xvfb display, started with `--status`: each
    line it prints says what its screen shows, and the test waits for those lines (and
    for what the screen itself shows) instead of for fixed times, so it passes on a
    machine however busy."""

    def __init__(self, display: str, process: subprocess.Popen[str]) -> None:
        self.display = display
        self.process = process
        self.lines: list[str] = []
        self.said: list[str] = []
        self._since = 0  # the first line that answers the last key sent
        self._changed = threading.Condition()
        self._readers = [
            threading.Thread(target=self._read, args=(process.stdout, self.lines), daemon=True),
            threading.Thread(target=self._read, args=(process.stderr, self.said), daemon=True),
        ]
        for reader in self._readers:
            reader.start()

    def _read(self, stream: IO[str] | None, into: list[str]) -> None:
        assert stream is not None
        for line in stream:
            with self._changed:
                into.append(line.rstrip("\n"))
                self._changed.notify_all()
        with self._changed:
            self._changed.notify_all()

    @property
    def status(self) -> str:
        """The last status line: what the screen shows now."""
        with self._changed:
            shown = [line for line in self.lines if line.startswith("status ")]
        return shown[-1] if shown else ""

    def wait_for(self, pattern: str, timeout_s: float = WAIT_S) -> str:
        """The first status line that matches `pattern` (a regex) among those the game
        printed since the last key this test sent (or the one on show when it was sent),
        waiting for it; fails, quoting the last lines, if none comes in `timeout_s`."""
        wanted = re.compile(pattern)
        deadline = time.monotonic() + timeout_s
        with self._changed:
            seen = self._since
            while True:
                for line in self.lines[seen:]:
                    if line.startswith("status ") and wanted.search(line):
                        return line
                seen = len(self.lines)
                left = deadline - time.monotonic()
                if left <= 0 or self.process.poll() is not None:
                    break
                self._changed.wait(min(left, 1.0))
        tail = "\n".join(self.lines[-40:] + self.said[-8:])
        pytest.fail(f"the game never showed {pattern!r}; its last lines:\n{tail}")

    def tap(self, key: str) -> None:
        """A key pressed and let go as a finger does: held 100 ms, then up for 100 ms
        before the finger can press again."""
        self.hold(key, 0.1)
        time.sleep(0.1)

    def hold(self, key: str, seconds: float) -> None:
        with self._changed:
            # What the screen shows from now on answers this key (see wait_for).
            self._since = max(len(self.lines) - 1, 0)
        xdotool(self.display, "keydown", key)
        time.sleep(seconds)
        xdotool(self.display, "keyup", key)

    def choose(self, items: tuple[str, ...], item: str) -> None:
        """On the menu on screen (of `items`), move the cursor onto `item` with the
        player 1 keys (S down, W up) and press punch (F); an item that leaves asks "are
        you sure" first: YES."""
        target = items.index(item)
        shown = re.search(r"cursor=(\d+)", self.status)  # (the caller waited for the menu)
        assert shown is not None, self.status
        cursor = int(shown.group(1))
        while cursor != target:
            step = 1 if cursor < target else -1
            self.tap("s" if step > 0 else "w")
            cursor += step
            self.wait_for(f"cursor={cursor} ")
        self.tap("f")
        if item in LEAVING_ITEMS:  # "are you sure": NO is chosen; up to YES, then punch
            self.wait_for(f"confirm={item.replace(' ', '_')}:NO")
            self.tap("w")
            self.wait_for(f"confirm={item.replace(' ', '_')}:YES")
            self.tap("f")

    def screenshot(self) -> np.ndarray:
        """What the X server shows now, as an RGB array."""
        image = ImageGrab.grab(xdisplay=self.display).convert("RGB")
        return np.asarray(image, dtype=np.int16)

    def shows(self, looks_right: Callable[[np.ndarray], bool], timeout_s: float = WAIT_S) -> None:
        """Wait until the screen shows something `looks_right` accepts."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and self.process.poll() is None:
            if looks_right(self.screenshot()):
                return
            time.sleep(0.1)
        pytest.fail(f"the screen never showed it; last status: {self.status}")

    def finish(self, timeout_s: float = WAIT_S) -> str:
        """Wait for the game to exit by itself; it must exit 0 with no traceback."""
        try:
            self.process.wait(timeout=timeout_s)
        finally:
            if self.process.poll() is None:
                self.process.kill()
        for reader in self._readers:
            reader.join(timeout=10)
        said = "\n".join(self.said)
        assert self.process.returncode == 0, said
        assert "Traceback" not in said
        return said


def start_game(
    display: str,
    tmp_path: Path,
    command: tuple[str, ...] = (),
    *,
    quit_after: float | None = None,
    frame: str = "frame.png",
    options: tuple[str, ...] = (),
) -> Game:
    """The game at 640x360 on `display` (running `command`, else the title), reporting
    its screens (`--status`); with `quit_after`, closing after that many seconds and
    saving its last frame as tmp_path/FRAME. Returns once its window is up (focus under
    the pointer) and has drawn its first screen."""
    # Without WAYLAND_DISPLAY, so that glfw opens the window on Xvfb on any machine.
    env = {k: v for k, v in os.environ.items() if k != "WAYLAND_DISPLAY"}
    env.update(
        DISPLAY=display,
        XDG_CONFIG_HOME=str(tmp_path / "config"),
        XDG_DATA_HOME=str(tmp_path / "data"),
    )
    timed = ("--quit-after", str(quit_after), "--capture", str(tmp_path / frame))
    process = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "game",
            "--size",
            "640x360",
            "--status",
            *(timed if quit_after is not None else ()),
            *options,
            *command,
        ],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    game = Game(display, process)
    deadline = time.monotonic() + WAIT_S
    while time.monotonic() < deadline and process.poll() is None:
        if xdotool(display, "search", "--name", "Chibi Shock").stdout.strip():
            break
        time.sleep(0.2)
    else:
        process.kill()
        shown = "answers" if answers(display) else "does not answer"
        pytest.fail(f"no game window appeared (X server {display} {shown}): {game.said}")
    xdotool(display, "mousemove", "320", "180")
    game.wait_for("screen=")  # its first tick has run: the window is up and drawing
    return game


def health_bars(frame: np.ndarray) -> bool:
    """Whether `frame` is of a match: its health bars fill the top band, and the 3D
    scene is there below them (many colours, not a blank or a menu card)."""
    top = frame[: frame.shape[0] // 8]
    yellow = (np.abs(top - HEALTH_YELLOW).max(axis=2) < 40).mean()
    wide = frame.astype(np.int32)
    packed = (wide[..., 0] << 16) | (wide[..., 1] << 8) | wide[..., 2]
    return bool(yellow > 0.05 and len(np.unique(packed)) > 500)


def quit_from_title(game: Game) -> str:
    """QUIT on the title screen, as a player does; the game must exit 0."""
    game.wait_for("screen=title")
    game.choose(TITLE_ITEMS, "QUIT")
    return game.finish()


def test_game_window_plays_a_match_from_the_title(display: str, tmp_path: Path) -> None:
    game = start_game(display, tmp_path)
    # Title: 1P VS CPU; select: ready; CPU side: ready. Punch is F for player 1.
    game.wait_for("screen=title")
    game.tap("f")
    game.wait_for("screen=select .*picked=00")
    game.tap("f")
    game.wait_for("screen=select .*picked=10")
    game.tap("f")
    game.wait_for("screen=match .*phase=fight")
    # Walk in and throw a punch.
    game.hold("d", 0.6)
    game.tap("f")
    game.shows(health_bars)
    frame = game.screenshot()
    assert frame.shape == (720, 1280, 3)  # the whole screen; the window is its top left
    # Esc pauses; QUIT TO TITLE; then QUIT on the title.
    game.tap("Escape")
    game.wait_for("screen=pause")
    game.choose(PAUSE_ITEMS, "QUIT TO TITLE")
    quit_from_title(game)


def test_title_left_idle_plays_attract_matches_silent_then_quits(
    display: str, tmp_path: Path
) -> None:
    """The title left alone with no sound device: the attract mode starts by itself and
    plays match after match (each new one repeats the last one's event keys from tick
    0: the mixer's voices must not pile up with nothing draining them), and the game
    still answers and quits cleanly after three whole attract matches."""
    started = time.monotonic()
    game = start_game(display, tmp_path, options=("--no-sound",))
    game.wait_for("screen=attract .*attract=1 ")
    game.wait_for("screen=attract .*attract=4 ", timeout_s=600)  # three played through
    idle_s = time.monotonic() - started
    game.tap("f")  # any key: back to the title
    said = quit_from_title(game)
    assert "playing silent" not in said  # --no-sound opened nothing, so it warned of nothing
    # (`pytest --log-cli-level=INFO` shows how long it ran.)
    logging.getLogger(__name__).info("idle on the title and in attract for %.0f s", idle_s)


@pytest.mark.parametrize("keys", ["F11", "alt+Return"])
def test_f11_makes_the_window_fill_the_screen(display: str, tmp_path: Path, keys: str) -> None:
    game = start_game(display, tmp_path)
    game.wait_for("screen=title cursor=0 ")
    game.tap(keys)
    # The screen is 1280x720: full screen, the window is that size.
    deadline = time.monotonic() + WAIT_S
    while time.monotonic() < deadline:
        shown = xdotool(display, "search", "--name", "Chibi Shock", "getwindowgeometry")
        if "Geometry: 1280x720" in shown.stdout:
            break
        time.sleep(0.1)
    else:
        pytest.fail(f"the window never filled the screen: {shown.stdout.strip()}")
    # The window's key went nowhere else: Alt+Enter did not choose 1P VS CPU.
    assert game.status.startswith("status screen=title cursor=0 "), game.status
    quit_from_title(game)


def test_two_windows_play_online_through_a_damaged_network(
    two_displays: tuple[str, str], tmp_path: Path
) -> None:
    """Two windows, two displays: one hosts, the other joins through the damage proxy
    (poor). Both get into the match; the guest leaves it and the host is told."""
    from game.app.menus import ALONE_RESULT_ITEMS, ONLINE_PAUSE_ITEMS

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    # The proxy runs in a process of its own, as the network between two machines does
    # (a thread of this one would wait for the GIL while the test looks at the screens).
    proxy = subprocess.Popen(
        [sys.executable, "-c", PROXY, str(port)],
        cwd=ROOT,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
    )
    assert proxy.stdout is not None
    proxy_port = int(proxy.stdout.readline())
    host_display, guest_display = two_displays
    try:
        host = start_game(host_display, tmp_path, ("netplay", "host", "--port", str(port)))
        guest = start_game(
            guest_display,
            tmp_path,
            ("netplay", "join", f"127.0.0.1:{proxy_port}", "--fighter", "tetsu"),
        )
        for game in (host, guest):
            game.wait_for("screen=online_select")
            game.tap("f")  # ready: the fighter is picked
        for game in (host, guest):
            game.wait_for("screen=match .*phase=fight")
        guest.hold("a", 0.6)  # the guest walks in (p2, from the right) and punches
        guest.tap("f")
        guest.shows(health_bars)
        guest.tap("Escape")
        guest.wait_for("screen=online_pause")
        guest.choose(ONLINE_PAUSE_ITEMS, "LEAVE MATCH")
        quit_from_title(guest)
        # The host is told at once: the results, their heading in red (OPPONENT LEFT).
        host.wait_for("screen=results .*message=OPPONENT LEFT")
        host.shows(red_heading)
        host.choose(ALONE_RESULT_ITEMS, "TITLE")
        quit_from_title(host)
    finally:
        forwarded, _ = proxy.communicate("stop\n", timeout=30)  # (its stdin closed: it ends)
    to_host, to_guest = (int(n) for n in forwarded.split())
    assert to_host > 100 and to_guest > 100


# The damage proxy (poor) between the two windows: prints its port, forwards until its
# standard input closes, then prints how many packets it forwarded each way.
PROXY = """
import select, sys
from game.net.proxy import DamageProxy
proxy = DamageProxy.open(0, ("127.0.0.1", int(sys.argv[1])), "poor", seed=2)
print(proxy.port, flush=True)
while not select.select([sys.stdin], [], [], 0)[0]:
    proxy.step(0.001)
proxy.close()
print(*proxy.forwarded, flush=True)
"""


def red_heading(frame: np.ndarray) -> bool:
    """Whether the 640x360 window at the screen's top left shows a red heading."""
    heading = frame[30:90, :640]
    return bool((np.abs(heading - np.array([235, 41, 46])).max(axis=2) < 50).mean() > 0.01)
