"""Tuning values shared by every fighter, with units in their names.

Per-fighter and per-move numbers live in `assets/`; these are the rules of the world.
"""

from __future__ import annotations

TICK_HZ = 60
TICK_SECONDS = 1.0 / TICK_HZ

# Formula (2)'s output clamp: the drawn head never flips, vanishes or balloons.
SCALE_MIN = 0.5
SCALE_MAX = 1.8

# The head on which a move's `shock_peak_pct` is stated (between rubber and wood).
REFERENCE_HARDNESS_HZ = 4.0
REFERENCE_HALF_LIFE_MS = 110.0

GRAVITY_MPS2 = 24.0
# Horizontal speed kept per tick by a sliding fighter (knock-back, block push-back).
GROUND_FRICTION_PER_TICK = 0.8
# A press made up to this many ticks before the fighter is free (or a string's window
# opens) still comes out, on the first tick it can; ticks frozen in hitstop do not count.
INPUT_BUFFER_TICKS = 8

# Default match rules (a `MatchConfig` can change them).
ROUND_SECONDS = 30
ROUNDS_TO_WIN = 2
RING_HALF_SIZE_M = 2.6
# Below the ring's edge, where a fighter who falls out lands.
OUTSIDE_FLOOR_M = -0.6
START_DISTANCE_M = 2.0
ROUND_INTRO_TICKS = 90  # "ROUND 1" ... "FIGHT!"
ROUND_OVER_TICKS = 150  # K.O. / TIME / RING OUT, then the winner's pose
