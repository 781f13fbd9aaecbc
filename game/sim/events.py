"""What a tick tells the presentation: hits, blocks, throws, shocks, falls, round and match
ends.

`step` returns these; it never plays a sound or spawns a spark itself. Every event has a
`key`, (tick, kind, player or round): no two events of one tick share a key, and the same
happening re-simulated after a rollback has the same key again. The match session's event
log fires a presentation effect the first time a key appears and cancels it when a
rollback removes the key, so a re-simulated tick never shows or plays anything twice.
Players are 0 and 1.
"""

from __future__ import annotations

from dataclasses import dataclass

from game.sim.components import Vec3

# (tick, kind, who: the player, attacker or round the event is about)
EventKey = tuple[int, str, int]


@dataclass(frozen=True, slots=True)
class Hit:
    tick: int
    attacker: int
    defender: int
    move: str
    part: str  # "head", "torso" or "legs"
    point: Vec3  # world-space contact point
    head_direction: Vec3  # the blow's direction in the struck head's axes (X, Y, Z)
    damage: int
    knockdown: bool
    # A counter-hit: it struck a fighter in the startup of its own attack or throw.
    counter: bool = False
    # Where it struck from, relative to the defender's facing: "front", "side", "back".
    flank: str = "front"

    @property
    def key(self) -> EventKey:
        return (self.tick, "hit", self.attacker)


@dataclass(frozen=True, slots=True)
class Swing:
    """An attack began: a new move's first frame (a string's next blow and a rising
    attack too; not a held move turning into its variant)."""

    tick: int
    player: int
    move: str

    @property
    def key(self) -> EventKey:
        return (self.tick, "swing", self.player)


@dataclass(frozen=True, slots=True)
class TakeOff:
    """A jump left the floor (its landing is a ShockEvent, cause "landing")."""

    tick: int
    player: int

    @property
    def key(self) -> EventKey:
        return (self.tick, "take_off", self.player)


@dataclass(frozen=True, slots=True)
class Block:
    tick: int
    attacker: int
    defender: int
    move: str
    point: Vec3

    @property
    def key(self) -> EventKey:
        return (self.tick, "block", self.attacker)


@dataclass(frozen=True, slots=True)
class Throw:
    """A throw grabbed its victim (the slam to come is a Knockdown, unless it breaks free)."""

    tick: int
    attacker: int
    defender: int
    move: str
    point: Vec3  # where the victim was grabbed (its feet)

    @property
    def key(self) -> EventKey:
        return (self.tick, "throw", self.attacker)


@dataclass(frozen=True, slots=True)
class ThrowEscape:
    """The grabbed fighter broke free with P+G (or both grabbed at once): both separate."""

    tick: int
    attacker: int  # the one who threw
    defender: int  # the one who broke free
    move: str

    @property
    def key(self) -> EventKey:
        return (self.tick, "throw_escape", self.defender)


@dataclass(frozen=True, slots=True)
class ShockEvent:
    """The head's oscillator was (re)started: step 213."""

    tick: int
    player: int
    cause: str  # "blow", "ground" (a fall) or "landing" (a jump)
    s0: Vec3
    v0: Vec3

    @property
    def key(self) -> EventKey:
        return (self.tick, "shock", self.player)


@dataclass(frozen=True, slots=True)
class Knockdown:
    """A knocked-down fighter hit the floor (a ground-contact shock)."""

    tick: int
    player: int
    point: Vec3

    @property
    def key(self) -> EventKey:
        return (self.tick, "knockdown", self.player)


@dataclass(frozen=True, slots=True)
class RingOut:
    tick: int
    player: int

    @property
    def key(self) -> EventKey:
        return (self.tick, "ring_out", self.player)


@dataclass(frozen=True, slots=True)
class KO:
    tick: int
    player: int

    @property
    def key(self) -> EventKey:
        return (self.tick, "ko", self.player)


@dataclass(frozen=True, slots=True)
class RoundStart:
    tick: int
    round: int

    @property
    def key(self) -> EventKey:
        return (self.tick, "round_start", self.round)


@dataclass(frozen=True, slots=True)
class Fight:
    """The intro is over: FIGHT!"""

    tick: int
    round: int

    @property
    def key(self) -> EventKey:
        return (self.tick, "fight", self.round)


@dataclass(frozen=True, slots=True)
class RoundEnd:
    tick: int
    round: int
    winner: str  # "p1", "p2" or "draw"
    reason: str  # "ko", "double_ko", "ring_out", "time"

    @property
    def key(self) -> EventKey:
        return (self.tick, "round_end", self.round)


@dataclass(frozen=True, slots=True)
class MatchEnd:
    tick: int
    winner: str

    @property
    def key(self) -> EventKey:
        return (self.tick, "match_end", 0)


Event = (
    Hit
    | Swing
    | TakeOff
    | Block
    | Throw
    | ThrowEscape
    | ShockEvent
    | Knockdown
    | RingOut
    | KO
    | RoundStart
    | Fight
    | RoundEnd
    | MatchEnd
)
