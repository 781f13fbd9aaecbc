"""Components: the plain data a fighter entity is made of.

Each is a slotted dataclass holding only immutable values, so `World.snapshot` can read
them shallowly (see `ecs.py`). Vectors are tuples; units are in the field names where
they are not obvious. Distances are metres, velocities metres per tick, time in ticks.
"""

from __future__ import annotations

from dataclasses import dataclass

from game.sim.kinds import ActionKind

Vec3 = tuple[float, float, float]
# A press tick for a button never pressed (far enough back to pair with no real press).
NEVER = -(1 << 30)


@dataclass(slots=True)
class Fighter:
    """Who this entity is: player slot (0 or 1) and the fighter definition's key."""

    player: int
    fighter_id: str


@dataclass(slots=True)
class Transform:
    """Position of the fighter's feet centre and its facing, a unit vector in the floor plane.

    World axes: x along the ring, y up, z across the ring.
    """

    x: float
    y: float
    z: float
    facing_x: float
    facing_z: float


@dataclass(slots=True)
class Motion:
    """Velocity in metres per tick and whether the feet are on the floor."""

    vx: float = 0.0
    vy: float = 0.0
    vz: float = 0.0
    grounded: bool = True


@dataclass(slots=True)
class Controls:
    """This tick's held buttons, last tick's, and the press buffer.

    `buffered` holds the buttons of the last press waiting to come out, kept for
    `buffer_ticks` more ticks of the fighter's own time, so a press made a few frames
    before a move ends (or a string's window opens) still comes out (a standard input
    buffer); `attack_tick` is the tick of the last P or K press and `buffered_stick` the
    directions held with it: a buffered D+K is a D+K move when it comes out even if the
    stick is back at neutral by then. `stick_ticks` are the last ticks up, down, back and
    forward were held (a motion: D, then F+P); `tap_ticks` the last fresh presses of up
    and down, and `tapped` the direction of a double tap made on `tapped_tick` (a
    sidestep), kept as a press is.
    The chord: `chord` is every P, K and G pressed from `chord_tick` (its first press) to
    CHORD_TICKS after it, pressed together (P+K, P+G, K+G); `chord_used` the part of it
    a move that came out has taken (it is not buffered again when the chord grows).
    `buffered` holds G only as part of a chord with P or K (G alone is a guard, held).
    `punch_tick`, `kick_tick` and `guard_tick` are the ticks P, K and G were last
    pressed: P and G pressed within CHORD_TICKS of each other are a throw escape.
    """

    held: int = 0
    previous: int = 0
    buffered: int = 0
    buffer_ticks: int = 0
    buffered_stick: int = 0
    stick_ticks: tuple[int, int, int, int] = (NEVER, NEVER, NEVER, NEVER)
    tap_ticks: tuple[int, int] = (NEVER, NEVER)
    tapped: int = 0
    tapped_tick: int = NEVER
    # Kids mode: the attack button pressed last on its own and how many times in a row;
    # whether the showcase combo waits for the fighter to be free, and the tick it began
    # (NEVER: none playing).
    repeat: int = 0
    repeats: int = 0
    showcase_armed: bool = False
    showcase_tick: int = NEVER
    attack_tick: int = NEVER
    punch_tick: int = NEVER
    kick_tick: int = NEVER
    guard_tick: int = NEVER
    chord: int = 0
    chord_tick: int = NEVER
    chord_used: int = 0

    def clear_buffer(self) -> None:
        """The buffered press came out (or must not): nothing waits, and the chord's
        buttons so far are spent."""
        self.buffered = self.buffer_ticks = self.buffered_stick = 0
        self.chord_used = self.chord


@dataclass(slots=True)
class Action:
    """What the fighter is doing: a move from its data, or a built-in state.

    `frame` is 1 on the action's first tick. `duration` 0 means open-ended (held moves,
    airborne states). `connected` is set once an attack has hit or been blocked, so one
    move touches the opponent at most once.
    """

    # The move's name or, for a built-in state, the state's (its kind's value).
    name: str = ActionKind.IDLE.value
    kind: ActionKind = ActionKind.IDLE
    frame: int = 1
    duration: int = 0
    connected: bool = False
    # Built-in states remember the move that put the fighter in them (hitstun, down).
    cause: str = ""
    # A held variant: the ticks its plain move ran before it turned (hold_frame - 1), so
    # one watching counts the blow from its press (`actions.move_age`); `frame` counts
    # the variant's own frame data from the turn. 0 for any other action.
    held_frames: int = 0


@dataclass(slots=True)
class Health:
    hp: int
    max_hp: int


@dataclass(slots=True)
class Freeze:
    """Hitstop and invulnerability, as the last tick each lasts (inclusive; -1 = none).

    Hitstop: a fighter neither moves nor advances its action. Ticks, not countdowns, so
    every system of a tick agrees on whether the fighter is frozen.
    """

    hitstop_until: int = -1
    invulnerable_until: int = -1

    def in_hitstop(self, tick: int) -> bool:
        """Whether the fighter is frozen on `tick` (the one test every system and view uses)."""
        return self.hitstop_until >= tick


@dataclass(slots=True)
class Shock:
    """The head's shock oscillator, patent formula (1), per axis (x, y, z).

    `s` is the scale deviation S, `u` the rotating partner of the exact step (u = V0 at
    the shock). `pending_v0` / `pending_s0` are a shock received this tick, applied by
    the shock-scale system after it advances the oscillator (step 213).
    """

    s: Vec3 = (0.0, 0.0, 0.0)
    u: Vec3 = (0.0, 0.0, 0.0)
    pending_v0: Vec3 | None = None
    pending_s0: Vec3 | None = None
    pending_cause: str = ""
    # Frames since the last shock; the presentation shows the freshest blow.
    ticks_since: int = 0


@dataclass(slots=True)
class Shield:
    """Embodiment 2's mesh shield and the light head shake a blocked blow causes.

    `shake_ticks` counts down through `swings * swing_ticks` ticks of back-and-forth
    head shake; the renderer turns the count into an angle.
    """

    up: bool = False
    crouching: bool = False
    shake_ticks: int = 0


@dataclass(slots=True)
class Struck:
    """The last move that touched the fighter (a blow struck or blocked, a throw that
    grabbed it): its name, `level` (a blow's "high", "mid" or "low"; a throw's "throw")
    and the tick it touched, and how many moves in a row touched it that the same
    defence stops: a standing guard stops highs and mids (P, P, K is three in a row), a
    crouching one lows, and throws are one kind. What a player remembers of the
    opponent's habit ("he keeps going high"), and what the CPU reads it by."""

    move: str = ""
    level: str = ""
    tick: int = NEVER
    streak: int = 0
    # The record before the last touch, (move, level, tick, streak): what a reader that
    # must not see a touch younger than online play's corrections (the CPU) reads while
    # the last is still that young, so a corrected input cannot change what it reads.
    previous: tuple[str, str, int, int] = ("", "", NEVER, 0)

    def remember(self, move: str, level: str, tick: int) -> None:
        self.previous = (self.move, self.level, self.tick, self.streak)
        same = _DEFENCE.get(level, level) == _DEFENCE.get(self.level, self.level)
        self.streak = self.streak + 1 if same else 1
        self.move, self.level, self.tick = move, level, tick


@dataclass(slots=True)
class Juggle:
    """How many blows have struck the fighter in the air since a launcher sent it up:
    each does less damage (`combat.JUGGLE_DAMAGE_PCT`), and at the limit it falls out of
    reach."""

    hits: int = 0


@dataclass(slots=True)
class Reads:
    """What the fighter has watched its opponent choose, over the whole match: the
    opponent's last moves as each began (a blow, a throw, a sidestep, a walk), oldest
    first, as (tick begun, move name). A choice the opponent turned into another within
    a chord's ticks (a jab that became P+K, a step that became a blow), or held on into
    its held variant, is the one it became. What a player learns of a loop ("after two
    jabs he always sweeps"), and what the CPU predicts by (`game.sim.sequences`)."""

    moves: tuple[tuple[int, str], ...] = ()

    def remember(self, tick: int, name: str, keep: int, merge_ticks: int) -> None:
        moves = self.moves
        if moves and tick - moves[-1][0] <= merge_ticks:
            moves = moves[:-1]
        self.moves = (*moves, (tick, name))[-keep:]

    def turned(self, begun: int, name: str) -> None:
        """The move begun on tick `begun` turned into `name` (a charge held on): the
        same choice, the one it became."""
        if self.moves and self.moves[-1][0] == begun:
            self.moves = (*self.moves[:-1], (begun, name))


# The defence that stops a blow of each level (`Struck`'s streaks), where it is not the
# level itself: a standing guard stops both highs and mids.
_DEFENCE = {"high": "stand", "mid": "stand"}


# Each component's name in the state's canonical encoding (`state.checksum`): stable
# names, so renaming or moving a class changes no checksum. Every component the world
# holds must have one; the encoding refuses one that does not.
STATE_NAMES: dict[type, str] = {
    Fighter: "fighter",
    Transform: "transform",
    Motion: "motion",
    Controls: "controls",
    Action: "action",
    Health: "health",
    Freeze: "freeze",
    Shock: "shock",
    Shield: "shield",
    Struck: "struck",
    Juggle: "juggle",
    Reads: "reads",
}
