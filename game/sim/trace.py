"""The shock trace: a fighter at rest takes one blow (or two), tick by tick.

Runs the real shock-scale system (`systems.update_shock`) on a real state, so the trace
shows what the game does, and reports the law's parameters so anyone can check the
numbers against formula (1) and (2).
"""

from __future__ import annotations

from collections.abc import Mapping

from game.sim.components import Shock, Vec3
from game.sim.constants import TICK_SECONDS
from game.sim.events import Event
from game.sim.fighters import AttackData, FighterDef
from game.sim.inputs import NEUTRAL
from game.sim.kinds import ATTACK
from game.sim.shock import AXES, initial_velocity, pancake_s0, scale
from game.sim.state import new_game
from game.sim.systems import update_shock

AXIS_DIRECTIONS: dict[str, Vec3] = {
    "x": (1.0, 0.0, 0.0),
    "y": (0.0, -1.0, 0.0),
    "z": (0.0, 0.0, -1.0),
}


def shock_trace(
    roster: Mapping[str, FighterDef],
    fighter_id: str,
    move_name: str,
    from_axis: str,
    ticks: int,
    rehit_tick: int | None = None,
) -> dict[str, object]:
    fighter = roster[fighter_id]
    move = fighter.moves[move_name]
    if move.kind is not ATTACK:
        raise ValueError(f"{move_name} is not an attack")
    if from_axis not in AXES:
        raise ValueError(f"--from must be x, y or z, not {from_axis!r}")
    state = new_game(roster, (fighter_id, fighter_id))
    entity = state.fighters[1]
    shock = state.world.component(entity, Shock)
    s0, v0 = _shock_of(move.attack, fighter, from_axis)
    events: list[Event] = []
    rows: list[list[float]] = []
    for i in range(ticks):
        if i in (0, rehit_tick):
            shock.pending_v0 = v0
            shock.pending_s0 = s0
        update_shock(state, NEUTRAL, events)
        state.tick += 1
        rows.append(list(scale(shock.s)))
    law = fighter.law
    return {
        "params": {
            "k": law.k,
            "omega": law.omega,
            "dt": TICK_SECONDS,
            "v0": list(v0),
            "s0": list(s0 if s0 is not None else (0.0, 0.0, 0.0)),
            "fighter": fighter_id,
            "material": fighter.material.name,
            "move": move_name,
            "from": from_axis,
            "rehit": rehit_tick,
        },
        "scale": rows,
    }


def _shock_of(attack: AttackData, fighter: FighterDef, from_axis: str) -> tuple[Vec3 | None, Vec3]:
    if attack.pancake is not None:
        return pancake_s0(*attack.pancake), (0.0, 0.0, 0.0)
    direction = AXIS_DIRECTIONS[from_axis]
    strength = attack.shock_strength
    return None, initial_velocity(direction, strength, fighter.material.volume_keeping)


def trace_list(roster: Mapping[str, FighterDef]) -> dict[str, object]:
    return {"fighters": {fid: [m.name for m in f.attacks] for fid, f in roster.items()}}
