"""Replay files: the per-tick inputs of a match plus what is needed to start it again.

Format (JSON, UTF-8), version 2:

    {
      "format": "chibi-shock-replay",
      "version": 2,
      "seed": 7,                                  # the match's RNG seed, 0..2^64 - 1
      "fighters": ["bonbon", "tetsu"],            # p1, p2 fighter ids
      "fighter_digests": ["...", "..."],          # their data files' digests
      "derived_digests": ["...", "..."],          # what loading computed from them
      "config": {"round_seconds": 30, "rounds_to_win": 2, "ring_half_size_m": 2.6, "kids": 0},
      "players": ["cpu:normal", "human"],         # who played (information only)
      "ticks": 3000,                              # number of recorded ticks
      "inputs": "0a10...",                        # 4 hex digits a tick: p1 byte, p2 byte
      "commands": [[812, "restart_round"]],       # logged between ticks: [tick, name]
      "checksum": "81c7ce3eaac857c0"              # state checksum after the last tick
    }

Every field is checked in its range: the seed 0..2^64 - 1, at most MAX_MATCH_TICKS ticks,
each command at a recorded tick, at most MAX_COMMANDS_PER_TICK a tick and
MAX_COMMANDS in all, the digests and the checksum 16 hexadecimal digits. (The players'
labels are information only, any strings: a `pattern:...` label has no set length.)

`derived_digests` cover the numbers computed when the fighters load (the shock law's
constants, hitboxes and hurt volumes placed by forward kinematics): a replay recorded on
a machine whose maths gives other numbers is refused with that reason, rather than
replaying to a misleading checksum mismatch. Version 1 files (checksums of an older
state encoding) are refused. Inputs are relative bitmasks (`game.sim.inputs.Buttons`),
so replaying needs neither the CPU nor any device. No pickle: a replay is data, safe to
open from anywhere. Writing goes to a temporary file renamed into place, so a crash never
leaves half a replay.
"""

from __future__ import annotations

import json
import re
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from game.files import atomic_write
from game.sim.encoding import digest
from game.sim.fighters import FighterDef
from game.sim.inputs import TickInput
from game.sim.rng import MASK64
from game.sim.state import CONFIG_RANGES, MAX_MATCH_TICKS, MatchConfig
from game.sim.step import COMMANDS
from game.sim.tables import clip

FORMAT = "chibi-shock-replay"
VERSION = 2
# A replay of the longest match (state.MAX_MATCH_TICKS, 4 hex digits a tick) and its
# other fields fit in this with room to spare; a bigger file is refused before it is read.
MAX_BYTES = 4 << 20
# Commands come from the pause menu (RESTART ROUND), one at a time: a tick never logs
# more than this, a match (a pause, a cursor move and a confirm each) never this many.
MAX_COMMANDS_PER_TICK = 4
MAX_COMMANDS = 10_000
DIGEST_HEX = 16  # the fighters' digests and the state checksum: 64-bit, in hexadecimal


_HEX = re.compile(r"[0-9a-fA-F]*")  # (digests and the checksum are compared lower-cased)


class ReplayError(ValueError):
    """A replay file that cannot be played, with the file and what is wrong."""


@dataclass(frozen=True)
class Replay:
    seed: int
    fighters: tuple[str, str]
    fighter_digests: tuple[str, str]
    derived_digests: tuple[str, str]
    config: MatchConfig
    players: tuple[str, str]
    inputs: tuple[TickInput, ...]
    # (tick, command name), in the order they were logged.
    commands: tuple[tuple[int, str], ...]
    checksum: str

    def command_log(self) -> dict[int, tuple[str, ...]]:
        """The commands by tick, each tick's in the order logged (linear in their count)."""
        log: dict[int, list[str]] = {}
        for tick, name in self.commands:
            log.setdefault(tick, []).append(name)
        return {tick: tuple(names) for tick, names in log.items()}

    def to_json(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "version": VERSION,
            "seed": self.seed,
            "fighters": list(self.fighters),
            "fighter_digests": list(self.fighter_digests),
            "derived_digests": list(self.derived_digests),
            "config": {
                "round_seconds": self.config.round_seconds,
                "rounds_to_win": self.config.rounds_to_win,
                "ring_half_size_m": self.config.ring_half_size_m,
                "kids": self.config.kids,
            },
            "players": list(self.players),
            "ticks": len(self.inputs),
            "inputs": "".join(f"{a:02x}{b:02x}" for a, b in self.inputs),
            "commands": [[tick, name] for tick, name in self.commands],
            "checksum": self.checksum,
        }


def save_replay(path: Path, replay: Replay) -> None:
    """Write atomically: the old file (if any) stays whole until the new one is."""
    text = json.dumps(replay.to_json(), indent=1) + "\n"
    try:
        atomic_write(path, text.encode("utf-8"))
    except OSError as exc:
        raise ReplayError(f"{path}: cannot write: {exc.strerror}") from None


def load_replay(path: Path) -> Replay:
    """Read and check a replay; any way it is unusable is one `ReplayError` line."""
    text = _read_text(path)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ReplayError(
            f"{path}: truncated or corrupt (bad JSON at line {exc.lineno}, column {exc.colno})"
        ) from None
    except (RecursionError, ValueError):
        # Nested past the parser's depth, or a number past the integer digit limit.
        raise ReplayError(f"{path}: corrupt (JSON nested too deep or a number too long)") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise ReplayError(f'{path}: not a Chibi Shock replay (no "format": "{FORMAT}")')
    version = data.get("version")
    if version != VERSION:
        raise ReplayError(
            f"{path}: replay version {clip(repr(version))} is not supported "
            f"(this game reads {VERSION})"
        )

    def field(name: str, kind: type | tuple[type, ...]) -> Any:
        if name not in data:
            raise ReplayError(f"{path}: {name}: missing")
        value = data[name]
        if not isinstance(value, kind) or isinstance(value, bool):
            raise ReplayError(f"{path}: {name}: wrong type ({type(value).__name__})")
        return value

    seed = field("seed", int)
    if not 0 <= seed <= MASK64:
        raise ReplayError(f"{path}: seed: {clip(str(seed))} is outside 0..2^64 - 1")
    fighters = field("fighters", list)
    digests = field("fighter_digests", list)
    derived = field("derived_digests", list)
    players = field("players", list)
    for name, value in (
        ("fighters", fighters),
        ("fighter_digests", digests),
        ("derived_digests", derived),
        ("players", players),
    ):
        if len(value) != 2 or not all(isinstance(v, str) for v in value):
            raise ReplayError(f"{path}: {name}: expected two strings")
    for name, value in (("fighter_digests", digests), ("derived_digests", derived)):
        if not all(_is_digest(v) for v in value):
            raise ReplayError(f"{path}: {name}: expected two {DIGEST_HEX}-digit hex digests")
    config = _config(path, field("config", dict))
    ticks = field("ticks", int)
    if not 0 <= ticks <= MAX_MATCH_TICKS:
        raise ReplayError(f"{path}: ticks: {clip(str(ticks))} is outside 0..{MAX_MATCH_TICKS}")
    hex_inputs = field("inputs", str)
    if len(hex_inputs) != ticks * 4:
        raise ReplayError(
            f"{path}: inputs: {ticks} ticks recorded but {len(hex_inputs) // 4} present "
            "(truncated or corrupt)"
        )
    if not _HEX.fullmatch(hex_inputs):  # (bytes.fromhex would skip spaces)
        raise ReplayError(f"{path}: inputs: not hexadecimal (corrupt)")
    raw = bytes.fromhex(hex_inputs)
    inputs = tuple((raw[i], raw[i + 1]) for i in range(0, len(raw), 2))
    commands = []
    entries = field("commands", list)
    if len(entries) > MAX_COMMANDS:
        raise ReplayError(
            f"{path}: commands: {len(entries)} commands, more than a match logs ({MAX_COMMANDS})"
        )
    per_tick: dict[int, int] = {}
    for i, entry in enumerate(entries):
        ok = (
            isinstance(entry, list)
            and len(entry) == 2
            and type(entry[0]) is int
            and 0 <= entry[0] < ticks
            and isinstance(entry[1], str)
            and entry[1] in COMMANDS
        )
        if not ok:
            known = ", ".join(COMMANDS)
            raise ReplayError(
                f"{path}: commands[{i}]: expected [tick in 0..{ticks - 1}, one of {known}]"
            )
        per_tick[entry[0]] = per_tick.get(entry[0], 0) + 1
        if per_tick[entry[0]] > MAX_COMMANDS_PER_TICK:
            raise ReplayError(
                f"{path}: commands[{i}]: more than {MAX_COMMANDS_PER_TICK} commands at tick "
                f"{entry[0]}"
            )
        commands.append((entry[0], entry[1]))
    checksum = field("checksum", str)
    if not _is_digest(checksum):
        raise ReplayError(
            f"{path}: checksum: expected {DIGEST_HEX} hex digits, got {clip(repr(checksum))}"
        )
    return Replay(
        seed=seed,
        fighters=(fighters[0], fighters[1]),
        fighter_digests=(digests[0].lower(), digests[1].lower()),
        derived_digests=(derived[0].lower(), derived[1].lower()),
        config=config,
        players=(players[0], players[1]),
        inputs=inputs,
        commands=tuple(commands),
        checksum=checksum.lower(),
    )


def _is_digest(text: str) -> bool:
    return len(text) == DIGEST_HEX and _HEX.fullmatch(text) is not None


def _read_text(path: Path) -> str:
    """The file's text: a regular file (never a FIFO or a device, which could block or
    never end) of at most MAX_BYTES, UTF-8."""
    try:
        if not stat.S_ISREG(path.stat().st_mode):
            raise ReplayError(f"{path}: not a regular file, not a replay")
        with path.open("rb") as f:
            data = f.read(MAX_BYTES + 1)
    except FileNotFoundError:
        raise ReplayError(f"{path}: file not found") from None
    except OSError as exc:
        raise ReplayError(f"{path}: cannot read: {exc.strerror}") from None
    if len(data) > MAX_BYTES:
        raise ReplayError(f"{path}: larger than {MAX_BYTES >> 20} MiB: not a replay")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise ReplayError(f"{path}: not a replay (not UTF-8 text)") from None


def _config(path: Path, cfg: dict[str, Any]) -> MatchConfig:
    """The match rules, in the ranges the `sim` command accepts them (CONFIG_RANGES)."""

    def number(name: str, kind: type[int] | type[float], default: float | None = None) -> float:
        value = cfg.get(name, default)
        if value is None:
            raise ReplayError(f"{path}: config.{name}: missing")
        # An integer field takes an integer; a float field a float or an integer. Never a
        # bool, which JSON's true/false would otherwise pass as 1/0.
        accepted = int if kind is int else (int, float)
        if not isinstance(value, accepted) or isinstance(value, bool):
            expected = "an integer" if kind is int else "a number"
            raise ReplayError(
                f"{path}: config.{name}: expected {expected}, got {type(value).__name__}"
            )
        problem = config_problem(name, value)
        if problem:
            raise ReplayError(f"{path}: config.{name}: {problem}")
        return value

    unknown = sorted(set(cfg) - set(CONFIG_RANGES))
    if unknown:
        raise ReplayError(f"{path}: config.{clip(unknown[0])}: unknown field")
    return MatchConfig(
        round_seconds=int(number("round_seconds", int)),
        rounds_to_win=int(number("rounds_to_win", int)),
        ring_half_size_m=float(number("ring_half_size_m", float)),
        # (Recorded before Kids mode existed: off.)
        kids=int(number("kids", int, default=0)),
    )


def config_problem(name: str, value: float) -> str | None:
    """What is wrong with a match rule's value (None: nothing), by CONFIG_RANGES."""
    low, high = CONFIG_RANGES[name]
    if not low <= value <= high:  # (False for NaN)
        return f"{clip(str(value))} is outside {low:g}..{high:g}"
    return None


def check_fighters(path: Path, replay: Replay, roster: dict[str, FighterDef]) -> None:
    """The replay's fighters must exist and have the data it was recorded with."""
    for fid, files, derived in zip(
        replay.fighters, replay.fighter_digests, replay.derived_digests, strict=True
    ):
        if fid not in roster:
            raise ReplayError(f"{path}: fighters: no fighter {clip(fid)!r} in this game")
        if roster[fid].digest != files:
            raise ReplayError(
                f"{path}: fighter_digests: {clip(fid)!r} has changed since this replay was recorded"
            )
        if derived_digest(roster[fid]) != derived:
            raise ReplayError(
                f"{path}: derived_digests: {clip(fid)!r} loads to different numbers on this "
                "machine than where the replay was recorded (floating-point maths differ), "
                "so it cannot replay exactly"
            )


def derived_digest(fighter: FighterDef) -> str:
    """A digest of what loading computed from the fighter's files: the shock law's
    constants, hitboxes and hurt volumes placed by forward kinematics, per-tick speeds,
    shock strengths. Two machines whose maths differ get different digests."""
    return digest(
        (
            fighter.law,
            fighter.hurt,
            fighter.shields,
            fighter.moves,
            fighter.fall_shock_strength,
            fighter.launch_rise_per_tick,
            fighter.launch_travel_per_tick,
            fighter.gravity_per_tick2,
            fighter.landing_pancake_c,
        )
    )
