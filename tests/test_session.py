"""The match session: rollback and re-simulation, the input log, commands, the event log
that fires and cancels effects by key, and replays made from a session."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import pytest

from game.controllers import CpuController, PatternController, ReplayController
from game.replay import load_replay, save_replay
from game.session import EventLog, MatchSession, RollbackError, replay_session
from game.sim import events as ev
from game.sim.events import EventKey
from game.sim.fighters import FighterDef
from game.sim.inputs import KICK, PUNCH
from game.sim.state import GameState, checksum
from tests.scenario import cpu_session

Roster = Mapping[str, FighterDef]
TICKS = 1500


@dataclass
class Effects:
    """A stand-in presentation: the effects alive, by the key of the event that made
    them. Spawning one that is alive, or cancelling one that is not, is a bug."""

    alive: dict[EventKey, ev.Event]
    spawned: int = 0
    cancelled: int = 0

    def take(self, session: MatchSession) -> None:
        fired, cancelled = session.drain_effects()
        for event in cancelled:
            assert event.key in self.alive, f"cancelled {event.key} that was never shown"
            del self.alive[event.key]
            self.cancelled += 1
        for event in fired:
            assert event.key not in self.alive, f"{event.key} shown twice"
            self.alive[event.key] = event
            self.spawned += 1


@dataclass
class Late:
    """A remote player whose inputs never arrive in time: the session predicts them."""

    label: str = "remote"

    def buttons(self, state: GameState, player: int) -> int | None:
        return None


@pytest.mark.parametrize("drain", ["every re-simulation", "once a frame"])
def test_rollbacks_with_wrong_then_right_inputs_show_each_effect_once(
    roster: Roster, drain: str
) -> None:
    """A CPU match, replayed with player 2 as a remote whose inputs arrive 10 ticks
    late. Every 10 ticks: roll back 8 and re-simulate with the same inputs; then with a
    wrong prediction for those 8; then the true inputs of the last 10 arrive and it rolls
    back again. The effects left alive are exactly those of the match run straight
    through, and none was shown twice or cancelled without having been shown."""
    straight = cpu_session(roster, ("kiko", "tetsu"), ("normal", "hard"), seed=21)
    plain = Effects({})
    while straight.tick < TICKS:
        straight.advance()
        plain.take(straight)
    # A real match: rounds, hits, blocks and shocks, dozens of effects.
    assert {"round_start", "fight", "hit", "block", "shock"} <= {k[1] for k in plain.alive}
    assert len(plain.alive) > 30
    truth = straight.inputs

    session = MatchSession(
        roster, ("kiko", "tetsu"), [ReplayController(truth), Late()], seed=21, views=False
    )
    effects = Effects({})
    each = drain == "every re-simulation"
    while session.tick < TICKS:
        session.advance()
        effects.take(session)
        now = session.tick
        if now % 10:
            continue
        session.rollback_to(now - 8)
        session.resimulate(now)
        fired, cancelled = session.drain_effects() if each else ([], [])
        assert not fired and not cancelled, "re-simulating the same inputs showed something"
        for t in range(now - 8, now):
            session.set_input(t, 1, truth[t][1] ^ (PUNCH | KICK), confirmed=False)
        session.rollback_to(now - 8)
        session.resimulate(now)
        if each:
            effects.take(session)
        for t in range(now - 10, now):
            session.set_input(t, 1, truth[t][1])
        assert session.confirmed_tick == now - 1
        session.rollback_to(now - 10)
        session.resimulate(now)
        effects.take(session)
    assert session.inputs == truth
    assert checksum(session.state) == checksum(straight.state)
    assert effects.alive == plain.alive
    if each:
        assert effects.cancelled > 0  # the wrong inputs really did change what happened
        assert effects.spawned > len(plain.alive)


def test_a_predicted_input_is_corrected_by_rolling_back(roster: Roster) -> None:
    """A remote side whose input arrives late: predicted, then confirmed and re-run."""
    pattern = PatternController(lambda tick: PUNCH if tick % 37 < 3 else 0)
    truth = MatchSession(roster, ("kiko", "tetsu"), [CpuController("hard"), pattern], seed=3)
    online = MatchSession(roster, ("kiko", "tetsu"), [CpuController("hard"), Late()], seed=3)
    for _ in range(400):
        truth.advance()
    delay = 4
    while online.tick < 400:
        online.advance()
        arrived = online.tick - delay
        if arrived >= 0:
            assert not online.is_confirmed(arrived, 1)
            if online.set_input(arrived, 1, truth.inputs[arrived][1]):
                now = online.tick
                online.rollback_to(arrived)
                online.resimulate(now)
            assert online.is_confirmed(arrived, 1)
            assert online.confirmed_tick == arrived
    for tick in range(online.tick - delay, online.tick):
        online.set_input(tick, 1, truth.inputs[tick][1])
    now = online.tick
    online.rollback_to(now - delay)
    online.resimulate(now)
    assert online.inputs == truth.inputs
    assert checksum(online.state) == checksum(truth.state)
    assert online.confirmed_tick == now - 1


def test_rollback_beyond_the_snapshots_is_refused(roster: Roster) -> None:
    session = cpu_session(roster, ("kiko", "tetsu"), seed=1)
    for _ in range(40):
        session.advance()
    session.rollback_to(40 - 16)  # the oldest kept
    session.resimulate(40)
    with pytest.raises(RollbackError, match="cannot roll back to tick 10"):
        session.rollback_to(10)
    with pytest.raises(RollbackError):
        session.rollback_to(41)


def test_a_session_replays_to_the_same_checksum(roster: Roster, tmp_path: object) -> None:
    session = cpu_session(roster, ("bonbon", "kiko"), ("hard", "easy"), seed=8)
    for _ in range(300):
        session.advance()
    assert session.state.match.phase == "fight"
    session.command("restart_round")  # logged, so the replay restarts here too
    for _ in range(700):
        session.advance()
    replay = session.to_replay()
    assert replay.commands == ((300, "restart_round"),)
    assert replay.players == ("cpu:hard", "cpu:easy")
    assert len(replay.inputs) == 1000
    again = replay_session(replay, roster)
    while again.tick < len(replay.inputs):
        again.advance()
    assert checksum(again.state) == replay.checksum == checksum(session.state)
    # Without the command the match goes differently: it really was applied.
    ignored = MatchSession(
        roster, replay.fighters, [ReplayController(replay.inputs)] * 2, seed=replay.seed
    )
    while ignored.tick < len(replay.inputs):
        ignored.advance()
    assert checksum(ignored.state) != replay.checksum


def test_restart_round_resets_the_round_at_the_next_tick(roster: Roster) -> None:
    session = cpu_session(roster, ("kiko", "tetsu"), seed=2)
    for _ in range(300):
        session.advance()
    assert session.state.match.phase == "fight"
    session.command("restart_round")
    events = session.advance()
    assert session.state.match.phase == "intro"
    assert any(isinstance(e, ev.RoundStart) for e in events)
    with pytest.raises(ValueError, match="unknown command"):
        session.command("win_now")


def test_replay_with_commands_survives_the_file(roster: Roster, tmp_path: object) -> None:
    from pathlib import Path

    assert isinstance(tmp_path, Path)
    session = cpu_session(roster, ("kiko", "tetsu"), seed=6)
    for _ in range(200):
        session.advance()
    session.command("restart_round")
    session.advance()
    path = tmp_path / "r.json"
    save_replay(path, session.to_replay())
    assert load_replay(path) == session.to_replay()


def test_views_follow_the_ticks(roster: Roster) -> None:
    session = MatchSession(roster, ("kiko", "tetsu"), [CpuController()] * 2, seed=4)
    assert session.view.tick == 0
    for _ in range(120):
        session.advance()
    assert session.view.tick == 120 and session.previous_view.tick == 119
    headless = cpu_session(roster, ("kiko", "tetsu"), seed=4)  # views=False
    for _ in range(5):
        headless.advance()
    assert headless.view.tick == 0  # nothing extracted where nothing is drawn


def test_an_unfinished_prediction_cannot_become_a_replay(roster: Roster) -> None:
    session = MatchSession(roster, ("kiko", "tetsu"), [CpuController(), Late()], seed=1)
    for _ in range(10):
        session.advance()
    assert session.confirmed_tick == -1
    with pytest.raises(ValueError, match="confirmed only up to tick -1"):
        session.to_replay()


def test_a_confirmed_input_cannot_change_and_a_late_one_fills_only_predictions(
    roster: Roster,
) -> None:
    """A controller that misses one tick: only that tick is predicted. Its late input
    fills that tick (and no confirmed one after it); a confirmed input is never
    rewritten."""

    @dataclass
    class Flaky:
        label: str = "remote"

        def buttons(self, state: GameState, player: int) -> int | None:
            if state.tick == 150:
                return None
            return PUNCH if state.tick % 4 == 1 else 0

    session = MatchSession(roster, ("kiko", "tetsu"), [CpuController(), Flaky()], seed=5)
    for _ in range(160):
        session.advance()
    assert not session.is_confirmed(150, 1) and session.is_confirmed(151, 1)
    assert session.confirmed_tick == 149
    logged = session.inputs
    assert logged[150][1] == logged[149][1] == PUNCH  # predicted: the last input holds
    assert session.set_input(150, 1, 0) is True  # the prediction was wrong: roll back
    after = session.inputs
    assert after[150][1] == 0
    assert after[:150] == logged[:150] and after[151:] == logged[151:]  # nothing else
    assert session.confirmed_tick == 159
    assert session.set_input(153, 1, PUNCH) is False  # confirmed, the same: fine
    with pytest.raises(ValueError, match="confirmed as 16; it cannot become 0"):
        session.set_input(153, 1, 0)
    session.to_replay()  # every input is confirmed


def test_rollback_to_the_current_tick_does_nothing(roster: Roster) -> None:
    session = cpu_session(roster, ("kiko", "tetsu"), seed=1)
    for _ in range(40):
        session.advance()
    before = checksum(session.state)
    session.rollback_to(40)
    assert checksum(session.state) == before and session.tick == 40
    with pytest.raises(RollbackError, match=r"snapshots hold ticks 24\.\.39"):
        session.rollback_to(23)


def _hit(tick: int, x: float) -> ev.Hit:
    return ev.Hit(tick, 0, 1, "jab_punch", "head", (x, 0.9, 0.0), (0.0, 0.0, -1.0), 8, False)


def test_the_event_log_settles_what_presentation_is_told() -> None:
    log = EventLog()
    log.record(10, [_hit(10, 0.5)])
    assert log.drain() == ([_hit(10, 0.5)], [])
    # Re-simulated the same: nothing to tell.
    log.undo_from(10)
    log.record(10, [_hit(10, 0.5)])
    assert log.drain() == ([], [])
    # Re-simulated with the blow landing elsewhere: the old effect goes, the new one comes.
    log.undo_from(10)
    log.record(10, [_hit(10, 0.6)])
    assert log.drain() == ([_hit(10, 0.6)], [_hit(10, 0.5)])
    log.undo_from(10)
    log.record(10, [])
    assert log.drain() == ([], [_hit(10, 0.6)])
    # Fired and cancelled between two drains: never told at all.
    log.record(11, [_hit(11, 0.5)])
    log.undo_from(11)
    log.record(11, [])
    assert log.drain() == ([], [])
    # Cancelled and fired again, unchanged, between two drains: left alone.
    log.record(12, [_hit(12, 0.5)])
    log.drain()
    log.undo_from(12)
    log.record(12, [])
    log.undo_from(12)
    log.record(12, [_hit(12, 0.5)])
    assert log.drain() == ([], [])
    assert log.live[_hit(12, 0.5).key] == _hit(12, 0.5)
