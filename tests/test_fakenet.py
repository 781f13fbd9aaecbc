"""The fake network the rollback tests play over: each preset's damage, measured."""

from __future__ import annotations

import itertools
import struct

import pytest

from game.net.fakenet import PRESETS, Damage, FakeNetwork

PACKETS = 20_000


def _run(net: FakeNetwork, packets: int = PACKETS) -> list[tuple[int, float]]:
    """Send `packets` from side 0, one a millisecond; (sequence, arrival ms) received."""
    got: list[tuple[int, float]] = []
    for n in range(packets):
        net.send(0, struct.pack("<I", n) + bytes(8))
        net.advance(1.0)
        got += [(struct.unpack_from("<I", d)[0], net.now_ms) for d in net.take(1)]
    net.advance(10_000.0)
    got += [(struct.unpack_from("<I", d)[0], net.now_ms) for d in net.take(1)]
    return got


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_each_preset_does_the_damage_it_says(name: str) -> None:
    damage = PRESETS[name]
    net = FakeNetwork.preset(name, seed=3)
    got = _run(net)
    seqs = [s for s, _ in got]
    unique = set(seqs)
    loss = 1.0 - len(unique) / PACKETS
    assert loss == pytest.approx(damage.loss, abs=0.012), loss
    assert net.stats(0) == (PACKETS, PACKETS - len(unique))
    duplicates = (len(seqs) - len(unique)) / len(unique)
    assert duplicates == pytest.approx(damage.duplicate, abs=0.006), duplicates
    # Delays (first copies, those that arrived while sending): latency +- jitter.
    delays = [at - (s + 1) for s, at in got if at < PACKETS]
    mean = sum(delays) / len(delays)
    assert mean == pytest.approx(damage.latency_ms, abs=3.0), mean
    assert min(delays) >= damage.latency_ms - damage.jitter_ms - 1.0
    assert max(delays) <= damage.latency_ms + damage.jitter_ms + 1.0
    reordered = sum(1 for a, b in itertools.pairwise(seqs) if b < a)
    assert (reordered > 0) == (damage.jitter_ms > 0), reordered


def test_mobile_loses_in_bursts_of_four() -> None:
    net = FakeNetwork.preset("mobile", seed=5)
    arrived = {s for s, _ in _run(net)}
    runs, current = [], 0
    for n in range(PACKETS):
        if n in arrived:
            if current:
                runs.append(current)
            current = 0
        else:
            current += 1
    mean_run = sum(runs) / len(runs)
    assert mean_run == pytest.approx(4.0, abs=0.5), mean_run
    poor_runs = FakeNetwork.preset("poor", seed=5)
    arrived = {s for s, _ in _run(poor_runs)}
    lost = [n for n in range(PACKETS) if n not in arrived]
    pairs = sum(1 for a, b in itertools.pairwise(lost) if b == a + 1)
    assert pairs / len(lost) < 0.1  # independent losses rarely come two in a row


def test_the_same_seed_gives_the_same_deliveries_and_directions_are_apart() -> None:
    a, b = FakeNetwork.preset("terrible", seed=9), FakeNetwork.preset("terrible", seed=9)
    assert _run(a, 3000) == _run(b, 3000)
    assert _run(FakeNetwork.preset("terrible", seed=10), 3000) != _run(
        FakeNetwork.preset("terrible", seed=9), 3000
    )
    net = FakeNetwork((Damage(latency_ms=5.0), Damage(latency_ms=50.0)))
    left, right = net.endpoint(0), net.endpoint(1)
    left.send(b"to the right")
    right.send(b"to the left")
    net.advance(10.0)
    assert right.receive() == [b"to the right"] and left.receive() == []
    net.advance(45.0)
    assert left.receive() == [b"to the left"]
