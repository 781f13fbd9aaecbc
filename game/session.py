"""The match session: the one seam every loop that plays a match goes through.

A `MatchSession` owns a match: its `GameState`, a ring of snapshots of the last ticks, the
input log (per tick, per player, confirmed or predicted), the commands logged between
ticks, the event log, and one controller per side. Windows, the headless `sim` and
`replay` commands, the GIF demo, the scene builder, attract mode and (later) training and
online play all drive a match through `advance()`; nothing else calls `step` in a loop.

GGPO's contract, in these terms:
- `advance()` runs one tick: it asks each controller for its player's buttons (a
  controller that does not know them yet, a remote peer, gets a prediction: that
  player's last input), saves the state, steps it, and logs inputs and events.
- `set_input(tick, player, buttons)` corrects a logged input (a late remote input);
  `rollback_to(tick)` loads the snapshot of `tick`, after which `advance()` re-simulates
  from the log up to where the match was, with the corrected inputs.
- Effects are keyed by the event log (`EventLog`): an event fires the first time its
  key appears; one that a rollback removes is cancelled; one re-simulated again with the
  same key fires nothing. `drain_effects()` hands presentation what is new.

The session reads no clock and draws nothing. It lives beside `game.sim`, not in it,
because it is where the simulation meets the rest of the game: controllers (devices,
the CPU, recordings) and replays.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

from game.controllers import ReplayController
from game.replay import Replay, derived_digest
from game.sim.events import Event, EventKey, MatchEnd
from game.sim.fighters import FighterDef
from game.sim.inputs import TickInput
from game.sim.state import GameState, MatchConfig, Snapshot, checksum, load, new_game, save
from game.sim.step import COMMANDS, step
from game.sim.view import MatchView, extract

# Snapshots kept: a rollback can go back this many ticks (GGPO's prediction window is 8).
SNAPSHOT_TICKS = 16
PLAYERS = (0, 1)


class Controller(Protocol):
    """Whatever gives one player's buttons for a tick: a device, the CPU, a replay..."""

    @property
    def label(self) -> str:
        """Who plays, as replays record it ("human", "cpu:normal", ...)."""
        ...

    def buttons(self, state: GameState, player: int) -> int | None:
        """The buttons for the tick `state` is about to run, or None if not known yet
        (a remote peer's late input): the session then predicts them."""
        ...


class RollbackError(ValueError):
    """A rollback to a tick the session no longer (or never) had a snapshot of."""


@dataclass
class EventLog:
    """Every event of the match by tick, and what presentation has been told of them.

    `live` holds the events whose effects were fired and not cancelled. A rollback moves
    the events of the ticks it undoes into `doubt`; re-simulating a tick takes back
    those it produces again unchanged (no second effect), and cancels those it no longer
    produces, or produces differently (then the new one fires). What is not drained yet
    is settled before it is told: an effect fired and cancelled between two drains is
    never told at all, one cancelled and fired again unchanged is left alone.
    """

    by_tick: dict[int, tuple[Event, ...]] = field(default_factory=dict)
    live: dict[EventKey, Event] = field(default_factory=dict)
    doubt: dict[EventKey, Event] = field(default_factory=dict)
    _fired: dict[EventKey, Event] = field(default_factory=dict)
    _cancelled: dict[EventKey, Event] = field(default_factory=dict)

    def record(self, tick: int, events: Sequence[Event]) -> None:
        if events:
            self.by_tick[tick] = tuple(events)
        for event in events:
            key = event.key
            before = self.doubt.pop(key, None)
            if before is not None and before == event:
                self.live[key] = event  # happened again, just the same: nothing new
                continue
            if before is not None:
                self._cancel(before)  # happened again, but otherwise: show the new one
            self.live[key] = event
            self._fire(event)
        # Whatever the rollback undid at this tick and did not happen again is gone.
        for key in [k for k in self.doubt if k[0] <= tick]:
            self.live.pop(key, None)
            self._cancel(self.doubt.pop(key))

    def _fire(self, event: Event) -> None:
        key = event.key
        if self._cancelled.get(key) == event:
            del self._cancelled[key]  # taken back and given again before anyone saw
        else:
            self._fired[key] = event

    def _cancel(self, event: Event) -> None:
        key = event.key
        if self._fired.pop(key, None) is None:
            self._cancelled[key] = event  # presentation was told: tell it to undo
        # else: fired and cancelled between two drains, so never told at all

    def undo_from(self, tick: int) -> None:
        for t in [t for t in self.by_tick if t >= tick]:
            for event in self.by_tick.pop(t):
                self.doubt[event.key] = event

    def forget_before(self, tick: int) -> None:
        """Events older than any snapshot can never be cancelled: stop tracking them."""
        for key in [k for k in self.live if k[0] < tick]:
            del self.live[key]

    def drain(self) -> tuple[list[Event], list[Event]]:
        """(fire, cancel) since the last drain. Presentation cancels first, then fires:
        a key in both is an event replaced by a different one."""
        fired, cancelled = list(self._fired.values()), list(self._cancelled.values())
        self._fired, self._cancelled = {}, {}
        return fired, cancelled

    def all_events(self) -> list[Event]:
        return [e for t in sorted(self.by_tick) for e in self.by_tick[t]]


class MatchSession:
    def __init__(
        self,
        roster: Mapping[str, FighterDef],
        fighters: tuple[str, str],
        controllers: Sequence[Controller],
        *,
        seed: int = 0,
        config: MatchConfig | None = None,
        commands: Mapping[int, Sequence[str]] | None = None,
        snapshot_ticks: int = SNAPSHOT_TICKS,
        views: bool = True,
    ) -> None:
        """`views=False` for headless runs that draw nothing: no view is extracted."""
        if len(controllers) != 2:
            raise ValueError("a match needs one controller per side")
        self.roster = roster
        self.fighters = fighters
        self.seed = seed
        self.config = config or MatchConfig()
        self.state = new_game(roster, fighters, seed=seed, config=self.config)
        self.controllers = list(controllers)
        self.events = EventLog()
        self._ring: list[tuple[int, Snapshot] | None] = [None] * max(1, snapshot_ticks)
        # The input log: `_inputs[t]` is what ran (or runs) at tick t, and
        # `_known[t - _known_from][p]` whether player p's input there is confirmed (given
        # by its controller or set confirmed) or predicted; every tick before
        # `_known_from` is confirmed for both (only the input log grows with the match).
        # `_confirmed_through` is the first tick not confirmed for both.
        self._inputs: list[TickInput] = []
        self._known: list[list[bool]] = []
        self._known_from = 0
        self._confirmed_through = 0
        self._pairs: dict[TickInput, TickInput] = {}
        self._commands: dict[int, tuple[str, ...]] = {
            t: tuple(c) for t, c in (commands or {}).items()
        }
        self._pending: list[str] = []
        self._views = views
        # The views after the last tick and the one before it, to draw between.
        self.view: MatchView = extract(self.state)
        self.previous_view: MatchView = self.view

    # -- reading ---------------------------------------------------------------------

    @property
    def tick(self) -> int:
        """The next tick to run (ticks run so far)."""
        return self.state.tick

    @property
    def over(self) -> bool:
        return self.state.match.phase == "match_over"

    @property
    def confirmed_tick(self) -> int:
        """The last tick up to which every input is confirmed for both players (-1: none)."""
        known, base = self._known, self._known_from
        through = self._confirmed_through
        while through - base < len(known) and all(known[through - base]):
            through += 1
        self._confirmed_through = through
        if through - base >= SNAPSHOT_TICKS * 4:  # confirmed for good: keep no flags
            del known[: through - base]
            self._known_from = through
        return through - 1

    @property
    def inputs(self) -> tuple[TickInput, ...]:
        return tuple(self._inputs)

    def input_range(self, start: int, stop: int) -> tuple[TickInput, ...]:
        """The logged inputs of ticks start..stop-1 (a slice: no copy of the whole log)."""
        return tuple(self._inputs[start:stop])

    @property
    def logged(self) -> int:
        """Ticks in the input log (more than `tick` after a rollback stopped short)."""
        return len(self._inputs)

    def snapshot_at(self, tick: int) -> Snapshot | None:
        """The state at the start of `tick`, if the session still has it: the current
        tick, or one of the last `snapshot_ticks` in the ring."""
        if tick == self.state.tick:
            return save(self.state)
        slot = self._ring[tick % len(self._ring)] if 0 <= tick < self.state.tick else None
        return slot[1] if slot is not None and slot[0] == tick else None

    def is_confirmed(self, tick: int, player: int) -> bool:
        if not 0 <= tick < len(self._inputs):
            return False
        return tick < self._known_from or self._known[tick - self._known_from][player]

    def commands(self) -> dict[int, tuple[str, ...]]:
        return dict(self._commands)

    # -- running ---------------------------------------------------------------------

    def command(self, name: str) -> None:
        """Log a command (e.g. "restart_round"); it applies at the start of the next tick."""
        if name not in COMMANDS:
            raise ValueError(f"unknown command {name!r} (known: {', '.join(COMMANDS)})")
        self._pending.append(name)

    def advance(self) -> list[Event]:
        """Run one tick (or, after a rollback, re-simulate the next one from the log)."""
        return self._advance(view=True)

    def _advance(self, *, view: bool) -> list[Event]:
        state = self.state
        tick = state.tick
        if tick < len(self._inputs):
            tick_input = self._inputs[tick]
        else:
            tick_input = self._gather(state, tick)
            if self._pending:
                self._commands[tick] = (*self._commands.get(tick, ()), *self._pending)
                self._pending = []
        self._ring[tick % len(self._ring)] = (tick, save(state))
        events = step(state, tick_input, self._commands.get(tick, ()))
        self.events.record(tick, events)
        self.events.forget_before(tick - len(self._ring))
        if self._views and view:
            self.previous_view, self.view = self.view, extract(state)
        return events

    def _gather(self, state: GameState, tick: int) -> TickInput:
        pair = [0, 0]
        known = [True, True]
        for player in PLAYERS:
            buttons = self.controllers[player].buttons(state, player)
            if buttons is None:
                # Predict: the player's last input holds (GGPO's prediction).
                pair[player] = self._inputs[-1][player] if self._inputs else 0
                known[player] = False
            else:
                pair[player] = buttons
        self._inputs.append(self._pair(pair[0], pair[1]))
        self._known.append(known)
        return self._inputs[-1]

    def set_input(self, tick: int, player: int, buttons: int, *, confirmed: bool = True) -> bool:
        """Give a player's input for a tick already run: a late input confirmed, or (with
        `confirmed=False`) a new prediction. True if any logged input changed: roll back
        to `tick` and re-simulate.

        A confirmed input becomes the prediction of the predicted ticks after it, up to
        the next confirmed one (the player's last input holds). A confirmed input cannot
        be changed: a different one for it is refused.
        """
        if not 0 <= tick < len(self._inputs):
            raise ValueError(f"tick {tick} has not run (log holds 0..{len(self._inputs) - 1})")
        if self.is_confirmed(tick, player):
            if self._inputs[tick][player] != buttons:
                raise ValueError(
                    f"p{player + 1}'s input at tick {tick} is confirmed as "
                    f"{self._inputs[tick][player]}; it cannot become {buttons}"
                )
            return False
        changed = self._put(tick, player, buttons)
        if confirmed:
            base = self._known_from  # (tick is past it: its input was not confirmed)
            self._known[tick - base][player] = True
            for later in range(tick + 1, len(self._inputs)):
                if self._known[later - base][player]:
                    break
                changed = self._put(later, player, buttons) or changed
        return changed

    def _put(self, tick: int, player: int, buttons: int) -> bool:
        pair = list(self._inputs[tick])
        if pair[player] == buttons:
            return False
        pair[player] = buttons
        self._inputs[tick] = self._pair(pair[0], pair[1])
        return True

    def _pair(self, p1: int, p2: int) -> TickInput:
        """One tuple for each pair of buttons the match has seen (at most one per pair of
        button sets), so the log holds a reference a tick, not a tuple: a long match's
        memory grows by 8 bytes a tick, not 64."""
        pair = (p1, p2)
        return self._pairs.setdefault(pair, pair)

    def rollback_to(self, tick: int) -> None:
        """Load the state of `tick`; `advance()` then re-simulates from the input log.
        Rolling back to the current tick does nothing."""
        now = self.state.tick
        if tick == now:
            return
        slot = self._ring[tick % len(self._ring)] if tick >= 0 else None
        if slot is None or slot[0] != tick or tick > now:
            oldest = max(0, now - len(self._ring))
            raise RollbackError(
                f"cannot roll back to tick {tick}: the snapshots hold ticks {oldest}..{now - 1} "
                f"(and {now} is the current tick)"
            )
        load(self.state, slot[1])
        self.events.undo_from(tick)

    def resimulate(self, until: int, *, stop_when_over: bool = False) -> None:
        """After a rollback: advance through the log back up to tick `until` (or, with
        `stop_when_over`, to the tick the match ends on if that comes first: an online
        match ends on the first tick it is over). Views are extracted only for the last
        two ticks, the ones presentation draws between."""
        while self.state.tick < until:
            if stop_when_over and self.over:
                if self._views:
                    self.previous_view = self.view = extract(self.state)
                return
            self._advance(view=self.state.tick >= until - 2)

    def peek(self, tick_input: TickInput) -> MatchView:
        """The view one tick on with these inputs, without taking the tick: the state is
        put back and nothing is logged (a scripted scene looking for the frame to stop
        on)."""
        snapshot = save(self.state)
        step(self.state, tick_input)
        view = extract(self.state)
        load(self.state, snapshot)
        return view

    def drain_effects(self) -> tuple[list[Event], list[Event]]:
        """Events presentation has not been told of yet (fire), and those a rollback
        took back (cancel their effects)."""
        return self.events.drain()

    # -- keeping it --------------------------------------------------------------------

    def to_replay(self) -> Replay:
        """The match so far as a replay (every logged input must be confirmed)."""
        ticks = self.state.tick
        if self.confirmed_tick < ticks - 1:
            raise ValueError(
                f"inputs are confirmed only up to tick {self.confirmed_tick} of {ticks - 1}"
            )
        defs = [self.roster[f] for f in self.fighters]
        return Replay(
            seed=self.seed,
            fighters=self.fighters,
            fighter_digests=(defs[0].digest, defs[1].digest),
            derived_digests=(derived_digest(defs[0]), derived_digest(defs[1])),
            config=self.config,
            players=(self.controllers[0].label, self.controllers[1].label),
            inputs=tuple(self._inputs[:ticks]),
            commands=tuple(
                (t, c) for t in sorted(self._commands) if t < ticks for c in self._commands[t]
            ),
            checksum=checksum(self.state),
        )

    def match_end(self) -> MatchEnd | None:
        for tick in sorted(self.events.by_tick, reverse=True):
            for event in self.events.by_tick[tick]:
                if isinstance(event, MatchEnd):
                    return event
        return None


def replay_session(
    replay: Replay, roster: Mapping[str, FighterDef], *, views: bool = True
) -> MatchSession:
    """A session that plays a recording back: its inputs, its commands, at their ticks."""
    return MatchSession(
        roster,
        replay.fighters,
        [ReplayController(replay.inputs, label) for label in replay.players],
        seed=replay.seed,
        config=replay.config,
        commands=replay.command_log(),
        views=views,
    )
