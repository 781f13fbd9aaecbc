"""The one object that holds everything that must roll back, and its save / load / checksum.

GGPO's contract: all game state in one place, `save`, `load`, advance without drawing, and
a checksum. Here that is the ECS world (fighters), the match (phase, round, timer, round
wins), the integer tick and the RNG. Fighter definitions and the match config are
read-only data the state points at; they are not saved because they never change.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from operator import attrgetter
from typing import Any

from game.sim.components import (
    STATE_NAMES,
    Action,
    Controls,
    Fighter,
    Freeze,
    Health,
    Juggle,
    Motion,
    Reads,
    Shield,
    Shock,
    Struck,
    Transform,
)
from game.sim.constants import (
    RING_HALF_SIZE_M,
    ROUND_SECONDS,
    ROUNDS_TO_WIN,
    START_DISTANCE_M,
    TICK_HZ,
)
from game.sim.ecs import Entity, World, WorldSnapshot
from game.sim.encoding import EncodingError, write, write_name
from game.sim.fighters import FighterDef
from game.sim.rng import seed_state

PHASES = ("intro", "fight", "round_over", "match_over")
# Round and match results name players as the CLI and replays do.
PLAYER_NAMES = ("p1", "p2")
DRAW = "draw"


@dataclass(frozen=True, slots=True)
class MatchConfig:
    """The rules a match is played under; recorded in replays. Every source of a config
    (the command line, a replay file) keeps it inside CONFIG_RANGES."""

    round_seconds: int = ROUND_SECONDS
    rounds_to_win: int = ROUNDS_TO_WIN
    ring_half_size_m: float = RING_HALF_SIZE_M
    # Kids mode, per player: bit 0 player 1, bit 1 player 2 (one button pressed three
    # times in a row plays the fighter's showcase combo).
    kids: int = 0

    def kids_mode(self, player: int) -> bool:
        return bool(self.kids >> player & 1)

    @property
    def round_ticks(self) -> int:
        return self.round_seconds * TICK_HZ


# The ranges a match's rules must fall in, from the command line or a replay alike: a
# real match is far inside them. The fighters start START_DISTANCE_M apart, so a smaller
# ring would start them out of it.
CONFIG_RANGES: dict[str, tuple[float, float]] = {
    "round_seconds": (1, 3600),
    "rounds_to_win": (1, 99),
    "ring_half_size_m": (START_DISTANCE_M / 2.0 + 0.5, 100.0),
    "kids": (0, 3),
}
# The longest match anything runs or records: two hours of ticks (memory stays bounded,
# a replay of it is under 2 MiB).
MAX_MATCH_TICKS = 2 * 60 * 60 * TICK_HZ


@dataclass(frozen=True, slots=True)
class RoundResult:
    round: int
    winner: str  # "p1", "p2" or "draw"
    reason: str  # "ko", "ring_out", "time", "double_ko"
    ticks: int  # ticks the round was fought


@dataclass(slots=True)
class MatchState:
    phase: str = "intro"
    round: int = 1
    phase_ticks: int = 0
    timer_ticks: int = 0
    wins: tuple[int, int] = (0, 0)
    results: tuple[RoundResult, ...] = ()
    winner: str | None = None
    # Attacks (and throws) each side has started this round: a record for tests and
    # tables. It decides nothing (time-over goes by health alone: match_rules).
    attacks_started: tuple[int, int] = (0, 0)


@dataclass(slots=True)
class GameState:
    world: World
    roster: Mapping[str, FighterDef]
    config: MatchConfig
    fighters: tuple[Entity, Entity]
    match: MatchState = field(default_factory=MatchState)
    tick: int = 0
    rng: int = 0

    def fighter_def(self, entity: Entity) -> FighterDef:
        return self.roster[self.world.component(entity, Fighter).fighter_id]


# The fields of GameState that `save` reads, and those that never change in a match
# (read-only data the state points at). Every field is one or the other: checked below at
# import and by the tests, so a new field cannot silently escape save, load and checksum.
SAVED_FIELDS = ("tick", "rng", "match", "world")
STATIC_FIELDS = ("roster", "config", "fighters")
MATCH_FIELDS = tuple(f.name for f in fields(MatchState))

# One value per name in SAVED_FIELDS, in that order: the tick, the RNG state, the match's
# field values (in MATCH_FIELDS order) and the world's snapshot.
Snapshot = tuple[Any, ...]


def new_game(
    roster: Mapping[str, FighterDef],
    fighter_ids: tuple[str, str],
    *,
    seed: int = 0,
    config: MatchConfig | None = None,
) -> GameState:
    """A match at its first tick: round 1's intro, both fighters at their marks."""
    for fid in fighter_ids:
        if fid not in roster:
            known = ", ".join(roster)
            raise KeyError(f"unknown fighter {fid!r} (known: {known})")
    cfg = config or MatchConfig()
    world = World()
    entities = []
    for player, fid in enumerate(fighter_ids):
        entities.append(
            world.create_entity(
                Fighter(player, fid),
                Transform(0.0, 0.0, 0.0, 1.0, 0.0),
                Motion(),
                Controls(),
                Action(),
                Health(roster[fid].health, roster[fid].health),
                Freeze(),
                Shock(),
                Shield(),
                Struck(),
                Juggle(),
                Reads(),
            )
        )
    state = GameState(world, roster, cfg, (entities[0], entities[1]), rng=seed_state(seed))
    start_round(state)
    return state


def start_round(state: GameState) -> None:
    """Put both fighters back at their marks with full health and still heads."""
    world = state.world
    half = START_DISTANCE_M / 2.0
    for entity in state.fighters:
        player = world.component(entity, Fighter).player
        side = -1.0 if player == 0 else 1.0
        world.add_component(entity, Transform(side * half, 0.0, 0.0, -side, 0.0))
        world.add_component(entity, Motion())
        world.add_component(entity, Action())
        hp = state.fighter_def(entity).health
        world.add_component(entity, Health(hp, hp))
        world.add_component(entity, Freeze())
        world.add_component(entity, Shock())
        world.add_component(entity, Shield())
        world.add_component(entity, Struck())
        world.add_component(entity, Juggle())
    state.match.phase = "intro"
    state.match.phase_ticks = 0
    state.match.attacks_started = (0, 0)
    state.match.timer_ticks = state.config.round_ticks


def restart_round(state: GameState) -> None:
    """The pause menu's RESTART ROUND: the round in play starts again (a decided round
    goes on to the next as usual)."""
    if state.match.phase in ("intro", "fight"):
        start_round(state)


def save(state: GameState) -> Snapshot:
    """Everything that rolls back, as immutable nested tuples (cheap: a shallow read):
    one value per name in SAVED_FIELDS, in that order."""
    return tuple([read(state) for read in _READERS])


def load(state: GameState, snapshot: Snapshot) -> None:
    """Make `state` exactly the state `save` read."""
    for put, value in zip(_WRITERS, snapshot, strict=True):
        put(state, value)


def checksum(state: GameState) -> str:
    """A 64-bit hex digest of the saved state: equal states, equal checksums, any process."""
    return checksum_of(save(state))


def checksum_of(snapshot: Snapshot) -> str:
    return hashlib.blake2b(encode_snapshot(snapshot), digest_size=8).hexdigest()


def encode_snapshot(snapshot: Snapshot) -> bytes:
    """The snapshot's canonical bytes (`game.sim.encoding`): every value with its field's
    name, components under their stable `STATE_NAMES`, never a class's name."""
    out = bytearray()
    for name, value in zip(SAVED_FIELDS, snapshot, strict=True):
        write_name(out, name)
        _ENCODERS.get(name, write)(out, value)
    return bytes(out)


def _encode_match(out: bytearray, values: tuple[Any, ...]) -> None:
    for name, value in zip(MATCH_FIELDS, values, strict=True):
        write_name(out, name)
        write(out, value)


def _encode_world(out: bytearray, snapshot: WorldSnapshot) -> None:
    next_entity, stores = snapshot
    write(out, next_entity)
    for header, rows in sorted((_component_header(kind), rows) for kind, rows in stores):
        out += header
        write(out, rows)


def _put_tick(state: GameState, value: int) -> None:
    state.tick = value


def _put_rng(state: GameState, value: int) -> None:
    state.rng = value


def _put_match(state: GameState, values: tuple[Any, ...]) -> None:
    state.match = MatchState(*values)


def _put_world(state: GameState, snapshot: WorldSnapshot) -> None:
    state.world.restore(snapshot)


_match_values: Callable[[MatchState], tuple[Any, ...]] = attrgetter(*MATCH_FIELDS)
# How each saved field is read into a snapshot, put back, and (where it is not a plain
# value) encoded: one entry per name in SAVED_FIELDS, checked below.
_READ: dict[str, Callable[[GameState], Any]] = {
    "tick": attrgetter("tick"),
    "rng": attrgetter("rng"),
    "match": lambda state: _match_values(state.match),
    "world": lambda state: state.world.snapshot(),
}
_WRITE: dict[str, Callable[[GameState, Any], None]] = {
    "tick": _put_tick,
    "rng": _put_rng,
    "match": _put_match,
    "world": _put_world,
}
_ENCODERS: dict[str, Callable[[bytearray, Any], None]] = {
    "match": _encode_match,
    "world": _encode_world,
}
_READERS = tuple(_READ[name] for name in SAVED_FIELDS)
_WRITERS = tuple(_WRITE[name] for name in SAVED_FIELDS)
_HEADERS: dict[type, bytes] = {}


def _component_header(kind: type) -> bytes:
    """A component's stable name and field names, encoded once."""
    header = _HEADERS.get(kind)
    if header is None:
        name = STATE_NAMES.get(kind)
        if name is None:
            raise EncodingError(
                f"component {kind.__name__} has no stable name in components.STATE_NAMES"
            )
        out = bytearray()
        write_name(out, name)
        write(out, tuple(f.name for f in fields(kind)))
        header = _HEADERS[kind] = bytes(out)
    return header


def _check_fields() -> None:
    if not set(SAVED_FIELDS) == set(_READ) == set(_WRITE):
        raise TypeError("every name in SAVED_FIELDS needs a reader and a writer in state.py")
    declared = set(SAVED_FIELDS) | set(STATIC_FIELDS)
    actual = {f.name for f in fields(GameState)}
    if declared != actual:
        raise TypeError(
            f"GameState fields {sorted(actual ^ declared)} are neither saved nor static: "
            "add each to SAVED_FIELDS or STATIC_FIELDS in game/sim/state.py"
        )


_check_fields()


def result_rows(state: GameState) -> list[dict[str, object]]:
    return [
        {"round": r.round, "winner": r.winner, "reason": r.reason, "ticks": r.ticks}
        for r in state.match.results
    ]
