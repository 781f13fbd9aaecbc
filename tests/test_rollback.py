"""Online play over the fake network: two rollback peers, each on its own clock, play
CPU-driven matches through every damage preset and must agree on the checksum of every
confirmed tick; the link watch, leaving, desyncs, the handshake's refusals, time sync,
and junk thrown at a live session."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import random
import struct
import zlib
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import pytest

from game.controllers import CpuController
from game.net import protocol as p
from game.net.fakenet import PRESETS, Damage, FakeNetwork
from game.net.handshake import FORGET_AFTER_MS, Handshake
from game.net.online import write_desync_dumps
from game.net.peer import (
    DISCONNECTED_MS,
    INTERRUPTED_MS,
    MAX_PREDICTION,
    MAX_SLOWDOWN,
    TICK_MS,
    RollbackPeer,
)
from game.net.rehearsal import Rehearsal, handshake, rehearse, run_handshakes
from game.net.transport import Transport
from game.runner import MatchStats
from game.sim.components import Health
from game.sim.events import Hit
from game.sim.fighters import FighterDef
from game.sim.state import MatchConfig

Roster = Mapping[str, FighterDef]
TICKS = 1800
FIGHTERS = ("kiko", "tetsu")
# A frame is late by at most one (lengthened) frame.
ONE_FRAME = TICK_MS * (1.0 + MAX_SLOWDOWN)


def _cpus(a: str = "4", b: str = "6") -> list[CpuController]:
    return [CpuController(a), CpuController(b)]


def _play(roster: Roster, preset: str, seed: int, **kw: object) -> Rehearsal:
    net = FakeNetwork.preset(preset, seed)
    return rehearse(net, roster, FIGHTERS, _cpus(), ticks=TICKS, seed=seed, **kw)  # type: ignore[arg-type]


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_both_sides_agree_on_every_confirmed_tick(roster: Roster, preset: str, seed: int) -> None:
    run = _play(roster, preset, seed)
    a, b = run.sides
    for side in run.sides:
        assert side.peer.status == "done" and side.peer.session.tick == TICKS
        assert len(side.sums) == TICKS + 1  # ticks 0..1800, every one confirmed
        assert side.peer.stats.longest_rollback <= MAX_PREDICTION
        assert side.most_predicted <= MAX_PREDICTION
        assert side.peer.stats.dropped == side.peer.stats.refused == 0
    assert a.sums == b.sums, f"first difference at tick {run.first_difference()}"
    assert sum(MatchStats.of(a.peer.session.events.all_events()).hits) >= 4  # a real fight
    assert a.peer.session.to_replay() == b.peer.session.to_replay()  # one replay, both sides
    if preset != "lan":  # the damage made the sides predict wrong, and roll back
        assert min(len(s.peer.stats.rollbacks) for s in run.sides) > 20


def test_a_pulled_cable_interrupts_then_disconnects_on_time(roster: Roster) -> None:
    cut = 10_000.0
    run = _play(roster, "lan", 1, cut_at_ms=cut)
    for side in run.sides:
        peer = side.peer
        heard = peer.last_heard_ms
        assert heard <= cut
        assert peer.interrupted_at_ms is not None and peer.disconnected_at_ms is not None
        assert 0 <= peer.interrupted_at_ms - (heard + INTERRUPTED_MS) < ONE_FRAME
        assert 0 <= peer.disconnected_at_ms - (heard + DISCONNECTED_MS) < ONE_FRAME
        assert peer.status == "disconnected"
        assert peer.predicted <= MAX_PREDICTION  # it waited, it did not run on alone
        assert 500 < peer.session.tick < 700  # 10 s in, and it stopped there


def test_leaving_ends_the_match_for_the_other_side_at_once(roster: Roster) -> None:
    def leave_at_5_s(side: int, peer: RollbackPeer) -> None:
        if side == 0 and peer.clock() >= 5000 and peer.status == "running":
            peer.leave()

    run = _play(roster, "poor", 4, on_frame=leave_at_5_s)
    left, other = run.sides[0].peer, run.sides[1].peer
    assert left.status == other.status == "disconnected"
    assert other.peer_left and not left.peer_left
    assert left.disconnected_at_ms is not None and other.disconnected_at_ms is not None
    # One trip across the network (100 +- 50 ms) and a frame, not the 5 s timeout.
    assert other.disconnected_at_ms - left.disconnected_at_ms < 150 + ONE_FRAME
    # Confirmed ticks agree up to where the match ended.
    n = min(len(run.sides[0].sums), len(run.sides[1].sums))
    assert n > 200 and run.sides[0].sums[:n] == run.sides[1].sums[:n]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_side_through_first_leaving_does_not_cut_the_other_short(
    roster: Roster, seed: int
) -> None:
    """A side leaves (Bye) as soon as its match has ended and the peer has all its
    inputs, as the game does; the peer, a tick or two from the end, still ends it."""

    def leave_when_through(side: int, peer: RollbackPeer) -> None:
        if peer.finished and not peer.link_lost and not left:
            left.append(side)
            peer.leave()

    left: list[int] = []
    # The side that leaves runs a little ahead (the other's clock is slow): the other is
    # behind when the Bye comes.
    run = _play(roster, "lan", seed, on_frame=leave_when_through, skew=(1.0, 1.08))
    assert len(left) == 1
    for side in run.sides:
        assert side.peer.status == "done" and side.peer.session.tick == TICKS
        assert len(side.sums) == TICKS + 1
    assert run.sides[0].sums == run.sides[1].sums
    assert run.sides[1 - left[0]].peer.link_lost  # it knows the other side has gone


def test_the_loss_figure_counts_a_duplicated_report_once(roster: Roster) -> None:
    """F1's LOSS over a link that loses 10 % and duplicates 30 %: about 10 %, not a
    figure the copies pull down to nothing."""
    damage = Damage(latency_ms=40.0, jitter_ms=10.0, loss=0.10, duplicate=0.30)
    net = FakeNetwork((damage, damage), seed=3)
    run = rehearse(net, roster, FIGHTERS, _cpus(), ticks=TICKS, seed=3)
    for side in run.sides:
        assert side.peer.stats.loss == pytest.approx(0.10, abs=0.04)


def test_a_desync_stops_both_sides_at_the_first_checked_tick_after_it(
    roster: Roster, tmp_path: Path
) -> None:
    def corrupt(side: int, peer: RollbackPeer) -> None:
        session = peer.session
        if side == 1 and session.tick == 300:  # a bug on one machine: health off by one
            health = session.state.world.component(session.state.fighters[0], Health)
            health.hp -= 1

    run = _play(roster, "lan", 5, on_frame=corrupt)
    for side in run.sides:
        peer = side.peer
        assert peer.status == "desync" and peer.desync is not None
        assert peer.desync.tick == 360  # the first checksum taken after tick 300
        assert peer.desync.local != peer.desync.remote
        assert peer.session.tick < 360 + 30  # it stopped there
        # The dump: the state at that tick and the inputs up to it, for debugging.
        (path,) = write_desync_dumps(peer, tmp_path, roster)
        dump = json.loads(path.read_text())
        assert path.name == f"desync-360-p{peer.local + 1}.json"
        assert dump["tick"] == 360 and dump["checksum"] == f"{peer.desync.local:016x}"
        assert dump["peer_checksum"] == f"{peer.desync.remote:016x}"
        assert len(dump["inputs"]) == 360 * 4
        state = bytes.fromhex(dump["state"])
        assert hashlib.blake2b(state, digest_size=8).hexdigest() == dump["checksum"]


def _shake(
    roster: Roster, change: Callable[[Handshake], None], wrap: Callable[[Transport], Transport]
) -> tuple[Handshake, Handshake]:
    net = FakeNetwork.preset("lan", 1)
    host = Handshake(net.endpoint(0), lambda: net.now_ms, roster, **_SIDE, role=p.HOST)
    guest = Handshake(wrap(net.endpoint(1)), lambda: net.now_ms, roster, **_SIDE, role=p.GUEST)
    change(guest)
    return run_handshakes(net, host, guest)


_SIDE: dict[str, Any] = {"fighter": "kiko", "label": "human", "delay": 2}


@pytest.mark.parametrize(
    ("field", "value", "words"),
    [
        ("version", "9.9.9", "the other side runs a different version of Chibi Shock"),
        ("data_digest", b"\x00" * 8, "the other side has different fighter data"),
        ("encoding_digest", b"\x00" * 8, "computes a different state from the same data"),
        ("role", p.HOST, "both sides are hosting"),
        ("fighter", "nobody", "picked a fighter this game does not have (nobody)"),
    ],
)
def test_a_handshake_with_a_different_game_says_what_differs_on_both_sides(
    roster: Roster, field: str, value: object, words: str
) -> None:
    def change(guest: Handshake) -> None:
        guest.mine = dataclasses.replace(guest.mine, **{field: value})

    host, guest = _shake(roster, change, lambda t: t)
    assert not host.done and not guest.done
    assert host.failure is not None and words in host.failure
    assert guest.failure is not None  # told why, not left to time out
    assert "\n" not in host.failure + guest.failure


def test_another_protocol_version_is_named_not_timed_out(roster: Roster) -> None:
    class Newer:
        """The guest's packets as a game one protocol version on would send them."""

        def __init__(self, inner: Transport) -> None:
            self.inner = inner

        def send(self, data: bytes) -> None:
            self.inner.send(_reframe(data[:2] + bytes([p.VERSION + 1]) + data[3:]))

        def receive(self) -> list[bytes]:
            return self.inner.receive()

    host, _guest = _shake(roster, lambda g: None, Newer)
    assert host.failure == (
        f"the other side runs a different version of Chibi Shock (it speaks protocol "
        f"{p.VERSION + 1}, this game {p.VERSION})"
    )


def test_a_guest_gives_up_on_a_host_that_answered_then_went_silent(roster: Roster) -> None:
    """The host answers once, then its process is killed (no Bye): the guest's handshake
    fails 5 s after the last packet, not never."""
    net = FakeNetwork.preset("lan", 1)
    host = Handshake(net.endpoint(0), lambda: net.now_ms, roster, **_SIDE, role=p.HOST)
    guest = Handshake(net.endpoint(1), lambda: net.now_ms, roster, **_SIDE, role=p.GUEST)
    for shake in (guest, host, guest):
        shake.poll()
        net.advance(TICK_MS)
    assert guest.theirs is not None and not guest.done  # in the middle of it
    heard = net.now_ms - TICK_MS
    while guest.failure is None and net.now_ms < 60_000:
        guest.poll()
        net.advance(TICK_MS)
    assert guest.failure == "the host went silent in the middle of the handshake"
    assert FORGET_AFTER_MS < net.now_ms - heard < FORGET_AFTER_MS + 2 * TICK_MS


def test_the_host_settings_win_and_each_side_plays_its_pick(roster: Roster) -> None:
    net = FakeNetwork.preset("poor", 2)
    config = MatchConfig(round_seconds=20, rounds_to_win=3)
    host, guest = handshake(net, roster, FIGHTERS, seed=99, config=config)
    for shake, local in ((host, 0), (guest, 1)):
        setup = shake.setup()
        assert setup.seed == 99 and setup.config == config and setup.fighters == FIGHTERS
        assert setup.local == local and setup.labels == ("host", "guest")
    assert host.setup().token == guest.setup().token != 0


def test_the_side_that_runs_fast_slows_down_smoothly(roster: Roster) -> None:
    # Side 1's clock runs 5 % fast: without time sync it would hit the prediction wall
    # (wait a whole frame) about one frame in twenty.
    run = _play(roster, "lan", 6, skew=(1.0, 0.95))
    fast = run.sides[1].peer
    assert fast.stats.waits < TICKS * 0.005
    assert TICK_MS < fast.frame_ms() <= TICK_MS * (1 + MAX_SLOWDOWN)
    assert run.sides[0].sums == run.sides[1].sums


class Junk:
    """A side's transport with junk mixed into what arrives: random bytes, real packets
    damaged, real packets with another session's token, hostile well-formed inputs."""

    def __init__(self, inner: Transport, rng: random.Random) -> None:
        self.inner, self.rng, self.thrown = inner, rng, 0
        self.seen: list[bytes] = []

    def send(self, data: bytes) -> None:
        self.inner.send(data)

    def receive(self) -> list[bytes]:
        got = self.inner.receive()
        self.seen = (self.seen + got)[-50:]
        junk = [self._junk() for _ in range(self.rng.randrange(4))]
        self.thrown += len(junk)
        mixed = got + junk
        self.rng.shuffle(mixed)  # (reordering among one poll's packets is harmless)
        return mixed

    def _junk(self) -> bytes:
        rng = self.rng
        kind = rng.randrange(4)
        if kind == 0 or not self.seen:
            return rng.randbytes(rng.randrange(120))
        real = bytearray(rng.choice(self.seen))
        if kind == 1:  # damaged on the way
            real[rng.randrange(len(real))] ^= 1 << rng.randrange(8)
            return bytes(real)
        if kind == 2:  # another match's (a wrong token, a CRC that fits)
            real[4:8] = struct.pack("<I", rng.getrandbits(32) | 1 << 31)
            return _reframe(bytes(real))
        # A hostile peer: its own token, but inputs for ticks far ahead, or a gap.
        token = struct.unpack_from("<I", real, 4)[0]
        first = rng.choice([10**6, 2**31 - 100])
        return p.encode(p.Inputs(first, (rng.randrange(256),), -1), token)


def _reframe(data: bytes) -> bytes:
    body = data[:-4]
    return body + struct.pack("<I", zlib.crc32(body))


def test_junk_thrown_at_a_live_session_changes_nothing(roster: Roster) -> None:
    clean = _play(roster, "poor", 7)
    rng = random.Random(7)
    junked: dict[int, Junk] = {}

    def wrap(side: int, transport: Transport) -> Transport:
        junked[side] = Junk(transport, rng)
        return junked[side]

    dirty = _play(roster, "poor", 7, wrap=wrap)
    assert dirty.sides[0].sums == clean.sides[0].sums  # tick for tick, the same match
    for side, j in junked.items():
        stats = dirty.sides[side].peer.stats
        assert j.thrown > 1000
        assert stats.dropped + stats.refused == j.thrown


def test_effects_through_rollbacks_fire_once_per_confirmed_event(roster: Roster) -> None:
    """What presentation is told online (fired minus cancelled, drained every frame as
    the window does) ends as exactly the confirmed match's events: a hit rolled back and
    re-simulated never sparks twice, one that did not happen after all is taken back."""
    shown: dict[object, object] = {}
    fired_total = [0, 0]  # fired, cancelled

    def drain(side: int, peer: RollbackPeer) -> None:
        if side != 1:
            return
        fired, cancelled = peer.session.drain_effects()
        for event in cancelled:
            assert shown.pop(event.key) == event  # only what was shown is taken back
            fired_total[1] += 1
        for event in fired:
            assert event.key not in shown  # never twice
            shown[event.key] = event
            fired_total[0] += 1

    run = _play(roster, "terrible", 2, on_frame=drain)
    session = run.sides[1].peer.session
    confirmed = {e.key: e for e in session.events.all_events()}
    assert shown == confirmed
    assert fired_total[1] > 0  # the rollbacks did take some back: the test saw them
    assert any(isinstance(e, Hit) for e in shown.values())


def test_a_checksum_forged_on_one_direction_stops_both_sides_with_desync(
    roster: Roster, tmp_path: Path
) -> None:
    """Side 1's checksums reach side 0 changed (a bit flipped, the CRC made to fit):
    side 0 finds the difference, and side 1, which saw nothing wrong, is told and stops
    with DESYNC at the same tick (not "the opponent left"); both write their dump."""

    class Forged:
        def __init__(self, inner: Transport) -> None:
            self.inner = inner

        def send(self, data: bytes) -> None:
            self.inner.send(data)

        def receive(self) -> list[bytes]:
            out = []
            for data in self.inner.receive():
                token, message = p.decode(data)
                if isinstance(message, p.Checksum):
                    data = p.encode(p.Checksum(message.tick, message.value ^ 1), token)
                out.append(data)
            return out

    run = _play(roster, "lan", 5, wrap=lambda side, t: Forged(t) if side == 0 else t)
    ticks = set()
    for side in run.sides:
        peer = side.peer
        assert peer.status == "desync" and peer.desync is not None, peer.status
        ticks.add(peer.desync.tick)
        (path,) = write_desync_dumps(peer, tmp_path, roster)
        assert json.loads(path.read_text())["tick"] == peer.desync.tick
    assert ticks == {60}  # the first checksum
    told = run.sides[1].peer.desync
    assert told is not None and told.local == told.remote  # its own sum matched: it was told


def test_a_long_match_keeps_only_its_input_log_a_tick(
    roster: Roster, monkeypatch: pytest.MonkeyPatch
) -> None:
    """What both peers keep between tick 600 and 1800 of a match over the poor network
    (rolling back all along), measured with tracemalloc: a reference a tick for the
    input log, and nothing else that grows with the match (the inputs planned and
    received are dropped once used, the confirmed flags once confirmed, the rollbacks
    kept are the last ROLLBACKS_KEPT). It was over 190 bytes a tick a side."""
    import gc
    import tracemalloc

    from game.controllers import PatternController
    from game.net import peer as peer_module
    from game.net.peer import online_peer

    monkeypatch.setattr(peer_module, "ROLLBACKS_KEPT", 64, raising=False)
    net = FakeNetwork.preset("poor", 3)
    config = MatchConfig(round_seconds=3600, rounds_to_win=1)  # walking, guarding: no end
    pads = [
        PatternController.looping("B*6,F*6,D*3,.*7,G*2"),
        PatternController.looping("F*5,B*5,G*4,.*3,D*2"),
    ]
    shakes = handshake(net, roster, FIGHTERS, seed=3, config=config)
    peers = [
        online_peer(shakes[s].setup(), roster, pads[s], net.endpoint(s), lambda: net.now_ms)
        for s in (0, 1)
    ]
    held: dict[int, tracemalloc.Snapshot] = {}  # tick -> bytes traced (all along: what is kept and
    # renewed, the snapshot ring, is traced at both points)
    tracemalloc.start()
    try:
        while peers[0].session.tick < 1800:
            net.advance(TICK_MS)
            for peer in peers:
                peer.frame()
            tick = peers[0].session.tick
            if tick in (600, 1800) and tick not in held:
                gc.collect()
                held[tick] = tracemalloc.take_snapshot()
    finally:
        tracemalloc.stop()
    # What the session and the peer allocate (the snapshots' contents, allocated by the
    # simulation, are left out: the ring keeps 16 and the checksums 8, whose sizes vary
    # with the state, up to 100 kB between two points).
    ours = [tracemalloc.Filter(False, "*/game/sim/*")]
    stats = held[1800].filter_traces(ours).compare_to(held[600].filter_traces(ours), "filename")
    grown = sum(s.size_diff for s in stats)
    assert min(p.stats.longest_rollback for p in peers) > 1  # it did roll back
    per_tick = grown / 1200 / 2
    # (15 today: the log's reference a tick, its list's spare room, the inputs not
    # dropped yet)
    assert per_tick < 24, f"{per_tick:.0f} bytes a tick a side"
