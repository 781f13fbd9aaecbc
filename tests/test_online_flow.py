"""The ONLINE screens, two flows on one fake network: host and join from the title,
the address typed, each side's pick, the match over the link, F1's panel, a pulled
cable (CONNECTION INTERRUPTED, then OPPONENT DISCONNECTED), leaving from the menu, the
results and a rematch."""

from __future__ import annotations

from collections.abc import Mapping

import pytest

from game.app.devices import Pad
from game.app.flow import Flow
from game.app.online import NetHooks, result_items
from game.net.fakenet import FakeNetwork
from game.net.transport import Transport
from game.net.udp import resolve
from game.sim.fighters import FighterDef
from game.sim.state import MatchConfig, checksum_of
from tests.pads import DOWN, KICK, NONE, PUNCH, RIGHT, START

FRAME_MS = 1000.0 / 60.0


def _hooks(net: FakeNetwork, side: int, opened: list[str]) -> NetHooks:
    def host(port: int) -> Transport:
        opened.append(f"host:{port}")
        return net.endpoint(side)

    def join(address: str) -> Transport:
        resolve(address)  # (as the real hook does: a bad address is refused here)
        opened.append(f"join:{address}")
        return net.endpoint(side)

    return NetHooks(host=host, join=join, clock=lambda: net.now_ms)


class Pair:
    """Two flows, host (0) and guest (1), ticked in turn on one network."""

    def __init__(self, roster: Mapping[str, FighterDef], preset: str = "lan") -> None:
        self.net = FakeNetwork.preset(preset, 1)
        self.opened: list[str] = []
        rules = MatchConfig(round_seconds=3, rounds_to_win=1)
        self.flows = [
            Flow(roster, net=_hooks(self.net, side, self.opened), online_rules=rules)
            for side in (0, 1)
        ]

    def tick(self, pads: tuple[Pad, Pad] = (NONE, NONE)) -> None:
        for flow, pad in zip(self.flows, pads, strict=True):
            flow.tick([pad, NONE])
        self.net.advance(FRAME_MS)

    def press(self, side: int, pad: Pad) -> None:
        pads = [NONE, NONE]
        pads[side] = pad
        self.tick((pads[0], pads[1]))
        self.tick()

    def until(self, done: object, ticks: int = 2000) -> None:
        for _ in range(ticks):
            if callable(done) and done():
                return
            self.tick()
        raise AssertionError(f"not reached in {ticks} ticks: {[f.screen for f in self.flows]}")

    def connect(self) -> None:
        host, guest = self.flows
        for _ in range(3):
            self.press(0, DOWN)
        self.press(0, PUNCH)  # ONLINE
        assert host.screen == "online"
        self.press(0, PUNCH)  # HOST
        assert host.screen == "online_select"
        self.press(0, RIGHT)  # the host plays the second fighter
        self.press(0, PUNCH)
        assert host.screen == "connecting"
        for _ in range(3):
            self.press(1, DOWN)
        self.press(1, PUNCH)  # ONLINE
        self.press(1, DOWN)
        self.press(1, PUNCH)  # JOIN
        assert guest.screen == "address"
        assert guest.address == "127.0.0.1:7500" and guest.address_fresh  # the last one
        guest.type_text("1")  # selected: the first key typed replaces it
        assert guest.address == "1"
        guest.key_named("backspace")
        assert guest.address == ""
        guest.type_text("127.0.0.1:7500 oops!")  # what is not an address character is not typed
        assert guest.address == "127.0.0.1:7500oops"
        for _ in range(4):
            guest.key_named("backspace")
        guest.key_named("enter")
        assert guest.screen == "online_select"
        self.tick()  # (the ENTER is not taken for the next screen's confirm)
        self.tick()
        self.press(1, PUNCH)
        assert guest.screen == "connecting"
        self.until(lambda: host.screen == guest.screen == "match")
        assert self.opened == ["host:7500", "join:127.0.0.1:7500"]


def _agree(pair: Pair) -> int:
    """The last tick both sides have confirmed; asserts they agree on its state."""
    a, b = (f.online.peer.session for f in pair.flows)  # type: ignore[union-attr]
    tick = min(a.confirmed_tick, b.confirmed_tick) + 1
    assert checksum_of(a.snapshot_at(tick)) == checksum_of(b.snapshot_at(tick))  # type: ignore[arg-type]
    return tick


def test_host_and_join_from_the_title_and_play_a_match(roster: Mapping[str, FighterDef]) -> None:
    pair = Pair(roster, "poor")
    pair.connect()
    host, guest = pair.flows
    ids = list(roster)
    assert host.session is not None and guest.session is not None
    assert host.session.fighters == guest.session.fighters == (ids[1], ids[0])
    for tick in range(300):  # the host punches, the guest walks in
        pair.tick((PUNCH if tick % 20 < 3 else NONE, Pad(left=True)))
    assert _agree(pair) > 250
    assert host.online is not None and host.online.peer is not None
    assert len(host.online.peer.stats.rollbacks) > 0  # 100 ms away: it had to roll back
    host.key_named("f1")
    assert host.online.panel


def test_a_pulled_cable_shows_interrupted_then_disconnected(
    roster: Mapping[str, FighterDef],
) -> None:
    pair = Pair(roster)
    pair.connect()
    for _ in range(60):
        pair.tick()
    pair.net.cut()
    seen_interrupted = False
    for _ in range(int(6000 / FRAME_MS)):
        pair.tick()
        peer = pair.flows[0].online.peer  # type: ignore[union-attr]
        seen_interrupted |= peer is not None and peer.interrupted
        if pair.flows[0].screen == "results":
            break
    assert seen_interrupted
    for flow in pair.flows:
        assert flow.screen == "results" and flow.message == "OPPONENT DISCONNECTED"
    for _ in range(30):  # the results menu answers once the controls are let go
        pair.tick()
    pair.press(0, PUNCH)  # TITLE (the cursor is put there: no rematch without the other)
    assert pair.flows[0].screen == "title" and pair.flows[0].online is None


def test_leaving_from_the_menu_tells_the_other_side_at_once(
    roster: Mapping[str, FighterDef],
) -> None:
    pair = Pair(roster)
    pair.connect()
    pair.press(0, START)
    host, guest = pair.flows
    assert host.screen == "online_pause"
    assert guest.screen == "match"  # nothing stops for the other side
    pair.press(0, DOWN)
    pair.press(0, PUNCH)  # LEAVE MATCH: are you sure? (NO chosen)
    assert host.screen == "online_pause" and host.confirming == "LEAVE MATCH"
    pair.press(0, PUNCH)  # NO: the menu again, the match on
    assert host.screen == "online_pause" and host.online is not None
    assert not host.confirming and guest.screen == "match"
    pair.press(0, PUNCH)
    pair.press(0, Pad(left=True))  # YES
    pair.press(0, PUNCH)
    assert host.screen == "title" and host.online is None
    pair.until(lambda: guest.screen == "results", ticks=10)
    assert guest.message == "OPPONENT LEFT"


def test_the_match_ends_in_results_and_both_can_rematch(roster: Mapping[str, FighterDef]) -> None:
    pair = Pair(roster)
    pair.flows[0].match_seed = 2**64 - 1  # the largest seed: the rematch's wraps to 0
    pair.connect()
    host, guest = pair.flows
    pair.until(lambda: host.screen == guest.screen == "results", ticks=3000)
    first = host.session
    assert first is not None and first.over
    assert _agree(pair) == first.tick
    for _ in range(30):  # the results menu answers once the controls are let go
        pair.tick()
    pair.press(0, PUNCH)  # REMATCH: the host waits for the guest
    assert host.screen == "connecting" and host.online is not None and host.online.rematch
    for _ in range(30):
        pair.tick()
    assert host.screen == "connecting"
    pair.press(1, PUNCH)  # REMATCH
    pair.until(lambda: host.screen == guest.screen == "match")
    assert host.session is not first and host.session is not None
    assert host.session.tick < 30


def test_joining_a_different_game_says_why(roster: Mapping[str, FighterDef]) -> None:
    net = FakeNetwork.preset("lan", 1)
    opened: list[str] = []
    guest = Flow(roster, net=_hooks(net, 1, opened))
    guest.start_online(1, "10.0.0.9:7500")
    guest.tick([PUNCH, NONE])
    guest.tick([NONE, NONE])
    assert guest.screen == "connecting"
    from game.net import protocol as p

    net.endpoint(0).send(p.encode(p.Bye(p.DIFFERENT_DATA), 77))
    for _ in range(30):
        guest.tick([NONE, NONE])
        net.advance(FRAME_MS)
    assert guest.online is not None and "DIFFERENT FIGHTER DATA" in guest.online.failure
    guest.tick([KICK, NONE])
    assert guest.screen == "online" and guest.online is None
    assert guest.cursor == 1  # on JOIN, where it came from


def test_a_guest_keeps_trying_a_host_still_picking_its_fighter(
    roster: Mapping[str, FighterDef],
) -> None:
    """The guest is ready first; the host takes 20 s over its pick. After 10 s the guest
    says what to check, and goes on trying: the match starts when the host is ready."""
    pair = Pair(roster)
    host, guest = pair.flows
    host.start_online(0)
    assert host.screen == "online_select"
    assert pair.opened == ["host:7500"]  # listening already, while it picks
    guest.start_online(1, "127.0.0.1:7500")
    pair.press(1, PUNCH)
    assert guest.screen == "connecting"
    for _ in range(int(20_000 / FRAME_MS)):
        pair.tick()
    assert guest.screen == "connecting" and guest.online is not None
    assert not guest.online.failure
    assert guest.online.hint.startswith("NO ANSWER YET AFTER 20 S: THE HOST MAY STILL BE")
    assert guest.online.hint.endswith("STILL TRYING")  # whole: the screen wraps it
    pair.press(0, PUNCH)  # the host: ready at last
    pair.until(lambda: host.screen == guest.screen == "match")


def _free_port() -> int:
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def test_watching_from_the_online_menu_over_real_udp(roster: Mapping[str, FighterDef]) -> None:
    """Host, guest and a spectator: three flows on real sockets over 127.0.0.1."""
    import time

    from game.cli_netplay import net_hooks

    port = _free_port()
    rules = MatchConfig(round_seconds=2, rounds_to_win=1)
    host, guest, watcher = (
        Flow(roster, net=net_hooks(roster), online_rules=rules, host_port=port) for _ in range(3)
    )
    flows = (host, guest, watcher)

    def run(ticks: int, done: object = None) -> None:
        for _ in range(ticks):
            for flow in flows:
                flow.tick([NONE, NONE])
            time.sleep(0.001)
            if callable(done) and done():
                return

    try:
        host.start_online(0, str(port))
        host.tick([PUNCH, NONE])
        guest.start_online(1, f"127.0.0.1:{port}")
        guest.tick([PUNCH, NONE])
        run(3000, lambda: host.screen == guest.screen == "match")
        assert host.screen == guest.screen == "match"
        run(30)
        for _ in range(3):
            watcher.tick([DOWN, NONE])
            watcher.tick([NONE, NONE])
        watcher.tick([PUNCH, NONE])  # ONLINE
        watcher.tick([NONE, NONE])
        for _ in range(2):
            watcher.tick([DOWN, NONE])
            watcher.tick([NONE, NONE])
        watcher.tick([PUNCH, NONE])  # WATCH
        assert watcher.screen == "address" and watcher.address_for == "watch"
        watcher.address = f"127.0.0.1:{port}"
        watcher.key_named("enter")
        run(3000, lambda: watcher.screen == "results" and host.screen == "results")
        assert watcher.screen == "results" and host.screen == "results"
        # A spectator's results: no REMATCH or CHARACTER SELECT (only the players can).
        assert result_items(watcher) == ("SAVE REPLAY", "TITLE") and watcher.cursor == 1
        seen, played = watcher.session, host.session
        assert seen is not None and played is not None and seen.over and played.over
        assert seen.tick == played.tick and seen.inputs == played.inputs
        assert checksum_of(seen.snapshot_at(seen.tick)) == checksum_of(  # type: ignore[arg-type]
            played.snapshot_at(played.tick)  # type: ignore[arg-type]
        )
    finally:
        for flow in flows:
            flow.leave_online()


def _to_results(pair: Pair) -> None:
    pair.connect()
    host, guest = pair.flows
    pair.until(lambda: host.screen == guest.screen == "results", ticks=3000)
    for _ in range(30):  # the results menu answers once the controls are let go
        pair.tick()


@pytest.mark.parametrize(("item", "cursor"), [("JOIN", 1), ("WATCH", 2)])
def test_esc_on_the_address_goes_back_to_the_online_menu(
    roster: Mapping[str, FighterDef], item: str, cursor: int
) -> None:
    """Esc is the keyboard's START too: the ONLINE menu must not take it as a choice."""
    flow = Flow(roster, net=_hooks(FakeNetwork.preset("lan", 1), 1, []))
    flow.screen, flow.cursor = "online", cursor
    flow.tick([PUNCH, NONE])
    flow.tick([NONE, NONE])
    assert flow.screen == "address" and flow.address_for == item.lower()
    flow.key_named("escape")
    for _ in range(3):
        flow.tick([START, NONE])  # the same Esc, held for a few ticks
    flow.tick([NONE, NONE])
    assert flow.screen == "online" and flow.cursor == cursor


@pytest.mark.parametrize("address", ["999.1.1.1:70000", "host:", "[::1]:7500"])
def test_a_bad_address_is_said_on_the_address_screen(
    roster: Mapping[str, FighterDef], address: str
) -> None:
    opened: list[str] = []
    flow = Flow(roster, net=_hooks(FakeNetwork.preset("lan", 1), 1, opened))
    flow.screen, flow.address_for, flow.address = "address", "join", address
    flow.key_named("enter")
    assert flow.screen == "address" and opened == []
    assert "NOT AN ADDRESS" in flow.message or "IPV6" in flow.message
    flow.address_for = "watch"
    flow.key_named("enter")
    assert flow.screen == "address" and flow.message and flow.online is None


def test_the_other_side_leaving_as_the_match_ends_is_said_on_the_results(
    roster: Mapping[str, FighterDef],
) -> None:
    """The guest leaves while the host still shows the match's end (the window's polls
    between frames may hear the Bye there too): the results still say so."""
    pair = Pair(roster)
    host, guest = pair.flows
    pair.connect()
    pair.until(lambda: guest.online is not None and guest.online.peer.status == "done")  # type: ignore[union-attr]
    guest.leave_online()
    pair.until(lambda: host.screen == "results")
    pair.tick()
    assert host.message == "OPPONENT LEFT"


def test_the_other_side_asking_for_a_rematch_is_said(roster: Mapping[str, FighterDef]) -> None:
    pair = Pair(roster)
    host, guest = pair.flows
    _to_results(pair)
    pair.press(1, PUNCH)  # the guest: REMATCH
    for _ in range(10):
        pair.tick()
    assert host.message == "THE OTHER SIDE WANTS A REMATCH"
    pair.press(0, PUNCH)
    pair.until(lambda: host.screen == guest.screen == "match")


def test_leaving_after_the_match_keeps_its_result_and_replay(
    roster: Mapping[str, FighterDef], tmp_path: object
) -> None:
    from pathlib import Path

    from game.app.replays import ReplayStore

    pair = Pair(roster)
    host, guest = pair.flows
    host.store = ReplayStore(Path(str(tmp_path)))
    _to_results(pair)
    for _ in range(3):
        pair.press(1, DOWN)
    pair.press(1, PUNCH)  # the guest: TITLE
    assert guest.screen == "title"
    pair.tick()
    assert host.message == "OPPONENT LEFT"
    # No one to play with: REMATCH and CHARACTER SELECT are no longer offered, and the
    # cursor, on REMATCH, goes to TITLE.
    pair.tick()
    assert result_items(host) == ("SAVE REPLAY", "TITLE") and host.cursor == 1
    pair.press(0, Pad(up=True))
    pair.press(0, PUNCH)  # SAVE REPLAY: the match did finish
    assert host.saved_to is not None and host.saved_to.exists()
    assert host.screen == "results" and host.online is not None


def test_leaving_while_the_other_waits_for_a_rematch_is_heard(
    roster: Mapping[str, FighterDef],
) -> None:
    pair = Pair(roster)
    host, _guest = pair.flows
    _to_results(pair)
    pair.press(0, PUNCH)  # the host: REMATCH
    assert host.screen == "connecting"
    for _ in range(3):
        pair.press(1, DOWN)
    pair.press(1, PUNCH)  # the guest: TITLE
    for _ in range(10):
        pair.tick()
    assert host.online is not None and host.online.failure == "THE OTHER SIDE LEFT"


def test_a_rematch_waits_more_than_a_join_does(roster: Mapping[str, FighterDef]) -> None:
    """The guest asks for the rematch first; the host comes back 12 s later."""
    pair = Pair(roster)
    host, guest = pair.flows
    _to_results(pair)
    pair.press(1, PUNCH)  # the guest: REMATCH
    for _ in range(int(12_000 / FRAME_MS)):
        pair.tick()
    assert guest.screen == "connecting" and guest.online is not None
    assert not guest.online.failure
    pair.press(0, PUNCH)  # the host: REMATCH
    pair.until(lambda: host.screen == guest.screen == "match")


def test_each_side_plays_with_its_own_input_delay(roster: Mapping[str, FighterDef]) -> None:
    pair = Pair(roster)
    host, guest = pair.flows
    host.online_delay = 4  # `netplay host --delay 4`
    pair.connect()
    assert host.online is not None and host.online.peer is not None
    assert guest.online is not None and guest.online.peer is not None
    assert (host.online.peer.delay, host.online.peer.remote_delay) == (4, 2)
    assert (guest.online.peer.delay, guest.online.peer.remote_delay) == (2, 4)


def test_a_second_try_starts_from_the_fighter_picked_before(
    roster: Mapping[str, FighterDef],
) -> None:
    flow = Flow(roster, net=_hooks(FakeNetwork.preset("lan", 1), 1, []))
    flow.screen, flow.address_for = "address", "join"
    flow.key_named("enter")
    for _ in range(3):
        flow.tick([NONE, NONE])
    for _ in range(2):
        flow.tick([RIGHT, NONE])
        flow.tick([NONE, NONE])
    assert flow.online is not None and flow.online.fighter == 2
    flow.tick([PUNCH, NONE])
    flow.tick([NONE, NONE])
    assert flow.screen == "connecting"
    flow.tick([KICK, NONE])  # no one there: give up
    assert flow.screen == "online" and flow.cursor == 1
    flow.tick([NONE, NONE])
    flow.tick([PUNCH, NONE])  # JOIN again
    flow.tick([NONE, NONE])
    flow.key_named("enter")
    assert flow.screen == "online_select" and flow.online is not None
    assert flow.online.fighter == 2


def test_a_desync_heard_on_the_results_is_said_and_dumped(
    roster: Mapping[str, FighterDef], tmp_path: object
) -> None:
    """The other side's last checksum can come after this side's match has ended: a
    difference then is a desync (with its dumps), not a disconnection."""
    from pathlib import Path

    from game.net import protocol as p

    pair = Pair(roster)
    host, _guest = pair.flows
    assert host.net is not None
    host.net.desync_folder = Path(str(tmp_path))
    _to_results(pair)
    peer = host.online.peer  # type: ignore[union-attr]
    assert peer is not None
    tick = max(peer._local_sums)
    peer._take_sum(p.Checksum(tick, peer._local_sums[tick][0] ^ 1))  # theirs, late, different
    pair.tick()
    assert host.message.startswith(f"DESYNC AT TICK {tick}: DUMP IN ")
    assert host.online is not None and host.online.dumps and host.online.dumps[0].exists()


def test_a_guest_that_gave_up_while_the_host_picked_does_not_hold_up_the_next(
    roster: Mapping[str, FighterDef],
) -> None:
    """Real UDP: one guest asks while the host picks, gives up, and another asks. Once
    the host is ready, the live one plays it at once (not 5 s later)."""
    import time

    from game.cli_netplay import net_hooks

    port = _free_port()
    host = Flow(roster, net=net_hooks(roster), host_port=port)
    first, second = (Flow(roster, net=net_hooks(roster)) for _ in range(2))
    flows = [host, first, second]

    def run(seconds: float, done: object = lambda: False) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end and not (callable(done) and done()):
            for flow in flows:
                flow.tick([NONE, NONE])
            time.sleep(1 / 120)

    try:
        host.screen, host.cursor = "online", 0
        host.tick([PUNCH, NONE])  # HOST: listening, picking
        host.tick([NONE, NONE])
        for guest in (first, second):
            guest.screen, guest.address_for = "address", "join"
            guest.address = f"127.0.0.1:{port}"
            guest.key_named("enter")
            run(0.1)
            guest.tick([PUNCH, NONE])
            guest.tick([NONE, NONE])
            assert guest.screen == "connecting"
            run(0.5)
            if guest is first:
                guest.tick([KICK, NONE])  # gives up
                flows.remove(first)
        host.tick([PUNCH, NONE])  # ready at last
        host.tick([NONE, NONE])
        start = time.monotonic()
        run(10, lambda: host.screen == second.screen == "match")
        assert host.screen == second.screen == "match"
        assert time.monotonic() - start < 2.0
    finally:
        for flow in (host, first, second):
            flow.leave_online()


def test_start_on_the_online_results_asks_for_no_rematch(
    roster: Mapping[str, FighterDef],
) -> None:
    """Esc (the keyboard's start) on the results, cursor on REMATCH: nothing is chosen."""
    pair = Pair(roster)
    host, guest = pair.flows
    _to_results(pair)
    assert host.cursor == 0
    pair.press(0, START)
    for _ in range(10):
        pair.tick()
    assert host.screen == "results" and guest.message != "THE OTHER SIDE WANTS A REMATCH"


def test_strangers_packets_do_not_end_hosting_in_the_window(
    roster: Mapping[str, FighterDef],
) -> None:
    """Real UDP: a 12-byte Sync of another protocol version and a Sync of another game
    version (its cookie echoed) once showed NO MATCH; now the host says whom it turned
    away and goes on waiting, and a guest then plays."""
    import dataclasses
    import socket
    import struct
    import time
    import zlib

    from game.cli_netplay import net_hooks
    from game.net import protocol as p
    from game.net.handshake import Handshake

    port = _free_port()
    host = Flow(roster, net=net_hooks(roster), host_port=port)
    guest = Flow(roster, net=net_hooks(roster))
    flows = [host]
    stranger = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    stranger.bind(("127.0.0.2", 0))  # another machine: one let go keeps it out
    stranger.setblocking(False)

    def run(seconds: float, done: object = lambda: False) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end and not (callable(done) and done()):
            for flow in flows:
                flow.tick([NONE, NONE])
            time.sleep(1 / 120)

    def answers() -> list[p.Message]:
        got = []
        while True:
            try:
                got.append(p.decode(stranger.recv(2048))[1])
            except BlockingIOError:
                return got

    try:
        host.screen, host.cursor = "online", 0
        host.tick([PUNCH, NONE])  # HOST
        host.tick([NONE, NONE])
        host.tick([PUNCH, NONE])  # the fighter: waiting for an opponent
        host.tick([NONE, NONE])
        assert host.screen == "connecting"
        head = struct.pack("<2sBBI", b"CS", p.VERSION + 1, p.SYNC, 0)
        stranger.sendto(head + struct.pack("<I", zlib.crc32(head)), ("127.0.0.1", port))
        mine = Handshake(
            _Silent(), lambda: 0.0, roster, role=p.GUEST, fighter="kiko", label="x", delay=2
        ).mine
        sync = dataclasses.replace(mine, version="9.9.9")
        stranger.sendto(p.encode(sync), ("127.0.0.1", port))
        cookies: list[p.Message] = []
        run(5, lambda: bool(cookies.extend(answers()) or cookies))
        (cookie,) = cookies
        assert isinstance(cookie, p.Cookie)
        stranger.sendto(
            p.encode(dataclasses.replace(sync, cookie=cookie.cookie)), ("127.0.0.1", port)
        )
        run(5, lambda: host.online is not None and bool(host.online.hint))
        assert host.screen == "connecting" and host.online is not None
        assert not host.online.failure  # no NO MATCH
        assert "DIFFERENT VERSION" in host.online.hint
        assert p.Bye(p.DIFFERENT_VERSION) in answers()
        guest.screen, guest.address_for = "address", "join"
        guest.address = f"127.0.0.1:{port}"
        guest.key_named("enter")
        flows.append(guest)
        run(0.1)
        guest.tick([PUNCH, NONE])
        guest.tick([NONE, NONE])
        run(10, lambda: host.screen == guest.screen == "match")
        assert host.screen == guest.screen == "match"
    finally:
        stranger.close()
        for flow in (host, guest):
            flow.leave_online()


class _Silent:
    def send(self, data: bytes) -> None:
        pass

    def receive(self) -> list[bytes]:
        return []
