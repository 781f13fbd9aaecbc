"""Scripted fights for tests: skip the intro, stand the fighters where a test wants them."""

from __future__ import annotations

from collections.abc import Mapping

from game.controllers import CpuController
from game.runner import MatchRun, run_match
from game.session import MatchSession
from game.sim.components import Transform
from game.sim.constants import ROUND_INTRO_TICKS
from game.sim.events import Event
from game.sim.fighters import FighterDef
from game.sim.inputs import NEUTRAL
from game.sim.state import GameState, MatchConfig, new_game
from game.sim.step import step


def fight_state(
    roster: Mapping[str, FighterDef],
    fighters: tuple[str, str] = ("kiko", "tetsu"),
    distance: float = 0.62,
    config: MatchConfig | None = None,
) -> GameState:
    """A state in the fight phase with the fighters `distance` apart, facing each other."""
    state = new_game(roster, fighters, seed=1, config=config)
    for _ in range(ROUND_INTRO_TICKS):
        step(state, NEUTRAL)
    assert state.match.phase == "fight"
    place(state, -distance / 2.0, distance / 2.0)
    return state


def cpu_session(
    roster: Mapping[str, FighterDef],
    fighters: tuple[str, str],
    levels: tuple[str, str] = ("normal", "normal"),
    *,
    seed: int = 0,
    config: MatchConfig | None = None,
) -> MatchSession:
    """A CPU-vs-CPU match session (no views: nothing is drawn)."""
    cpus = [CpuController(levels[0]), CpuController(levels[1])]
    return MatchSession(roster, fighters, cpus, seed=seed, config=config, views=False)


def play_cpu(
    roster: Mapping[str, FighterDef],
    fighters: tuple[str, str],
    levels: tuple[str, str] = ("normal", "normal"),
    *,
    seed: int = 0,
    max_ticks: int = 20_000,
    config: MatchConfig | None = None,
) -> MatchRun:
    """A CPU-vs-CPU match played through its session to the end (or `max_ticks`)."""
    return run_match(
        cpu_session(roster, fighters, levels, seed=seed, config=config), max_ticks=max_ticks
    )


def place(state: GameState, x1: float, x2: float) -> None:
    t1 = state.world.component(state.fighters[0], Transform)
    t2 = state.world.component(state.fighters[1], Transform)
    t1.x, t1.z, t1.facing_x, t1.facing_z = x1, 0.0, 1.0, 0.0
    t2.x, t2.z, t2.facing_x, t2.facing_z = x2, 0.0, -1.0, 0.0


def hold(state: GameState, p1: int, p2: int, ticks: int) -> list[Event]:
    """Hold these buttons for `ticks` ticks; every event that happened."""
    events: list[Event] = []
    for _ in range(ticks):
        events.extend(step(state, (p1, p2)))
    return events


def press(state: GameState, p1: int, p2: int, then: int = 0, ticks: int = 40) -> list[Event]:
    """Press for one tick, then hold `then` buttons (both players) for the rest."""
    events = hold(state, p1, p2, 1)
    events.extend(hold(state, then, then, ticks - 1))
    return events


def of_type(events: list[Event], kind: type) -> list:  # type: ignore[type-arg]
    return [e for e in events if isinstance(e, kind)]
