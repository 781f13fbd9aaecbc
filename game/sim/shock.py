"""The shock scale: patent embodiment 1, formula (1) and (2), as an exact per-tick update.

Formula (1), per axis a:  S_a(t) = e^(-k t) (S_a0 cos(w t) + (1/w) V_a0 sin(w t)).
We keep the pair (S, u) with u(0) = V0. Over one tick the pair turns through a damped
rotation (E = e^(-k dt), C = cos(w dt), s = sin(w dt)):

    S <- E (C S + (s/w) u)        u <- E (-w s S + C u)

which reproduces (1) exactly at every tick, and makes a new shock the patent's rule
[0042] by construction: keep the current S as S0, set u to the new V0. The constants are
computed once per material when the fighter is loaded, never inside a tick, so the tick
itself is only multiplications and additions (identical on every IEEE-754 machine).

Formula (2): the drawn scale is S' = 1 + S, clamped to [SCALE_MIN, SCALE_MAX] so an axis
never flips or vanishes under a storm of re-hits. The clamp is on the output only: the
oscillator state stays the exact law.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from game.sim.components import Vec3
from game.sim.constants import (
    REFERENCE_HALF_LIFE_MS,
    REFERENCE_HARDNESS_HZ,
    SCALE_MAX,
    SCALE_MIN,
    TICK_SECONDS,
)

AXES = ("x", "y", "z")

# Fig. 6: signs of (Vx0, Vy0, Vz0) by the axis the blow travels along, in the head's own
# axes (X sideways, Y up, Z forward). +V: that axis swells first; -V: it squashes first.
FIG6_SIGNS: dict[int, Vec3] = {
    0: (-1.0, +1.0, +1.0),  # from X (the side)
    1: (+1.0, -1.0, +1.0),  # from Y (the top)
    2: (-1.0, +1.0, -1.0),  # from Z (the front)
}


@dataclass(frozen=True, slots=True)
class ShockLaw:
    """A material's oscillator constants: hardness gives omega, viscosity gives k."""

    omega: float  # rad/s
    k: float  # 1/s
    e: float  # e^(-k dt)
    c: float  # cos(omega dt)
    s_over_w: float  # sin(omega dt) / omega
    w_s: float  # omega * sin(omega dt)
    # |V| that gives a unit first peak on this material: V = peak * peak_gain.
    peak_gain: float

    @classmethod
    def from_material(cls, hardness_hz: float, half_life_ms: float) -> ShockLaw:
        omega = 2.0 * math.pi * hardness_hz
        k = math.log(2.0) / (half_life_ms / 1000.0)
        dt = TICK_SECONDS
        return cls(
            omega=omega,
            k=k,
            e=math.exp(-k * dt),
            c=math.cos(omega * dt),
            s_over_w=math.sin(omega * dt) / omega,
            w_s=omega * math.sin(omega * dt),
            peak_gain=peak_gain(omega, k),
        )

    def advance(self, s: Vec3, u: Vec3) -> tuple[Vec3, Vec3]:
        """One tick of the exact update for all three axes."""
        e, c, sw, ws = self.e, self.c, self.s_over_w, self.w_s
        sx, sy, sz = s
        ux, uy, uz = u
        return (
            (e * (c * sx + sw * ux), e * (c * sy + sw * uy), e * (c * sz + sw * uz)),
            (e * (c * ux - ws * sx), e * (c * uy - ws * sy), e * (c * uz - ws * sz)),
        )

    def closed_form(self, s0: float, v0: float, t: float) -> float:
        """Formula (1) itself, for tests and the trace tool."""
        return math.exp(-self.k * t) * (
            s0 * math.cos(self.omega * t) + v0 / self.omega * math.sin(self.omega * t)
        )


def peak_gain(omega: float, k: float) -> float:
    """sqrt(w^2 + k^2) e^(k t*), t* = atan(w/k)/w: the |V| per unit of first-peak height."""
    t_peak = math.atan2(omega, k) / omega
    return math.hypot(omega, k) * math.exp(k * t_peak)


# The material on which a move's `shock_peak_pct` is measured. A move's |V| is a property
# of the blow alone (as in the patent); softer heads then swing wider, harder ones ring
# smaller and faster.
REFERENCE_LAW = ShockLaw.from_material(REFERENCE_HARDNESS_HZ, REFERENCE_HALF_LIFE_MS)


def strength_from_peak(peak_fraction: float) -> float:
    """A designer's peak squash (on the reference material) -> the patent's |V| (1/s)."""
    return peak_fraction * REFERENCE_LAW.peak_gain


def dominant_axis(direction: Vec3) -> int:
    """0, 1 or 2: the axis the blow travels along most. Ties go to the earlier axis."""
    ax, ay, az = abs(direction[0]), abs(direction[1]), abs(direction[2])
    if ax >= ay and ax >= az:
        return 0
    return 1 if ay >= az else 2


def initial_velocity(direction: Vec3, strength: float, volume_keeping: bool) -> Vec3:
    """V0 per axis from Fig. 6 for a blow along `direction` (head axes), |V| = strength.

    The default is the patent's equal magnitudes. With `volume_keeping` ([0043] allows
    per-axis magnitudes) the two swelling axes get half, so the head keeps its volume to
    first order.
    """
    axis = dominant_axis(direction)
    sx, sy, sz = FIG6_SIGNS[axis]
    if not volume_keeping:
        return (sx * strength, sy * strength, sz * strength)
    weights = [0.5, 0.5, 0.5]
    weights[axis] = 1.0
    return (sx * strength * weights[0], sy * strength * weights[1], sz * strength * weights[2])


def pancake_s0(flat_axis: int, c: float) -> Vec3:
    """[0044] the senbei state: the two other axes start at c > 0, the flat axis at 0."""
    values = [c, c, c]
    values[flat_axis] = 0.0
    return (values[0], values[1], values[2])


def scale(s: Vec3) -> Vec3:
    """Formula (2): S' = 1 + S per axis, kept inside [SCALE_MIN, SCALE_MAX]."""
    lo, hi = SCALE_MIN, SCALE_MAX
    return (
        min(hi, max(lo, 1.0 + s[0])),
        min(hi, max(lo, 1.0 + s[1])),
        min(hi, max(lo, 1.0 + s[2])),
    )
