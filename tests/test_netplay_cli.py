"""Online play as two processes: `netplay host` and `netplay join`, headless, over
127.0.0.1 through the UDP damage proxy (the `poor` preset), finish with the same
confirmed checksum; the sync test; the command line's one-line refusals."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from game.net.proxy import DamageProxy
from game.sim.fighters import FighterDef

ROOT = Path(__file__).resolve().parent.parent
TICKS = 600  # 10 s at 60 Hz


def _game(*args: str) -> subprocess.Popen[str]:
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    return subprocess.Popen(
        [sys.executable, "-m", "game", *args],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )


def _port_of(process: subprocess.Popen[str]) -> int:
    assert process.stderr is not None
    line = process.stderr.readline()
    assert "hosting on UDP port" in line, line
    return int(line.split("port ")[1].split(",")[0])


def test_two_processes_through_a_poor_network_finish_with_the_same_checksum(
    tmp_path: Path,
) -> None:
    """A host and a guest through the proxy, and a spectator straight to the host."""
    host = _game(
        "netplay", "host", "--headless", "--port", "0", "--input", "cpu:6",
        "--fighter", "kiko", "--ticks", str(TICKS), "--seed", "3", "--wait", "60",
        "--record", str(tmp_path / "host.replay.json"),
    )  # fmt: skip
    port = _port_of(host)
    proxy = DamageProxy.open(0, ("127.0.0.1", port), "poor", seed=5)
    ports = (proxy.port, proxy.upstream.getsockname()[1])  # the guest's way in, the host's
    stop = threading.Event()

    def forward() -> None:
        while not stop.is_set():
            proxy.step(0.001)

    thread = threading.Thread(target=forward, daemon=True)
    thread.start()
    try:
        guest = _game(
            "netplay", "join", f"127.0.0.1:{proxy.port}", "--headless", "--input", "cpu:4",
            "--fighter", "tetsu", "--record", str(tmp_path / "guest.replay.json"),
        )  # fmt: skip
        watcher = _game(
            "netplay", "watch", f"127.0.0.1:{port}", "--headless",
            "--record", str(tmp_path / "watcher.replay.json"),
        )  # fmt: skip
        guest_out, guest_err = guest.communicate(timeout=60)
        host_out, host_err = host.communicate(timeout=30)
        watcher_out, watcher_err = watcher.communicate(timeout=30)
    finally:
        stop.set()
        thread.join()
        proxy.close()
        host.kill()
    assert guest.returncode == host.returncode == watcher.returncode == 0, (
        guest_err + host_err + watcher_err
    )
    a, b = json.loads(host_out), json.loads(guest_out)
    assert a["status"] == b["status"] == "done"
    assert a["ticks"] == b["ticks"] == TICKS  # the host's --ticks counts for both
    assert a["checksum"] == b["checksum"]
    assert (a["player"], b["player"]) == ("p1", "p2")
    assert (b["peer"], a["peer"]) == (f"127.0.0.1:{ports[0]}", f"127.0.0.1:{ports[1]}")
    assert max(a["rollbacks"]["longest"], b["rollbacks"]["longest"]) <= 8
    assert a["rollbacks"]["count"] + b["rollbacks"]["count"] > 0  # the damage told
    assert 100 < b["ping_ms"] < 400  # 2 x (100 +- 50) ms
    # Both saved the same replay, and it plays back to that checksum.
    host_replay = (tmp_path / "host.replay.json").read_text()
    assert host_replay == (tmp_path / "guest.replay.json").read_text()
    assert host_replay == (tmp_path / "watcher.replay.json").read_text()
    w = json.loads(watcher_out)
    assert (w["status"], w["ticks"], w["checksum"]) == ("done", TICKS, a["checksum"])
    assert json.loads(host_replay)["checksum"] == a["checksum"]
    assert json.loads(host_replay)["players"] == ["cpu:6", "cpu:4"]
    check = subprocess.run(
        [sys.executable, "-m", "game", "replay", str(tmp_path / "host.replay.json"), "--headless"],
        cwd=ROOT, capture_output=True, text=True, timeout=60, check=False,
    )  # fmt: skip
    assert check.returncode == 0, check.stderr


def test_two_processes_on_a_direct_link_both_see_the_match_to_its_end() -> None:
    """Straight over 127.0.0.1 (a millisecond's ping): a whole match, to its natural end.
    The side through first says Bye while the other may be a tick from the end: that
    one still plays its last ticks and ends the match as the first did."""
    host = _game(
        "netplay", "host", "--headless", "--port", "0", "--input", "cpu:6", "--wait", "60",
        "--round-seconds", "2", "--rounds-to-win", "1", "--seed", "4",
    )  # fmt: skip
    port = _port_of(host)
    guest = _game("netplay", "join", f"127.0.0.1:{port}", "--headless", "--input", "cpu:4")
    try:
        guest_out, guest_err = guest.communicate(timeout=60)
        host_out, host_err = host.communicate(timeout=30)
    finally:
        host.kill()
    assert guest.returncode == host.returncode == 0, guest_err + host_err
    a, b = json.loads(host_out), json.loads(guest_out)
    assert a["status"] == b["status"] == "done"
    assert a["ticks"] == b["ticks"] > 120
    assert (a["checksum"], a["winner"], a["rounds"]) == (b["checksum"], b["winner"], b["rounds"])
    assert a["rounds"]  # the match's result rows: it ended, it was not cut off


def test_the_sync_test_rolls_back_every_tick_and_finds_nothing_different() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "game", "netplay", "synctest", "--ticks", "300", "--distance", "5"],
        cwd=ROOT, capture_output=True, text=True, timeout=120, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert result["rollbacks"] == 300 - 5 + 1 and result["mismatch_tick"] is None
    assert result["effects_replayed"] == 0


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["join", "nowhere:", "--headless"], "is not an address like"),
        (["join", "127.0.0.1:\u00b2", "--headless"], "is not an address like"),
        (["join", "[::1]:7500", "--headless"], "IPv6 addresses are not supported yet"),
        (["watch", "fe80::1", "--headless"], "IPv6 addresses are not supported yet"),
        (["join", "127.0.0.1:1", "--headless", "--delay", "9"], "--delay: 0 to 4 ticks"),
        (["host", "--headless", "--fighter", "nobody"], "--fighter: no fighter 'nobody'"),
        (["host", "--headless", "--port", "70000"], "--port: 70000 is not a port"),
        (["synctest", "--distance", "9"], "--distance: 1 to 8 ticks"),
        (["join", "127.0.0.1:9", "--headless", "--wait", "0.5"], "no answer from 127.0.0.1:9"),
        (["host", "--headless", "--wait", "nan"], "--wait: a number of seconds above 0"),
        (["host", "--headless", "--wait", "-5"], "--wait: a number of seconds above 0"),
        (["join", "127.0.0.1:9", "--headless", "--wait", "inf"], "--wait: a number of seconds"),
    ],
)
def test_bad_netplay_arguments_are_one_line(args: list[str], words: str) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "game", "netplay", *args],
        cwd=ROOT, capture_output=True, text=True, timeout=60, check=False,
    )  # fmt: skip
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0], done.stderr


def test_the_netplay_benchmark_reports_rollbacks_and_frame_costs() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "game", "bench", "--netplay", "--json"],
        cwd=ROOT, capture_output=True, text=True, timeout=300, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert result["netplay_preset"] == "poor" and result["rollbacks_per_second"] > 0
    assert result["rollback_ticks"]["max"] <= 8
    for key in ("rollback_cost_ms", "netplay_frame_ms"):
        assert 0 < result[key]["p50"] <= result[key]["p99"] <= result[key]["max"]


def _answers(sock: socket.socket, count: int, seconds: float = 20.0) -> list[object]:
    """The next `count` datagrams that come to `sock`, decoded (waited for, up to a
    generous deadline)."""
    import select
    import time

    from game.net import protocol as p

    got: list[object] = []
    end = time.monotonic() + seconds
    while len(got) < count and time.monotonic() < end:
        ready, _, _ = select.select([sock], [], [], 0.1)
        if ready:
            got.append(p.decode(sock.recv(2048))[1])
    return got


def test_strangers_cannot_stop_a_headless_host_and_a_guest_still_plays(
    shipped_roster: dict[str, FighterDef],
) -> None:
    """One 12-byte Sync of another protocol version used to end hosting (exit 2 in 0.1 s);
    so did a Sync of another game version, fighter data or an unknown fighter. Now each
    is answered (a cookie first: only an address that echoes it is heard out, then told
    why) and the host goes on: a real guest then plays the match to its end."""
    import dataclasses
    import struct
    import zlib

    from game.net import protocol as p
    from game.net.handshake import Handshake

    host = _game(
        "netplay", "host", "--headless", "--port", "0", "--input", "cpu:6",
        "--ticks", "120", "--wait", "60",
    )  # fmt: skip
    socks: list[socket.socket] = []
    try:
        port = _port_of(host)

        def stranger() -> socket.socket:
            # Each a machine of its own (all of 127/8 is loopback): the host keeps the
            # machine of a guest it let go out for a while, the real guest's included.
            sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            sock.bind((f"127.0.0.{20 + len(socks)}", 0))
            sock.connect(("127.0.0.1", port))
            socks.append(sock)
            return sock

        raw = stranger()
        for version in (p.VERSION - 1, p.VERSION, p.VERSION + 1):
            head = struct.pack("<2sBBI", b"CS", version, p.SYNC, 0)
            raw.send(head + struct.pack("<I", zlib.crc32(head)))  # 12 bytes
        shake = Handshake(
            _Nowhere(), lambda: 0.0, shipped_roster, role=p.GUEST, fighter="tetsu", label="x",
            delay=2,
        )  # fmt: skip
        for change, reason in (
            ({"version": "9.9.9"}, p.DIFFERENT_VERSION),
            ({"data_digest": b"\x00" * 8}, p.DIFFERENT_DATA),
            ({"fighter": "nobody"}, p.NO_FIGHTER),
        ):
            sync = dataclasses.replace(shake.mine, nonce=11, **change)  # type: ignore[arg-type]
            sock = stranger()
            sock.send(p.encode(sync))
            (cookie,) = _answers(sock, 1)
            assert isinstance(cookie, p.Cookie)
            sock.send(p.encode(dataclasses.replace(sync, cookie=cookie.cookie)))
            assert p.Bye(reason) in _answers(sock, 3)
        assert host.poll() is None  # still hosting
        guest = _game("netplay", "join", f"127.0.0.1:{port}", "--headless", "--input", "cpu:4")
        guest_out, guest_err = guest.communicate(timeout=60)
        host_out, host_err = host.communicate(timeout=30)
    finally:
        host.kill()
        for sock in socks:
            sock.close()
    assert guest.returncode == host.returncode == 0, guest_err + host_err
    a, b = json.loads(host_out), json.loads(guest_out)
    assert a["status"] == b["status"] == "done" and a["ticks"] == b["ticks"] == 120
    assert a["checksum"] == b["checksum"]
    assert a["dropped"] >= 3  # the 12-byte ones, counted


class _Nowhere:
    def send(self, data: bytes) -> None:
        pass

    def receive(self) -> list[bytes]:
        return []


def test_a_spectator_whose_host_leaves_exits_1_as_the_players_do() -> None:
    """Exit 1 is a match cut short, for a spectator too (it was 2, the status for no
    match at all): a host that sends 30 ticks and leaves."""
    from game.net import protocol as p
    from game.sim.state import MatchConfig

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as host:
        host.bind(("127.0.0.1", 0))
        watcher = _game("netplay", "watch", f"127.0.0.1:{host.getsockname()[1]}", "--headless")
        try:
            import select

            ready, _, _ = select.select([host], [], [], 30)
            assert ready
            data, address = host.recvfrom(2048)
            watch = p.decode(data)[1]
            assert isinstance(watch, p.Watch)
            setup = p.WatchSetup(
                watch.nonce, 0, MatchConfig(), 0, 0x99, ("bonbon", "tetsu"), ("a", "b")
            )
            host.sendto(p.encode(setup, 0x99), address)
            host.sendto(p.encode(p.Confirmed(0, ((0, 0),) * 30), 0x99), address)
            host.sendto(p.encode(p.Bye(), 0x99), address)
            out, err = watcher.communicate(timeout=60)
        finally:
            watcher.kill()
    assert watcher.returncode == 1, err
    assert err.strip().splitlines()[-1].startswith("chibi-shock: the host left")
    result = json.loads(out)
    assert result["status"] == "gone" and result["ticks"] == 30
