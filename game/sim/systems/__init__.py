"""The systems of one tick, one module each, in the patent's order (Fig. 2 with Fig. 4 and
Fig. 11 inside it). `step.SYSTEMS` runs them in this order and no other:

1. input.read_input                (201) both players' stick and buttons
2. moves.select_moves              (202) each fighter's motion: moves, walking, guarding,
                                   jumping; actions that run out
3. motion.move_fighters            movement, landing, ring edge, pushing apart, facing
4. throws.resolve_throws           grabs, the escape window, carrying and slamming the
                                   thrown (before blows: a grabbed fighter is untouchable)
5. combat.detect_hits              (211) 3D hit test of attack volumes on hurt volumes and
                                   shields; the level rule; hits, blocks, hitstop
6. shock_scale.update_shock        (212-215) each head's damped oscillation, S' = 1 + S
7. shield.update_shields           (221-228) the mesh shield up or down, the head shake
8. match_rules.apply_match_rules   round intro, timer, KO, ring-out, time-over, match end

Each is a plain function `(state, inputs, events) -> None` over the world's components,
reached through `world.query` where it works fighter by fighter. Frame data are integers;
positions are metres and velocities metres per tick.
"""

from __future__ import annotations

from game.sim.systems.combat import detect_hits
from game.sim.systems.input import read_input
from game.sim.systems.match_rules import apply_match_rules
from game.sim.systems.motion import move_fighters
from game.sim.systems.moves import select_moves
from game.sim.systems.shield import update_shields
from game.sim.systems.shock_scale import update_shock
from game.sim.systems.throws import resolve_throws

__all__ = [
    "apply_match_rules",
    "detect_hits",
    "move_fighters",
    "read_input",
    "resolve_throws",
    "select_moves",
    "update_shields",
    "update_shock",
]
