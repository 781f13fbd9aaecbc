"""GGPO-style sync test: re-simulating a tick from a saved state gives the same state."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Mapping
from pathlib import Path

from game.sim import events as ev
from game.sim.cpu import cpu_input, level_named
from game.sim.fighters import FighterDef
from game.sim.state import MatchConfig, checksum, checksum_of, load, new_game, save
from game.sim.step import step
from tests.scenario import play_cpu

Roster = Mapping[str, FighterDef]
ROOT = Path(__file__).resolve().parent.parent
SYNC_TICKS = 3000

CHECKSUM_SCRIPT = """
from game.sim.state import checksum
from tests.fixtures import load_fixture_roster
from tests.scenario import play_cpu

run = play_cpu(load_fixture_roster(), ("kiko", "tetsu"), ("normal", "hard"), seed=77, max_ticks=600)
print(run.state.tick, checksum(run.state))
"""


def test_every_tick_resimulates_identically(roster: Roster) -> None:
    # Three wins needed, so the 3000 ticks are (nearly) all live fighting.
    # Seed 4: a run whose 3000 ticks hold every kind of event below (seeds 1-3 and 5,
    # with the CPU that reads sequences' trust and steps out of the edge, no knockdown).
    state = new_game(roster, ("kiko", "tetsu"), seed=4, config=MatchConfig(rounds_to_win=3))
    level = level_named("normal")
    seen: dict[type, int] = {}
    for _ in range(SYNC_TICKS):
        inp = (cpu_input(state, 0, level), cpu_input(state, 1, level))
        snap = save(state)
        events_a = step(state, inp)
        c1 = checksum(state)
        load(state, snap)
        assert save(state) == snap
        events_b = step(state, inp)
        c2 = checksum(state)
        assert c1 == c2, f"tick {state.tick - 1}: checksum differs after rollback"
        assert events_a == events_b, f"tick {state.tick - 1}: events differ after rollback"
        for e in events_a:
            seen[type(e)] = seen.get(type(e), 0) + 1
    assert state.tick == SYNC_TICKS
    # The run covered the interesting ticks: blows, shocks, falls and round ends.
    for kind in (ev.Hit, ev.ShockEvent, ev.Knockdown, ev.RoundEnd, ev.RoundStart):
        assert seen.get(kind, 0) > 0, f"no {kind.__name__} in {SYNC_TICKS} ticks"


def test_rollback_several_ticks_replays_identically(roster: Roster) -> None:
    """Load a state saved 8 ticks back and re-run the same inputs: same checksums."""
    state = new_game(roster, ("bonbon", "tetsu"), seed=5)
    hard, normal = level_named("hard"), level_named("normal")
    history: list[tuple[tuple[int, int], str]] = []
    snaps = []
    for _ in range(1200):
        snaps.append(save(state))
        inp = (cpu_input(state, 0, hard), cpu_input(state, 1, normal))
        step(state, inp)
        history.append((inp, checksum(state)))
    for start in range(0, 1200 - 8, 97):
        load(state, snaps[start])
        for inp, expected in history[start : start + 8]:
            step(state, inp)
            assert checksum(state) == expected


def test_checksum_is_the_same_in_every_process(roster: Roster) -> None:
    outputs = []
    for hash_seed in ("0", "12345", "random"):
        env = {**os.environ, "PYTHONHASHSEED": hash_seed}
        done = subprocess.run(
            [sys.executable, "-c", CHECKSUM_SCRIPT],
            cwd=ROOT,
            env=env,
            capture_output=True,
            text=True,
            timeout=60,
            check=True,
        )
        outputs.append(done.stdout.strip())
    assert len(set(outputs)) == 1, outputs
    # And the same as this process's own.
    state = play_cpu(roster, ("kiko", "tetsu"), ("normal", "hard"), seed=77, max_ticks=600).state
    assert outputs[0] == f"{state.tick} {checksum(state)}"
    assert state.tick == 600


def test_saved_snapshot_does_not_change_when_the_state_moves_on(roster: Roster) -> None:
    state = new_game(roster, ("kiko", "bonbon"), seed=9)
    level = level_named("normal")

    def run_to(tick: int) -> None:
        while state.tick < tick:
            step(state, (cpu_input(state, 0, level), cpu_input(state, 1, level)))

    run_to(400)
    snap = save(state)
    text = repr(snap)
    digest = checksum_of(snap)
    assert digest == checksum(state)
    run_to(900)
    assert checksum(state) != digest
    assert repr(snap) == text
    assert checksum_of(snap) == digest
    # The snapshot still restores the state it was taken from.
    load(state, snap)
    assert checksum(state) == digest
    assert state.tick == 400
    # And stepping the restored state does not reach back into the snapshot either.
    run_to(500)
    assert repr(snap) == text


def test_checksum_tells_states_apart(roster: Roster) -> None:
    a = new_game(roster, ("kiko", "tetsu"), seed=1)
    b = new_game(roster, ("kiko", "tetsu"), seed=1)
    assert checksum(a) == checksum(b)
    assert checksum(a) != checksum(new_game(roster, ("kiko", "tetsu"), seed=2))
    assert checksum(a) != checksum(new_game(roster, ("tetsu", "kiko"), seed=1))
    step(a, (0, 0))
    assert checksum(a) != checksum(b)
    step(b, (0, 0))
    assert checksum(a) == checksum(b)
    step(a, (1, 0))  # held buttons are state too
    step(b, (0, 0))
    assert checksum(a) != checksum(b)
